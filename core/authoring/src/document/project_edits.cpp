#include "standee/authoring/document/project_edits.h"

#include <optional>
#include <vector>

#include "standee/authoring/document/document_commands.h"

namespace standee::authoring {

void setLambdaByHand(Project& project, std::size_t part, View view, double lambda) {
  PartView& pv = project.parts[part].view(view);
  pv.lambda = lambda;
  pv.lambdaOverride = true;
}

void setLambdaOverridden(Project& project, std::size_t part, View view, bool overridden, double automatic) {
  PartView& pv = project.parts[part].view(view);
  pv.lambdaOverride = overridden;
  if (!overridden) pv.lambda = automatic;
}

void setDrawOrderByHand(Project& project, std::size_t part, View view, int drawOrder) {
  PartView& pv = project.parts[part].view(view);
  pv.drawOrder = drawOrder;
  pv.drawOrderOverride = true;
}

void setDrawOrderPinned(Project& project, std::size_t part, View view, bool pinned) {
  project.parts[part].view(view).drawOrderOverride = pinned;
}

AutoLambda automaticLambda(const EditDocument& document, const AutoLambdaParams& params) {
  const Project& project = document.project();
  PartViewDrawings drawings(project.parts.size());
  for (std::size_t p = 0; p < project.parts.size(); ++p)
    for (View v : kAllViews) drawings(p, v) = document.images(p, v).drawing;
  return computeAutoLambda(project, drawings, params);
}

int applyAutomaticLambda(EditDocument& document, const AutoLambda& automatic, const AutoLambdaParams& params) {
  int changed = 0;
  editProject(document, "apply automatic λ", [&](Project& p) {
    const bool newZero = !params.zeroPart.empty() && p.findPart(params.zeroPart) && p.lambdaZeroPart != params.zeroPart;
    if (newZero) p.lambdaZeroPart = params.zeroPart;
    changed = applyAutoLambda(p, automatic);
    return changed > 0 || newZero;
  });
  return changed;
}

int applyAutomaticLambda(EditDocument& document, const AutoLambdaParams& params) {
  return applyAutomaticLambda(document, automaticLambda(document, params), params);
}

}  // namespace standee::authoring
