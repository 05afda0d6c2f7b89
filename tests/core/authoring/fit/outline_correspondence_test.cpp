// Outline correspondence that follows the shapes (issue 17, item 3; real-art.md §2-3): registration,
// landmarks, cyclic DTW against the arc-length baseline, bounded slopes, pins.
#include "standee/authoring/fit/outline_correspondence.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <string>

#include "outline_shapes.h"

namespace standee::authoring {
namespace {

using Complex = std::complex<double>;
using test::arc;
using test::hand;
using test::segment;
using test::star;
using test::torso;
constexpr double kPi = std::numbers::pi;

std::vector<double> arcParams(const std::vector<Vec2>& ring) {
  std::vector<double> cumulative(ring.size() + 1, 0.0);
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Vec2 a = ring[k], b = ring[(k + 1) % ring.size()];
    cumulative[k + 1] = cumulative[k] + std::hypot(b.x - a.x, b.y - a.y);
  }
  std::vector<double> u(ring.size());
  for (std::size_t k = 0; k < ring.size(); ++k) u[k] = cumulative[k] / cumulative.back();
  return u;
}

double cyclicError(double a, double b) {
  const double d = std::abs(a - b) - std::floor(std::abs(a - b));
  return std::min(d, 1 - d);
}

// A copy of `ring` mapped by an affine map, its points renumbered from `start`: target point k is
// the image of source point (k + start) mod n, which gives the true correspondence.
struct Moved {
  std::vector<Vec2> ring;
  int start = 0;
};

Moved affineCopy(const std::vector<Vec2>& ring, double angleDeg, double sx, double sy, Vec2 shift, int start) {
  const Complex turn = std::polar(1.0, angleDeg * kPi / 180);
  Moved m;
  m.start = start;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Vec2 p = ring[(k + static_cast<std::size_t>(start)) % ring.size()];
    const Complex q = turn * Complex(sx * p.x, sy * p.y);
    m.ring.push_back({q.real() + shift.x, q.imag() + shift.y});
  }
  return m;
}

// Mean and max error, in outline parameter, of `map` against the true vertex correspondence.
template <class Map>
std::pair<double, double> mapError(const std::vector<Vec2>& source, const Moved& target, Map map) {
  const std::vector<double> u = arcParams(source), w = arcParams(target.ring);
  const std::size_t n = source.size();
  double sum = 0, worst = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t targetIndex = (k + n - static_cast<std::size_t>(target.start)) % n;
    const double e = cyclicError(map(u[k]), w[targetIndex]);
    sum += e;
    worst = std::max(worst, e);
  }
  return {sum / static_cast<double>(n), worst};
}

// Today's correspondence (transition_build.cpp's bestShift): arc length with the best cyclic shift
// after centring and scaling both outlines to unit RMS radius.
double bestShiftBaseline(const std::vector<Vec2>& s, const std::vector<Vec2>& t, int samples = 256) {
  const auto sampleRing = [&](const std::vector<Vec2>& ring) {
    const std::vector<double> u = arcParams(ring);
    std::vector<Complex> out;
    std::size_t k = 0;
    for (int i = 0; i < samples; ++i) {
      const double x = (i + 0.5) / samples;
      while (k + 1 < ring.size() && u[k + 1] <= x) ++k;
      const double u1 = k + 1 < ring.size() ? u[k + 1] : 1.0;
      const double f = (x - u[k]) / (u1 - u[k]);
      const Vec2 a = ring[k], b = ring[(k + 1) % ring.size()];
      out.emplace_back(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y));
    }
    Complex mean;
    for (Complex z : out) mean += z;
    mean /= static_cast<double>(samples);
    double rms = 0;
    for (Complex& z : out) rms += std::norm(z -= mean);
    for (Complex& z : out) z /= std::sqrt(rms / samples);
    return out;
  };
  const std::vector<Complex> a = sampleRing(s), b = sampleRing(t);
  int best = 0;
  double bestCost = 1e300;
  for (int j = 0; j < samples; ++j) {
    double cost = 0;
    for (int i = 0; i < samples; ++i)
      cost += std::norm(a[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>((i + j) % samples)]);
    if (cost < bestCost) bestCost = cost, best = j;
  }
  return static_cast<double>(best) / samples;
}

