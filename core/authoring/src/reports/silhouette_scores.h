// Scores of a rendered character against a reference picture, shared by the quality report
// (docs/quality.md, against the mannequin's 3D truth) and the real-art page (docs/real_art.md,
// against held-out drawings): one home for what counts as solid, the part IoU and the cross-fade
// baseline.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "standee/authoring/reports/software_raster.h"
#include "standee/runtime/character.h"
#include "standee/runtime/image.h"

namespace standee::authoring::scores {

/// A pixel counts as part of a silhouette at alpha >= 128 of 255 (alpha > 0.5).
inline bool solid(double alpha) { return std::lround(alpha * 255.0) >= 128; }

/// Premultiplied channel value (0..1).
inline double premultiplied(const Image& image, std::size_t pixel, int channel) {
  const std::uint8_t* p = image.rgba.data() + pixel * 4;
  return channel == 3 ? p[3] / 255.0 : p[channel] / 255.0 * p[3] / 255.0;
}

/// Silhouette IoU of two same-sized pictures, and the mean absolute premultiplied RGB difference
/// (0..1) over the union of both silhouettes.
inline void compare(const Image& truth, const Image& shown, double& iou, double& colour) {
  std::size_t both = 0, either = 0;
  double error = 0;
  for (std::size_t i = 0; i < truth.rgba.size() / 4; ++i) {
    const bool t = truth.rgba[i * 4 + 3] >= 128, s = shown.rgba[i * 4 + 3] >= 128;
    both += t && s;
    either += t || s;
    if (t || s) {
      for (int c = 0; c < 3; ++c) error += std::abs(premultiplied(truth, i, c) - premultiplied(shown, i, c)) / 3.0;
    }
  }
  iou = either ? static_cast<double>(both) / static_cast<double>(either) : 1.0;
  colour = either ? error / static_cast<double>(either) : 0.0;
}

/// A part's own silhouette against its truth, and the distance between their alpha-weighted
/// centroids.
struct PartScore {
  bool counted = false;  ///< we draw the part, or it is visible enough in the truth
  double iou = 0;
  bool centroid = false;  ///< both are non-empty
  double centroidError = 0;
};

/// The share of a part that must be visible in the truth for its absence to count as a miss (the
/// rule writeMannequinProject uses to mark a part absent in a view).
inline constexpr double kCountedVisibleFraction = 0.03;

/// `ours` and `truth` give alpha (0..1) at canvas pixels of `rect`.
template <class Ours, class Truth>
PartScore scorePart(PixelRect rect, const Ours& ours, const Truth& truth, double truthVisibleFraction) {
  std::size_t both = 0, either = 0, oursSolid = 0, truthSolid = 0;
  double ow = 0, ox = 0, oy = 0, tw = 0, tx = 0, ty = 0;
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    for (int x = rect.x; x < rect.x + rect.width; ++x) {
      const double a = ours(x, y), b = truth(x, y);
      const bool s = solid(a), t = solid(b);
      both += s && t;
      either += s || t;
      oursSolid += s;
      truthSolid += t;
      ow += a;
      ox += a * (x + 0.5);
      oy += a * (y + 0.5);
      tw += b;
      tx += b * (x + 0.5);
      ty += b * (y + 0.5);
    }
  }
  PartScore score;
  score.counted = oursSolid > 0 || (truthSolid > 0 && truthVisibleFraction >= kCountedVisibleFraction);
  score.iou = either ? static_cast<double>(both) / static_cast<double>(either) : 1.0;
  if (ow > 0 && tw > 0) {
    score.centroid = true;
    score.centroidError = std::hypot(ox / ow - tx / tw, oy / ow - ty / tw);
  }
  return score;
}

/// Alpha (0..1) of a raster canvas pixel.
inline double canvasAlpha(const RasterCanvas& canvas, int x, int y) {
  return static_cast<double>(std::clamp(
      canvas.rgba[(static_cast<std::size_t>(y) * static_cast<std::size_t>(canvas.width) + static_cast<std::size_t>(x)) *
                      4 +
                  3],
      0.f, 1.f));
}

inline PixelRect unite(PixelRect a, PixelRect b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  const int x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const int x1 = std::max(a.x + a.width, b.x + b.width), y1 = std::max(a.y + a.height, b.y + b.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

inline void clearRect(RasterCanvas& canvas, PixelRect rect) {
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    float* row =
        canvas.rgba.data() +
        (static_cast<std::size_t>(y) * static_cast<std::size_t>(canvas.width) + static_cast<std::size_t>(rect.x)) * 4;
    std::fill(row, row + static_cast<std::size_t>(rect.width) * 4, 0.f);
  }
}

/// The cross-fade baseline: the asset with every morph replaced by a cross-fade of its two drawings.
inline CharacterAsset crossFadeEverywhere(const CharacterAsset& asset) {
  CharacterAsset crossFade = asset;
  for (TransitionData& d : crossFade.transitions) {
    if (d.kind == TransitionKind::Morph) d.kind = TransitionKind::CrossFade;
  }
  crossFade.prepare();
  return crossFade;
}

}  // namespace standee::authoring::scores
