#include "standee/render/environment_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <numbers>
#include <string>

#include "gl_program.h"
#include "standee/render/gl.h"

namespace standee::render {

namespace viewer_shaders {
// Named after the shader files by EmbedResources. NOLINTBEGIN(readability-identifier-naming)
extern const char* const sky_vert;
extern const char* const sky_frag;
extern const char* const lit_vert;
extern const char* const lit_frag;
extern const char* const shadow_vert;
extern const char* const shadow_frag;
extern const char* const terrain_vert;
extern const char* const terrain_frag;
// NOLINTEND(readability-identifier-naming)
}  // namespace viewer_shaders

namespace {

constexpr double kPi = std::numbers::pi;
constexpr float kGroundTileMetres = 3.0f;
enum MeshId { kBox, kCylinder, kCone, kSphere, kGround };
enum Material { kPlain = 0, kCrate = 1, kStone = 2, kBark = 3, kFoliage = 4 };  // lit.frag's MATERIAL

void push(std::vector<float>& out, glm::vec3 p, glm::vec3 n) { out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z}); }

/// Unit cube centred on the origin, faces outward.
std::vector<float> boxMesh() {
  std::vector<float> v;
  for (int axis = 0; axis < 3; ++axis) {
    for (float side : {-1.0f, 1.0f}) {
      glm::vec3 n(0.0f);
      n[axis] = side;
      glm::vec3 u(0.0f), w(0.0f);
      u[(axis + 1) % 3] = 1.0f;
      w[(axis + 2) % 3] = 1.0f;
      if (side < 0) std::swap(u, w);  // keep counter-clockwise seen from outside
      const glm::vec3 c = n * 0.5f;
      const glm::vec3 a = c - 0.5f * u - 0.5f * w, b = c + 0.5f * u - 0.5f * w, d = c + 0.5f * u + 0.5f * w,
                      e = c - 0.5f * u + 0.5f * w;
      for (glm::vec3 p : {a, b, d, a, d, e}) push(v, p, n);
    }
  }
  return v;
}

/// Radius 1, from y = 0 to y = 1, with caps; `topRadius` 0 makes a cone.
std::vector<float> cylinderMesh(int segments, float topRadius) {
  std::vector<float> v;
  const float slope = 1.0f - topRadius;  // side normal leans up for a cone
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * kPi * i / segments, a1 = 2 * kPi * (i + 1) / segments;
    const glm::vec3 r0(static_cast<float>(std::sin(a0)), 0.0f, static_cast<float>(std::cos(a0)));
    const glm::vec3 r1(static_cast<float>(std::sin(a1)), 0.0f, static_cast<float>(std::cos(a1)));
    const glm::vec3 n0 = glm::normalize(r0 + glm::vec3(0, slope, 0)), n1 = glm::normalize(r1 + glm::vec3(0, slope, 0));
    const glm::vec3 b0 = r0, b1 = r1, t0 = r0 * topRadius + glm::vec3(0, 1, 0),
                    t1 = r1 * topRadius + glm::vec3(0, 1, 0);
    push(v, b0, n0), push(v, b1, n1), push(v, t1, n1);
    push(v, b0, n0), push(v, t1, n1), push(v, t0, n0);
    push(v, glm::vec3(0), glm::vec3(0, -1, 0)), push(v, b1, glm::vec3(0, -1, 0)), push(v, b0, glm::vec3(0, -1, 0));
    if (topRadius > 0) {
      const glm::vec3 top(0, 1, 0);
      push(v, top, top), push(v, t0, top), push(v, t1, top);
    }
  }
  return v;
}

/// Radius 1 around the origin.
std::vector<float> sphereMesh(int slices, int stacks) {
  std::vector<float> v;
  auto point = [&](int i, int j) {
    const double theta = kPi * j / stacks, phi = 2 * kPi * i / slices;
    return glm::vec3(static_cast<float>(std::sin(theta) * std::sin(phi)), static_cast<float>(std::cos(theta)),
                     static_cast<float>(std::sin(theta) * std::cos(phi)));
  };
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      const glm::vec3 a = point(i, j), b = point(i, j + 1), c = point(i + 1, j + 1), d = point(i + 1, j);
      push(v, a, a), push(v, b, b), push(v, c, c);
      push(v, a, a), push(v, c, c), push(v, d, d);
    }
  }
  return v;
}

