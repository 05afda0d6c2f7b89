#include "standee/runtime/frame.h"

#include <cmath>
#include <numbers>

namespace standee {

double signedAzimuthDeg(double viewerX, double viewerZ, double characterX, double characterZ) {
  // Viewer direction d = (-sin a, 0, cos a)  =>  a = atan2(-dx, dz).
  const double dx = viewerX - characterX, dz = viewerZ - characterZ;
  double degrees = std::atan2(-dx, dz) * 180.0 / std::numbers::pi;
  if (degrees < 0) degrees += 360.0;
  if (degrees >= 360.0) degrees -= 360.0;
  return degrees;
}

void buildSnapDrawList(const Project& project, const std::vector<std::array<int, 2>>& drawingSizes, double azimuthDeg,
                       std::vector<DrawItem>& out) {
  out.clear();
  const View view = sectorView(azimuthDeg);
  const double scale = 1.0 / project.pixelsPerUnit;
  for (std::size_t index = 0; index < project.parts.size(); ++index) {
    const PartView& pv = project.parts[index].view(view);
    if (pv.absent) continue;
    const int texture = drawingTextureIndex(static_cast<int>(index), view);
    const auto size = drawingSizes[static_cast<std::size_t>(texture)];
    const auto x0 = static_cast<float>((pv.placement.x - project.anchor.x) * scale);
    const auto x1 = static_cast<float>((pv.placement.x + size[0] - project.anchor.x) * scale);
    const auto y0 = static_cast<float>((project.anchor.y - pv.placement.y) * scale);
    const auto y1 = static_cast<float>((project.anchor.y - pv.placement.y - size[1]) * scale);
    DrawItem item;
    item.part = static_cast<int>(index);
    item.view = view;
    item.texture = texture;
    item.drawOrder = pv.drawOrder;
    item.quad = {PlaneVertex{x0, y0, 0, 0}, PlaneVertex{x1, y0, 1, 0}, PlaneVertex{x1, y1, 1, 1},
                 PlaneVertex{x0, y1, 0, 1}};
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
