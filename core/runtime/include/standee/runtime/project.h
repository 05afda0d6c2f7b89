// The character project: plain data, the same in the editor, the CLI and the runtime.
// File format and every field's meaning: docs/format.md. Coordinates are canvas pixels,
// x to the right, y down, as in the images.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "standee/runtime/views.h"

namespace standee {

struct Vec2 {
  double x = 0;
  double y = 0;
  bool operator==(const Vec2&) const = default;
};

/// Character-wide parameters (product.md §1, §2.2).
struct CharacterSettings {
  double zeta = 1.0;                   ///< ζ: balances how far one λ unit moves a part (> 0).
  double xi = 0.3;                     ///< ξ: attenuation of the billboard tilt about x, in [0, 1].
  double thresholdHalfWidthDeg = 8.0;  ///< δ: half-width of each transition zone, degrees, (0, 22.5].
  bool operator==(const CharacterSettings&) const = default;
};

/// Per-part overrides of the character settings; unset fields use the character's value.
struct PartOverrides {
  std::optional<double> zeta;
  std::optional<double> xi;
  std::optional<double> thresholdHalfWidthDeg;
  bool operator==(const PartOverrides&) const = default;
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
  bool operator==(const PartView&) const = default;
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
  PartOverrides overrides;
  std::vector<Pin> pins;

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

  [[nodiscard]] const Part* findPart(std::string_view partName) const;
  bool operator==(const Project&) const = default;
};

/// Effective settings of a part: the character's values with the part's overrides applied.
CharacterSettings effectiveSettings(const Project& project, const Part& part);

}  // namespace standee
