// Closed outlines for correspondence tests and benchmarks (point lists in the (x, y) frame of
// contours.h, positive shoelace area): a hand, a star, a torso with an optional arm.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "standee/runtime/project.h"

namespace standee::test {

// Appends the segment a -> b (b excluded) in steps of at most `step`.
inline void segment(std::vector<Vec2>& out, Vec2 a, Vec2 b, double step = 1.5) {
  const int count = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / step)));
  for (int k = 0; k < count; ++k) out.push_back({a.x + (b.x - a.x) * k / count, a.y + (b.y - a.y) * k / count});
}

// Appends an arc about c from angle a0 to a1 (a1 excluded).
inline void arc(std::vector<Vec2>& out, Vec2 c, double r, double a0, double a1, double step = 1.5) {
  const int count = std::max(2, static_cast<int>(std::ceil(std::abs(a1 - a0) * r / step)));
  for (int k = 0; k < count; ++k) {
    const double a = a0 + (a1 - a0) * k / count;
    out.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
}

// A hand: a palm with four fingers of different lengths and rounded notches between them, and a
// thumb on the left, counter-clockwise (positive shoelace area).
inline std::vector<Vec2> hand() {
  std::vector<Vec2> out;
  segment(out, {0, 0}, {100, 0});
  segment(out, {100, 0}, {100, 80});
  segment(out, {100, 80}, {98, 80});
  const double centres[4] = {88, 64, 40, 16}, lengths[4] = {45, 62, 56, 38};
  for (int f = 0; f < 4; ++f) {
    const double x = centres[f], top = 80 + lengths[f];
    segment(out, {x + 10, 80}, {x + 10, top});
    arc(out, {x, top}, 10, 0, std::numbers::pi);
    segment(out, {x - 10, top}, {x - 10, 80});
    if (f < 3) arc(out, {x - 12, 80}, 2, 0, -std::numbers::pi);  // the notch dips below the finger bases
  }
  segment(out, {6, 80}, {0, 80});
  segment(out, {0, 80}, {0, 62});
  // The thumb, pointing out to the upper left.
  segment(out, {0, 62}, {-34, 84});
  arc(out, {-38, 76}, 9, 1.1, 1.1 + std::numbers::pi);
  segment(out, {-42, 68}, {0, 36});
  segment(out, {0, 36}, {0, 0});
  return out;
}

// A five-pointed star (tips at radius 100, notches at 42), densified, counter-clockwise.
inline std::vector<Vec2> star(int pointsPerEdge = 24) {
  std::vector<Vec2> corners;
  for (int k = 0; k < 10; ++k) {
    const double a = std::numbers::pi / 2 + k * std::numbers::pi / 5, r = k % 2 == 0 ? 100 : 42;
    corners.push_back({200 + r * std::cos(a), 200 + r * std::sin(a)});
  }
  std::vector<Vec2> out;
  const double edge = std::hypot(corners[0].x - corners[1].x, corners[0].y - corners[1].y);
  // Slightly under edge / pointsPerEdge, so that every edge gets exactly pointsPerEdge points.
  for (int k = 0; k < 10; ++k) {
    segment(out, corners[static_cast<std::size_t>(k)], corners[static_cast<std::size_t>((k + 1) % 10)],
            edge / pointsPerEdge * 1.0001);
  }
  return out;
}

// A torso, optionally with an arm of the given reach sticking out of its right side.
inline std::vector<Vec2> torso(double arm) {
  std::vector<Vec2> out;
  segment(out, {0, 0}, {60, 0});
  segment(out, {60, 0}, {60, 55});
  if (arm > 0) {
    segment(out, {60, 55}, {60 + arm, 55});
    arc(out, {60 + arm, 65}, 10, -std::numbers::pi / 2, std::numbers::pi / 2);
    segment(out, {60 + arm, 75}, {60, 75});
  }
  segment(out, {60, 75}, {60, 100});
  arc(out, {45, 100}, 15, 0, std::numbers::pi / 2);  // a shoulder
  segment(out, {45, 115}, {10, 115});
  arc(out, {10, 105}, 10, std::numbers::pi / 2, std::numbers::pi);
  segment(out, {0, 105}, {0, 0});
  return out;
}

}  // namespace standee::test
