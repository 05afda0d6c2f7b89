#include "standee/runtime/animation.h"

#include <algorithm>
#include <cmath>

#include "standee/runtime/limits.h"

namespace standee {

namespace {

constexpr std::array<std::string_view, 3> kModeNames = {"loop", "ping_pong", "once"};
constexpr std::array<std::string_view, 3> kInterpolationNames = {"step", "linear", "smooth"};
constexpr std::array<std::string_view, kChannelCount> kChannelNames = {"x",      "y",       "rotation", "scaleX",
                                                                       "scaleY", "opacity", "drawing"};

template <class Enum, std::size_t N>
std::optional<Enum> fromName(const std::array<std::string_view, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

double lerp(double a, double b, double t) { return a + (b - a) * t; }

}  // namespace

std::string_view clipModeName(ClipMode mode) { return kModeNames[static_cast<std::size_t>(mode)]; }
std::optional<ClipMode> clipModeFromName(std::string_view name) { return fromName<ClipMode>(kModeNames, name); }
std::string_view keyInterpolationName(KeyInterpolation interpolation) {
  return kInterpolationNames[static_cast<std::size_t>(interpolation)];
}
std::optional<KeyInterpolation> keyInterpolationFromName(std::string_view name) {
  return fromName<KeyInterpolation>(kInterpolationNames, name);
}
std::string_view channelName(Channel channel) { return kChannelNames[static_cast<std::size_t>(channel)]; }
std::optional<Channel> channelFromName(std::string_view name) { return fromName<Channel>(kChannelNames, name); }

std::pair<double, double> channelValueRange(Channel channel) {
  switch (channel) {
    case Channel::ScaleX:
    case Channel::ScaleY:
      return {-1e3, 1e3};
    case Channel::Opacity:
      return {0, 1};
    case Channel::Drawing:
      return {0, limits::kMaxDrawingsPerPartView - 1};
    default:
      return {-1e6, 1e6};
  }
}

double channelRestValue(Channel channel) {
  switch (channel) {
    case Channel::ScaleX:
    case Channel::ScaleY:
    case Channel::Opacity:
      return 1;
    default:
      return 0;
  }
}

bool ViewTrack::empty() const {
  if (sharedFrom) return false;
  return std::all_of(channels.begin(), channels.end(), [](const std::vector<Key>& k) { return k.empty(); });
}

const PartTracks* Clip::findPart(std::string_view partName) const {
  for (const PartTracks& tracks : parts) {
    if (tracks.part == partName) return &tracks;
  }
  return nullptr;
}

double clipLocalTime(const Clip& clip, double seconds) {
  const double d = clip.duration;
  if (!std::isfinite(seconds) || !(d > 0)) return 0;
  double t = 0;
  switch (clip.mode) {
    case ClipMode::Loop:
      t = seconds - d * std::floor(seconds / d);
      if (t >= d) t = 0;
      break;
    case ClipMode::PingPong: {
      const double period = 2 * d;
      const double phase = seconds - period * std::floor(seconds / period);
      t = phase <= d ? phase : period - phase;
      break;
    }
    case ClipMode::Once:
      t = std::clamp(seconds, 0.0, d);
      break;
  }
  if (clip.frameRate > 0) {
    // The small epsilon keeps a time that is a whole frame in exact arithmetic on that frame.
    t = std::floor(t * clip.frameRate + 1e-9) / clip.frameRate;
    t = std::min(t, d);
  }
  return t;
}

double sampleChannel(const std::vector<Key>& keys, double time, double restValue) {
  if (keys.empty()) return restValue;
  if (!(time > keys.front().time)) return keys.front().value;
  if (time >= keys.back().time) return keys.back().value;
  // The last key at or before `time`.
  const auto after =
      std::upper_bound(keys.begin(), keys.end(), time, [](double value, const Key& key) { return value < key.time; });
  // Keys out of order (a caller that edited them without setKey) must not read out of range.
  if (after == keys.begin()) return keys.front().value;
  if (after == keys.end()) return keys.back().value;
  const Key& a = *(after - 1);
  const Key& b = *after;
  const double span = b.time - a.time;
  double u = span > 0 ? (time - a.time) / span : 1.0;
  switch (a.interpolation) {
    case KeyInterpolation::Step:
      return a.value;
    case KeyInterpolation::Linear:
      break;
    case KeyInterpolation::Smooth:
      u = u * u * (3 - 2 * u);
      break;
  }
  return lerp(a.value, b.value, u);
}

PartPose sampleViewPose(const PartTracks* tracks, View view, double time) {
  PartPose pose;
  if (!tracks) return pose;
  const ViewTrack& own = tracks->view(view);
  pose.pivotX = own.pivotX;
  pose.pivotY = own.pivotY;
  const ViewTrack& keyed = own.sharedFrom ? tracks->view(*own.sharedFrom) : own;
  auto value = [&](Channel c) { return sampleChannel(keyed.keys(c), time, channelRestValue(c)); };
  const double flip = own.sharedFrom && own.mirrored ? -1.0 : 1.0;
  pose.x = flip * value(Channel::X);
  pose.y = value(Channel::Y);
  pose.rotationDeg = flip * value(Channel::Rotation);
  pose.scaleX = value(Channel::ScaleX);
  pose.scaleY = value(Channel::ScaleY);
  pose.opacity = std::clamp(value(Channel::Opacity), 0.0, 1.0);
  const double drawing = value(Channel::Drawing);
  pose.drawing = std::isfinite(drawing) && drawing > 0 ? static_cast<int>(std::lround(drawing)) : 0;
  return pose;
}

PartPose blendPoses(const PartPose& a, const PartPose& b, double t) {
  if (t <= 0) return a;
  if (t >= 1) return b;
  PartPose out;
  out.x = lerp(a.x, b.x, t);
  out.y = lerp(a.y, b.y, t);
  double arc = std::remainder(b.rotationDeg - a.rotationDeg, 360.0);  // in [-180, 180]
  out.rotationDeg = a.rotationDeg + arc * t;
  out.scaleX = lerp(a.scaleX, b.scaleX, t);
  out.scaleY = lerp(a.scaleY, b.scaleY, t);
  out.opacity = lerp(a.opacity, b.opacity, t);
  // A view at rest has no pivot of its own to offer: the other view's is used throughout.
  const PartPose& pivotA = a.identityTransform() ? b : a;
  const PartPose& pivotB = b.identityTransform() ? a : b;
  out.pivotX = lerp(pivotA.pivotX, pivotB.pivotX, t);
  out.pivotY = lerp(pivotA.pivotY, pivotB.pivotY, t);
  out.drawing = t < 0.5 ? a.drawing : b.drawing;
  return out;
}

}  // namespace standee
