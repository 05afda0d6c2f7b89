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

TEST(SnapDrawList, OrdersByDrawOrderAndPlacesQuadsFromTheAnchor) {
  const Project project = twoPartProject();
  std::vector<std::array<int, 2>> sizes(partViewSlots(project.parts.size()), {30, 40});
  std::vector<DrawItem> items;
  buildSnapDrawList(project, sizes, 10, items);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].part, 1);  // lower draw order first
  EXPECT_EQ(items[1].part, 0);
  EXPECT_EQ(items[1].texture, drawingTextureIndex(0, View::Front));
  // Top-left corner at canvas (10, 20): 40 px left of the anchor, 180 px above it, 100 px/unit.
  EXPECT_FLOAT_EQ(items[0].quad[0].x, -0.4f);
  EXPECT_FLOAT_EQ(items[0].quad[0].y, 1.8f);
  EXPECT_FLOAT_EQ(items[0].quad[2].x, -0.1f);
  EXPECT_FLOAT_EQ(items[0].quad[2].y, 1.4f);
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

}  // namespace
}  // namespace standee
