// Headless pictures of a character in the scene (standee-cli render, golden-image tests): a
// hidden window for the GL context, a render target of the asked size, pixels read back.
#pragma once

#include <glm/glm.hpp>

#include "standee/render/scene_renderer.h"
#include "standee/runtime/character.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"

namespace standee::render {

struct OffscreenShot {
  OrbitCamera camera;
  int width = 512;
  int height = 512;
  glm::vec3 sky{0.55f, 0.68f, 0.82f};
  bool ground = true;
  RigOptions rig;
};

/// The camera that frames the whole character: aimed at the middle of its canvas, far enough
/// that the canvas height fills about 80 % of the picture.
OrbitCamera framingCamera(const Project& project, double azimuthDeg, double elevationDeg, double verticalFovDeg = 30);

/// The billboard's orientation for the camera (eq. 1 and the ξ tilt): shared by every program.
CharacterPlacement placementFor(const ViewAngles& angles, const Project& project);

/// Renders one frame of the character as the scene shows it (perspective, depth-tested,
/// premultiplied). Needs a display (run under xvfb-run when headless); errors say so.
Expected<Image> renderCharacterShot(const CharacterAsset& asset, const OffscreenShot& shot);

}  // namespace standee::render