/// A square grid of `cells` x `cells` (the fog is interpolated across each cell).
std::vector<float> groundMesh(float size, int cells) {
  std::vector<float> v;
  const float step = size / static_cast<float>(cells), h = size / 2;
  const glm::vec3 up(0, 1, 0);
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const float x0 = -h + step * static_cast<float>(i), z0 = -h + step * static_cast<float>(j);
      const float x1 = x0 + step, z1 = z0 + step;
      for (glm::vec3 p : {glm::vec3(x0, 0, z0), glm::vec3(x0, 0, z1), glm::vec3(x1, 0, z1), glm::vec3(x0, 0, z0),
                          glm::vec3(x1, 0, z1), glm::vec3(x1, 0, z0)}) {
        push(v, p, up);
      }
    }
  }
  return v;
}

/// Periodic value noise on a `cells` x `cells` lattice over [0, 1)^2.
class TileNoise {
 public:
  TileNoise(int cells, std::uint32_t seed) : cells_(cells), values_(static_cast<std::size_t>(cells * cells)) {
    std::uint32_t state = seed;
    for (float& value : values_) {
      state = state * 1664525u + 1013904223u;  // a fixed LCG: the texture is the same on every run
      value = static_cast<float>(state >> 8) / static_cast<float>(1u << 24);
    }
  }
  [[nodiscard]] float at(float u, float v) const {
    const float x = u * static_cast<float>(cells_), y = v * static_cast<float>(cells_);
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    const float sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
    auto value = [&](int i, int j) {
      i = ((i % cells_) + cells_) % cells_;
      j = ((j % cells_) + cells_) % cells_;
      return values_[static_cast<std::size_t>(j * cells_ + i)];
    };
    const float top = value(x0, y0) + (value(x0 + 1, y0) - value(x0, y0)) * sx;
    const float bottom = value(x0, y0 + 1) + (value(x0 + 1, y0 + 1) - value(x0, y0 + 1)) * sx;
    return top + (bottom - top) * sy;
  }

 private:
  int cells_;
  std::vector<float> values_;
};

}  // namespace

Image groundTexture(int size) {
  // A meadow: broad patches (fbm), fine tufts, and a faint grain per texel; hue shifts between a
  // yellower and a bluer green so the tint from the scene file stays the average.
  const TileNoise broad(4, 11), middle(12, 23), fine(48, 37), grain(size / 2, 53), hue(6, 71);
  Image image(size, size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float u = static_cast<float>(x) / static_cast<float>(size),
                  v = static_cast<float>(y) / static_cast<float>(size);
      const float patches = 0.5f * broad.at(u, v) + 0.3f * middle.at(u, v) + 0.2f * fine.at(u, v);
      const float tufts = grain.at(u, v);
      const float light = 0.34f + 0.30f * patches + 0.12f * tufts;
      const float shift = (hue.at(u, v) - 0.5f) * 0.25f;
      const float r = light * (1.0f + shift * 1.2f), g = light, b = light * (1.0f - shift * 0.8f);
      std::uint8_t* p = image.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(std::clamp(r, 0.0f, 1.0f) * 255.0f + 0.5f);
      p[1] = static_cast<std::uint8_t>(std::clamp(g, 0.0f, 1.0f) * 255.0f + 0.5f);
      p[2] = static_cast<std::uint8_t>(std::clamp(b, 0.0f, 1.0f) * 255.0f + 0.5f);
      p[3] = 255;
    }
  }
  return image;
}

