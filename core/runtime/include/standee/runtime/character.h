// A whole character every frame (product.md §2.2, the paper's Algorithm 2 done as a pure
// function of the pose): signed azimuth, per-part transition zone and t, the transition's draw
// data, stateless parallax blended through the zones, and the draw order.
//
// Asset (CharacterAsset: project, drawings, built transitions and their precomputed evaluation
// models) is shared and read-only, from any number of threads; the instance (CharacterInstance)
// holds one set of per-frame scratch buffers and the last frame's draw data. evaluate() allocates
// nothing.
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "standee/runtime/atlas.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project.h"
#include "standee/runtime/transition.h"

namespace standee {

/// Shared, read-only data of one character.
struct CharacterAsset {
  Project project;
  /// `drawings`, `transitions` and the atlas rects are indexed by expanded part and view: the
  /// project's parts (drawing 0), then the frame parts of expandDrawingFrames() (drawing index
  /// k >= 1 of a part that has frames). This says which expanded part holds which drawing index.
  DrawingLayout drawingLayout;
  PerPartView<Image> drawings;              ///< Empty where the part is absent.
  PerPartView<TransitionData> transitions;  ///< (part, from): from -> nextView(from).
  /// Where each drawing is in the character's texture atlas (rects: partViewSlot(part, view), like
  /// `drawings`). A package stores the pages; the loaders keep only the drawings (cropped from the
  /// pages) and this layout, and atlasPage() composes a page again from the drawings when an
  /// engine asks for one, so the pixels are held once. A project loaded from JSON is packed on load.
  AtlasLayout atlas;
  /// The evaluation models of `transitions` (same order: BDH trees and calibrations, frame
  /// templates), read by every instance. Built by prepare(), which the loaders call. They read
  /// `transitions`: call prepare() again after editing them. A moved asset keeps its models; a
  /// copy has none until prepare() (an instance of an unprepared asset builds its own).
  PerPartView<std::shared_ptr<const TransitionModel>> models;
  /// (part, view): the project's part in that view toward the same view from above, its ring
  /// part's (drawingLayout.ringPart; docs/transitions.md, "Elevation ring"). Empty for the parts
  /// without a ring. `verticalModels` are their models (null there), built by prepare() too.
  PerPartView<TransitionData> verticalTransitions;
  PerPartView<std::shared_ptr<const TransitionModel>> verticalModels;
  /// True when some part has an elevation ring.
  [[nodiscard]] bool hasRing() const {
    return std::any_of(drawingLayout.ringPart.begin(), drawingLayout.ringPart.end(), [](int r) { return r >= 0; });
  }

  CharacterAsset() = default;
  CharacterAsset(CharacterAsset&&) = default;
  CharacterAsset& operator=(CharacterAsset&&) = default;
  CharacterAsset(const CharacterAsset& other);
  CharacterAsset& operator=(const CharacterAsset& other);
  ~CharacterAsset();

  /// (Re)builds `models` from `transitions` (which must have passed validateTransition()).
  void prepare();
  [[nodiscard]] bool prepared() const { return models.size() == transitions.size(); }
  /// Heap bytes of the models (precomputed data, frame templates), not counting `transitions`.
  [[nodiscard]] std::size_t modelBytes() const;
  /// Heap bytes of `transitions` (the built data: BDH fields, meshes, margins).
  [[nodiscard]] std::size_t transitionBytes() const;

  /// Parts with their frame parts (transitions.size() / 8).
  [[nodiscard]] int expandedPartCount() const { return static_cast<int>(transitions.parts()); }
  [[nodiscard]] const Image& drawing(int part, View view) const { return drawings(part, view); }
  [[nodiscard]] const AtlasRect& atlasRect(int part, View view) const { return atlas.rects[partViewSlot(part, view)]; }
  /// Page `page` of the atlas (0 <= page < atlas.pages.size()), composed from `drawings`.
  [[nodiscard]] Image atlasPage(int page) const { return composeAtlasPage(drawings.slots(), atlas, page); }
  /// Heap bytes of the drawings' pixels.
  [[nodiscard]] std::size_t drawingBytes() const;
  [[nodiscard]] const TransitionData& transition(int part, View from) const { return transitions(part, from); }

  /// Takes every rig parameter (withRigParameters) of `parameters` into `project`, so a built
  /// character follows edits of ζ, ξ, δ, D, λ, draw order and clips without a rebuild. Returns
  /// false and changes nothing when the structure differs (sameStructure): the built data is then
  /// stale. Instances notice by rigRevision() on their next evaluate(). Not concurrently with an
  /// evaluate() of any of its instances.
  bool setRigParameters(const Project& parameters);
  /// Counts setRigParameters() calls that changed something.
  [[nodiscard]] std::uint64_t rigRevision() const { return rigRevision_; }

