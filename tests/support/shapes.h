// Synthetic drawings for meshing tests and benchmarks: discs, rings, random blobs, pixel art.
#pragma once

#include <cmath>
#include <functional>
#include <random>

#include "standee/runtime/image.h"

namespace standee::test {

/// An image whose alpha is `inside(x, y)` at pixel centres, anti-aliased with 4x4 samples when
/// `antialias`, else hard-edged like pixel art.
inline Image paint(int w, int h, const std::function<bool(double, double)>& inside, bool antialias = true) {
  Image image(w, h);
  const int n = antialias ? 4 : 1;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int hits = 0;
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) hits += inside(x + (sx + 0.5) / n, y + (sy + 0.5) / n);
      }
      std::uint8_t* p = image.pixel(x, y);
      p[0] = 200;
      p[1] = 120;
      p[2] = 60;
      p[3] = static_cast<std::uint8_t>(std::lround(255.0 * hits / (n * n)));
    }
  }
  return image;
}

inline Image disc(int size, double radius) {
  const double c = size / 2.0;
  return paint(size, size, [=](double x, double y) { return std::hypot(x - c, y - c) <= radius; });
}

inline Image ring(int size, double outer, double inner) {
  const double c = size / 2.0;
  return paint(size, size, [=](double x, double y) {
    const double r = std::hypot(x - c, y - c);
    return r <= outer && r >= inner;
  });
}

/// A random star-shaped blob: radius modulated by a few random harmonics (seeded).
inline Image blob(int size, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> amplitude(0.0, 0.12), phase(0.0, 6.283185307179586);
  double a[5], p[5];
  for (int k = 0; k < 5; ++k) {
    a[k] = amplitude(random);
    p[k] = phase(random);
  }
  const double c = size / 2.0, base = size * 0.32;
  return paint(size, size, [=](double x, double y) {
    const double theta = std::atan2(y - c, x - c);
    double r = base;
    for (int k = 0; k < 5; ++k) r += base * a[k] * std::sin((k + 2) * theta + p[k]);
    return std::hypot(x - c, y - c) <= r;
  });
}

/// A mask image (red, opaque where set) of the same size, set where `inside(x, y)`.
inline Image mask(int w, int h, const std::function<bool(double, double)>& inside) {
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!inside(x + 0.5, y + 0.5)) continue;
      image.pixel(x, y)[0] = 255;
      image.pixel(x, y)[3] = 255;
    }
  }
  return image;
}

}  // namespace standee::test