// The knots form a monotone circle map with slopes in [lo, hi] (CyclicMap's contract).
void expectMonotoneBounded(const OutlineKnots& k, double lo, double hi) {
  ASSERT_FALSE(k.u.empty());
  ASSERT_EQ(k.u.size(), k.w.size());
  EXPECT_GE(k.u.front(), 0.0);
  EXPECT_LT(k.u.back(), 1.0);
  EXPECT_GE(k.w.front(), 0.0);
  EXPECT_LT(k.w.front(), 1.0);
  for (std::size_t i = 0; i < k.u.size(); ++i) {
    const bool last = i + 1 == k.u.size();
    const double du = (last ? k.u[0] + 1 : k.u[i + 1]) - k.u[i];
    const double dw = (last ? k.w[0] + 1 : k.w[i + 1]) - k.w[i];
    ASSERT_GT(du, 0) << "knot " << i;
    ASSERT_GT(dw, 0) << "knot " << i;
    EXPECT_GE(dw / du, lo - 1e-9) << "segment " << i;
    EXPECT_LE(dw / du, hi + 1e-9) << "segment " << i;
  }
}

TEST(OutlineCorrespondence, RecoversTheTrueMapOfARotatedStretchedShiftedHand) {
  const std::vector<Vec2> source = hand();
  const Moved target = affineCopy(source, 5.0, 1.35, 0.85, {412, -37}, static_cast<int>(source.size() / 3));
  const auto result = correspondOutlines(source, target.ring);
  ASSERT_TRUE(result.ok()) << result.error().message();
  expectMonotoneBounded(result->knots, 1.0 / 3.0, 3.0);
  const auto [mean, worst] = mapError(source, target, [&](double u) { return result->knots.apply(u); });
  const double shift = bestShiftBaseline(source, target.ring);
  const auto [baseMean, baseWorst] = mapError(source, target, [&](double u) { return u + shift; });
  // One sample of 256 is 0.0039 of the outline. (The upright registration leaves the rotation to the
  // warp: unrotated, the mean error is 0.0012 and the largest 0.0036.)
  EXPECT_LT(mean, 0.0035);
  EXPECT_LT(worst, 0.011);
  EXPECT_LT(mean, 0.3 * baseMean) << "baseline mean " << baseMean << ", max " << baseWorst;
  EXPECT_LT(worst, 0.3 * baseWorst);
  EXPECT_FALSE(result->lowConfidence) << result->meanCost;
  // The proposed pins: fingertips and notches, each target point the source point's true image.
  EXPECT_GE(result->landmarks.size(), 8u);
  const Complex turn = std::polar(1.0, 5.0 * kPi / 180);
  for (const OutlineLandmarkMatch& l : result->landmarks) {
    const Complex image = turn * Complex(1.35 * l.source.x, 0.85 * l.source.y) + Complex(412, -37);
    EXPECT_LT(std::abs(image - Complex(l.target.x, l.target.y)), 4.0) << "landmark at u " << l.u;
    EXPECT_NEAR(result->knots.apply(l.u), l.w, 1e-12);
  }
}

TEST(OutlineCorrespondence, RecoversTheTrueMapOfAStretchedStarWithUnevenVertices) {
  // Vertices dense on some edges and sparse on others: arc length does not care, vertex counts would.
  std::vector<Vec2> source;
  const std::vector<Vec2> corners = [] {
    std::vector<Vec2> c;
    for (int k = 0; k < 10; ++k) {
      const double a = kPi / 2 + k * kPi / 5 + (k == 3 ? 0.15 : 0.0), r = k % 2 == 0 ? (k == 4 ? 120 : 100) : 42;
      c.push_back({200 + r * std::cos(a), 200 + r * std::sin(a)});
    }
    return c;
  }();
  for (int k = 0; k < 10; ++k)
    segment(source, corners[static_cast<std::size_t>(k)], corners[static_cast<std::size_t>((k + 1) % 10)],
            k % 3 == 0 ? 0.7 : 9.0);
  const Moved target = affineCopy(source, -5.0, 0.8, 1.2, {-90, 60}, 7);
  const auto result = correspondOutlines(source, target.ring);
  ASSERT_TRUE(result.ok()) << result.error().message();
  expectMonotoneBounded(result->knots, 1.0 / 3.0, 3.0);
  const auto [mean, worst] = mapError(source, target, [&](double u) { return result->knots.apply(u); });
  const double shift = bestShiftBaseline(source, target.ring);
  const auto [baseMean, baseWorst] = mapError(source, target, [&](double u) { return u + shift; });
  EXPECT_LT(mean, 0.003);
  EXPECT_LT(worst, 0.012);
  EXPECT_LT(mean, 0.35 * baseMean) << "baseline mean " << baseMean << ", max " << baseWorst;
}

