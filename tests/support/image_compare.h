// Tolerant comparison of two pictures for golden-image tests: a pixel differs when a channel is
// off by more than a threshold; the fraction of differing pixels and the PSNR are reported, and a
// diff image marks the differing pixels red over the expected picture faded to grey.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "standee/runtime/image.h"

namespace standee::test {

struct ImageComparison {
  double differingFraction = 1;
  double psnrDb = 0;
  Image diff;
};

inline ImageComparison compareImages(const Image& expected, const Image& actual, int channelThreshold) {
  ImageComparison c;
  if (expected.width != actual.width || expected.height != actual.height) return c;
  c.diff = Image(expected.width, expected.height);
  long long differing = 0;
  double squared = 0;
  for (std::size_t i = 0; i < expected.rgba.size(); i += 4) {
    int worst = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const int d = std::abs(static_cast<int>(expected.rgba[i + k]) - static_cast<int>(actual.rgba[i + k]));
      worst = std::max(worst, d);
      squared += static_cast<double>(d) * d;
    }
    const bool differs = worst > channelThreshold;
    differing += differs;
    const int grey = (expected.rgba[i] + expected.rgba[i + 1] + expected.rgba[i + 2]) / 12 + 191;
    c.diff.rgba[i] = differs ? 255 : static_cast<std::uint8_t>(grey);
    c.diff.rgba[i + 1] = differs ? 0 : static_cast<std::uint8_t>(grey);
    c.diff.rgba[i + 2] = differs ? 0 : static_cast<std::uint8_t>(grey);
    c.diff.rgba[i + 3] = 255;
  }
  const double pixels = static_cast<double>(expected.rgba.size() / 4);
  c.differingFraction = pixels > 0 ? static_cast<double>(differing) / pixels : 1;
  const double mse = squared / static_cast<double>(std::max<std::size_t>(1, expected.rgba.size()));
  c.psnrDb = mse <= 0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
  return c;
}

}  // namespace standee::test
