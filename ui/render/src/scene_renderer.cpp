#include "standee/render/scene_renderer.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <numbers>
#include <string>

#include "gl_program.h"
#include "standee/render/gl.h"
#include "standee/runtime/views.h"

namespace standee::render {

namespace shaders {
// Named after the shader files by EmbedResources. NOLINTBEGIN(readability-identifier-naming)
extern const char* const card_vert;
extern const char* const card_frag;
extern const char* const ground_vert;
extern const char* const ground_frag;
extern const char* const morph_vert;
extern const char* const morph_frag;
// NOLINTEND(readability-identifier-naming)
}  // namespace shaders

namespace {}  // namespace

// ---- Texture -------------------------------------------------------------------------------
Texture::Texture(const Image& image) : width_(image.width), height_(image.height) {
  glGenTextures(1, &id_);
  glBindTexture(GL_TEXTURE_2D, id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

Texture::~Texture() {
  if (id_) glDeleteTextures(1, &id_);
}

Texture::Texture(Texture&& other) noexcept : id_(other.id_), width_(other.width_), height_(other.height_) {
  other.id_ = 0;
}

Texture& Texture::operator=(Texture&& other) noexcept {
  if (this != &other) {
    if (id_) glDeleteTextures(1, &id_);
    id_ = other.id_;
    width_ = other.width_;
    height_ = other.height_;
    other.id_ = 0;
  }
  return *this;
}

// ---- RenderTarget --------------------------------------------------------------------------
RenderTarget::~RenderTarget() { release(); }

void RenderTarget::release() {
  if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
  if (colour_) glDeleteTextures(1, &colour_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
  framebuffer_ = colour_ = depth_ = 0;
  width_ = height_ = 0;
}

bool RenderTarget::resize(int width, int height) {
  if (width == width_ && height == height_ && framebuffer_) return true;
  release();
  if (width <= 0 || height <= 0) return false;
  width_ = width;
  height_ = height;
  glGenTextures(1, &colour_);
  glBindTexture(GL_TEXTURE_2D, colour_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_);
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return complete;
}

void RenderTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width_, height_);
}

void RenderTarget::bindDefault(int width, int height) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
}

// ---- OrbitCamera ---------------------------------------------------------------------------
glm::vec3 OrbitCamera::eye() const {
  const double a = azimuthDeg * kRadiansPerDegree, e = elevationDeg * kRadiansPerDegree;
  const glm::dvec3 toViewer{-std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e)};
  return target + glm::vec3(toViewer * distance);
}

glm::mat4 OrbitCamera::view() const { return glm::lookAt(eye(), target, glm::vec3(0, 1, 0)); }

glm::mat4 OrbitCamera::projection(float aspect) const {
  return glm::perspective(static_cast<float>(verticalFovDeg * kRadiansPerDegree), aspect, 0.05f, 200.0f);
}

// ---- SceneRenderer -------------------------------------------------------------------------
Expected<std::unique_ptr<SceneRenderer>> SceneRenderer::create() {
  std::unique_ptr<SceneRenderer> renderer(new SceneRenderer());
  auto card = gl_program::link(shaders::card_vert, shaders::card_frag, "card shader");
  if (!card) return card.error();
  renderer->cardProgram_ = *card;
  auto ground = gl_program::link(shaders::ground_vert, shaders::ground_frag, "ground shader");
  if (!ground) return ground.error();
  renderer->groundProgram_ = *ground;
  auto morph = gl_program::link(shaders::morph_vert, shaders::morph_frag, "morph shader");
  if (!morph) return morph.error();
  renderer->morphProgram_ = *morph;
  glGenVertexArrays(1, &renderer->morphVao_);
  glGenBuffers(1, &renderer->morphVbo_);
  glGenBuffers(1, &renderer->morphEbo_);
  glBindVertexArray(renderer->morphVao_);
  glBindBuffer(GL_ARRAY_BUFFER, renderer->morphVbo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, renderer->morphEbo_);
  constexpr GLsizei kStride = 8 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(5 * sizeof(float)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(7 * sizeof(float)));
  glBindVertexArray(0);

  glGenVertexArrays(1, &renderer->cardVao_);
  glGenBuffers(1, &renderer->cardVbo_);
  glBindVertexArray(renderer->cardVao_);
  glBindBuffer(GL_ARRAY_BUFFER, renderer->cardVbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));

  const float size = 40.0f;
  const float groundQuad[] = {-size, 0, -size, size, 0, -size, size,  0, size,
                              -size, 0, -size, size, 0, size,  -size, 0, size};
  glGenVertexArrays(1, &renderer->groundVao_);
  glGenBuffers(1, &renderer->groundVbo_);
  glBindVertexArray(renderer->groundVao_);
  glBindBuffer(GL_ARRAY_BUFFER, renderer->groundVbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof groundQuad, groundQuad, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glBindVertexArray(0);
  return renderer;
}

