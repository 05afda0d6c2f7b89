// The rules of editing a character's depth by hand, in one place for the editor's panels and
// the CLI (the panels only choose widgets): a λ set by hand is overridden, so automatic λ leaves
// it alone; letting it follow the drawings again takes the automatic value; a draw order set by
// hand is pinned. The automatic λ of a document is gathered from its drawings one way.
#pragma once

#include <cstddef>
#include <string>

#include "standee/authoring/build/auto_lambda.h"
#include "standee/authoring/document/edit_document.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

/// λ of one part view set by hand: marked overridden.
void setLambdaByHand(Project& project, std::size_t part, View view, double lambda);
/// Overridden: λ stays as set. Not overridden: λ follows the drawings, `automatic` now.
void setLambdaOverridden(Project& project, std::size_t part, View view, bool overridden, double automatic);
/// The draw order of one part view set by hand: pinned.
void setDrawOrderByHand(Project& project, std::size_t part, View view, int drawOrder);
/// Pinned: automatic λ leaves this draw order alone.
void setDrawOrderPinned(Project& project, std::size_t part, View view, bool pinned);

/// The automatic λ of the document's drawings (as they are in the document, saved or not) for
/// the zero part and ranking of `params` (`zeroPart` empty: the project's own).
AutoLambda automaticLambda(const EditDocument& document, const AutoLambdaParams& params = {});
/// Applies `automatic` (from automaticLambda(document, params); overridden values kept, draw
/// orders re-derived where not pinned) as one undo step, and keeps a `params.zeroPart` that names
/// a part as the project's zero part. Returns the number of values changed (0: no step).
int applyAutomaticLambda(EditDocument& document, const AutoLambda& automatic, const AutoLambdaParams& params = {});
/// The same for the document's automatic λ now.
int applyAutomaticLambda(EditDocument& document, const AutoLambdaParams& params = {});

}  // namespace standee::authoring
