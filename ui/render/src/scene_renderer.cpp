#include "standee/render/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <numbers>
#include <string>

#include "gl_program.h"
#include "standee/render/gl.h"
#include "standee/runtime/draw_data.h"
#include "standee/runtime/views.h"
#include "standee_gl.h"

namespace standee::render {

namespace shaders {
// Named after the shader files by EmbedResources. NOLINTBEGIN(readability-identifier-naming)
extern const char* const ground_vert;
extern const char* const ground_frag;
// NOLINTEND(readability-identifier-naming)
}  // namespace shaders

// ---- Texture -------------------------------------------------------------------------------
Texture::Texture(const Image& image)
    : id_(standee_gl_create_texture(image.rgba.data(), image.width, image.height)),
      width_(image.width),
      height_(image.height) {}

Texture Texture::mipmapped(const Image& image, int levels) {
  Texture texture(image);
  if (texture.id_ == 0 || levels <= 0) return texture;
  glBindTexture(GL_TEXTURE_2D, texture.id_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, levels);
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
  return texture;
}

namespace {

// Gives every transparent texel the colour (not the alpha) of its nearest visible texel, by a
// breadth-first flood from all visible texels at once: the mipmap levels then average an
// outline's colour with itself, not with the black of the transparent texels around it.
void bleedColourIntoTransparent(Image& image) {
  const int w = image.width, h = image.height;
  std::vector<int> queue;
  std::vector<char> coloured(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  for (int i = 0; i < w * h; ++i) {
    if (image.rgba[static_cast<std::size_t>(i) * 4 + 3] > 0) {
      coloured[static_cast<std::size_t>(i)] = 1;
      queue.push_back(i);
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int i = queue[head], x = i % w, y = i / w;
    for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int n = ny * w + nx;
      if (coloured[static_cast<std::size_t>(n)]) continue;
      coloured[static_cast<std::size_t>(n)] = 1;
      std::copy_n(&image.rgba[static_cast<std::size_t>(i) * 4], 3, &image.rgba[static_cast<std::size_t>(n) * 4]);
      queue.push_back(n);
    }
  }
}

}  // namespace

AtlasTextures::AtlasTextures(const std::vector<Image>& drawings) {
  constexpr int pad = kMipPadding;
  std::vector<ImageSize> padded(drawings.size());
  for (std::size_t i = 0; i < drawings.size(); ++i) {
    if (!drawings[i].empty()) padded[i] = {drawings[i].width + 2 * pad, drawings[i].height + 2 * pad};
  }
  const AtlasLayout layout = packAtlas(padded);
  std::vector<Image> pages;
  for (const ImageSize& size : layout.pages) pages.emplace_back(size.width, size.height);
  for (std::size_t i = 0; i < drawings.size(); ++i) {
    const AtlasRect& r = layout.rects[i];
    if (r.empty()) continue;
    Image& page = pages[static_cast<std::size_t>(r.page)];
    const Image& d = drawings[i];
    for (int y = 0; y < d.height; ++y) {
      std::copy_n(d.pixel(0, y), static_cast<std::size_t>(d.width) * 4, page.pixel(r.x + pad, r.y + pad + y));
    }
  }
  for (Image& page : pages) {
    bleedColourIntoTransparent(page);
    pages_.push_back(Texture::mipmapped(page, kMipLevels));
  }
  regions_.resize(drawings.size());
  for (std::size_t i = 0; i < drawings.size(); ++i) {
    const AtlasRect& r = layout.rects[i];
    if (r.empty()) continue;
    const Texture& page = pages_[static_cast<std::size_t>(r.page)];
    regions_[i] = {page.id(), static_cast<float>(r.x + pad), static_cast<float>(r.y + pad),
                   static_cast<float>(page.width()), static_cast<float>(page.height())};
  }
}

Texture::~Texture() {
  if (id_) glDeleteTextures(1, &id_);
}

void Texture::update(const Image& image, PixelRect rect) {
  if (!id_ || image.width != width_ || image.height != height_) return;
  const int x0 = std::clamp(rect.x, 0, width_), y0 = std::clamp(rect.y, 0, height_);
  const int x1 = std::clamp(rect.x + rect.width, 0, width_), y1 = std::clamp(rect.y + rect.height, 0, height_);
  if (x1 <= x0 || y1 <= y0) return;
  glBindTexture(GL_TEXTURE_2D, id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, width_);
  glTexSubImage2D(GL_TEXTURE_2D, 0, x0, y0, x1 - x0, y1 - y0, GL_RGBA, GL_UNSIGNED_BYTE,
                  image.rgba.data() + (static_cast<std::size_t>(y0) * width_ + x0) * 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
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
  auto ground = gl_program::link(shaders::ground_vert, shaders::ground_frag, "ground shader");
  if (!ground) return ground.error();
  renderer->groundProgram_ = *ground;
  char error[1024] = {};
  renderer->reference_ = standee_gl_create(error, sizeof error);
  if (!renderer->reference_) return Error{"", "shader", error};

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
  standee_gl_destroy(reference_);
  glDeleteProgram(groundProgram_);
  glDeleteBuffers(1, &groundVbo_);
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

namespace {

StandeeGlPlane planeFor(const CharacterPlacement& placement, const Project& project, double tiltDeg,
                        double shiftYPx = 0.0, double verticalScale = 1.0) {
  const BillboardBasis basis = billboardBasis(placement.billboardAzimuthDeg, tiltDeg);
  const auto stretch = static_cast<float>(verticalScale);
  StandeeGlPlane plane{};
  for (int k = 0; k < 3; ++k) {
    plane.origin[k] = placement.position[k];
    plane.right[k] = basis.right[static_cast<std::size_t>(k)];
    plane.up[k] = basis.up[static_cast<std::size_t>(k)] * stretch;
  }
  plane.anchor_x = static_cast<float>(project.anchor.x);
  plane.anchor_y = static_cast<float>(project.anchor.y);
  plane.pixels_per_unit = static_cast<float>(project.pixelsPerUnit);
  plane.shift_y_px = static_cast<float>(shiftYPx);
  return plane;
}

/// A drawing on its own texture (UVs are its pixels); id 0 when there is none.
StandeeGlTexture drawingTexture(const std::vector<Texture>& textures, std::size_t index) {
  if (index >= textures.size() || textures[index].id() == 0) return {};
  const Texture& texture = textures[index];
  return {texture.id(), 0.0f, 0.0f, static_cast<float>(texture.width()), static_cast<float>(texture.height())};
}

}  // namespace

void SceneRenderer::drawCharacter(const std::vector<DrawItem>& items, const std::vector<Texture>& textures,
                                  const CharacterPlacement& placement, const Project& project,
                                  const glm::mat4& viewProjection) {
  // Each drawing as a part of four vertices with one whole-drawing layer.
  static constexpr std::array<std::uint32_t, 6> kQuadIndices = {0, 1, 2, 0, 2, 3};
  const StandeeGlPlane plane = planeFor(placement, project, placement.tiltDeg);
  standee_gl_begin(reference_, glm::value_ptr(viewProjection), &plane);
  for (const DrawItem& item : items) {
    std::array<StandeeVertex, 4> corners{};
    for (std::size_t c = 0; c < 4; ++c) {
      const CanvasVertex& v = item.quad[c];
      corners[c] = {v.x, v.y, v.u, v.v, v.u, v.v, 0.0f};
    }
    const StandeeLayer layer{STANDEE_LAYER_SOURCE_DRAWING, 0, 6, 0.0f, item.opacity, 1.0f};
    StandeePart part{};
    part.vertices = corners.data();
    part.vertex_count = 4;
    part.indices = kQuadIndices.data();
    part.index_count = 6;
    part.layers = &layer;
    part.layer_count = 1;
    const StandeeGlTexture drawing = drawingTexture(textures, static_cast<std::size_t>(item.texture));
    standee_gl_draw_part(reference_, &part, &drawing, nullptr, STANDEE_GL_ALL_LAYERS);
  }
  standee_gl_end(reference_);
}

void SceneRenderer::drawCharacterFrame(const CharacterFrame& frame, const Project& project,
                                       const std::vector<Texture>& textures, const CharacterPlacement& placement,
                                       const glm::mat4& viewProjection) {
  drawCharacterFrame(frame, project, textures, placement, viewProjection, FrameStyle{});
}

void SceneRenderer::drawCharacterFrame(const CharacterFrame& frame, const Project& project,
                                       const std::vector<Texture>& textures, const CharacterPlacement& placement,
                                       const glm::mat4& viewProjection, const FrameStyle& style) {
  drawFrame(
      frame, project, [&](int index) { return drawingTexture(textures, static_cast<std::size_t>(index)); }, placement,
      viewProjection, style);
}

void SceneRenderer::drawCharacterFrame(const CharacterFrame& frame, const Project& project,
                                       const std::vector<StandeeGlTexture>& regions,
                                       const CharacterPlacement& placement, const glm::mat4& viewProjection) {
  drawFrame(
      frame, project,
      [&](int index) {
        return static_cast<std::size_t>(index) < regions.size() ? regions[static_cast<std::size_t>(index)]
                                                                : StandeeGlTexture{};
      },
      placement, viewProjection, FrameStyle{});
}

template <typename TextureOf>
void SceneRenderer::drawFrame(const CharacterFrame& frame, const Project& project, const TextureOf& textureOf,
                              const CharacterPlacement& placement, const glm::mat4& viewProjection,
                              const FrameStyle& style) {
  // Each part's plane leans by its own tilt (its ξ) and shifts by its own vertical parallax.
  StandeeGlPlane plane = frame.parts.empty() ? planeFor(placement, project, 0.0)
                                             : planeFor(placement, project, frame.parts.front().tiltDeg,
                                                        frame.parts.front().verticalParallaxPx);
  standee_gl_begin(reference_, glm::value_ptr(viewProjection), &plane);
  for (const PartState& state : frame.parts) {
    if (!state.frame) continue;
    plane = planeFor(placement, project, state.tiltDeg, state.verticalParallaxPx, state.verticalScale);
    standee_gl_set_plane(reference_, &plane);
    layers_.clear();
    for (const TransitionLayer& layer : state.frame->layers) layers_.push_back(cLayer(layer));
    const StandeePart part = cPart(state, layers_.data());
    const StandeeGlTexture source = textureOf(drawingTextureIndex(state.drawingPart, state.from));
    const StandeeGlTexture target = textureOf(drawingTextureIndex(state.targetPart, state.to));
    standee_gl_draw_part(reference_, &part, &source, &target,
                         style.margins ? STANDEE_GL_ALL_LAYERS : STANDEE_GL_NO_MARGINS);
    if (style.distortionHeat) standee_gl_draw_distortion(reference_, &part, 0.75f);
  }
  standee_gl_end(reference_);
}

}  // namespace standee::render
