#include "standee/authoring/import/layers.h"

#include <algorithm>

#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/runtime/file_io.h"

namespace standee::authoring {

std::optional<TrimmedLayer> trimLayer(const Image& canvasLayer, const std::array<std::optional<Image>, 2>& canvasMasks,
                                      std::array<int, 2>* maskPixelsLost) {
  const PixelRect rect = opaqueBounds(canvasLayer);
  if (rect.empty()) return std::nullopt;
  TrimmedLayer layer{crop(canvasLayer, rect), rect, {}};
  for (std::size_t slot = 0; slot < 2; ++slot) {
    if (!canvasMasks[slot]) continue;
    const Image& mask = *canvasMasks[slot];
    STANDEE_ASSERT(mask.width == canvasLayer.width && mask.height == canvasLayer.height,
                   "standee::authoring::trimLayer(): mask and layer sizes differ");
    int lost = 0;
    for (int y = 0; y < mask.height; ++y) {
      for (int x = 0; x < mask.width; ++x) {
        const bool inside = x >= rect.x && x < rect.x + rect.width && y >= rect.y && y < rect.y + rect.height;
        if (!inside && mask.alpha(x, y) >= kMaskAlphaThreshold) ++lost;
      }
    }
    if (maskPixelsLost) (*maskPixelsLost)[slot] = lost;
    layer.jointMasks[slot] = crop(mask, rect);
  }
  return layer;
}

std::string drawingFileName(std::string_view part, View view) {
  return "drawings/" + std::string(part) + "/" + std::string(viewName(view)) + ".png";
}

std::string jointMaskFileName(std::string_view part, View view, View toward) {
  return "drawings/" + std::string(part) + "/" + std::string(viewName(view)) + ".joint-" +
         std::string(viewName(toward)) + ".png";
}

std::string ringFileName(std::string_view part, View view) {
  return "drawings/" + std::string(part) + "/" + std::string(viewName(view)) + "@ring.png";
}

std::string ringMaskFileName(std::string_view part, View view, View toward) {
  return "drawings/" + std::string(part) + "/" + std::string(viewName(view)) + "@ring.joint-" +
         std::string(viewName(toward)) + ".png";
}

std::string frameFileName(std::string_view part, View view, int frame) {
  return "drawings/" + std::string(part) + "/" + std::string(viewName(view)) + ".frame-" + std::to_string(frame) +
         ".png";
}

std::string frameMaskFileName(std::string_view part, View view, int frame, View toward) {
  return "drawings/" + std::string(part) + "/" + std::string(viewName(view)) + ".frame-" + std::to_string(frame) +
         ".joint-" + std::string(viewName(toward)) + ".png";
}

Expected<Project> writeLayerStack(const LayerStack& stack, const std::filesystem::path& projectFolder,
                                  const std::string& characterName,
                                  const std::vector<std::filesystem::path>& protectedInputs) {
  std::vector<std::filesystem::path> protectedCanonical;
  for (const auto& input : protectedInputs) {
    std::error_code ec;
    auto canonical = std::filesystem::weakly_canonical(input, ec);
    protectedCanonical.push_back(ec ? input : canonical);
  }
  Project project;
  project.name = characterName;
  project.canvasWidth = stack.canvasWidth;
  project.canvasHeight = stack.canvasHeight;

  // Plan every file first so a collision with an input is refused before anything is written.
  struct PlannedFile {
    std::string relative;
    const Image* image;
  };
  std::vector<PlannedFile> planned;
  for (std::size_t index = 0; index < stack.parts.size(); ++index) {
    const PartLayers& layers = stack.parts[index];
    Part part;
    part.name = layers.name;
    for (View view : kAllViews) {
      const auto& layer = layers.views[static_cast<std::size_t>(viewIndex(view))];
      PartView& pv = part.view(view);
      if (!layer) {
        pv.absent = true;
        continue;
      }
      pv.drawing = drawingFileName(part.name, view);
      pv.placement = {static_cast<double>(layer->rect.x), static_cast<double>(layer->rect.y)};
      pv.drawOrder = static_cast<int>(index);
      planned.push_back({pv.drawing, &layer->drawing});
      for (std::size_t slot = 0; slot < 2; ++slot) {
        if (!layer->jointMasks[slot]) continue;
        const View toward = slot == 0 ? previousView(view) : nextView(view);
        pv.jointMasks[slot] = jointMaskFileName(part.name, view, toward);
        planned.push_back({pv.jointMasks[slot], &*layer->jointMasks[slot]});
      }
      const auto& frames = layers.frames[static_cast<std::size_t>(viewIndex(view))];
      for (std::size_t k = 0; k < frames.size(); ++k) {
        const int frameIndex = static_cast<int>(k) + 1;
        DrawingFrame frame;
        frame.drawing = frameFileName(part.name, view, frameIndex);
        frame.placement = {static_cast<double>(frames[k].rect.x), static_cast<double>(frames[k].rect.y)};
        planned.push_back({frame.drawing, &frames[k].drawing});
        for (std::size_t slot = 0; slot < 2; ++slot) {
          if (!frames[k].jointMasks[slot]) continue;
          const View toward = slot == 0 ? previousView(view) : nextView(view);
          frame.jointMasks[slot] = frameMaskFileName(part.name, view, frameIndex, toward);
          planned.push_back({frame.jointMasks[slot], &*frames[k].jointMasks[slot]});
        }
        pv.frames.push_back(std::move(frame));
      }
      const PartLayers::RingLayer& above = layers.ring[static_cast<std::size_t>(viewIndex(view))];
      if (!above.drawn) continue;
      PartView& ring = part.ring[static_cast<std::size_t>(viewIndex(view))].emplace();
      if (!above.layer) {
        ring.absent = true;
        continue;
      }
      ring.drawing = ringFileName(part.name, view);
      ring.placement = {static_cast<double>(above.layer->rect.x), static_cast<double>(above.layer->rect.y)};
      ring.drawOrder = static_cast<int>(index);
      planned.push_back({ring.drawing, &above.layer->drawing});
      for (std::size_t slot = 0; slot < 2; ++slot) {
        if (!above.layer->jointMasks[slot]) continue;
        const View toward = slot == 0 ? previousView(view) : nextView(view);
        ring.jointMasks[slot] = ringMaskFileName(part.name, view, toward);
        planned.push_back({ring.jointMasks[slot], &*above.layer->jointMasks[slot]});
      }
    }
    project.parts.push_back(std::move(part));
  }
  for (const PlannedFile& file : planned) {
    std::error_code ec;
    auto target = std::filesystem::weakly_canonical(projectFolder / file.relative, ec);
    if (std::find(protectedCanonical.begin(), protectedCanonical.end(), target) != protectedCanonical.end()) {
      return Error{displayPath(projectFolder / file.relative), "",
                   "would overwrite an input file; choose another output folder"};
    }
  }
  for (const PlannedFile& file : planned) {
    const std::filesystem::path target = projectFolder / file.relative;
    std::error_code ec;
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) return Error{displayPath(target.parent_path()), "", "cannot create folder: " + ec.message()};
    if (Status written = writeFileAtomic(target, encodePng(*file.image)); !written) return written.error();
  }
  return project;
}

}  // namespace standee::authoring
