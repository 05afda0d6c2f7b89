#include "standee/authoring/mesh/contours.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "shapes.h"

namespace standee::authoring {
namespace {

constexpr double kPi = std::numbers::pi;

double totalArea(const std::vector<ContourComponent>& components) {
  double area = 0;
  for (const auto& c : components) {
    area += signedArea(c.outer);
    for (const auto& h : c.holes) area += signedArea(h);
  }
  return area;
}

TEST(Contours, RingHasOneHoleWithOppositeOrientation) {
  const auto components = traceAlphaContours(test::ring(64, 24, 12));
  ASSERT_EQ(components.size(), 1u);
  ASSERT_EQ(components[0].holes.size(), 1u);
  EXPECT_GT(signedArea(components[0].outer), 0);
  EXPECT_LT(signedArea(components[0].holes[0]), 0);
  EXPECT_NEAR(totalArea(components), kPi * (24 * 24 - 12 * 12), 0.02 * kPi * (24 * 24 - 12 * 12));
}

TEST(Contours, SeveralHolesAndSeparateComponents) {
  const Image image = test::paint(80, 40, [](double x, double y) {
    const bool left =
        std::hypot(x - 20, y - 20) < 16 && std::hypot(x - 14, y - 20) > 4 && std::hypot(x - 27, y - 20) > 4;
    const bool right = std::hypot(x - 60, y - 20) < 12;
    return left || right;
  });
  const auto components = traceAlphaContours(image);
  ASSERT_EQ(components.size(), 2u);
  std::size_t holes = components[0].holes.size() + components[1].holes.size();
  EXPECT_EQ(holes, 2u);
}

TEST(Contours, DiagonallyTouchingPixelsResolveWithoutCrossing) {
  // A checkerboard of opaque pixels: every cell is a saddle.
  const Image image = test::paint(
      12, 12,
      [](double x, double y) {
        return (static_cast<int>(x) + static_cast<int>(y)) % 2 == 0 && x > 2 && x < 10 && y > 2 && y < 10;
      },
      false);
  ContourParams params;
  params.minAreaPx = 0;
  const auto rings = traceAlphaRings(image, params.alphaThreshold);
  ASSERT_FALSE(rings.empty());
  std::vector<const Ring*> pointers;
  for (const Ring& r : rings) pointers.push_back(&r);
  EXPECT_TRUE(ringsAreSimple(pointers));
  // Saddles are joined through the cell centre (its mean is exactly at the level): one piece.
  EXPECT_EQ(traceAlphaContours(image, params).size(), 1u);
}

TEST(Contours, OnePixelLineKeepsItsThickness) {
  const Image image = test::paint(
      30, 9, [](double x, double y) { return x > 5 && x < 25 && y > 4 && y < 5; }, false);
  const auto components = traceAlphaContours(image);
  ASSERT_EQ(components.size(), 1u);
  const double area = totalArea(components);
  EXPECT_GT(area, 17.0);
  EXPECT_LT(area, 21.0);
}

TEST(Contours, FullyOpaqueAndFullyTransparent) {
  Image opaque = test::paint(
      10, 6, [](double, double) { return true; }, false);
  const auto components = traceAlphaContours(opaque);
  ASSERT_EQ(components.size(), 1u);
  EXPECT_NEAR(totalArea(components), 59.5, 0.6);  // the image border, corners chamfered by 1/8 px²
  EXPECT_TRUE(traceAlphaContours(Image(10, 6)).empty());
}

TEST(Contours, SpecksAndPinHolesAreRemoved) {
  const Image image = test::paint(
      40, 40,
      [](double x, double y) {
        const bool square = x > 5 && x < 30 && y > 5 && y < 30 && !(x > 15 && x < 16 && y > 15 && y < 16);
        const bool speck = x > 35 && x < 36 && y > 35 && y < 36;
        return square || speck;
      },
      false);
  const auto cleaned = traceAlphaContours(image);
  ASSERT_EQ(cleaned.size(), 1u);
  EXPECT_TRUE(cleaned[0].holes.empty());
  ContourParams keepAll;
  keepAll.minAreaPx = 0;
  const auto raw = traceAlphaContours(image, keepAll);
  EXPECT_EQ(raw.size(), 2u);
  EXPECT_EQ(raw[0].holes.size() + raw[1].holes.size(), 1u);
}

TEST(ContoursProperty, SimplifiedRingsStayWithinToleranceAndSimple) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const Image image = test::blob(96, seed);
    const auto exact = traceAlphaRings(image, 128);
    ContourParams params;
    params.maxDeviationPx = 0.5;
    const auto components = traceAlphaContours(image, params);
    std::vector<Ring> simplified;
    std::vector<const Ring*> pointers;
    std::size_t exactPoints = 0, keptPoints = 0;
    for (const auto& c : components) simplified.push_back(c.outer);
    for (const auto& r : simplified) {
      pointers.push_back(&r);
      keptPoints += r.points.size();
    }
    for (const auto& r : exact) exactPoints += r.points.size();
    EXPECT_TRUE(ringsAreSimple(pointers)) << "seed " << seed;
    EXPECT_LE(ringsHausdorffDistance(simplified, exact), 0.5 + 1e-6) << "seed " << seed;
    EXPECT_LT(keptPoints * 3, exactPoints) << "simplification should remove most points, seed " << seed;
  }
}

TEST(ContoursProperty, HausdorffDetectsADisplacedRing) {
  // Guard for the measure itself: a ring moved by 2 px must measure about 2 px.
  Ring a{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}};
  Ring b{{{2, 0}, {12, 0}, {12, 10}, {2, 10}}};
  EXPECT_NEAR(ringsHausdorffDistance({a}, {b}), 2.0, 1e-6);
}

}  // namespace
}  // namespace standee::authoring
