#include "standee/runtime/views.h"

#include <algorithm>
#include <cmath>

namespace standee {
namespace {
constexpr std::array<std::string_view, kViewCount> kNames = {"front", "front_right", "right", "rear_right",
                                                             "rear",  "rear_left",   "left",  "front_left"};
}  // namespace

std::string_view viewName(View view) { return kNames[static_cast<std::size_t>(viewIndex(view))]; }

std::optional<View> viewFromName(std::string_view name) {
  for (View view : kAllViews) {
    if (viewName(view) == name) return view;
  }
  return std::nullopt;
}

double wrapAzimuthDegrees(double azimuthDeg) {
  if (!std::isfinite(azimuthDeg)) return 0.0;
  const double wrapped = azimuthDeg - 360.0 * std::floor(azimuthDeg / 360.0);
  return wrapped >= 360.0 ? wrapped - 360.0 : wrapped;
}

View sectorView(double azimuthDeg) {
  return viewAt(static_cast<int>(std::floor((wrapAzimuthDegrees(azimuthDeg) + 22.5) / 45.0)));
}

namespace {
double clampedHalfWidth(double halfWidthDeg) {
  // A programmatic δ of 0 (or less) would divide by zero: the narrowest zone stands for it.
  return std::clamp(std::isfinite(halfWidthDeg) ? halfWidthDeg : kMaxZoneHalfWidthDeg, 1e-6, kMaxZoneHalfWidthDeg);
}
}  // namespace

ZoneSample sampleZone(double azimuthDeg, double halfWidthDeg) {
  const double delta = clampedHalfWidth(halfWidthDeg);
  const double a = wrapAzimuthDegrees(azimuthDeg);
  ZoneSample z;
  z.view = sectorView(a);
  z.from = z.view;
  double offset = a - viewCentreDegrees(z.view);  // in [-22.5, 22.5)
  if (offset >= 180.0) offset -= 360.0;
  if (offset < -180.0) offset += 360.0;
  if (offset > 22.5 - delta) {  // the zone toward the next view
    z.inZone = true;
    z.t = (offset - (22.5 - delta)) / (2 * delta);
  } else if (offset < -22.5 + delta) {  // the zone from the previous view
    z.inZone = true;
    z.from = previousView(z.view);
    z.t = (offset + 22.5 + delta) / (2 * delta);
  }
  z.t = std::clamp(z.t, 0.0, 1.0);
  return z;
}

ZoneBounds zoneBounds(View from, double halfWidthDeg) {
  const double delta = clampedHalfWidth(halfWidthDeg);
  const double boundary = viewCentreDegrees(from) + 22.5;
  return {boundary - delta, boundary, boundary + delta};
}

double zoneAzimuth(View from, double halfWidthDeg, double t) {
  const ZoneBounds z = zoneBounds(from, halfWidthDeg);
  return z.first + (z.last - z.first) * t;
}

}  // namespace standee
