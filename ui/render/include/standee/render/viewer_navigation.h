// The viewer's head navigation: orbit around a character, walk on the ground, or an automatic
// orbit, driven by one frame's input (mouse motion, wheel, the walking keys). Pure: no window, so
// it is tested headless; the viewer reads GLFW into a NavigationInput.
#pragma once

#include <glm/glm.hpp>

#include "standee/render/view_target.h"

namespace standee::render {

enum class NavigationMode { Orbit, Walk, Auto };

/// One frame's input.
struct NavigationInput {
  double dx = 0, dy = 0;  ///< Mouse motion while the left button is held, pixels.
  double scroll = 0;      ///< Wheel steps (positive: closer).
  bool forward = false, back = false, left = false, right = false;  ///< W S A D
  bool run = false;                                                 ///< Shift
};

struct Navigation {
  static constexpr float kEyeHeight = 1.6f;                   ///< Metres above the ground while walking.
  static constexpr double kWalkSpeed = 1.6, kRunSpeed = 4.0;  ///< Metres per second.

  NavigationMode mode = NavigationMode::Orbit;
  int focus = 0;  ///< The character orbited.
  double azimuthDeg = 20, elevationDeg = 8, distance = 4.5, orbitSpeed = 20;
  HeadPose walk;

  /// The orbit's head around `target` (a character's middle).
  [[nodiscard]] HeadPose orbitHead(const glm::vec3& target) const;
  /// Walking from where the orbit is, at eye height, looking level where it looked.
  void walkFromOrbit(const glm::vec3& target);
  /// M: orbit -> walk -> automatic orbit -> orbit; walking starts from the orbit.
  void cycleMode(const glm::vec3& target);
  /// Applies one frame's input over `dt` seconds: walking moves and looks, the orbits turn
  /// (the automatic one by itself too) and the wheel zooms.
  void step(const NavigationInput& input, double dt);
  /// The head this frame: walking's, else the orbit's around `target`.
  [[nodiscard]] HeadPose head(const glm::vec3& target) const;
};

}  // namespace standee::render
