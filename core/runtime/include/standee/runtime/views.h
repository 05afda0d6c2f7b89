// The eight views of a character and the angles that relate them (product.md §1).
#pragma once

#include <array>
#include <optional>
#include <string_view>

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
/// Centre azimuth of the view's sector, degrees in [0, 360).
inline constexpr double viewCentreDegrees(View view) { return 45.0 * viewIndex(view); }

}  // namespace standee
