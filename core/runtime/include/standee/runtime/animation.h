// Animation clips (docs/animation.md): an existing walk cycle or idle loop, drawn for the eight
// views, played on the standing character while the viewer walks around it.
//
// A clip holds, per part and per view, a track of keyed channels: translation, rotation and scale
// on the character plane around a pivot, opacity, and a drawing index (frame-by-frame swap among
// the drawings of that part in that view, PartView::frames). A view may share another view's
// track, mirrored (horizontally flipped) or not. Plain data, part of the project, so the editor's
// undo snapshots cover it; evaluation below is pure and allocation-free (binary search into the
// keys).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "standee/runtime/views.h"

namespace standee {

/// How clip time maps past the clip's duration.
enum class ClipMode : std::uint8_t { Loop = 0, PingPong = 1, Once = 2 };
std::string_view clipModeName(ClipMode mode);
std::optional<ClipMode> clipModeFromName(std::string_view name);

/// How a channel goes from one key to the next (the key's own interpolation is used up to the
/// next key). Drawing indices always step.
enum class KeyInterpolation : std::uint8_t { Step = 0, Linear = 1, Smooth = 2 };
std::string_view keyInterpolationName(KeyInterpolation interpolation);
std::optional<KeyInterpolation> keyInterpolationFromName(std::string_view name);

/// The keyed channels of a track. Units: canvas pixels (x right, y down) for the translation;
/// degrees, counter-clockwise as seen on the canvas, for the rotation; factors for the scale;
/// [0, 1] for the opacity (multiplies the part's layers); an integer >= 0 for the drawing index.
enum class Channel : std::uint8_t { X = 0, Y = 1, Rotation = 2, ScaleX = 3, ScaleY = 4, Opacity = 5, Drawing = 6 };
inline constexpr int kChannelCount = 7;
inline constexpr std::array<Channel, kChannelCount> kAllChannels = {
    Channel::X, Channel::Y, Channel::Rotation, Channel::ScaleX, Channel::ScaleY, Channel::Opacity, Channel::Drawing};
/// Names used in files: "x", "y", "rotation", "scaleX", "scaleY", "opacity", "drawing".
std::string_view channelName(Channel channel);
std::optional<Channel> channelFromName(std::string_view name);
/// The value of a channel with no keys (the rest pose).
double channelRestValue(Channel channel);
/// The values a channel's keys may take (loading refuses others, authoring too).
std::pair<double, double> channelValueRange(Channel channel);

struct Key {
  double time = 0;  ///< Clip seconds, in [0, duration]; strictly increasing within a channel.
  double value = 0;
  KeyInterpolation interpolation = KeyInterpolation::Linear;  ///< Toward the next key.
  bool operator==(const Key&) const = default;
};

/// One part's animation in one view.
struct ViewTrack {
  /// Use another view's channels instead of this one's (that view must have its own); mirrored
  /// flips them horizontally (x and rotation change sign), for the mirrored pair of a view.
  std::optional<View> sharedFrom;
  bool mirrored = false;
  /// The point the rotation and scale turn about, canvas pixels in this view (each view has its
  /// own, also when it shares the channels).
  double pivotX = 0, pivotY = 0;
  std::array<std::vector<Key>, kChannelCount> channels;  ///< Indexed by Channel; empty = rest value.

  [[nodiscard]] const std::vector<Key>& keys(Channel c) const { return channels[static_cast<std::size_t>(c)]; }
  std::vector<Key>& keys(Channel c) { return channels[static_cast<std::size_t>(c)]; }
  /// No keys and no sharing: the rest pose in this view.
  [[nodiscard]] bool empty() const;
  bool operator==(const ViewTrack&) const = default;
};

/// The tracks of one part in one clip (a part the clip does not list stays at rest).
struct PartTracks {
  std::string part;                         ///< Part name.
  std::array<ViewTrack, kViewCount> views;  ///< Indexed by viewIndex().
  ViewTrack& view(View v) { return views[static_cast<std::size_t>(viewIndex(v))]; }
  [[nodiscard]] const ViewTrack& view(View v) const { return views[static_cast<std::size_t>(viewIndex(v))]; }
  bool operator==(const PartTracks&) const = default;
};

struct Clip {
  std::string name;
  double duration = 1;   ///< Seconds (> 0).
  double frameRate = 0;  ///< > 0: clip time is held on a grid of 1/frameRate s (sprite timing); 0: continuous.
  ClipMode mode = ClipMode::Loop;
  std::vector<PartTracks> parts;

  [[nodiscard]] const PartTracks* findPart(std::string_view partName) const;
  bool operator==(const Clip&) const = default;
};

/// A part's pose in one view at one clip time (or blended between two views).
struct PartPose {
  double x = 0, y = 0;  ///< Translation, canvas pixels.
  double rotationDeg = 0;
  double scaleX = 1, scaleY = 1;
  double opacity = 1;
  int drawing = 0;  ///< Drawing index (0 = PartView::drawing).
  double pivotX = 0, pivotY = 0;
  /// True when the pose moves nothing (translation 0, rotation 0, scale 1): the draw data is left
  /// as the transition wrote it, bit for bit.
  [[nodiscard]] bool identityTransform() const {
    return x == 0 && y == 0 && rotationDeg == 0 && scaleX == 1 && scaleY == 1;
  }
};

/// Clip-local time for a playback time (seconds since the clip started): wrapped (Loop),
/// reflected (PingPong) or clamped (Once) to [0, duration], then held on the frame grid when the
/// clip has a frame rate. Non-finite times give 0.
double clipLocalTime(const Clip& clip, double playbackSeconds);

/// A channel's value at clip-local time `time`: the first key's value before it, the last's
/// after it, otherwise by the interpolation of the key before. Binary search; no allocation.
double sampleChannel(const std::vector<Key>& keys, double time, double restValue);

/// The pose of one view's track at clip-local time `time` (following sharedFrom, with the
/// mirror flip). `tracks` may be null (the part is not animated): the rest pose.
PartPose sampleViewPose(const PartTracks* tracks, View view, double time);

/// The blend of two views' poses by t (components linearly, the rotation along the shortest arc);
/// the drawing index is the dominant view's (a's for t < 1/2, b's from t = 1/2).
PartPose blendPoses(const PartPose& a, const PartPose& b, double t);

}  // namespace standee
