#include "standee/authoring/reports/transition_strip.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "standee/authoring/build/project_build.h"
#include "standee/authoring/mesh/mesh_build.h"
#include "standee/authoring/reports/software_raster.h"

namespace standee::authoring {

Expected<TransitionStrip> drawTransitionStrip(const Project& project, const std::filesystem::path& projectFile,
                                              int part, View from, const TransitionStripParams& params) {
  const auto build = buildProject(project, projectFile, {});
  const BuiltTransition* found = nullptr;
  for (const auto& t : build.transitions) {
    if (t.part == part && t.from == from) found = &t;
  }
  const std::string where = project.parts[static_cast<std::size_t>(part)].name + " " + std::string(viewName(from));
  if (!found) {
    return Error{
        projectFile.generic_string(), where,
        build.errors.empty() ? "no such transition was built" : "not built: " + build.errors.front().message()};
  }
  std::vector<Error> errors;
  const auto drawings = loadDrawings(project, projectFile, errors);
  const auto& sourceImage = drawings(part, found->from);
  const auto& targetImage = drawings(part, found->to);
  // The region both drawings cover on the canvas, padded.
  const TransitionData& data = found->data;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto extend = [&](Vec2 p, int w, int h) {
    if (w <= 0) return;
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x + w);
    y1 = std::max(y1, p.y + h);
  };
  extend(data.sourcePlacement, data.sourceWidth, data.sourceHeight);
  extend(data.targetPlacement, data.targetWidth, data.targetHeight);
  if (x1 <= x0) return Error{projectFile.generic_string(), where, "the part is absent in both views"};
  const int pad = 8;
  const int cellW = static_cast<int>((x1 - x0) * params.scale) + 2 * pad,
            cellH = static_cast<int>((y1 - y0) * params.scale) + 2 * pad;
  RasterCanvas canvas(cellW * params.frames, cellH);
  for (std::size_t i = 0; i < canvas.rgba.size(); i += 4) {  // light grey paper
    for (int k = 0; k < 3; ++k) canvas.rgba[i + static_cast<std::size_t>(k)] = 0.92f;
    canvas.rgba[i + 3] = 1.f;
  }
  TransitionEvaluator evaluator(data);
  TransitionFrame frame = evaluator.makeFrame();
  const bool wire = params.wire;
  for (int f = 0; f < params.frames; ++f) {
    const double t = static_cast<double>(f) / (params.frames - 1);
    evaluator.evaluate(t, frame);
    const Vec2 offset{f * cellW + pad - x0 * params.scale, pad - y0 * params.scale};
    rasterizeFrame(frame, sourceImage ? &*sourceImage : nullptr, targetImage ? &*targetImage : nullptr, canvas,
                   params.scale, offset);
    if (!wire) continue;
    for (const auto& layer : frame.layers) {
      if (!layer.visible()) continue;
      const float colour[3] = {layer.kind == LayerKind::Morph ? 0.1f : 0.9f, 0.3f,
                               layer.kind == LayerKind::TargetMargin ? 0.9f : 0.2f};
      for (int i = layer.firstIndex; i + 2 < layer.firstIndex + layer.indexCount; i += 3) {
        for (int k = 0; k < 3; ++k) {
          const auto& a = frame.vertices[frame.indices[static_cast<std::size_t>(i + k)]];
          const auto& b = frame.vertices[frame.indices[static_cast<std::size_t>(i + (k + 1) % 3)]];
          const double ax = a.x * params.scale + offset.x, ay = a.y * params.scale + offset.y;
          const double bx = b.x * params.scale + offset.x, by = b.y * params.scale + offset.y;
          const int n = static_cast<int>(std::ceil(std::max(std::abs(bx - ax), std::abs(by - ay)))) + 1;
          for (int s = 0; s <= n; ++s) {
            const int x = static_cast<int>(ax + (bx - ax) * s / n), y = static_cast<int>(ay + (by - ay) * s / n);
            if (x < 0 || y < 0 || x >= canvas.width || y >= canvas.height) continue;
            float* px = canvas.rgba.data() + (static_cast<std::size_t>(y) * canvas.width + x) * 4;
            for (int c = 0; c < 3; ++c) px[c] = colour[c];
            px[3] = 1.f;
          }
        }
      }
    }
  }
  return TransitionStrip{canvas.toImage(), found->from, found->to, data.kind, data.reason};
}

}  // namespace standee::authoring