double steepestSlope(const OutlineKnots& k) {
  double steepest = 0;
  for (std::size_t i = 0; i < k.u.size(); ++i) {
    const bool last = i + 1 == k.u.size();
    steepest =
        std::max(steepest, ((last ? k.w[0] + 1 : k.w[i + 1]) - k.w[i]) / ((last ? k.u[0] + 1 : k.u[i + 1]) - k.u[i]));
  }
  return steepest;
}

TEST(OutlineCorrespondence, ARevealedSideGivesAMonotoneSlopeBoundedClosingMap) {
  // The turn reveals an arm: a side seen in one view only, 130 px of outline against 20.
  const std::vector<Vec2> source = torso(0), target = torso(50);
  OutlineCorrespondenceParams unbounded;
  unbounded.minSlope = unbounded.maxSlope = 0;
  unbounded.maxStallRun = 0;
  const auto raw = correspondOutlines(source, target, unbounded);
  ASSERT_TRUE(raw.ok()) << raw.error().message();
  // Without the bounds the warp stalls where the arm is (the case that folds keyframes) ...
  EXPECT_GT(steepestSlope(raw->knots), 3.0);
  // ... with them the map is a bounded circle homeomorphism,
  const auto result = correspondOutlines(source, target);
  ASSERT_TRUE(result.ok()) << result.error().message();
  expectMonotoneBounded(result->knots, 1.0 / 3.0, 3.0);
  // that still matches the corners the two share.
  const std::vector<double> u = arcParams(source), w = arcParams(target);
  const std::size_t armPoints = target.size() - source.size();
  for (const Vec2 corner : {Vec2{0, 0}, Vec2{60, 0}, Vec2{45, 115}, Vec2{0, 105}}) {
    const auto at = [&](const std::vector<Vec2>& ring) {
      return static_cast<std::size_t>(
          std::find_if(ring.begin(), ring.end(),
                       [&](Vec2 p) { return std::hypot(p.x - corner.x, p.y - corner.y) < 1e-9; }) -
          ring.begin());
    };
    const std::size_t s = at(source), t = at(target);
    ASSERT_LT(s, source.size());
    ASSERT_LT(t, target.size());
    ASSERT_TRUE(t == s || t == s + armPoints);
    EXPECT_LT(cyclicError(result->knots.apply(u[s]), w[t]), 0.02) << "corner " << corner.x << "," << corner.y;
  }
}

TEST(OutlineCorrespondence, LandmarksAreSignedTipsAndNotchesOfAStar) {
  const std::vector<Vec2> ring = star();
  const std::vector<double> u = arcParams(ring);
  const std::size_t perEdge = ring.size() / 10;
  for (bool reversed : {false, true}) {
    std::vector<Vec2> input = ring;
    if (reversed) std::reverse(input.begin(), input.end());
    const auto landmarks = findOutlineLandmarks(input);
    ASSERT_TRUE(landmarks.ok()) << landmarks.error().message();
    ASSERT_EQ(landmarks->size(), 10u) << (reversed ? "clockwise" : "counter-clockwise");
    for (std::size_t c = 0; c < 10; ++c) {
      // Corner c of the star and where it lies on the (possibly reversed) outline.
      const double corner = reversed ? 1.0 - u[c * perEdge] : u[c * perEdge];
      const auto nearest = std::min_element(landmarks->begin(), landmarks->end(), [&](const auto& a, const auto& b) {
        return cyclicError(a.u, corner) < cyclicError(b.u, corner);
      });
      EXPECT_LT(cyclicError(nearest->u, corner), 0.006) << "corner " << c;
      EXPECT_EQ(nearest->sign, c % 2 == 0 ? 1 : -1) << "corner " << c << (reversed ? " (clockwise)" : "");
      EXPECT_GE(nearest->scaleCount, 2);
    }
  }
}

// A square with round corners of radius r (side 277), counter-clockwise.
std::vector<Vec2> roundedSquare(double r) {
  const double side = 277;
  std::vector<Vec2> out;
  const Vec2 centres[4] = {{side - r, r}, {side - r, side - r}, {r, side - r}, {r, r}};
  for (int k = 0; k < 4; ++k) {
    const Vec2 c = centres[k];
    const double a = -kPi / 2 + k * kPi / 2;
    const Vec2 from{c.x + r * std::cos(a), c.y + r * std::sin(a)};
    const Vec2 previousEnd = [&] {
      const Vec2 pc = centres[(k + 3) % 4];
      return Vec2{pc.x + r * std::cos(a), pc.y + r * std::sin(a)};
    }();
    segment(out, previousEnd, from);
    arc(out, c, r, a, a + kPi / 2);
  }
  return out;
}

