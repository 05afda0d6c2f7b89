// The character project: plain data, the same in the editor, the CLI and the runtime.
// File format and every field's meaning: docs/format.md. Coordinates are canvas pixels,
// x to the right, y down, as in the images.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "standee/runtime/animation.h"
#include "standee/runtime/views.h"

namespace standee {

struct Vec2 {
  double x = 0;
  double y = 0;
  bool operator==(const Vec2&) const = default;
};

/// Character-wide parameters (product.md §1, §2.2).
struct CharacterSettings {
  double zeta = 1.0;  ///< ζ: balances how far one λ unit moves a part (> 0).
  /// ξ: attenuation of the billboard tilt about x, in [0, 1]. 0 (the default) keeps the plane
  /// upright, as a body stands: with vertical parallax that is what a 3D figure seen from above
  /// looks like (docs/quality.md, "Elevations"); more leans it toward a camera above.
  double xi = 0.0;
  double thresholdHalfWidthDeg = 8.0;  ///< δ: half-width of each transition zone, degrees, (0, kMaxZoneHalfWidthDeg].
  /// Seen from above or below, layers also shift down the screen by their depth (layerShift).
  bool verticalParallax = true;
  /// The elevation ring (parts drawn from above, Part::ring): the elevation it is drawn from and
  /// the half-width of the zone around half of it where the runtime morphs between the rings
  /// (docs/transitions.md, "Elevation ring"). Unused without ring drawings.
  double ringElevationDeg = 30.0;
  double ringZoneHalfWidthDeg = 8.0;
  bool operator==(const CharacterSettings&) const = default;
};

/// Per-part overrides of the character settings; unset fields use the character's value.
struct PartOverrides {
  std::optional<double> zeta;
  std::optional<double> xi;
  std::optional<double> thresholdHalfWidthDeg;
  bool operator==(const PartOverrides&) const = default;
};

/// A further drawing of a part in a view: one frame of a frame-by-frame animation (drawing index
/// 1, 2, ...; index 0 is the PartView's own drawing). Each has its own mesh, joint masks and
/// transitions (docs/animation.md).
struct DrawingFrame {
  std::string drawing;                    ///< RGBA PNG, path relative to the project file.
  Vec2 placement;                         ///< Canvas position of the drawing's top-left pixel.
  std::array<std::string, 2> jointMasks;  ///< As PartView::jointMasks; empty = not painted yet.
  std::array<bool, 2> jointMaskProposed{};
  bool operator==(const DrawingFrame&) const = default;
};

/// One part as drawn in one view.
struct PartView {
  bool absent = false;  ///< Hidden in this view (behind the body): data, not an error.
  std::string drawing;  ///< RGBA PNG, path relative to the project file.
  Vec2 placement;       ///< Canvas position of the drawing's top-left pixel.
  /// Joint masks, one toward each neighbouring view: index 0 toward previousView (k-1),
  /// index 1 toward nextView (k+1). Same size as the drawing; empty string = not painted yet.
  std::array<std::string, 2> jointMasks;
  /// The mask in that slot is an automatic proposal the artist has not accepted or repainted yet.
  std::array<bool, 2> jointMaskProposed{};
  double lambda = 0.0;             ///< λ: proximity to the viewer in this view (0 = torso plane).
  bool lambdaOverride = false;     ///< The artist set λ by hand; automatic λ leaves it alone.
  int drawOrder = 0;               ///< Higher is drawn later (on top).
  bool drawOrderOverride = false;  ///< The artist pinned drawOrder; automatic λ leaves it alone.
  /// Drawings 1, 2, ... of this part in this view (frames a clip's drawing track swaps to).
  std::vector<DrawingFrame> frames;
  /// How many drawings this part has in this view (0 when absent).
  [[nodiscard]] int drawingCount() const { return absent ? 0 : 1 + static_cast<int>(frames.size()); }
  // Drawing `k` (0: this view's own drawing, k >= 1: frames[k - 1]); 0 <= k < 1 + frames.size().
  [[nodiscard]] const std::string& drawingFile(int k) const { return k == 0 ? drawing : frame(k).drawing; }
  std::string& drawingFile(int k) { return k == 0 ? drawing : frame(k).drawing; }
  [[nodiscard]] Vec2 drawingPlacement(int k) const { return k == 0 ? placement : frame(k).placement; }
  [[nodiscard]] const std::array<std::string, 2>& jointMasksOf(int k) const {
    return k == 0 ? jointMasks : frame(k).jointMasks;
  }
  std::array<std::string, 2>& jointMasksOf(int k) { return k == 0 ? jointMasks : frame(k).jointMasks; }
  [[nodiscard]] const std::array<bool, 2>& jointMaskProposedOf(int k) const {
    return k == 0 ? jointMaskProposed : frame(k).jointMaskProposed;
  }
  std::array<bool, 2>& jointMaskProposedOf(int k) { return k == 0 ? jointMaskProposed : frame(k).jointMaskProposed; }
  /// Whether drawing k's joint mask in `slot` is the artist's (painted, or a proposal accepted or
  /// repainted): only those shape the build. An unpainted or merely proposed one is derived by
  /// the build (the whole drawing is the joint), so a proposal never stands in for a painted mask.
  [[nodiscard]] bool jointMaskPainted(int k, int slot) const {
    const auto s = static_cast<std::size_t>(slot);
    return !jointMasksOf(k)[s].empty() && !jointMaskProposedOf(k)[s];
  }
  bool operator==(const PartView&) const = default;

