#include "standee/authoring/reports/software_raster.h"
#include "standee/runtime/frame.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace standee::authoring {

namespace {

struct Texel {
  float r = 0, g = 0, b = 0, a = 0;  // premultiplied
};

Texel fetch(const Image* image, float u, float v) {
  if (!image) return {};
  const int x = static_cast<int>(std::floor(u)), y = static_cast<int>(std::floor(v));
  if (x < 0 || y < 0 || x >= image->width || y >= image->height) return {};
  const std::uint8_t* p = image->pixel(x, y);
  const float a = p[3] / 255.f;
  return {p[0] / 255.f * a, p[1] / 255.f * a, p[2] / 255.f * a, a};
}

void blendOver(RasterCanvas& c, int x, int y, Texel t) {
  float* d = c.rgba.data() + (static_cast<std::size_t>(y) * c.width + x) * 4;
  const float k = 1.f - t.a;
  d[0] = t.r + d[0] * k;
  d[1] = t.g + d[1] * k;
  d[2] = t.b + d[2] * k;
  d[3] = t.a + d[3] * k;
}

// Edge ownership for pixel centres exactly on an edge: the same edge seen from its two triangles
// runs in opposite directions, so exactly one of them owns the pixel.
bool owns(double dx, double dy) { return dy > 0 || (dy == 0 && dx < 0); }

template <class Shade>
void fillTriangle(RasterCanvas& c, std::array<double, 2> p0, std::array<double, 2> p1, std::array<double, 2> p2,
                  const Shade& shade) {
  auto edge = [](const std::array<double, 2>& a, const std::array<double, 2>& b, double x, double y) {
    return (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
  };
  double area = edge(p0, p1, p2[0], p2[1]);
  if (area == 0) return;
  if (area < 0) {  // draw either orientation (a folded triangle shows, as on the GPU without culling)
    std::swap(p1, p2);
    area = -area;
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p0[0], p1[0], p2[0]}))));
  const int x1 = std::min(c.width - 1, static_cast<int>(std::ceil(std::max({p0[0], p1[0], p2[0]}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p0[1], p1[1], p2[1]}))));
  const int y1 = std::min(c.height - 1, static_cast<int>(std::ceil(std::max({p0[1], p1[1], p2[1]}))));
  const std::array<const std::array<double, 2>*, 3> v = {&p0, &p1, &p2};
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      double w[3];
      bool inside = true;
      for (int k = 0; k < 3 && inside; ++k) {
        const auto& a = *v[static_cast<std::size_t>((k + 1) % 3)];
        const auto& b = *v[static_cast<std::size_t>((k + 2) % 3)];
        w[k] = edge(a, b, px, py);
        inside = w[k] > 0 || (w[k] == 0 && owns(b[0] - a[0], b[1] - a[1]));
      }
      if (!inside) continue;
      shade(x, y, w[0] / area, w[1] / area, w[2] / area);
    }
  }
}

}  // namespace

Image RasterCanvas::toImage() const {
  Image out(width, height);
  for (std::size_t i = 0; i < static_cast<std::size_t>(width) * height; ++i) {
    const float* p = rgba.data() + i * 4;
    const float a = std::clamp(p[3], 0.f, 1.f);
    std::uint8_t* q = out.rgba.data() + i * 4;
    if (std::lround(a * 255.f) == 0) continue;  // transparent: no colour either (stays 0, 0, 0, 0)
    for (int k = 0; k < 3; ++k) {
      q[k] = static_cast<std::uint8_t>(std::lround(a > 0 ? std::clamp(p[k] / a, 0.f, 1.f) * 255.f : 0.f));
    }
    q[3] = static_cast<std::uint8_t>(std::lround(a * 255.f));
  }
  return out;
}

void rasterizeFrame(const TransitionFrame& frame, const Image* source, const Image* target, RasterCanvas& canvas,
                    double scale, Vec2 offset) {
  rasterizeFrame(frame, source, target, canvas, Vec2{scale, scale}, offset);
}

