// Automatic λ (product.md §2.1 step 5, paper §3 and fig. 4): each part's depth is read from
// where it is drawn in the cardinal views, then turned into λ for every view.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "standee/authoring/mesh/mesh_build.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

struct AutoLambdaParams {
  /// λ = 0 at this part's depth in every view; empty = the project's lambdaZeroPart, and when
  /// that is empty too the character's vertical axis (the anchor), the paper's "middle point".
  std::string zeroPart;
  /// The paper's regular intervals: consecutive integers in depth order (parts closer than
  /// `rankTolerance` λ units share a value). Off: λ is the measured depth in units of
  /// depthUnitPx, which makes the parallax match a 3D figure of those depths.
  bool ranked = false;
  double rankTolerance = 0.5;
};

/// The measured depths and the λ they give, for every part and view.
struct AutoLambda {
  /// Per part: depth toward the front viewer and toward the right-side viewer, canvas pixels,
  /// relative to the anchor (or the zero part). nullopt where no cardinal drawing tells it.
  std::vector<std::array<std::optional<double>, 2>> depths;
  /// Per part, indexed by viewIndex(): the automatic λ (0 where the depth is unknown).
  std::vector<std::array<double, kViewCount>> lambda;
  std::vector<Warning> warnings;  ///< Parts whose depth some view cannot tell, an unknown zero part.
};

/// Computes λ from the drawings (one per partViewSlot(), as loadDrawings() returns them).
/// Depth toward the front viewer comes from the horizontal centroid in the right view (the
/// front is on the canvas' right there) and the left view (on its left), averaged; depth
/// toward the right-side viewer from the front and rear views. The value for a view at
/// azimuth θ is the depth along that viewer's direction, front·cos θ + right·sin θ: rear and
/// left are the negated front and right values, and the diagonal views get the projection
/// rather than the paper's copy of the left and right values (the parallax of a part at
/// 45° is the projection, so the copy over- or under-shifts parts that are far to the front).
AutoLambda computeAutoLambda(const Project& project, const PartViewDrawings& drawings,
                             const AutoLambdaParams& params = {});

/// Writes the automatic values into every present part view without lambdaOverride, and
/// re-derives the draw order of every view from λ (higher λ later; ties keep the current
/// order) for part views without drawOrderOverride. Returns how many part views changed.
int applyAutoLambda(Project& project, const AutoLambda& automatic);

}  // namespace standee::authoring
