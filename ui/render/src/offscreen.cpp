#include "standee/render/offscreen.h"

#include <algorithm>
#include <cmath>

#include "standee/render/gl.h"
#include "standee/render/window.h"

namespace standee::render {

OrbitCamera framingCamera(const Project& project, double azimuthDeg, double elevationDeg, double verticalFovDeg) {
  OrbitCamera camera;
  const double ppu = project.pixelsPerUnit > 0 ? project.pixelsPerUnit : 100.0;
  const double heightM = project.canvasHeight / ppu;
  const double middleY = (project.anchor.y - 0.5 * project.canvasHeight) / ppu;
  camera.target = glm::vec3(0.0f, static_cast<float>(middleY), 0.0f);
  camera.azimuthDeg = azimuthDeg;
  camera.elevationDeg = elevationDeg;
  camera.verticalFovDeg = verticalFovDeg;
  const double halfFov = 0.5 * verticalFovDeg * 3.14159265358979323846 / 180.0;
  camera.distance = (0.5 * heightM / 0.8) / std::tan(halfFov);
  return camera;
}

CharacterPlacement placementFor(const ViewAngles& angles, const Project& project) {
  CharacterPlacement placement;
  placement.billboardAzimuthDeg = angles.azimuthDeg;
  placement.tiltDeg = project.settings.xi * angles.elevationDeg;
  return placement;
}

Expected<Image> renderCharacterShot(const CharacterAsset& asset, const OffscreenShot& shot) {
  // One hidden context per process; the render target carries the picture's size.
  static Expected<std::unique_ptr<Window>> window = Window::open({"Standee render", 64, 64, false, false});
  if (!window) return window.error();
  static Expected<std::unique_ptr<SceneRenderer>> renderer = SceneRenderer::create();
  if (!renderer) return renderer.error();
  RenderTarget target;
  if (!target.resize(shot.width, shot.height))
    return Error{
        "", "render",
        "cannot allocate a " + std::to_string(shot.width) + "x" + std::to_string(shot.height) + " render target"};
  std::vector<Texture> textures(asset.drawings.size());
  for (std::size_t i = 0; i < textures.size(); ++i)
    if (!asset.drawings[i].empty()) textures[i] = Texture(asset.drawings[i]);

  target.bind();
  SceneRenderer& scene = **renderer;
  scene.clear(shot.width, shot.height, shot.sky);
  const glm::mat4 viewProjection =
      shot.camera.projection(static_cast<float>(shot.width) / static_cast<float>(shot.height)) * shot.camera.view();
  if (shot.ground) scene.drawGround(viewProjection);
  const glm::vec3 eye = shot.camera.eye();
  const ViewAngles angles = viewAnglesFrom(eye.x, eye.y - shot.camera.target.y, eye.z);
  CharacterInstance instance(asset);
  const CharacterFrame& frame = instance.evaluate(angles, shot.rig);
  scene.drawCharacterFrame(frame, asset.project, textures, placementFor(angles, asset.project), viewProjection);
  glFinish();
  Image picture = readFramebuffer(shot.width, shot.height);
  RenderTarget::bindDefault(shot.width, shot.height);
  return picture;
}

}  // namespace standee::render
