#include "standee/runtime/frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace standee {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

// Viewer at azimuth a (product.md §1): direction (-sin a, 0, cos a).
double azimuthOfViewerAt(double degrees, double radius = 3) {
  return signedAzimuthDeg(-std::sin(degrees * kDegree) * radius, std::cos(degrees * kDegree) * radius);
}

TEST(SignedAzimuth, TellsLeftFromRight) {
  EXPECT_NEAR(signedAzimuthDeg(0, 5), 0, 1e-12);     // in front (+z)
  EXPECT_NEAR(signedAzimuthDeg(-5, 0), 90, 1e-12);   // on the character's right (-x)
  EXPECT_NEAR(signedAzimuthDeg(5, 0), 270, 1e-12);   // on its left
  EXPECT_NEAR(signedAzimuthDeg(0, -5), 180, 1e-12);  // behind
  for (double a = 0; a < 360; a += 7.5) EXPECT_NEAR(azimuthOfViewerAt(a), a, 1e-9) << a;
  // arccos(u.v) would give 90 for both sides; the signed angle does not.
  EXPECT_NE(azimuthOfViewerAt(90), azimuthOfViewerAt(270));
}

TEST(SignedAzimuth, IsRelativeToTheCharacterPosition) { EXPECT_NEAR(signedAzimuthDeg(10 - 2, 4, 10, 4), 90, 1e-12); }

TEST(NearestView, SectorsAreCentredOnTheViews) {
  EXPECT_EQ(sectorView(0), View::Front);
  EXPECT_EQ(sectorView(22.4), View::Front);
  EXPECT_EQ(sectorView(22.6), View::FrontRight);
  EXPECT_EQ(sectorView(359), View::Front);
  EXPECT_EQ(sectorView(337.4), View::FrontLeft);
  EXPECT_EQ(sectorView(-10), View::Front);
  EXPECT_EQ(sectorView(720 + 90), View::Right);
}

Project twoPartProject() {
  Project project;
  project.canvasWidth = 100;
  project.canvasHeight = 200;
  project.anchor = {50, 200};
  project.pixelsPerUnit = 100;
  for (const char* name : {"front_part", "back_part"}) {
    Part part;
    part.name = name;
    for (View view : kAllViews) {
      part.view(view).drawing = std::string(name) + ".png";
      part.view(view).placement = {10, 20};
    }
    project.parts.push_back(part);
  }
  project.parts[0].view(View::Front).drawOrder = 5;
  project.parts[1].view(View::Front).drawOrder = 1;
  project.parts[1].view(View::Rear).absent = true;
  return project;
}

TEST(SnapDrawList, OrdersByDrawOrderAndPlacesQuadsOnTheCanvas) {
  const Project project = twoPartProject();
  std::vector<std::array<int, 2>> sizes(partViewSlots(project.parts.size()), {30, 40});
  std::vector<DrawItem> items;
  buildSnapDrawList(project, sizes, 10, items);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].part, 1);  // lower draw order first
  EXPECT_EQ(items[1].part, 0);
  EXPECT_EQ(items[1].texture, drawingTextureIndex(0, View::Front));
  // The 30x40 drawing placed with its top-left corner at canvas (10, 20); UVs in its pixels.
  EXPECT_FLOAT_EQ(items[0].quad[0].x, 10.0f);
  EXPECT_FLOAT_EQ(items[0].quad[0].y, 20.0f);
  EXPECT_FLOAT_EQ(items[0].quad[2].x, 40.0f);
  EXPECT_FLOAT_EQ(items[0].quad[2].y, 60.0f);
  EXPECT_FLOAT_EQ(items[0].quad[2].u, 30.0f);
  EXPECT_FLOAT_EQ(items[0].quad[2].v, 40.0f);
  EXPECT_FLOAT_EQ(items[0].quad[1].v, 0.0f);
}

TEST(SnapDrawList, SkipsAbsentPartsAndReusesTheBuffer) {
  const Project project = twoPartProject();
  std::vector<std::array<int, 2>> sizes(partViewSlots(project.parts.size()), {30, 40});
  std::vector<DrawItem> items;
  buildSnapDrawList(project, sizes, 180, items);
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].part, 0);
  buildSnapDrawList(project, sizes, 0, items);
  const auto* data = items.data();
  const auto capacity = items.capacity();
  for (int i = 0; i < 100; ++i) buildSnapDrawList(project, sizes, i * 3.6, items);
  EXPECT_EQ(items.capacity(), capacity);
  EXPECT_EQ(items.data(), data);  // no reallocation in steady state
}

TEST(SnapDrawList, IsAPureFunctionOfThePose) {
  const Project project = twoPartProject();
  std::vector<std::array<int, 2>> sizes(partViewSlots(project.parts.size()), {30, 40});
  std::vector<DrawItem> first, again;
  buildSnapDrawList(project, sizes, 33, first);
  for (int lap = 0; lap < 10; ++lap) {
    for (double a = 0; a < 360; a += 5) buildSnapDrawList(project, sizes, a, again);
  }
  buildSnapDrawList(project, sizes, 33 + 3600, again);
  ASSERT_EQ(first.size(), again.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].part, again[i].part);
    EXPECT_EQ(first[i].quad[0].x, again[i].quad[0].x);
  }
}

TEST(Billboard, FacesTheViewerAndLeansBackByTheTilt) {
  const BillboardBasis front = billboardBasis(0, 0);
  EXPECT_FLOAT_EQ(front.right[0], 1.0f);
  EXPECT_FLOAT_EQ(front.up[1], 1.0f);
  // A viewer at the character's right (azimuth 90, at -x) sees its right axis along +z.
  const BillboardBasis right = billboardBasis(90, 0);
  EXPECT_NEAR(right.right[0], 0.0f, 1e-7f);
  EXPECT_FLOAT_EQ(right.right[2], 1.0f);
  // Tilted by 30 degrees, the top leans away from a front viewer (-z), so the plane faces up at him.
  const BillboardBasis tilted = billboardBasis(0, 30);
  EXPECT_NEAR(tilted.up[1], std::cos(30 * kRadiansPerDegree), 1e-6);
  EXPECT_NEAR(tilted.up[2], -0.5, 1e-6);
  EXPECT_NEAR(tilted.up[0], 0.0, 1e-7);
}

}  // namespace
}  // namespace standee
