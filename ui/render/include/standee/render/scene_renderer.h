// The OpenGL 3.3 renderer shared by the editor preview, the viewer and headless renders:
// ground, characters (drawn by the reference renderer, ui/render/reference), offscreen targets.
// Knows nothing of ImGui.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "standee/runtime/character.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/frame.h"
#include "standee/runtime/image.h"
#include "standee/standee.h"
#include "standee_gl.h"

struct StandeeGl;  // ui/render/reference/standee_gl.h

namespace standee::render {

/// An RGBA8 texture (linear filtering, clamped).
class Texture {
 public:
  Texture() = default;
  explicit Texture(const Image& image);
  ~Texture();
  Texture(Texture&& other) noexcept;
  Texture& operator=(Texture&& other) noexcept;
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;

  /// With `levels` mipmap levels below the image (trilinear filtering; none: as the constructor).
  static Texture mipmapped(const Image& image, int levels);
  /// Uploads `rect` of `image` (the texture's size) again: what a brush stroke changed.
  void update(const Image& image, PixelRect rect);
  [[nodiscard]] unsigned id() const { return id_; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

 private:
  unsigned id_ = 0;
  int width_ = 0;
  int height_ = 0;
};

/// A character's drawings on mipmapped pages of their own packing, for characters seen from afar
/// (the viewer): each drawing has kMipPadding transparent texels around it, holding the colour of
/// its nearest opaque texel, so the kMipLevels levels below neither mix in a neighbour nor darken
/// the outline (the shader premultiplies after filtering), and a distant character does not
/// shimmer. The editor, which repaints single drawings, keeps a texture per drawing.
class AtlasTextures {
 public:
  static constexpr int kMipLevels = 4;
  static constexpr int kMipPadding = 1 << kMipLevels;
  AtlasTextures() = default;
  /// `drawings` as CharacterAsset::drawings (an empty image: no drawing).
  explicit AtlasTextures(const std::vector<Image>& drawings);
  /// Per drawing, its region of a page (id 0 where there is none).
  [[nodiscard]] const std::vector<StandeeGlTexture>& regions() const { return regions_; }
  [[nodiscard]] std::size_t pageCount() const { return pages_.size(); }

 private:
  std::vector<Texture> pages_;
  std::vector<StandeeGlTexture> regions_;
};

/// Colour texture + depth buffer to render into (the editor's 3D preview).
class RenderTarget {
 public:
  RenderTarget() = default;
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;
  /// (Re)allocates when the size changes. Returns false if the framebuffer is incomplete.
  bool resize(int width, int height);
  void bind() const;
  static void bindDefault(int width, int height);
  [[nodiscard]] unsigned colourTexture() const { return colour_; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

 private:
  void release();
  unsigned framebuffer_ = 0, colour_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
};

/// A camera orbiting a target (degrees; azimuth as in product.md §1).
struct OrbitCamera {
  glm::vec3 target{0.0f, 0.9f, 0.0f};
  double azimuthDeg = 20;
  double elevationDeg = 8;
  double distance = 3.5;
  double verticalFovDeg = 40;

  [[nodiscard]] glm::vec3 eye() const;
  [[nodiscard]] glm::mat4 view() const;
  [[nodiscard]] glm::mat4 projection(float aspect) const;
};

/// Where a character stands and how its billboard plane is oriented this frame.
struct CharacterPlacement {
  glm::vec3 position{0.0f};
  double billboardAzimuthDeg = 0;  ///< The plane faces the viewer at this azimuth (eq. 1).
  /// Rotation about the plane's x axis toward the camera (ξ × elevation), for a draw list; the
  /// parts of a frame carry their own (PartState::tiltDeg: a part may override ξ).
  double tiltDeg = 0;
};

class SceneRenderer {
 public:
  static Expected<std::unique_ptr<SceneRenderer>> create();
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  void clear(int width, int height, glm::vec3 colour) const;
  void drawGround(const glm::mat4& viewProjection) const;
  /// Draws a character's draw list (back to front, as given). `textures` is indexed by
  /// DrawItem::texture; canvas pixels map to the plane as for a frame.
  void drawCharacter(const std::vector<DrawItem>& items, const std::vector<Texture>& textures,
                     const CharacterPlacement& placement, const Project& project, const glm::mat4& viewProjection);
  /// Draws a character frame of the rig (transitions, margin cuts, parallax), back to front.
  /// `textures` holds the project's drawings, indexed part * 8 + view; canvas pixels map to the
  /// plane through the project's anchor and pixelsPerUnit.
  /// Editor views of a frame.
  struct FrameStyle {
    bool margins = true;          ///< false: the margin layers are left out (the joint parts alone).
    bool distortionHeat = false;  ///< The morphs' conformal distortion k per triangle over them.
  };
  void drawCharacterFrame(const CharacterFrame& frame, const Project& project, const std::vector<Texture>& textures,
                          const CharacterPlacement& placement, const glm::mat4& viewProjection);
  void drawCharacterFrame(const CharacterFrame& frame, const Project& project, const std::vector<Texture>& textures,
                          const CharacterPlacement& placement, const glm::mat4& viewProjection,
                          const FrameStyle& style);
  /// The same from regions of textures (AtlasTextures::regions()), indexed like `textures`.
  void drawCharacterFrame(const CharacterFrame& frame, const Project& project,
                          const std::vector<StandeeGlTexture>& regions, const CharacterPlacement& placement,
                          const glm::mat4& viewProjection);

 private:
  SceneRenderer() = default;
  StandeeGl* reference_ = nullptr;  // the reference renderer (ui/render/reference): draws the characters
  unsigned groundProgram_ = 0, groundVao_ = 0, groundVbo_ = 0;
  std::vector<StandeeLayer> layers_;  // a part's layers in the C ABI's shape, reused every frame
  template <typename TextureOf>
  void drawFrame(const CharacterFrame& frame, const Project& project, const TextureOf& textureOf,
                 const CharacterPlacement& placement, const glm::mat4& viewProjection, const FrameStyle& style);
};

}  // namespace standee::render
