// Full-canvas layers -> project: the shared back end of folder import and the mannequin.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

/// One part in one view, already trimmed to its opaque pixels.
struct TrimmedLayer {
  Image drawing;                                   ///< Trimmed RGBA.
  PixelRect rect;                                  ///< Where the trimmed drawing sits on the canvas.
  std::array<std::optional<Image>, 2> jointMasks;  ///< Same size as drawing; [0] toward k-1, [1] toward k+1.
};

struct PartLayers {
  std::string name;
  std::array<std::optional<TrimmedLayer>, kViewCount> views;  ///< nullopt = absent in that view.
  /// Further drawings (frames 1, 2, ... of a frame-by-frame animation) of each present view.
  std::array<std::vector<TrimmedLayer>, kViewCount> frames;
  /// The views drawn from above (Part::ring): `drawn` false = not drawn from above (the ring shows
  /// the level drawing); drawn without a layer = hidden from above.
  struct RingLayer {
    bool drawn = false;
    std::optional<TrimmedLayer> layer;
  };
  std::array<RingLayer, kViewCount> ring;
};

struct LayerStack {
  int canvasWidth = 0;
  int canvasHeight = 0;
  std::vector<PartLayers> parts;
};

/// Trims a full-canvas layer (and its full-canvas masks) to the layer's opaque bounds.
/// Returns nullopt when the layer is fully transparent. Mask pixels outside the drawing are
/// dropped; `maskPixelsLost` (if given) receives how many set mask pixels were dropped per mask.
std::optional<TrimmedLayer> trimLayer(const Image& canvasLayer, const std::array<std::optional<Image>, 2>& canvasMasks,
                                      std::array<int, 2>* maskPixelsLost = nullptr);

/// Where the files of a project go, relative to the project file's folder.
std::string drawingFileName(std::string_view part, View view);
std::string jointMaskFileName(std::string_view part, View view, View toward);
/// A part's view drawn from above (the elevation ring), and its joint masks toward the ring's
/// neighbouring views: "<view>@ring.png", "<view>@ring.joint-<neighbour>.png".
std::string ringFileName(std::string_view part, View view);
std::string ringMaskFileName(std::string_view part, View view, View toward);
/// Frame k >= 1 of a part in a view, and its joint masks.
std::string frameFileName(std::string_view part, View view, int frame);
std::string frameMaskFileName(std::string_view part, View view, int frame, View toward);

/// Writes every drawing and mask of the stack under `projectFolder` (creating folders, atomic
/// writes) and returns the project that refers to them: placements from the trim rectangles,
/// absent views where a layer is missing, λ = 0 and draw order = part index as defaults.
/// Refuses to overwrite any file listed in `protectedInputs`.
Expected<Project> writeLayerStack(const LayerStack& stack, const std::filesystem::path& projectFolder,
                                  const std::string& characterName,
                                  const std::vector<std::filesystem::path>& protectedInputs = {});

}  // namespace standee::authoring
