#include "standee/authoring/build/auto_lambda.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "standee/authoring/mesh/mesh_build.h"
#include "standee/runtime/views.h"

namespace standee::authoring {
namespace {

/// Alpha-weighted horizontal centroid on the canvas, or nullopt for an absent or empty drawing.
std::optional<double> canvasCentroidX(const Project& project, const PartViewDrawings& drawings, int part, View view) {
  const PartView& pv = project.parts[static_cast<std::size_t>(part)].view(view);
  if (pv.absent || static_cast<std::size_t>(part) >= drawings.parts() || !drawings(part, view)) return std::nullopt;
  const Image& image = *drawings(part, view);
  double weight = 0, sum = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const double a = image.alpha(x, y);
      weight += a;
      sum += a * (x + 0.5);
    }
  }
  if (weight <= 0) return std::nullopt;
  return pv.placement.x + sum / weight;
}

/// Mean of the available estimates.
std::optional<double> mean(std::optional<double> a, std::optional<double> b) {
  if (a && b) return 0.5 * (*a + *b);
  return a ? a : b;
}

}  // namespace

AutoLambda computeAutoLambda(const Project& project, const PartViewDrawings& drawings, const AutoLambdaParams& params) {
  AutoLambda out;
  const int partCount = static_cast<int>(project.parts.size());
  out.depths.resize(project.parts.size());
  out.lambda.assign(project.parts.size(), {});
  const double axis = project.anchor.x;
  for (int p = 0; p < partCount; ++p) {
    auto centroid = [&](View v) { return canvasCentroidX(project, drawings, p, v); };
    auto offset = [&](View v, double sign) -> std::optional<double> {
      auto x = centroid(v);
      if (!x) return std::nullopt;
      return sign * (*x - axis);
    };
    // The character faces the front viewer. Seen from its right side, its front is on the
    // canvas' right; from its left side, on the canvas' left. Seen from the front, its right
    // side is on the canvas' left; from the rear, on the canvas' right.
    out.depths[static_cast<std::size_t>(p)] = {mean(offset(View::Right, +1), offset(View::Left, -1)),
                                               mean(offset(View::Front, -1), offset(View::Rear, +1))};
    const std::string& name = project.parts[static_cast<std::size_t>(p)].name;
    if (!out.depths[static_cast<std::size_t>(p)][0])
      out.warnings.push_back({"", name, "drawn in neither the left nor the right view: its front and rear λ are 0"});
    if (!out.depths[static_cast<std::size_t>(p)][1])
      out.warnings.push_back({"", name, "drawn in neither the front nor the rear view: its left and right λ are 0"});
  }
  const std::string& zeroPart = params.zeroPart.empty() ? project.lambdaZeroPart : params.zeroPart;
  if (!zeroPart.empty()) {
    const Part* zero = project.findPart(zeroPart);
    if (!zero) {
      out.warnings.push_back({"", zeroPart, "the zero part of λ is not a part; the character's axis is used"});
    } else {
      const auto index = static_cast<std::size_t>(zero - project.parts.data());
      const auto reference = out.depths[index];
      for (auto& d : out.depths) {
        for (std::size_t axisIndex = 0; axisIndex < 2; ++axisIndex)
          if (d[axisIndex] && reference[axisIndex]) *d[axisIndex] -= *reference[axisIndex];
      }
    }
  }

  const double unit = project.depthUnitPx > 0 ? project.depthUnitPx : 1.0;
  for (View view : kAllViews) {
    const double theta = viewCentreDegrees(view) * kRadiansPerDegree;
    const double c = std::abs(std::cos(theta)) < 1e-12 ? 0.0 : std::cos(theta);
    const double s = std::abs(std::sin(theta)) < 1e-12 ? 0.0 : std::sin(theta);
    std::vector<double> measured(project.parts.size());
    for (std::size_t p = 0; p < project.parts.size(); ++p) {
      const auto& [front, right] = out.depths[p];
      measured[p] = (c != 0.0 ? c * front.value_or(0.0) : 0.0) + (s != 0.0 ? s * right.value_or(0.0) : 0.0);
      measured[p] /= unit;
    }
    if (params.ranked) {
      // Groups of nearly equal depth, numbered outward from the group holding depth 0.
      std::vector<std::size_t> order(measured.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return measured[a] < measured[b]; });
      std::vector<int> group(measured.size(), 0);
      int current = 0;
      for (std::size_t i = 1; i < order.size(); ++i) {
        if (measured[order[i]] - measured[order[i - 1]] > params.rankTolerance) ++current;
        group[order[i]] = current;
      }
      std::size_t nearest = 0;
      for (std::size_t p = 1; p < measured.size(); ++p)
        if (std::abs(measured[p]) < std::abs(measured[nearest])) nearest = p;
      const int zeroGroup = measured.empty() ? 0 : group[nearest];
      for (std::size_t p = 0; p < measured.size(); ++p) measured[p] = group[p] - zeroGroup;
    }
    for (std::size_t p = 0; p < measured.size(); ++p)
      out.lambda[p][static_cast<std::size_t>(viewIndex(view))] = std::round(measured[p] * 100.0) / 100.0 + 0.0;
  }
  return out;
}

int applyAutoLambda(Project& project, const AutoLambda& automatic) {
  int changed = 0;
  for (View view : kAllViews) {
    std::vector<std::size_t> present;
    for (std::size_t p = 0; p < project.parts.size(); ++p) {
      PartView& pv = project.parts[p].view(view);
      if (pv.absent) continue;
      present.push_back(p);
      if (!pv.lambdaOverride && p < automatic.lambda.size()) {
        const double value = automatic.lambda[p][static_cast<std::size_t>(viewIndex(view))];
        if (pv.lambda != value) {
          pv.lambda = value;
          ++changed;
        }
      }
    }
    // Rank by λ among every present part; a pinned part keeps its own number.
    std::stable_sort(present.begin(), present.end(), [&](std::size_t a, std::size_t b) {
      const PartView& pa = project.parts[a].view(view);
      const PartView& pb = project.parts[b].view(view);
      if (pa.lambda != pb.lambda) return pa.lambda < pb.lambda;
      return pa.drawOrder < pb.drawOrder;
    });
    for (std::size_t rank = 0; rank < present.size(); ++rank) {
      PartView& pv = project.parts[present[rank]].view(view);
      if (pv.drawOrderOverride || pv.drawOrder == static_cast<int>(rank)) continue;
      pv.drawOrder = static_cast<int>(rank);
      ++changed;
    }
  }
  return changed;
}

}  // namespace standee::authoring
