// The 3D world the viewer's characters stand in: sky gradient with a sun, a textured ground,
// lit props (boxes, columns, trees, spheres) and soft contact shadows. Drawn per eye from an
// EyeView; knows nothing of characters beyond where their shadows fall.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "standee/render/scene_file.h"
#include "standee/render/view_target.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"

namespace standee::render {

/// A soft shadow on the ground: an ellipse at `centre` (y: the ground height) with half axes.
struct GroundShadow {
  glm::vec3 centre{0.0f};
  glm::vec2 axisX{0.4f, 0.0f};
  glm::vec2 axisZ{0.0f, 0.4f};
  float strength = 0.45f;
};

/// The ground's texture (tileable meadow, RGB around 0.5 so the scene's ground colour tints it).
Image groundTexture(int size);

class EnvironmentRenderer {
 public:
  static Expected<std::unique_ptr<EnvironmentRenderer>> create(const SceneEnvironment& environment);
  ~EnvironmentRenderer();
  EnvironmentRenderer(const EnvironmentRenderer&) = delete;
  EnvironmentRenderer& operator=(const EnvironmentRenderer&) = delete;

  /// Clears the depth of the eye's viewport; ground, shadows (props' and `extra`), the props,
  /// then the sky where nothing was drawn (so no colour clear is needed). Characters come after.
  void draw(const EyeView& eye, const std::vector<GroundShadow>& extra) const;
  /// The shadow of a character of this height whose feet are at `position`.
  [[nodiscard]] GroundShadow characterShadow(const glm::vec3& position, float height) const;

 private:
  EnvironmentRenderer() = default;
  struct Mesh {
    unsigned vao = 0, vbo = 0;
    int vertexCount = 0;
  };
  struct Piece {  // one mesh draw of a prop
    int mesh = 0;
    glm::mat4 model{1.0f};
    glm::vec3 colour{1.0f};
    int material = 0;
  };
  Mesh upload(const std::vector<float>& positionsAndNormals);
  void addProp(const SceneProp& prop);
  void drawShadows(const EyeView& eye, const std::vector<GroundShadow>& shadows) const;
  void useLit(int material, const EyeView& eye) const;
  [[nodiscard]] glm::vec3 skyAmbient() const;

  SceneEnvironment environment_;
  unsigned skyProgram_ = 0, shadowProgram_ = 0, terrainProgram_ = 0;
  std::vector<unsigned> litPrograms_;  // one per material (lit.frag's MATERIAL)
  unsigned skyVao_ = 0, shadowVao_ = 0, shadowVbo_ = 0, groundTexture_ = 0;
  std::vector<Mesh> meshes_;  // kBox, kCylinder, kCone, kSphere, kGround
  std::vector<Piece> pieces_;
  std::vector<GroundShadow> propShadows_;
};

}  // namespace standee::render