 private:
  std::uint64_t rigRevision_ = 0;
};

/// Loads a built project: the project JSON, its drawings and the transitions named by the
/// build index. Refuses a project that was never built or whose build data is stale, with a
/// message that says to run `standee-cli build`.
Expected<CharacterAsset> loadBuiltCharacter(const std::filesystem::path& projectFile);

/// Where the viewer is, relative to the character (the character stands at the origin of its
/// frame facing +z, product.md §1).
struct ViewAngles {
  double azimuthDeg = 0;    ///< Signed azimuth, [0, 360).
  double elevationDeg = 0;  ///< Camera pitch above the ground plane.
};
ViewAngles viewAnglesFrom(double viewerX, double viewerY, double viewerZ, double characterX = 0, double characterY = 0,
                          double characterZ = 0);

/// Where a part is in the current frame.
struct PartState {
  int part = 0;
  /// The expanded part whose drawings and transition this frame shows (== part for drawing 0):
  /// the texture of view v is drawingTextureIndex(drawingPart, v).
  int drawingPart = 0;
  PartPose pose;            ///< The clip pose applied to `frame` (blended between the two views by t).
  View from = View::Front;  ///< The transition being shown (from -> nextView(from)).
  double t = 0;             ///< 0 outside a zone (the view `from` itself).
  /// The drawing the transition ends on: view `to` of expanded part `targetPart`, which are
  /// nextView(from) and drawingPart for a turn, and `from` and the ring part between a view and
  /// the same view from above (the elevation ring, `vertical`).
  View to = View::FrontRight;
  int targetPart = 0;
  bool vertical = false;
  /// Between the level views and the ring a part may be drawn twice to four times, each draw
  /// with its share of the opacity (already multiplied into `frame`'s layers): 1 elsewhere.
  float opacity = 1;
  bool inZone = false;
  double parallaxPx = 0;          ///< Shift along the canvas x axis, pixels.
  double verticalParallaxPx = 0;  ///< Shift down the canvas (on the part's plane), pixels: seen from above.
  /// The part's plane leans back by this toward a camera above: its ξ (the part's override or
  /// the character's) times the elevation, degrees (billboardBasis).
  double tiltDeg = 0;
  /// How much longer the shown drawing is on its plane than on its canvas, vertically about the
  /// anchor (drawingVerticalScale): 1 for the level views, 1 / cos E for the ring's, between
  /// during a tilt (docs/transitions.md, "Elevation ring"). The renderers stretch by it.
  double verticalScale = 1;
  int drawOrder = 0;
  const TransitionFrame* frame = nullptr;  ///< The part's draw data (canvas pixels, before the shift).
  const Image* source = nullptr;           ///< Drawing of `from` (may be null when absent).
  const Image* target = nullptr;           ///< Drawing of the next view (may be null when absent).
};

struct CharacterFrame {
  ViewAngles angles;
  std::vector<PartState> parts;  ///< Back to front.
};

/// Options of the per-frame evaluation (the methods compared in the quality report).
struct RigOptions {
  bool parallax = true;  ///< Shift parts by their depth (layerShift), blended through zones.
  /// With parallax, the vertical shift too where the character's setting asks for it.
  bool verticalParallax = true;
  bool snap = false;  ///< Nearest view only, no transitions (baseline).
  /// The clip playing (index into project.clips; -1 or out of range: none, the rest pose) and the
  /// playback time in seconds since it started (clipLocalTime() wraps it).
  int clip = -1;
  double clipTime = 0;
};

class CharacterInstance {
 public:
  /// Builds the morph interpolator of a transition (null: its BDH data), for comparisons.
  using MorphFactory = std::function<std::unique_ptr<MeshInterpolator>(const TransitionData&)>;
  /// `asset` must outlive the instance.
  explicit CharacterInstance(const CharacterAsset& asset, const MorphFactory& morphFactory = {});
  ~CharacterInstance();
  CharacterInstance(const CharacterInstance&) = delete;
  CharacterInstance& operator=(const CharacterInstance&) = delete;

  /// The frame for these angles. A pure function of its arguments and the asset's rig parameters;
  /// allocates nothing (except on the first call after CharacterAsset::setRigParameters, which
  /// resolves the clips' tracks again). The frame (and the draw data it points to) stays valid
  /// until the next evaluate().
  const CharacterFrame& evaluate(const ViewAngles& angles, const RigOptions& options = {});
  [[nodiscard]] const CharacterFrame& frame() const { return frame_; }
  /// Heap bytes of this instance's own state (scratch, draw data, private models if any).
  [[nodiscard]] std::size_t bytes() const;

 private:
  const CharacterAsset& asset_;
  PerPartView<std::shared_ptr<const TransitionModel>> models_;  // (part, from): the asset's, or private
  bool privateModels_ = false;
  PerPartView<std::unique_ptr<MeshInterpolator>> morphs_;  // (part, from), from the MorphFactory (or empty)
  TransitionScratch scratch_;                              // one for all transitions, fits the largest
  // Per draw buffer (drawsPerPart_ for each part: one, or four with an elevation ring):
  std::vector<TransitionFrame> frames_;  // draw data of its current transition
  std::vector<int> frameSlots_;          // the transition frames_ holds (-1: none; vertical ones after the others)
  std::vector<double> frameTimes_;       // the t frames_ was evaluated at (-1: none)
  std::vector<char> posed_;              // frames_ holds a clip pose or an opacity share (restore before the next)
  std::size_t drawsPerPart_ = 1;
  PerPartView<std::shared_ptr<const TransitionModel>> verticalModels_;  // (part, view): the asset's, or private
  std::vector<const PartTracks*> clipTracks_;  // clip * parts + part: the part's tracks, or null
  std::uint64_t clipsRevision_ = 0;            // the asset's rigRevision() clipTracks_ was resolved at
  CharacterFrame frame_;

  // Clip tracks by part index, resolved by part name once per change of the rig parameters.
  void resolveClips();
  // Evaluates `model` at t into draw buffer `buffer` (model key `key`: its slot, or a vertical
  // transition's after them), poses it, scales its layers by `opacity` and fills `state`'s draw data.
  void drawInto(std::size_t buffer, int key, const TransitionModel& model, double t, const PartPose& pose,
                float opacity, PartState& state);
};

}  // namespace standee