SceneRenderer::~SceneRenderer() {
  glDeleteProgram(morphProgram_);
  glDeleteBuffers(1, &morphVbo_);
  glDeleteBuffers(1, &morphEbo_);
  glDeleteVertexArrays(1, &morphVao_);
  glDeleteProgram(cardProgram_);
  glDeleteProgram(groundProgram_);
  glDeleteBuffers(1, &cardVbo_);
  glDeleteBuffers(1, &groundVbo_);
  glDeleteVertexArrays(1, &cardVao_);
  glDeleteVertexArrays(1, &groundVao_);
}

void SceneRenderer::clear(int width, int height, glm::vec3 colour) const {
  glViewport(0, 0, width, height);
  glClearColor(colour.r, colour.g, colour.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void SceneRenderer::drawGround(const glm::mat4& viewProjection) const {
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glUseProgram(groundProgram_);
  glUniformMatrix4fv(glGetUniformLocation(groundProgram_, "uViewProjection"), 1, GL_FALSE,
                     glm::value_ptr(viewProjection));
  glUniform3f(glGetUniformLocation(groundProgram_, "uBase"), 0.42f, 0.47f, 0.40f);
  glUniform3f(glGetUniformLocation(groundProgram_, "uLine"), 0.30f, 0.34f, 0.29f);
  glBindVertexArray(groundVao_);
  glDrawArrays(GL_TRIANGLES, 0, 6);
}

void SceneRenderer::drawCharacter(const std::vector<DrawItem>& items, const std::vector<Texture>& textures,
                                  const CharacterPlacement& placement, const glm::mat4& viewProjection) {
  // Billboard basis (paper eq. 1 with the signed azimuth): the plane's right axis is the screen
  // right of a viewer at that azimuth, its up axis is world up.
  const double a = placement.billboardAzimuthDeg * kRadiansPerDegree;
  const glm::vec3 right{static_cast<float>(std::cos(a)), 0.0f, static_cast<float>(std::sin(a))};
  const glm::vec3 up{0.0f, 1.0f, 0.0f};
  scratch_.clear();
  for (const DrawItem& item : items) {
    static constexpr std::array<int, 6> kCorners = {0, 1, 2, 0, 2, 3};
    for (int corner : kCorners) {
      const PlaneVertex& v = item.quad[static_cast<std::size_t>(corner)];
      const glm::vec3 p = placement.position + right * v.x + up * v.y;
      scratch_.insert(scratch_.end(), {p.x, p.y, p.z, v.u, v.v});
    }
  }
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);  // parts share one plane: order, not depth, decides among them
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(cardProgram_);
  glUniformMatrix4fv(glGetUniformLocation(cardProgram_, "uViewProjection"), 1, GL_FALSE,
                     glm::value_ptr(viewProjection));
  glUniform1i(glGetUniformLocation(cardProgram_, "uDrawing"), 0);
  glBindVertexArray(cardVao_);
  glBindBuffer(GL_ARRAY_BUFFER, cardVbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scratch_.size() * sizeof(float)), scratch_.data(),
               GL_STREAM_DRAW);
  glActiveTexture(GL_TEXTURE0);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto texture = static_cast<std::size_t>(items[i].texture);
    if (texture >= textures.size() || textures[texture].id() == 0) continue;
    glBindTexture(GL_TEXTURE_2D, textures[texture].id());
    glUniform1f(glGetUniformLocation(cardProgram_, "uOpacity"), items[i].opacity);
    glDrawArrays(GL_TRIANGLES, static_cast<GLint>(i * 6), 6);
  }
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
}