TEST(OutlineCorrespondence, GentleBendsAreNoLandmarks) {
  // Corners turning 90° over 10 % of the outline reach the threshold at the coarsest scale only.
  const auto gentle = findOutlineLandmarks(roundedSquare(64));
  ASSERT_TRUE(gentle.ok()) << gentle.error().message();
  EXPECT_TRUE(gentle->empty()) << gentle->size() << " landmarks";
  const auto sharp = findOutlineLandmarks(roundedSquare(4));
  ASSERT_TRUE(sharp.ok()) << sharp.error().message();
  ASSERT_EQ(sharp->size(), 4u);
  for (const OutlineLandmark& l : *sharp) EXPECT_EQ(l.sign, 1);
}

TEST(OutlineCorrespondence, CongruentStarsPairEveryLandmark) {
  // A star and a copy whose point 0 moved by one notch: every tip and notch is proposed as a pin.
  const std::vector<Vec2> source = star();
  const Moved target = affineCopy(source, 0, 1.0, 1.0, {0, 0}, static_cast<int>(source.size() / 10));
  const auto result = correspondOutlines(source, target.ring);
  ASSERT_TRUE(result.ok()) << result.error().message();
  EXPECT_EQ(result->landmarks.size(), 10u);
  for (const OutlineLandmarkMatch& l : result->landmarks) {
    EXPECT_LT(std::hypot(l.source.x - l.target.x, l.source.y - l.target.y), 2.0);
  }
}

TEST(OutlineCorrespondence, PinsAreHonouredExactly) {
  const std::vector<Vec2> source = hand();
  const Moved target = affineCopy(source, 0, 1.2, 0.9, {10, 5}, 40);
  // Three pins, one of them well away from the shapes' own match (the artist knows better).
  const std::vector<OutlinePin> pins{{0.9, 0.31}, {0.12, 0.55}, {0.5, 0.07}};
  const auto result = correspondOutlines(source, target.ring, {}, pins);
  ASSERT_TRUE(result.ok()) << result.error().message();
  expectMonotoneBounded(result->knots, 0.0, 1e9);
  for (const OutlinePin& pin : pins) {
    const auto it = std::find(result->knots.u.begin(), result->knots.u.end(), pin.u);
    ASSERT_NE(it, result->knots.u.end()) << "pin at u " << pin.u << " is not a knot";
    const double w = result->knots.w[static_cast<std::size_t>(it - result->knots.u.begin())];
    EXPECT_NEAR(w - std::floor(w), pin.w, 1e-12);
    EXPECT_NEAR(result->knots.apply(pin.u), pin.w, 1e-12);
  }
}

TEST(OutlineCorrespondence, RegistrationRecoversUprightScalesAndRotations) {
  const std::vector<Vec2> source = hand();
  const Moved upright = affineCopy(source, 0, 1.3, 0.9, {50, 20}, 11);
  const auto r = registerOutlines(source, upright.ring);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->rotation, 0.0);
  EXPECT_NEAR(r->scaleX, 1.3, 0.02);
  EXPECT_NEAR(r->scaleY, 0.9, 0.02);
  EXPECT_NEAR(r->translation.x, 50, 2.0);
  EXPECT_NEAR(r->translation.y, 20, 2.0);
  // A long hand turned by 40 degrees: principal axes differ, so a similarity (never a reflection).
  std::vector<Vec2> longHand;
  for (const Vec2& p : source) longHand.push_back({p.x, 1.8 * p.y});
  const Moved turned = affineCopy(longHand, 40, 1.1, 1.1, {-30, 70}, 0);
  const auto s = registerOutlines(longHand, turned.ring);
  ASSERT_TRUE(s.ok()) << s.error().message();
  EXPECT_NEAR(s->rotation * 180 / kPi, 40, 1.0);
  EXPECT_NEAR(s->scaleX, 1.1, 0.02);
  EXPECT_EQ(s->scaleX, s->scaleY);
}

TEST(OutlineCorrespondence, RegistrationCanKeepHeights) {
  // A hand widened unevenly (wider toward the right), as high, shifted. With keepHeight only scaleX
  // and the shifts are fitted; a free fit also scales y (the uneven widening weights rows unevenly).
  const std::vector<Vec2> source = hand();
  std::vector<Vec2> target;
  for (const Vec2& p : source) target.push_back({1.3 * p.x + 0.002 * p.x * p.x + 40, p.y - 12});
  OutlineCorrespondenceParams keep;
  keep.keepHeight = true;
  const auto r = registerOutlines(source, target, keep);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->scaleY, 1.0);
  EXPECT_NEAR(r->translation.y, -12, 0.5);
  EXPECT_GT(r->scaleX, 1.3);
  const auto free = registerOutlines(source, target);
  ASSERT_TRUE(free.ok()) << free.error().message();
  EXPECT_GT(std::abs(free->scaleY - 1.0), 0.005);
}

