// Pixel checks of screenshots for the GUI tests: count the pixels of a colour class in a region,
// and the colour classes of the mannequin as the editor and viewer show it.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <functional>

#include "standee/runtime/image.h"

namespace standee::test {

struct Region {
  int x0, y0, x1, y1;
};

inline long long countPixels(const Image& image, Region r, const std::function<bool(int, int, int)>& test) {
  long long n = 0;
  for (int y = std::max(0, r.y0); y < std::min(image.height, r.y1); ++y) {
    for (int x = std::max(0, r.x0); x < std::min(image.width, r.x1); ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      n += test(p[0], p[1], p[2]);
    }
  }
  return n;
}

/// Mean x of the pixels of a colour class (fails the test when there are hardly any).
inline double meanX(const Image& image, const std::function<bool(int, int, int)>& test) {
  double sum = 0;
  long long n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      if (test(p[0], p[1], p[2])) {
        sum += x;
        ++n;
      }
    }
  }
  EXPECT_GT(n, 200) << "colour class not found in the screenshot";
  return n ? sum / static_cast<double>(n) : 0;
}

/// Pixels of region r whose colours differ by more than 30 (summed over RGB) between two
/// screenshots of the same size; -1 if their sizes differ.
inline long long differingPixels(const Image& a, const Image& b, Region r) {
  if (a.width != b.width || a.height != b.height) return -1;
  long long n = 0;
  for (int y = std::max(0, r.y0); y < std::min(a.height, r.y1); ++y)
    for (int x = std::max(0, r.x0); x < std::min(a.width, r.x1); ++x) {
      const std::uint8_t *p = a.pixel(x, y), *q = b.pixel(x, y);
      n += std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 30;
    }
  return n;
}

inline bool near(int r, int g, int b, int R, int G, int B, int tolerance) {
  return std::abs(r - R) + std::abs(g - G) + std::abs(b - B) <= tolerance;
}

// Colour classes of the mannequin (shaded, so by ratio): the character's right side is warm,
// its left side cool. Joint masks are drawn red over the drawings in the canvas.
inline bool rightArmRed(int r, int g, int b) { return r > 90 && r > 1.8 * g && r > 1.8 * b; }
inline bool leftArmBlue(int r, int g, int b) { return b > 90 && b > 1.8 * r && b > 1.4 * g; }
inline bool torsoTeal(int r, int g, int b) { return g > 60 && g > 2.2 * r && std::abs(g - b) < 0.35 * g; }
inline bool jointRed(int r, int g, int b) { return r > 170 && g < 150 && b < 150 && r > g + 60; }
inline bool sky(int r, int g, int b) { return near(r, g, b, 140, 173, 209, 12); }

}  // namespace standee::test