void SceneRenderer::drawCharacterFrame(const CharacterFrame& frame, const Project& project,
                                       const std::vector<Texture>& textures, const CharacterPlacement& placement,
                                       const glm::mat4& viewProjection) {
  drawCharacterFrame(frame, project, textures, placement, viewProjection, FrameStyle{});
}

namespace {

/// Conformal distortion k = |f_zbar| / |f_z| of the affine map of one triangle from its rest
/// position (the source drawing's pixels) to now; infinity when it is flipped.
float triangleDistortion(const TransitionVertex& a, const TransitionVertex& b, const TransitionVertex& c) {
  const double e11 = b.u0 - a.u0, e12 = c.u0 - a.u0, e21 = b.v0 - a.v0, e22 = c.v0 - a.v0;
  const double d11 = b.x - a.x, d12 = c.x - a.x, d21 = b.y - a.y, d22 = c.y - a.y;
  const double det = e11 * e22 - e12 * e21;
  if (std::abs(det) < 1e-12) return 0.0f;
  // J = D E^-1.
  const double i11 = e22 / det, i12 = -e12 / det, i21 = -e21 / det, i22 = e11 / det;
  const double ja = d11 * i11 + d12 * i21, jb = d11 * i12 + d12 * i22;
  const double jc = d21 * i11 + d22 * i21, jd = d21 * i12 + d22 * i22;
  if (ja * jd - jb * jc <= 0) return std::numeric_limits<float>::infinity();
  const double fz = std::hypot(ja + jd, jc - jb), fzbar = std::hypot(ja - jd, jc + jb);
  return static_cast<float>(fzbar / fz);
}

}  // namespace