TEST(OutlineCorrespondence, RegistrationIgnoresARevealedArm) {
  // The arm fools the moments (wider, shifted); the trimmed refits alternating with the warp do not.
  OutlineCorrespondenceParams momentsOnly;
  momentsOnly.registrationRounds = 0;
  const auto guess = registerOutlines(torso(0), torso(50), momentsOnly);
  ASSERT_TRUE(guess.ok()) << guess.error().message();
  EXPECT_GT(guess->scaleX, 1.3);
  const auto r = registerOutlines(torso(0), torso(50));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_NEAR(r->scaleX, 1.0, 0.05);
  EXPECT_NEAR(r->scaleY, 1.0, 0.03);
  EXPECT_LT(std::hypot(r->translation.x, r->translation.y), 2.0);
}

// A random star-shaped blob: radius 60 (1 + a sum of random harmonics), points at random angles.
std::vector<Vec2> randomBlob(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double amplitude[9], phase[9];
  for (int k = 2; k <= 8; ++k) amplitude[k] = 0.25 * unit(rng) / k * 2, phase[k] = 2 * kPi * unit(rng);
  const int count = 40 + static_cast<int>(400 * unit(rng));
  std::vector<double> angles;
  for (int i = 0; i < count; ++i) angles.push_back(2 * kPi * unit(rng));
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end()), angles.end());
  std::vector<Vec2> out;
  for (double a : angles) {
    double r = 1;
    for (int k = 2; k <= 8; ++k) r += amplitude[k] * std::cos(k * a + phase[k]);
    out.push_back({60 * std::max(0.2, r) * std::cos(a), 60 * std::max(0.2, r) * std::sin(a)});
  }
  return out;
}

TEST(OutlineCorrespondence, AnyTwoOutlinesGiveABoundedCircleMap) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const std::vector<Vec2> source = randomBlob(rng);
    // Every other trial an unrelated shape, else a turned, stretched, shifted copy.
    const Moved target = trial % 2 == 0 ? Moved{randomBlob(rng), 0}
                                        : affineCopy(source, 40 * unit(rng) - 20, 0.6 + unit(rng),
                                                     0.8 + 0.4 * unit(rng), {300 * unit(rng), 300 * unit(rng)},
                                                     static_cast<int>(unit(rng) * static_cast<double>(source.size())));
    std::vector<OutlinePin> pins;
    if (trial % 3 == 0) {  // one to three pins in a consistent order
      const int count = 1 + trial % 4 % 3;
      const double w0 = unit(rng);
      for (int k = 0; k < count; ++k)
        pins.push_back({(k + 0.5 * unit(rng)) / count, w0 + (k + 0.5 * unit(rng)) / count});
      for (OutlinePin& pin : pins) pin.w -= std::floor(pin.w);
    }
    const auto result = correspondOutlines(source, target.ring, {}, pins);
    ASSERT_TRUE(result.ok()) << result.error().message();
    expectMonotoneBounded(result->knots, pins.empty() ? 1.0 / 3.0 : 0.0, pins.empty() ? 3.0 : 1e9);
    for (const OutlinePin& pin : pins) EXPECT_NEAR(result->knots.apply(pin.u), pin.w, 1e-12);
  }
}

TEST(OutlineCorrespondence, BadInputIsNamed) {
  const std::vector<Vec2> good = hand();
  const std::vector<Vec2> two{{0, 0}, {1, 1}};
  auto r = correspondOutlines(two, good);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "source outline");
  std::vector<Vec2> reversed = good;
  std::reverse(reversed.begin(), reversed.end());
  r = correspondOutlines(good, reversed);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().what.find("opposite"), std::string::npos);
  const std::vector<Vec2> line{{0, 0}, {10, 0}, {20, 0}};
  r = correspondOutlines(good, line);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().what.find("no area"), std::string::npos);
  const std::vector<OutlinePin> crossing{{0.1, 0.5}, {0.3, 0.2}, {0.6, 0.9}};
  r = correspondOutlines(good, good, {}, crossing);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().what.find("cross"), std::string::npos);
  const std::vector<OutlinePin> close{{0.1, 0.1}, {0.101, 0.4}};
  r = correspondOutlines(good, good, {}, close);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "pins");
}

}  // namespace
}  // namespace standee::authoring
