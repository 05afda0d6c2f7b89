#include "standee/runtime/views.h"

#include <gtest/gtest.h>

#include <cmath>

#include "standee/runtime/project.h"

namespace standee {
namespace {

TEST(Views, NamesRoundTripAndAreTheFileNames) {
  EXPECT_EQ(viewName(View::Front), "front");
  EXPECT_EQ(viewName(View::RearLeft), "rear_left");
  for (View view : kAllViews) EXPECT_EQ(viewFromName(viewName(view)), view);
  EXPECT_FALSE(viewFromName("frnt").has_value());
  EXPECT_FALSE(viewFromName("").has_value());
}

TEST(Views, NeighboursWrapAround) {
  EXPECT_EQ(nextView(View::FrontLeft), View::Front);
  EXPECT_EQ(previousView(View::Front), View::FrontLeft);
  EXPECT_TRUE(areNeighbours(View::Front, View::FrontRight));
  EXPECT_TRUE(areNeighbours(View::Front, View::FrontLeft));
  EXPECT_FALSE(areNeighbours(View::Front, View::Right));
  EXPECT_FALSE(areNeighbours(View::Front, View::Front));
}

TEST(Views, CentresTurnTowardTheCharactersRight) {
  EXPECT_DOUBLE_EQ(viewCentreDegrees(View::Front), 0);
  EXPECT_DOUBLE_EQ(viewCentreDegrees(View::Right), 90);
  EXPECT_DOUBLE_EQ(viewCentreDegrees(View::Rear), 180);
  EXPECT_DOUBLE_EQ(viewCentreDegrees(View::Left), 270);
}

TEST(Views, JointSlotFacesTheNamedNeighbour) {
  EXPECT_EQ(jointSlotToward(View::Front, View::FrontRight), 1);
  EXPECT_EQ(jointSlotToward(View::Front, View::FrontLeft), 0);
  EXPECT_EQ(jointSlotToward(View::FrontLeft, View::Front), 1);
}

// The zone rule, written out here independently of views.cpp: sector k is [45k - 22.5, 45k + 22.5),
// the zone from k to k+1 is [45k + 22.5 - d, 45k + 22.5 + d] with t linear across it.
TEST(Views, PerPartViewHoldsEachPartAndViewInItsSlot) {
  PerPartView<int> table(3);
  ASSERT_EQ(table.parts(), 3U);
  ASSERT_EQ(table.size(), partViewSlots(3));
  for (std::size_t p = 0; p < 3; ++p)
    for (View v : kAllViews) table(p, v) = static_cast<int>(p * 100) + viewIndex(v);
  for (std::size_t slot = 0; slot < table.size(); ++slot) {
    EXPECT_EQ(table[slot], static_cast<int>(slotPart(slot) * 100) + viewIndex(slotView(slot))) << slot;
  }
  table.resizeParts(4);  // the parts that stay keep their values; the new one starts empty
  EXPECT_EQ(table(2, View::Left), 206);
  EXPECT_EQ(table(3, View::Front), 0);
  table.resizeParts(1);
  EXPECT_EQ(table.size(), std::size_t{kViewCount});
  EXPECT_EQ(table(0, View::FrontLeft), 7);
}

TEST(Zones, SampleFollowsTheRuleAtEveryView) {
  const double d = 8.0;
  for (View v : kAllViews) {
    const double c = 45.0 * viewIndex(v), b = c + 22.5;
    const ZoneSample centre = sampleZone(c, d);
    EXPECT_EQ(centre.view, v);
    EXPECT_FALSE(centre.inZone);
    EXPECT_EQ(centre.from, v);
    EXPECT_EQ(centre.t, 0.0);
    for (double t : {0.01, 0.25, 0.5, 0.75, 0.99}) {
      const ZoneSample z = sampleZone(b - d + 2 * d * t, d);
      EXPECT_TRUE(z.inZone) << viewName(v) << " " << t;
      EXPECT_EQ(z.from, v) << viewName(v) << " " << t;
      EXPECT_NEAR(z.t, t, 1e-12) << viewName(v) << " " << t;
      EXPECT_EQ(z.view, t < 0.5 ? v : nextView(v)) << viewName(v) << " " << t;
      EXPECT_NEAR(zoneAzimuth(v, d, t), b - d + 2 * d * t, 1e-12);
    }
    const ZoneBounds bounds = zoneBounds(v, d);
    EXPECT_DOUBLE_EQ(bounds.first, b - d);
    EXPECT_DOUBLE_EQ(bounds.boundary, b);
    EXPECT_DOUBLE_EQ(bounds.last, b + d);
    EXPECT_FALSE(sampleZone(b - d - 0.01, d).inZone);
    EXPECT_FALSE(sampleZone(b + d + 0.01, d).inZone);
  }
  // Wrapping: any number of turns, either way.
  const ZoneSample wrapped = sampleZone(340.0 - 360.0 * 3, d);
  EXPECT_TRUE(wrapped.inZone);
  EXPECT_EQ(wrapped.view, View::Front);
  EXPECT_EQ(wrapped.from, View::FrontLeft);
  EXPECT_NEAR(wrapped.t, (340.0 - (337.5 - d)) / (2 * d), 1e-9);
  EXPECT_EQ(wrapAzimuthDegrees(-90), 270);
  EXPECT_EQ(wrapAzimuthDegrees(std::nan("")), 0);
  // δ = 22.5: the zones touch, every azimuth but a view centre is in one.
  EXPECT_TRUE(sampleZone(1.0, kMaxZoneHalfWidthDeg).inZone);
  EXPECT_NEAR(sampleZone(22.5, kMaxZoneHalfWidthDeg).t, 0.5, 1e-12);
  // A δ of 0 is no division by zero: the narrowest zone.
  const ZoneSample zero = sampleZone(22.5, 0.0);
  EXPECT_TRUE(std::isfinite(zero.t));
}

TEST(Zones, TheNarrowestZoneCountsEveryPartsOverride) {
  Project project;
  project.settings.thresholdHalfWidthDeg = 8;
  EXPECT_EQ(narrowestZoneHalfWidthDeg(project), 8);
  project.parts.resize(3);
  EXPECT_EQ(narrowestZoneHalfWidthDeg(project), 8);
  project.parts[1].overrides.thresholdHalfWidthDeg = 3;
  project.parts[2].overrides.thresholdHalfWidthDeg = 12;
  EXPECT_EQ(narrowestZoneHalfWidthDeg(project), 3);
  EXPECT_EQ(effectiveSettings(project, project.parts[2]).thresholdHalfWidthDeg, 12);
}

}  // namespace
}  // namespace standee