void SceneRenderer::drawCharacterFrame(const CharacterFrame& frame, const Project& project,
                                       const std::vector<Texture>& textures, const CharacterPlacement& placement,
                                       const glm::mat4& viewProjection, const FrameStyle& style) {
  const bool margins = style.margins;
  // Billboard basis (eq. 1) and the xi-attenuated tilt: the plane's up axis leans back by tiltDeg
  // about its right axis, toward a camera above.
  const double a = placement.billboardAzimuthDeg * kRadiansPerDegree, tilt = placement.tiltDeg * kRadiansPerDegree;
  const glm::vec3 right{static_cast<float>(std::cos(a)), 0.0f, static_cast<float>(std::sin(a))};
  const glm::vec3 normal{static_cast<float>(-std::sin(a)), 0.0f, static_cast<float>(std::cos(a))};
  const glm::vec3 up =
      glm::vec3(0.0f, 1.0f, 0.0f) * static_cast<float>(std::cos(tilt)) - normal * static_cast<float>(std::sin(tilt));
  const auto scale = static_cast<float>(1.0 / project.pixelsPerUnit);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);  // parts share one plane: order, not depth, decides among them
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied, as the shader writes
  glUseProgram(morphProgram_);
  glUniformMatrix4fv(glGetUniformLocation(morphProgram_, "uViewProjection"), 1, GL_FALSE,
                     glm::value_ptr(viewProjection));
  glUniform1i(glGetUniformLocation(morphProgram_, "uSource"), 0);
  glUniform1i(glGetUniformLocation(morphProgram_, "uTarget"), 1);
  const GLint sourceSize = glGetUniformLocation(morphProgram_, "uSourceSize");
  const GLint targetSize = glGetUniformLocation(morphProgram_, "uTargetSize");
  const GLint mode = glGetUniformLocation(morphProgram_, "uMode");
  const GLint blend = glGetUniformLocation(morphProgram_, "uBlend");
  const GLint opacity = glGetUniformLocation(morphProgram_, "uOpacity");
  const GLint cut = glGetUniformLocation(morphProgram_, "uCutThreshold");
  glBindVertexArray(morphVao_);
  glBindBuffer(GL_ARRAY_BUFFER, morphVbo_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, morphEbo_);
  for (const PartState& part : frame.parts) {
    if (!part.frame) continue;
    const TransitionFrame& f = *part.frame;
    scratch_.clear();
    for (const TransitionVertex& v : f.vertices) {
      const float x = (v.x + static_cast<float>(part.parallaxPx) - static_cast<float>(project.anchor.x)) * scale;
      const float y = (static_cast<float>(project.anchor.y) - v.y) * scale;
      const glm::vec3 p = placement.position + right * x + up * y;
      scratch_.insert(scratch_.end(), {p.x, p.y, p.z, v.u0, v.v0, v.u1, v.v1, v.m});
    }
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scratch_.size() * sizeof(float)), scratch_.data(),
                 GL_STREAM_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(f.indices.size() * sizeof(std::uint32_t)),
                 f.indices.data(), GL_STREAM_DRAW);
    const auto texture = [&](View view) -> const Texture* {
      const auto index = static_cast<std::size_t>(drawingTextureIndex(part.drawingPart, view));
      return index < textures.size() && textures[index].id() != 0 ? &textures[index] : nullptr;
    };
    const Texture* source = texture(part.from);
    const Texture* target = texture(nextView(part.from));
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, source ? source->id() : 0);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, target ? target->id() : 0);
    glUniform2f(sourceSize, source ? static_cast<float>(source->width()) : 1.0f,
                source ? static_cast<float>(source->height()) : 1.0f);
    glUniform2f(targetSize, target ? static_cast<float>(target->width()) : 1.0f,
                target ? static_cast<float>(target->height()) : 1.0f);
    for (const TransitionLayer& layer : f.layers) {
      if (!layer.visible()) continue;
      if (!margins && (layer.kind == LayerKind::SourceMargin || layer.kind == LayerKind::TargetMargin)) continue;
      const bool usesSource = layer.kind != LayerKind::TargetMargin && layer.kind != LayerKind::TargetDrawing;
      const bool usesTarget = layer.kind != LayerKind::SourceMargin && layer.kind != LayerKind::SourceDrawing;
      if ((usesSource && !source && layer.kind != LayerKind::Morph) ||
          (usesTarget && !target && layer.kind != LayerKind::Morph)) {
        continue;
      }
      const int m = layer.kind == LayerKind::Morph ? 0 : usesSource ? 1 : 2;
      glUniform1i(mode, m);
      glUniform1f(blend, layer.blend);
      glUniform1f(opacity, layer.opacity);
      glUniform1f(cut, layer.cutThreshold);
      glDrawElements(GL_TRIANGLES, layer.indexCount, GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(static_cast<std::uintptr_t>(layer.firstIndex) * sizeof(std::uint32_t)));
    }
    if (style.distortionHeat) {
      // The morph layer again, one flat-coloured copy of each triangle with its k in the m slot.
      heatScratch_.clear();
      for (const TransitionLayer& layer : f.layers) {
        if (layer.kind != LayerKind::Morph || !layer.visible()) continue;
        for (int i = layer.firstIndex; i + 2 < layer.firstIndex + layer.indexCount; i += 3) {
          const TransitionVertex* v[3] = {&f.vertices[f.indices[static_cast<std::size_t>(i)]],
                                          &f.vertices[f.indices[static_cast<std::size_t>(i) + 1]],
                                          &f.vertices[f.indices[static_cast<std::size_t>(i) + 2]]};
          const float k = triangleDistortion(*v[0], *v[1], *v[2]);
          for (int corner = 0; corner < 3; ++corner) {
            const std::size_t base =
                static_cast<std::size_t>(f.indices[static_cast<std::size_t>(i + corner)]) * 8;  // into scratch_
            heatScratch_.insert(heatScratch_.end(), {scratch_[base], scratch_[base + 1], scratch_[base + 2], 0.0f, 0.0f,
                                                     0.0f, 0.0f, std::isinf(k) ? 1e9f : k});
          }
        }
      }
      if (!heatScratch_.empty()) {
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(heatScratch_.size() * sizeof(float)), heatScratch_.data(),
                     GL_STREAM_DRAW);
        glUniform1i(mode, 3);
        glUniform1f(opacity, 0.75f);
        glUniform1f(cut, 1e30f);
        glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(heatScratch_.size() / 8));
      }
    }
  }
  glActiveTexture(GL_TEXTURE0);
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
}

}  // namespace standee::render
