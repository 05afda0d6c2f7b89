#include "standee/authoring/reports/morph_comparison.h"

#include <memory>

#include "standee/runtime/shape_interpolation.h"

namespace standee::authoring {

std::string_view morphMethodName(MorphMethod method) {
  switch (method) {
    case MorphMethod::Bdh:
      return "bdh";
    case MorphMethod::Arap:
      return "arap";
    case MorphMethod::Linear:
      return "linear";
    case MorphMethod::CrossFade:
      return "cross-fade";
    case MorphMethod::Snap:
      return "snap";
  }
  return "?";
}

CharacterInstance::MorphFactory morphFactoryFor(MorphMethod method, int* fallbacks) {
  if (method != MorphMethod::Arap && method != MorphMethod::Linear) return {};
  return [method, fallbacks](const TransitionData& d) -> std::unique_ptr<MeshInterpolator> {
    Eigen::MatrixX2d y0 = d.morphUvSource, y1 = d.morphUvTarget;
    y0.col(0).array() += d.sourcePlacement.x;
    y0.col(1).array() += d.sourcePlacement.y;
    y1.col(0).array() += d.targetPlacement.x;
    y1.col(1).array() += d.targetPlacement.y;
    if (method == MorphMethod::Linear) return std::make_unique<LinearInterpolator>(y0, y1);
    auto arap = ArapInterpolator::create(TriMesh2{y0, d.morphTriangles}, y1);
    if (!arap) {
      if (fallbacks) ++*fallbacks;
      return nullptr;
    }
    return std::move(*arap);
  };
}

}  // namespace standee::authoring