 private:
  [[nodiscard]] const DrawingFrame& frame(int k) const { return frames[static_cast<std::size_t>(k - 1)]; }
  DrawingFrame& frame(int k) { return frames[static_cast<std::size_t>(k - 1)]; }
};

/// Index into PartView::jointMasks for the mask toward a neighbour of `view`.
inline constexpr int jointSlotToward(View view, View neighbour) { return nextView(view) == neighbour ? 1 : 0; }

/// A correspondence pin: a point in the drawing of views[0] that must land on a point in the
/// drawing of views[1] (neighbouring views). Points are in drawing pixels.
struct Pin {
  std::array<View, 2> views{View::Front, View::FrontRight};
  std::array<Vec2, 2> points;
  bool operator==(const Pin&) const = default;
};

struct Part {
  std::string name;
  std::array<PartView, kViewCount> views;  ///< Indexed by viewIndex().
  /// The part drawn from above (CharacterSettings::ringElevationDeg), indexed by viewIndex():
  /// empty where the view is not drawn from above (the ring shows the level drawing there); a
  /// PartView marked absent where the part is hidden from above. No drawing frames.
  std::array<std::optional<PartView>, kViewCount> ring;
  PartOverrides overrides;
  std::vector<Pin> pins;

  /// True when some view is drawn (or marked absent) from above.
  [[nodiscard]] bool hasRing() const;
  /// What the ring shows in view v: its drawing from above, or the level one.
  [[nodiscard]] const PartView& ringView(View v) const {
    const auto& above = ring[static_cast<std::size_t>(viewIndex(v))];
    return above ? *above : view(v);
  }

  PartView& view(View v) { return views[static_cast<std::size_t>(viewIndex(v))]; }
  [[nodiscard]] const PartView& view(View v) const { return views[static_cast<std::size_t>(viewIndex(v))]; }
  bool operator==(const Part&) const = default;
};

struct Project {
  std::string name;
  int canvasWidth = 0;  ///< Every view shares one canvas size.
  int canvasHeight = 0;
  Vec2 anchor;                   ///< Canvas point that stands on the character's origin (between the feet).
  double pixelsPerUnit = 100.0;  ///< Canvas pixels per world unit (metre) on the billboard plane.
  double depthUnitPx = 20.0;     ///< D: parallax shift in pixels of one λ unit at ζ = 1 (product.md §2.2).
  std::string lambdaZeroPart;    ///< Automatic λ is 0 at this part's depth; empty = the character's axis.
  CharacterSettings settings;
  std::vector<Part> parts;
  std::vector<Clip> clips;  ///< Animation clips (docs/animation.md).

  [[nodiscard]] const Part* findPart(std::string_view partName) const;
  [[nodiscard]] const Clip* findClip(std::string_view clipName) const;
  /// True if the project uses a feature of format version 2 (clips or drawing frames).
  [[nodiscard]] bool animated() const;
  /// True if some part has an elevation ring (format version 4).
  [[nodiscard]] bool hasRing() const;
  bool operator==(const Project&) const = default;
};

/// The project as the build and the runtime see it: its parts, then one part per further drawing
/// index k >= 1 of a part that has frames, named "<part>#<k>" (a name no real part can have),
/// then one part per part with an elevation ring, named "<part>@ring", whose view v is
/// Part::ringView(v) (drawing 0 only).
/// In view v that part shows drawing min(k, count_v - 1) of the original (absent where the
/// original is), so transitions exist for every pair of drawings with the same index, and a view
/// with fewer drawings holds its last one. Its pins are the original's between views that both
/// show drawing 0 (pins are in drawing pixels). Clips are not copied.
/// Where each drawing index of each part is among the expanded parts.
struct DrawingLayout {
  std::vector<int> firstFramePart;  ///< Per original part: index of its "#1" part, or -1.
  std::vector<int> drawingCount;    ///< Per original part: drawing indices in use (max over views, >= 1).
  /// Per original part: index of its ring part ("<part>@ring", after every frame part), or -1.
  std::vector<int> ringPart;
  /// The expanded part that shows drawing index `drawing` (clamped to the part's count) of `part`.
  /// An empty layout (a project without frames) maps every part to itself.
  [[nodiscard]] int partFor(int part, int drawing) const;
};
struct FrameExpansion {
  Project project;
  DrawingLayout layout;
};
FrameExpansion expandDrawingFrames(const Project& project);

/// Rig parameters are what the runtime reads every frame and nothing built depends on: the
/// character's settings (ζ, ξ, δ), D, the λ = 0 part, every part's overrides, λ and draw order
/// (with their override flags), the clips, and the image paths (a staged build of unsaved edits
/// names the same images differently; changed pixels are caught by the build's hashes). The rest
/// (parts, their names, presence, pins, frames, placements) is the structure the build reads.
/// `structure` with every rig parameter taken from `parameters` (parts matched by index).
Project withRigParameters(Project structure, const Project& parameters);
/// True when `a` and `b` differ at most in rig parameters: a character built from one shows the
/// other after CharacterAsset::setRigParameters, without a rebuild.
bool sameStructure(const Project& a, const Project& b);

/// Effective settings of a part: the character's values with the part's overrides applied.
CharacterSettings effectiveSettings(const Project& project, const Part& part);

/// The narrowest effective zone half-width δ over the parts (the character's δ without parts): an
/// azimuth inside that zone around a boundary is inside every part's zone there.
double narrowestZoneHalfWidthDeg(const Project& project);

}  // namespace standee