void rasterizeFrame(const TransitionFrame& frame, const Image* source, const Image* target, RasterCanvas& canvas,
                    Vec2 scale, Vec2 offset) {
  for (const TransitionLayer& layer : frame.layers) {
    if (!layer.visible()) continue;
    const bool usesTarget = layer.kind == LayerKind::TargetMargin || layer.kind == LayerKind::TargetDrawing;
    const bool morph = layer.kind == LayerKind::Morph;
    for (int i = layer.firstIndex; i + 2 < layer.firstIndex + layer.indexCount; i += 3) {
      const TransitionVertex* t[3];
      std::array<double, 2> p[3];
      for (int k = 0; k < 3; ++k) {
        t[k] = &frame.vertices[frame.indices[static_cast<std::size_t>(i + k)]];
        p[k] = {scale.x * t[k]->x + offset.x, scale.y * t[k]->y + offset.y};
      }
      fillTriangle(canvas, p[0], p[1], p[2], [&](int x, int y, double b0, double b1, double b2) {
        const double m = b0 * t[0]->m + b1 * t[1]->m + b2 * t[2]->m;
        if (m > layer.cutThreshold) return;
        const auto u0 = static_cast<float>(b0 * t[0]->u0 + b1 * t[1]->u0 + b2 * t[2]->u0);
        const auto v0 = static_cast<float>(b0 * t[0]->v0 + b1 * t[1]->v0 + b2 * t[2]->v0);
        Texel c;
        if (morph) {
          const auto u1 = static_cast<float>(b0 * t[0]->u1 + b1 * t[1]->u1 + b2 * t[2]->u1);
          const auto v1 = static_cast<float>(b0 * t[0]->v1 + b1 * t[1]->v1 + b2 * t[2]->v1);
          const Texel a = layer.blend < 1 ? fetch(source, u0, v0) : Texel{};
          const Texel b = layer.blend > 0 ? fetch(target, u1, v1) : Texel{};
          const float s = layer.blend;
          c = {a.r * (1 - s) + b.r * s, a.g * (1 - s) + b.g * s, a.b * (1 - s) + b.b * s, a.a * (1 - s) + b.a * s};
        } else {
          c = fetch(usesTarget ? target : source, u0, v0);
        }
        c = {c.r * layer.opacity, c.g * layer.opacity, c.b * layer.opacity, c.a * layer.opacity};
        if (c.a > 0) blendOver(canvas, x, y, c);
      });
    }
  }
}

void rasterizeDrawing(const Image& drawing, Vec2 placement, RasterCanvas& canvas, double scale, Vec2 offset) {
  TransitionFrame frame;
  const auto w = static_cast<float>(drawing.width), h = static_cast<float>(drawing.height);
  const auto x = static_cast<float>(placement.x), y = static_cast<float>(placement.y);
  frame.vertices = {
      {x, y, 0, 0, 0, 0, 0}, {x + w, y, w, 0, w, 0, 0}, {x + w, y + h, w, h, w, h, 0}, {x, y + h, 0, h, 0, h, 0}};
  frame.indices = {0, 1, 2, 0, 2, 3};
  TransitionLayer layer;
  layer.kind = LayerKind::SourceDrawing;
  layer.indexCount = 6;
  frame.layers = {layer};
  rasterizeFrame(frame, &drawing, nullptr, canvas, scale, offset);
}

void rasterizeCharacter(const CharacterFrame& frame, RasterCanvas& canvas, double scale, Vec2 offset) {
  rasterizeCharacter(frame, canvas, Vec2{scale, scale}, offset);
}

void rasterizeCharacter(const CharacterFrame& frame, RasterCanvas& canvas, Vec2 scale, Vec2 offset) {
  for (const PartState& part : frame.parts) rasterizePart(part, canvas, scale, offset);
}

void rasterizeCharacterSeenFromElevation(const CharacterFrame& frame, RasterCanvas& canvas, double anchorY,
                                         double scale, Vec2 offset) {
  for (const PartState& part : frame.parts)
    rasterizePartSeenFromElevation(part, frame.angles.elevationDeg, canvas, anchorY, scale, offset);
}

PixelRect rasterizePartSeenFromElevation(const PartState& part, double elevationDeg, RasterCanvas& canvas,
                                         double anchorY, double scale, Vec2 offset) {
  const double c = std::cos((elevationDeg - part.tiltDeg) * kRadiansPerDegree) * part.verticalScale;
  return rasterizePart(part, canvas, Vec2{scale, scale * c}, Vec2{offset.x, offset.y + scale * anchorY * (1.0 - c)});
}

PixelRect rasterizePart(const PartState& part, RasterCanvas& canvas, Vec2 scale, Vec2 offset) {
  if (!part.frame) return {};
  const Vec2 shifted{offset.x + scale.x * part.parallaxPx, offset.y + scale.y * part.verticalParallaxPx};
  rasterizeFrame(*part.frame, part.source, part.target, canvas, scale, shifted);
  // Bounds of the visible layers' vertices, as fillTriangle bounds each triangle.
  double minX = 0, minY = 0, maxX = 0, maxY = 0;
  bool any = false;
  for (const TransitionLayer& layer : part.frame->layers) {
    if (!layer.visible()) continue;
    for (int i = layer.firstIndex; i < layer.firstIndex + layer.indexCount; ++i) {
      const TransitionVertex& v = part.frame->vertices[part.frame->indices[static_cast<std::size_t>(i)]];
      const double x = scale.x * v.x + shifted.x, y = scale.y * v.y + shifted.y;
      minX = any ? std::min(minX, x) : x;
      maxX = any ? std::max(maxX, x) : x;
      minY = any ? std::min(minY, y) : y;
      maxY = any ? std::max(maxY, y) : y;
      any = true;
    }
  }
  if (!any) return {};
  const int x0 = std::clamp(static_cast<int>(std::floor(minX)), 0, canvas.width);
  const int y0 = std::clamp(static_cast<int>(std::floor(minY)), 0, canvas.height);
  const int x1 = std::clamp(static_cast<int>(std::ceil(maxX)) + 1, 0, canvas.width);
  const int y1 = std::clamp(static_cast<int>(std::ceil(maxY)) + 1, 0, canvas.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace standee::authoring
