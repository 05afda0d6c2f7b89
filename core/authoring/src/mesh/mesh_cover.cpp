// Cover and spill of a drawing mesh: its triangles rasterised exactly onto the pixel grid.
#include <algorithm>
#include <cmath>
#include <vector>

#include "standee/authoring/mesh/alpha_mesh.h"

namespace standee::authoring {
namespace {

double polygonArea(const std::vector<Vec2>& polygon) {
  double area = 0;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    area += polygon[j].x * polygon[i].y - polygon[i].x * polygon[j].y;
  }
  return area / 2;
}

// Sutherland-Hodgman against one axis-aligned half-plane: keeps coordinate `axis` (0 x, 1 y)
// >= bound when `keepAbove`, else <= bound.
void clip(std::vector<Vec2>& polygon, int axis, double bound, bool keepAbove, std::vector<Vec2>& scratch) {
  scratch.clear();
  auto coordinate = [axis](Vec2 p) { return axis == 0 ? p.x : p.y; };
  auto in = [&](Vec2 p) { return keepAbove ? coordinate(p) >= bound : coordinate(p) <= bound; };
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 p = polygon[i], q = polygon[(i + 1) % polygon.size()];
    const bool pIn = in(p), qIn = in(q);
    if (pIn) scratch.push_back(p);
    if (pIn != qIn) {
      const double t = (bound - coordinate(p)) / (coordinate(q) - coordinate(p));
      scratch.push_back({p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t});
    }
  }
  polygon.swap(scratch);
}

}  // namespace

MeshCover measureCover(const DrawingMesh& mesh, const Image& drawing, int alphaThreshold) {
  MeshCover out;
  const int w = drawing.width, h = drawing.height;
  // Covered area of every pixel of the image; the mesh's area off the image is spill outright.
  std::vector<double> covered(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0);
  std::vector<Vec2> polygon, scratch;
  for (const auto& t : mesh.triangles) {
    const Vec2 a = mesh.vertices[static_cast<std::size_t>(t[0])], b = mesh.vertices[static_cast<std::size_t>(t[1])],
               c = mesh.vertices[static_cast<std::size_t>(t[2])];
    const double area = polygonArea({a, b, c});
    out.meshArea += area;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::floor(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::floor(std::max({a.y, b.y, c.y}))));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        polygon.assign({a, b, c});
        clip(polygon, 0, x, true, scratch);
        if (polygon.size() >= 3) clip(polygon, 0, x + 1, false, scratch);
        if (polygon.size() >= 3) clip(polygon, 1, y, true, scratch);
        if (polygon.size() >= 3) clip(polygon, 1, y + 1, false, scratch);
        if (polygon.size() >= 3)
          covered[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] +=
              std::abs(polygonArea(polygon));
      }
    }
  }
  double overOpaque = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (drawing.alpha(x, y) < alphaThreshold) continue;
      const double area =
          covered[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
      ++out.opaquePixels;
      overOpaque += std::min(1.0, area);
      if (area < 0.999) ++out.uncoveredPixels;
    }
  }
  out.cover = out.opaquePixels > 0 ? 1.0 - static_cast<double>(out.uncoveredPixels) / out.opaquePixels : 1.0;
  out.spill = out.meshArea > 0 ? std::max(0.0, out.meshArea - overOpaque) / out.meshArea : 0.0;
  return out;
}

}  // namespace standee::authoring
