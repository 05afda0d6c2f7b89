// The eight views of a character and the angles that relate them (product.md §1).
#pragma once

#include <array>
#include <cstddef>
#include <numbers>
#include <optional>
#include <string_view>
#include <vector>

namespace standee {

/// View index k = 0..7, by the viewer's azimuth around the character, measured from the facing
/// direction and turning toward the character's right side, 45° apart.
enum class View : int {
  Front = 0,
  FrontRight = 1,
  Right = 2,
  RearRight = 3,
  Rear = 4,
  RearLeft = 5,
  Left = 6,
  FrontLeft = 7,
};

inline constexpr int kViewCount = 8;
inline constexpr std::array<View, kViewCount> kAllViews = {View::Front, View::FrontRight, View::Right, View::RearRight,
                                                           View::Rear,  View::RearLeft,   View::Left,  View::FrontLeft};

/// Stable names used in files: "front", "front_right", ...
std::string_view viewName(View view);
/// Inverse of viewName; nullopt for an unknown name.
std::optional<View> viewFromName(std::string_view name);

inline constexpr int viewIndex(View view) { return static_cast<int>(view); }
inline constexpr View viewAt(int index) { return static_cast<View>(((index % kViewCount) + kViewCount) % kViewCount); }
/// The neighbour reached by turning toward the character's right side (k+1 mod 8).
inline constexpr View nextView(View view) { return viewAt(viewIndex(view) + 1); }
/// The neighbour reached by turning toward the character's left side (k-1 mod 8).
inline constexpr View previousView(View view) { return viewAt(viewIndex(view) - 1); }
inline constexpr bool areNeighbours(View a, View b) { return nextView(a) == b || previousView(a) == b; }
/// Arrays with one entry per part and view (drawings, transitions from a view, atlas rects, ...)
/// are indexed part * 8 + view: the only place that rule is written.
template <class PartIndex>
constexpr std::size_t partViewSlot(PartIndex part, View view) {
  return static_cast<std::size_t>(part) * kViewCount + static_cast<std::size_t>(viewIndex(view));
}
/// The part and the view of a slot (the inverse of partViewSlot).
constexpr std::size_t slotPart(std::size_t slot) { return slot / kViewCount; }
constexpr View slotView(std::size_t slot) { return kAllViews[slot % kViewCount]; }
/// The size of such an array for `parts` parts.
template <class PartCount>
constexpr std::size_t partViewSlots(PartCount parts) {
  return static_cast<std::size_t>(parts) * kViewCount;
}

/// One value per part and view: drawings, transitions from a view, atlas rects, masks. Slot
/// partViewSlot(part, view) holds (part, view); the reads of a vector of slots (size, [slot],
/// iteration) work as before, and its size is always a whole number of parts.
template <class T>
class PerPartView {
 public:
  PerPartView() = default;
  explicit PerPartView(std::size_t parts) : slots_(partViewSlots(parts)) {}
  PerPartView(std::size_t parts, const T& value) : slots_(partViewSlots(parts), value) {}

  [[nodiscard]] std::size_t parts() const { return slotPart(slots_.size()); }
  /// Keeps the slots of the parts below `parts`; new parts' slots hold T{}.
  void resizeParts(std::size_t parts) { slots_.resize(partViewSlots(parts)); }
  [[nodiscard]] std::size_t size() const { return slots_.size(); }
  [[nodiscard]] bool empty() const { return slots_.empty(); }
  [[nodiscard]] std::size_t capacity() const { return slots_.capacity(); }

  template <class PartIndex>
  [[nodiscard]] T& operator()(PartIndex part, View view) {
    return slots_[partViewSlot(part, view)];
  }
  template <class PartIndex>
  [[nodiscard]] const T& operator()(PartIndex part, View view) const {
    return slots_[partViewSlot(part, view)];
  }
  [[nodiscard]] T& operator[](std::size_t slot) { return slots_[slot]; }
  [[nodiscard]] const T& operator[](std::size_t slot) const { return slots_[slot]; }

  [[nodiscard]] auto begin() { return slots_.begin(); }
  [[nodiscard]] auto end() { return slots_.end(); }
  [[nodiscard]] auto begin() const { return slots_.begin(); }
  [[nodiscard]] auto end() const { return slots_.end(); }
  /// The slots in order, for code that is indifferent to parts and views (atlas packing, sizes).
  [[nodiscard]] const std::vector<T>& slots() const { return slots_; }

  bool operator==(const PerPartView&) const = default;

 private:
  std::vector<T> slots_;
};

/// Degrees to radians: the one place the factor is written.
inline constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

/// Centre azimuth of the view's sector, degrees in [0, 360).
inline constexpr double viewCentreDegrees(View view) { return 45.0 * viewIndex(view); }

// [SECTION] Sectors and transition zones (product.md §2.1) ------------------------------------
// View k's sector is [45k - 22.5, 45k + 22.5). Around each sector boundary b = 45k + 22.5 lies the
// transition zone [b - δ, b + δ] from view k to k+1, with t = (azimuth - (b - δ)) / 2δ. These are
// the only places the rule is written.

/// δ, the zone half-width in degrees: settings and files hold any value in (0, kMaxZoneHalfWidthDeg]
/// (22.5: the zones touch and every azimuth is in one).
inline constexpr double kMaxZoneHalfWidthDeg = 22.5;
/// The smallest δ the editor's widgets offer (narrower zones are a snap to the eye).
inline constexpr double kMinEditableZoneHalfWidthDeg = 0.5;

/// Azimuth wrapped into [0, 360); 0 for a value that is not finite.
double wrapAzimuthDegrees(double azimuthDeg);

/// The view whose sector holds the azimuth (the nearest view).
View sectorView(double azimuthDeg);

/// Where an azimuth falls for zone half-width δ (clamped into (0, kMaxZoneHalfWidthDeg]).
struct ZoneSample {
  View view = View::Front;  ///< The sector's view.
  bool inZone = false;      ///< Inside the transition zone from `from` to nextView(from).
  View from = View::Front;  ///< The transition's first view; `view` outside a zone.
  double t = 0.0;           ///< Its t in [0, 1]; 0 outside a zone.
};
ZoneSample sampleZone(double azimuthDeg, double halfWidthDeg);

/// The transition zone from `from` to nextView(from): its first and last azimuths (degrees, the
/// last possibly past 360) and the sector boundary in its middle.
struct ZoneBounds {
  double first = 0.0, boundary = 0.0, last = 0.0;
};
ZoneBounds zoneBounds(View from, double halfWidthDeg);
/// The azimuth at `t` of the zone from `from` (t = 0: its first azimuth; 1: its last).
double zoneAzimuth(View from, double halfWidthDeg, double t);

}  // namespace standee
