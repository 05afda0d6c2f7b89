#include "standee/render/viewer_navigation.h"
#include "standee/runtime/views.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace standee::render {
namespace {}  // namespace

HeadPose Navigation::orbitHead(const glm::vec3& target) const {
  const double a = azimuthDeg * kRadiansPerDegree, e = elevationDeg * kRadiansPerDegree;
  const glm::vec3 toViewer(static_cast<float>(-std::sin(a) * std::cos(e)), static_cast<float>(std::sin(e)),
                           static_cast<float>(std::cos(a) * std::cos(e)));
  return HeadPose::lookingAt(target + toViewer * static_cast<float>(distance), target);
}

void Navigation::walkFromOrbit(const glm::vec3& target) {
  walk = orbitHead(target);
  walk.position.y = kEyeHeight;
  walk.pitchDeg = 0;
}

void Navigation::cycleMode(const glm::vec3& target) {
  if (mode == NavigationMode::Orbit || mode == NavigationMode::Auto) walkFromOrbit(target);
  mode = mode == NavigationMode::Orbit  ? NavigationMode::Walk
         : mode == NavigationMode::Walk ? NavigationMode::Auto
                                        : NavigationMode::Orbit;
}

void Navigation::step(const NavigationInput& input, double dt) {
  if (mode == NavigationMode::Walk) {
    walk.yawDeg -= input.dx * 0.25;
    walk.pitchDeg = std::clamp(walk.pitchDeg - input.dy * 0.25, -80.0, 80.0);
    const glm::vec3 f = walk.forward(), r = walk.right();
    const glm::vec3 ahead = glm::normalize(glm::vec3(f.x, 0.0f, f.z) + glm::vec3(1e-6f, 0, 0));
    glm::vec3 move(0.0f);
    if (input.forward) move += ahead;
    if (input.back) move -= ahead;
    if (input.right) move += r;
    if (input.left) move -= r;
    if (glm::length(move) > 0) {
      walk.position += glm::normalize(move) * static_cast<float>((input.run ? kRunSpeed : kWalkSpeed) * dt);
    }
  } else {
    azimuthDeg -= input.dx * 0.4;
    elevationDeg = std::clamp(elevationDeg + input.dy * 0.3, -10.0, 80.0);
    if (mode == NavigationMode::Auto) azimuthDeg += orbitSpeed * dt;
  }
  distance = std::clamp(distance * (1.0 - input.scroll * 0.1), 0.8, 40.0);
}

HeadPose Navigation::head(const glm::vec3& target) const {
  return mode == NavigationMode::Walk ? walk : orbitHead(target);
}

}  // namespace standee::render
