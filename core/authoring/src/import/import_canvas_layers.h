// Internal to the importers: full-canvas layers collected by (part, view, frame), then trimmed
// into a LayerStack (frame 0 of each part-view), with the checks every source shares.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "standee/authoring/import/import_art.h"

namespace standee::authoring {

class CanvasLayers {
 public:
  CanvasLayers(int canvasWidth, int canvasHeight, std::string sourceName)
      : canvasWidth_(canvasWidth), canvasHeight_(canvasHeight), sourceName_(std::move(sourceName)) {}

  [[nodiscard]] int canvasWidth() const { return canvasWidth_; }
  [[nodiscard]] int canvasHeight() const { return canvasHeight_; }
  /// Warnings for missing views name the file the layer folder would hold (SOURCE/part/view.png).
  void nameMissingViewsAsFolderFiles() { folderLayout_ = true; }

  /// A canvas-sized drawing or joint mask; `source` names it in errors. Refuses a second layer
  /// for the same part, view, frame and kind, and a mask toward a view that is not a neighbour.
  /// `seconds` > 0: how long the frame shows (an Aseprite frame's duration); 0: not said.
  Status add(const ArtName& name, Image layer, const std::string& source, double seconds = 0);

  /// Checks frames (0..n-1, no gaps, no mask without its drawing) and trims frame 0 of every
  /// part-view. Parts in name order, or in the order they were first added.
  Expected<LayerStack> finish(bool partsInAddOrder, std::vector<Warning>& warnings, int& extraFrames, int& masksFound,
                              std::vector<ImportedClip>* clips = nullptr) const;

 private:
  struct Entry {
    std::optional<Image> drawing;
    std::array<std::optional<Image>, 2> masks;
    std::string drawingSource;
    std::array<std::string, 2> maskSources;
    double seconds = 0;
  };
  int canvasWidth_, canvasHeight_;
  std::string sourceName_;
  bool folderLayout_ = false;
  // (part, view index, clip, frame in the clip); the unnamed clip "" first.
  std::map<std::tuple<std::string, int, std::string, int>, Entry> entries_;
  std::map<std::string, int> partOrder_;
};

/// A layer of a layered file (OpenRaster, PSD): its path (group names and its own name joined by
/// '/'), where its pixels sit on the canvas, and how it is composed (group opacity and visibility
/// already folded in).
struct PathLayer {
  std::string path;
  int x = 0, y = 0;
  double opacity = 1.0;
  bool hidden = false;
  std::string blendMode;  ///< Empty: normal ("source over").
};

/// What a layered file gives, whatever the format: the layers (top-most first) are named by the
/// pattern that names the most of them (`options.namePattern`, or the usual ones), each named
/// layer's pixels (`pixels(i)`, straight RGBA) placed on the canvas with its opacity, and the
/// hidden and blended ones reported once each (they are imported: an artist hides the other views
/// while drawing one). `where` names the layer list in errors (e.g. "stack.xml").
Expected<ArtSet> composeLayeredArt(ArtSet art, const std::vector<PathLayer>& layers, int canvasWidth, int canvasHeight,
                                   const std::string& fileName, const std::string& where, const ImportOptions& options,
                                   const std::function<Expected<Image>(std::size_t)>& pixels);

}  // namespace standee::authoring