Expected<std::unique_ptr<EnvironmentRenderer>> EnvironmentRenderer::create(const SceneEnvironment& environment) {
  std::unique_ptr<EnvironmentRenderer> r(new EnvironmentRenderer());
  r->environment_ = environment;
  auto sky = gl_program::link(viewer_shaders::sky_vert, viewer_shaders::sky_frag, "sky shader");
  if (!sky) return sky.error();
  r->skyProgram_ = *sky;
  // One program per material, MATERIAL defined after the #version line.
  const std::string litSource = viewer_shaders::lit_frag;
  const std::size_t afterVersion = litSource.find('\n') + 1;
  for (int material = 0; material <= kFoliage; ++material) {
    const std::string source = litSource.substr(0, afterVersion) + "#define MATERIAL " + std::to_string(material) +
                               "\n" + litSource.substr(afterVersion);
    auto lit = gl_program::link(viewer_shaders::lit_vert, source.c_str(), "lit shader");
    if (!lit) return lit.error();
    r->litPrograms_.push_back(*lit);
  }
  auto terrain = gl_program::link(viewer_shaders::terrain_vert, viewer_shaders::terrain_frag, "terrain shader");
  if (!terrain) return terrain.error();
  r->terrainProgram_ = *terrain;
  auto shadow = gl_program::link(viewer_shaders::shadow_vert, viewer_shaders::shadow_frag, "shadow shader");
  if (!shadow) return shadow.error();
  r->shadowProgram_ = *shadow;

  glGenVertexArrays(1, &r->skyVao_);
  r->meshes_.push_back(r->upload(boxMesh()));
  r->meshes_.push_back(r->upload(cylinderMesh(28, 1.0f)));
  r->meshes_.push_back(r->upload(cylinderMesh(28, 0.0f)));
  r->meshes_.push_back(r->upload(sphereMesh(24, 14)));
  r->meshes_.push_back(r->upload(groundMesh(static_cast<float>(environment.groundSize), 64)));

  const float corners[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
  glGenVertexArrays(1, &r->shadowVao_);
  glGenBuffers(1, &r->shadowVbo_);
  glBindVertexArray(r->shadowVao_);
  glBindBuffer(GL_ARRAY_BUFFER, r->shadowVbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glBindVertexArray(0);

  const Image texture = groundTexture(256);
  glGenTextures(1, &r->groundTexture_);
  glBindTexture(GL_TEXTURE_2D, r->groundTexture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, texture.width, texture.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               texture.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);

  for (const SceneProp& prop : environment.props) r->addProp(prop);
  return r;
}

EnvironmentRenderer::~EnvironmentRenderer() {
  for (const Mesh& mesh : meshes_) {
    glDeleteBuffers(1, &mesh.vbo);
    glDeleteVertexArrays(1, &mesh.vao);
  }
  glDeleteBuffers(1, &shadowVbo_);
  glDeleteVertexArrays(1, &shadowVao_);
  glDeleteVertexArrays(1, &skyVao_);
  glDeleteTextures(1, &groundTexture_);
  glDeleteProgram(skyProgram_);
  for (unsigned program : litPrograms_) glDeleteProgram(program);
  glDeleteProgram(shadowProgram_);
  glDeleteProgram(terrainProgram_);
}

EnvironmentRenderer::Mesh EnvironmentRenderer::upload(const std::vector<float>& positionsAndNormals) {
  Mesh mesh;
  mesh.vertexCount = static_cast<int>(positionsAndNormals.size() / 6);
  glGenVertexArrays(1, &mesh.vao);
  glGenBuffers(1, &mesh.vbo);
  glBindVertexArray(mesh.vao);
  glBindBuffer(GL_ARRAY_BUFFER, mesh.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(positionsAndNormals.size() * sizeof(float)),
               positionsAndNormals.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  return mesh;
}

void EnvironmentRenderer::addProp(const SceneProp& prop) {
  const glm::mat4 base = glm::rotate(glm::translate(glm::mat4(1.0f), prop.position),
                                     static_cast<float>(prop.rotationDeg * kPi / 180.0), glm::vec3(0, 1, 0));
  auto scaled = [&](glm::vec3 offset, glm::vec3 scale) { return glm::scale(glm::translate(base, offset), scale); };
  const glm::vec3 s = prop.size;
  switch (prop.kind) {
    case SceneProp::Kind::Box:
      pieces_.push_back({kBox, scaled(glm::vec3(0, s.y / 2, 0), s), prop.colour, kCrate});
      propShadows_.push_back(
          {prop.position, glm::vec2(0.75f * std::max(s.x, s.z), 0), glm::vec2(0, 0.75f * std::max(s.x, s.z)), 0.5f});
      break;
    case SceneProp::Kind::Column: {
      const float r = s.x / 2, plinth = std::min(0.25f * s.y, 0.22f);
      pieces_.push_back({kBox, scaled(glm::vec3(0, plinth / 2, 0), glm::vec3(2.6f * r, plinth, 2.6f * r)),
                         prop.colour * 0.92f, kStone});
      pieces_.push_back(
          {kCylinder, scaled(glm::vec3(0, plinth, 0), glm::vec3(r, s.y - 2 * plinth, r)), prop.colour, kStone});
      pieces_.push_back({kBox, scaled(glm::vec3(0, s.y - plinth / 2, 0), glm::vec3(2.6f * r, plinth, 2.6f * r)),
                         prop.colour * 0.92f, kStone});
      propShadows_.push_back({prop.position, glm::vec2(2.4f * r, 0), glm::vec2(0, 2.4f * r), 0.5f});
      break;
    }
    case SceneProp::Kind::Tree: {
      // A trunk and three stacked cones, each narrower and higher.
      const float crown = s.x / 2, height = s.y, trunk = 0.35f * height;
      const glm::vec3 bark(0.36f, 0.25f, 0.16f);
      pieces_.push_back(
          {kCylinder,
           scaled(glm::vec3(0), glm::vec3(0.09f * crown + 0.04f, trunk + 0.1f * height, 0.09f * crown + 0.04f)), bark,
           kBark});
      for (int tier = 0; tier < 3; ++tier) {
        const float t = static_cast<float>(tier) / 3.0f;
        const float radius = crown * (1.0f - 0.28f * static_cast<float>(tier));
        const float y0 = trunk + t * (height - trunk) * 0.62f,
                    h = (height - trunk) * (0.55f - 0.06f * static_cast<float>(tier));
        pieces_.push_back({kCone, scaled(glm::vec3(0, y0, 0), glm::vec3(radius, h, radius)),
                           prop.colour * (0.9f + 0.1f * static_cast<float>(tier)), kFoliage});
      }
      propShadows_.push_back({prop.position, glm::vec2(1.05f * crown, 0), glm::vec2(0, 1.05f * crown), 0.55f});
      break;
    }
    case SceneProp::Kind::Sphere:
      pieces_.push_back({kSphere, scaled(glm::vec3(0, s.y / 2, 0), s / 2.0f), prop.colour, kStone});
      propShadows_.push_back({prop.position, glm::vec2(0.6f * s.x, 0), glm::vec2(0, 0.6f * s.z), 0.55f});
      break;
  }
}

GroundShadow EnvironmentRenderer::characterShadow(const glm::vec3& position, float height) const {
  // Slightly stretched away from the sun along the ground.
  const glm::vec2 away = -glm::normalize(glm::vec2(environment_.sunDirection.x, environment_.sunDirection.z) + 1e-6f);
  GroundShadow shadow;
  shadow.centre = glm::vec3(position.x, position.y, position.z) + glm::vec3(away.x, 0, away.y) * (0.06f * height);
  shadow.axisX = away * (0.26f * height);
  shadow.axisZ = glm::vec2(-away.y, away.x) * (0.17f * height);
  shadow.strength = 0.5f;
  return shadow;
}

void EnvironmentRenderer::drawShadows(const EyeView& eye, const std::vector<GroundShadow>& shadows) const {
  glUseProgram(shadowProgram_);
  glUniformMatrix4fv(glGetUniformLocation(shadowProgram_, "uViewProjection"), 1, GL_FALSE,
                     glm::value_ptr(eye.viewProjection()));
  const GLint centre = glGetUniformLocation(shadowProgram_, "uCentre");
  const GLint axisX = glGetUniformLocation(shadowProgram_, "uAxisX");
  const GLint axisZ = glGetUniformLocation(shadowProgram_, "uAxisZ");
  const GLint strength = glGetUniformLocation(shadowProgram_, "uStrength");
  glBindVertexArray(shadowVao_);
  for (const GroundShadow& s : shadows) {
    glUniform3f(centre, s.centre.x, s.centre.y + 0.004f, s.centre.z);
    glUniform2f(axisX, s.axisX.x, s.axisX.y);
    glUniform2f(axisZ, s.axisZ.x, s.axisZ.y);
    glUniform1f(strength, s.strength);
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }
}

glm::vec3 EnvironmentRenderer::skyAmbient() const {
  return glm::mix(environment_.skyZenith, environment_.skyHorizon, 0.5f) * 0.55f;
}

void EnvironmentRenderer::useLit(int material, const EyeView& eye) const {
  const unsigned program = litPrograms_[static_cast<std::size_t>(material)];
  const SceneEnvironment& env = environment_;
  glUseProgram(program);
  glUniformMatrix4fv(glGetUniformLocation(program, "uViewProjection"), 1, GL_FALSE,
                     glm::value_ptr(eye.viewProjection()));
  glUniform3fv(glGetUniformLocation(program, "uSunDirection"), 1, glm::value_ptr(env.sunDirection));
  glUniform3f(glGetUniformLocation(program, "uSunColour"), 0.95f, 0.88f, 0.74f);
  const glm::vec3 sky = skyAmbient();
  glUniform3fv(glGetUniformLocation(program, "uSkyAmbient"), 1, glm::value_ptr(sky));
  const glm::vec3 groundAmbient = env.groundColour * 0.35f;
  glUniform3fv(glGetUniformLocation(program, "uGroundAmbient"), 1, glm::value_ptr(groundAmbient));
  glUniform3fv(glGetUniformLocation(program, "uFogColour"), 1, glm::value_ptr(env.skyHorizon));
  glUniform3fv(glGetUniformLocation(program, "uEye"), 1, glm::value_ptr(eye.position));
}

void EnvironmentRenderer::draw(const EyeView& eye, const std::vector<GroundShadow>& extra) const {
  glDepthMask(GL_TRUE);
  glClear(GL_DEPTH_BUFFER_BIT);
  glDisable(GL_BLEND);
  const SceneEnvironment& env = environment_;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);

  // Ground, then the shadows on it (blended, no depth write), then the props.
  glUseProgram(terrainProgram_);
  glUniformMatrix4fv(glGetUniformLocation(terrainProgram_, "uViewProjection"), 1, GL_FALSE,
                     glm::value_ptr(eye.viewProjection()));
  glUniform3fv(glGetUniformLocation(terrainProgram_, "uEye"), 1, glm::value_ptr(eye.position));
  glUniform1f(glGetUniformLocation(terrainProgram_, "uGroundTile"), kGroundTileMetres);
  glUniform1i(glGetUniformLocation(terrainProgram_, "uGroundTexture"), 0);
  // The light of lit.frag for a surface facing up (contact darkening does not apply to the ground),
  // with the texture's 0.5 midpoint and the tint folded in.
  const glm::vec3 sunColour(0.95f, 0.88f, 0.74f);
  const glm::vec3 light = sunColour * std::max(env.sunDirection.y, 0.0f) + skyAmbient();
  const glm::vec3 litTint = env.groundColour * 2.0f * light;
  glUniform3fv(glGetUniformLocation(terrainProgram_, "uLitTint"), 1, glm::value_ptr(litTint));
  glUniform3fv(glGetUniformLocation(terrainProgram_, "uFogColour"), 1, glm::value_ptr(env.skyHorizon));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, groundTexture_);
  glBindVertexArray(meshes_[kGround].vao);
  glDrawArrays(GL_TRIANGLES, 0, meshes_[kGround].vertexCount);

  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_ZERO, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);  // darken colour, keep alpha
  glDepthMask(GL_FALSE);
  glDisable(GL_CULL_FACE);  // the quads' winding depends on their axes
  drawShadows(eye, propShadows_);
  drawShadows(eye, extra);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glEnable(GL_CULL_FACE);

  int current = -1;
  for (const Piece& piece : pieces_) {
    const unsigned program = litPrograms_[static_cast<std::size_t>(piece.material)];
    if (piece.material != current) {
      useLit(piece.material, eye);
      current = piece.material;
    }
    glUniformMatrix4fv(glGetUniformLocation(program, "uModel"), 1, GL_FALSE, glm::value_ptr(piece.model));
    glUniform3fv(glGetUniformLocation(program, "uColour"), 1, glm::value_ptr(piece.colour));
    const Mesh& mesh = meshes_[static_cast<std::size_t>(piece.mesh)];
    glBindVertexArray(mesh.vao);
    glDrawArrays(GL_TRIANGLES, 0, mesh.vertexCount);
  }
  // The sky last, at the far plane, only where nothing was drawn (depth still cleared): it is the
  // colour clear without shading the pixels the ground and props cover.
  glDisable(GL_CULL_FACE);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glUseProgram(skyProgram_);
  const glm::mat4 rotationOnly = glm::mat4(glm::mat3(eye.view));
  const glm::mat4 inverse = glm::inverse(eye.projection * rotationOnly);
  glUniformMatrix4fv(glGetUniformLocation(skyProgram_, "uInverseViewProjection"), 1, GL_FALSE, glm::value_ptr(inverse));
  glUniform3fv(glGetUniformLocation(skyProgram_, "uZenith"), 1, glm::value_ptr(env.skyZenith));
  glUniform3fv(glGetUniformLocation(skyProgram_, "uHorizon"), 1, glm::value_ptr(env.skyHorizon));
  glUniform3fv(glGetUniformLocation(skyProgram_, "uSunDirection"), 1, glm::value_ptr(env.sunDirection));
  glBindVertexArray(skyVao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  glBindVertexArray(0);
}

}  // namespace standee::render
