#include "standee/runtime/views.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace standee
