// The viewer's navigation without a window: what one frame's input does to the head.
#include "standee/render/viewer_navigation.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>

namespace standee::render {
namespace {

const glm::vec3 kTarget(0.0f, 1.0f, 0.0f);

TEST(ViewerNavigation, TheOrbitKeepsItsDistanceAndTurnsWithTheMouse) {
  Navigation nav;
  nav.azimuthDeg = 0;
  nav.elevationDeg = 0;
  nav.distance = 5;
  const HeadPose front = nav.orbitHead(kTarget);
  EXPECT_NEAR(glm::length(front.position - kTarget), 5.0f, 1e-4f);
  EXPECT_NEAR(front.position.z, 5.0f, 1e-4f) << "azimuth 0 looks at the character's front from +z";
  NavigationInput drag;
  drag.dx = -225;  // 0.4 degrees a pixel: 90 degrees
  nav.step(drag, 1.0 / 60);
  EXPECT_NEAR(nav.azimuthDeg, 90, 1e-9);
  const HeadPose side = nav.orbitHead(kTarget);
  EXPECT_NEAR(glm::length(side.position - kTarget), 5.0f, 1e-4f);
  EXPECT_NEAR(side.position.z, 0.0f, 1e-4f);
  EXPECT_NEAR(side.position.x, -5.0f, 1e-4f);
}

TEST(ViewerNavigation, TheAutomaticOrbitTurnsByItselfAndTheOrbitDoesNot) {
  Navigation nav;
  nav.orbitSpeed = 30;
  const double start = nav.azimuthDeg;
  nav.step({}, 0.5);
  EXPECT_EQ(nav.azimuthDeg, start) << "orbit: no input, no turn";
  nav.mode = NavigationMode::Auto;
  nav.step({}, 0.5);
  EXPECT_NEAR(nav.azimuthDeg, start + 15, 1e-9);
}

TEST(ViewerNavigation, WalkingStartsAtEyeHeightWhereTheOrbitWasAndMovesAtWalkingSpeed) {
  Navigation nav;
  nav.elevationDeg = 30;
  const HeadPose orbit = nav.orbitHead(kTarget);
  nav.cycleMode(kTarget);
  ASSERT_EQ(nav.mode, NavigationMode::Walk);
  EXPECT_EQ(nav.walk.position.y, Navigation::kEyeHeight);
  EXPECT_EQ(nav.walk.position.x, orbit.position.x);
  EXPECT_EQ(nav.walk.pitchDeg, 0);
  const glm::vec3 before = nav.walk.position;
  NavigationInput keys;
  keys.forward = true;
  nav.step(keys, 0.5);
  const glm::vec3 moved = nav.walk.position - before;
  EXPECT_NEAR(glm::length(moved), Navigation::kWalkSpeed * 0.5, 1e-4);
  EXPECT_NEAR(moved.y, 0.0f, 1e-6f) << "walking stays on the ground";
  EXPECT_GT(glm::dot(moved, nav.walk.forward()), 0.0f);
  keys.run = true;
  const glm::vec3 again = nav.walk.position;
  nav.step(keys, 0.5);
  EXPECT_NEAR(glm::length(nav.walk.position - again), Navigation::kRunSpeed * 0.5, 1e-4);
  EXPECT_EQ(nav.head(kTarget).position, nav.walk.position);
  nav.cycleMode(kTarget);
  EXPECT_EQ(nav.mode, NavigationMode::Auto);
  nav.cycleMode(kTarget);
  EXPECT_EQ(nav.mode, NavigationMode::Orbit);
}

TEST(ViewerNavigation, TheWheelZoomsWithinItsLimits) {
  Navigation nav;
  nav.distance = 4;
  NavigationInput wheel;
  wheel.scroll = 1;
  nav.step(wheel, 0);
  EXPECT_NEAR(nav.distance, 3.6, 1e-9);
  wheel.scroll = 1000;
  nav.step(wheel, 0);
  EXPECT_EQ(nav.distance, 0.8);
  wheel.scroll = -1e6;
  nav.step(wheel, 0);
  EXPECT_EQ(nav.distance, 40.0);
}

}  // namespace
}  // namespace standee::render
