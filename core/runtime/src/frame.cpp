#include "standee/runtime/frame.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "standee/runtime/views.h"

namespace standee {

double signedAzimuthDeg(double viewerX, double viewerZ, double characterX, double characterZ) {
  // Viewer direction d = (-sin a, 0, cos a)  =>  a = atan2(-dx, dz).
  const double dx = viewerX - characterX, dz = viewerZ - characterZ;
  double degrees = std::atan2(-dx, dz) * 180.0 / std::numbers::pi;
  if (degrees < 0) degrees += 360.0;
  if (degrees >= 360.0) degrees -= 360.0;
  return degrees;
}

BillboardBasis billboardBasis(double azimuthDeg, double tiltDeg) {
  const double a = azimuthDeg * kRadiansPerDegree, tilt = tiltDeg * kRadiansPerDegree;
  const double normal[3] = {-std::sin(a), 0.0, std::cos(a)};
  BillboardBasis basis;
  basis.right = {static_cast<float>(std::cos(a)), 0.0f, static_cast<float>(std::sin(a))};
  for (std::size_t k = 0; k < 3; ++k)
    basis.up[k] = static_cast<float>((k == 1 ? std::cos(tilt) : 0.0) - normal[k] * std::sin(tilt));
  return basis;
}

namespace {

// The foreshortening f of a drawing `drawnAbove` from above (layerShift).
double foreshortening(double drawnAbove, double ringElevationDeg) {
  return 1.0 - drawnAbove + drawnAbove * std::cos(ringElevationDeg * kRadiansPerDegree);
}

}  // namespace

LayerShift layerShift(double depthPx, double azimuthFromViewDeg, double elevationDeg, double tiltDeg, double drawnAbove,
                      double ringElevationDeg) {
  const double a = azimuthFromViewDeg * kRadiansPerDegree, e = elevationDeg * kRadiansPerDegree;
  const double facing = std::max(std::cos((elevationDeg - tiltDeg) * kRadiansPerDegree), kMinPlaneFacing);
  const double down = drawnAbove == 0 ? std::sin(e) / facing
                                      : foreshortening(drawnAbove, ringElevationDeg) * std::sin(e) / facing -
                                            drawnAbove * std::sin(ringElevationDeg * kRadiansPerDegree);
  return {depthPx * std::sin(a), depthPx * std::cos(a) * down};
}

double drawingVerticalScale(double drawnAbove, double ringElevationDeg) {
  return 1.0 / std::max(foreshortening(drawnAbove, ringElevationDeg), kMinPlaneFacing);
}

void buildSnapDrawList(const Project& project, const std::vector<std::array<int, 2>>& drawingSizes, double azimuthDeg,
                       std::vector<DrawItem>& out) {
  out.clear();
  const View view = sectorView(azimuthDeg);
  for (std::size_t index = 0; index < project.parts.size(); ++index) {
    const PartView& pv = project.parts[index].view(view);
    if (pv.absent) continue;
    const int texture = drawingTextureIndex(static_cast<int>(index), view);
    const auto size = drawingSizes[static_cast<std::size_t>(texture)];
    const auto x0 = static_cast<float>(pv.placement.x), y0 = static_cast<float>(pv.placement.y);
    const auto w = static_cast<float>(size[0]), h = static_cast<float>(size[1]);
    DrawItem item;
    item.part = static_cast<int>(index);
    item.view = view;
    item.texture = texture;
    item.drawOrder = pv.drawOrder;
    item.quad = {CanvasVertex{x0, y0, 0, 0}, CanvasVertex{x0 + w, y0, w, 0}, CanvasVertex{x0 + w, y0 + h, w, h},
                 CanvasVertex{x0, y0 + h, 0, h}};
    out.push_back(item);
  }
  // Insertion sort: stable (equal draw orders keep the file's part order) and, unlike
  // std::stable_sort, it never allocates a buffer.
  for (std::size_t i = 1; i < out.size(); ++i) {
    const DrawItem item = out[i];
    std::size_t j = i;
    for (; j > 0 && out[j - 1].drawOrder > item.drawOrder; --j) out[j] = out[j - 1];
    out[j] = item;
  }
}

}  // namespace standee
