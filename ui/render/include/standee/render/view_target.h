// Where a frame is drawn and from which eyes: the head pose (one per frame) and a view target
// that turns it into one or more eyes, each with its own view, projection and viewport.
//
// Characters are evaluated once per frame for the head (the centre eye) and their billboards face
// the head, so every eye sees the same card; only the view and projection differ per eye. A mono
// window, a side-by-side stereo window and, later, an OpenXR swapchain (one image per eye, poses
// and field of view from xrLocateViews) are all ViewTargets: the scene code does not change.
#pragma once

#include <glm/glm.hpp>

namespace standee::render {

/// The viewer's head: the centre eye's position and orientation (degrees). Yaw 0 looks along -z
/// and turns counter-clockwise seen from above (yaw 90 looks along -x); pitch > 0 looks up.
struct HeadPose {
  glm::vec3 position{0.0f, 1.6f, 4.0f};
  double yawDeg = 0;
  double pitchDeg = 0;

  [[nodiscard]] glm::vec3 forward() const;
  [[nodiscard]] glm::vec3 right() const;  ///< Horizontal, perpendicular to forward.
  [[nodiscard]] glm::vec3 up() const;
  /// The centre eye's view matrix.
  [[nodiscard]] glm::mat4 view() const;
  /// A head at `eye` looking at `target` (pitch clamped to ±89°).
  static HeadPose lookingAt(const glm::vec3& eye, const glm::vec3& target);
};

/// One eye of a frame: what the scene needs to draw it.
struct EyeView {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  glm::vec3 position{0.0f};                 ///< The eye in the world (fog, specular; not the billboards).
  int x = 0, y = 0, width = 1, height = 1;  ///< Viewport in the bound framebuffer (GL, y up).

  [[nodiscard]] glm::mat4 viewProjection() const { return projection * view; }
};

/// Near and far clip distances of every eye, metres.
inline constexpr float kNearClip = 0.05f;
inline constexpr float kFarClip = 250.0f;

/// A frame's destination. begin() binds eye `index` (framebuffer, viewport, scissor) and returns
/// its view; end() releases it (an OpenXR target would release the swapchain image there).
class ViewTarget {
 public:
  virtual ~ViewTarget() = default;
  [[nodiscard]] virtual int eyeCount() const = 0;
  virtual EyeView begin(int index, const HeadPose& head) = 0;
  virtual void end(int /*index*/) {}
  /// The whole drawable area (for overlays and screenshots).
  [[nodiscard]] virtual int width() const = 0;
  [[nodiscard]] virtual int height() const = 0;
};

/// The default framebuffer of a window, one eye at the head.
class MonoWindowTarget : public ViewTarget {
 public:
  MonoWindowTarget(int width, int height, double verticalFovDeg);
  void resize(int width, int height);
  [[nodiscard]] int eyeCount() const override { return 1; }
  /// Eye `index` for `head`, without touching GL.
  [[nodiscard]] EyeView eye(int index, const HeadPose& head) const;
  EyeView begin(int index, const HeadPose& head) override;
  void end(int index) override;
  [[nodiscard]] int width() const override { return width_; }
  [[nodiscard]] int height() const override { return height_; }

 private:
  int width_, height_;
  double verticalFovDeg_;
};

/// Two eyes side by side in the default framebuffer (left eye on the left half), each offset from
/// the head by half the interpupillary distance along the head's right axis, with parallel view
/// axes and a symmetric frustum of the given vertical field of view.
class SideBySideStereoTarget : public ViewTarget {
 public:
  SideBySideStereoTarget(int width, int height, double interpupillaryMetres, double verticalFovDeg);
  void resize(int width, int height);
  [[nodiscard]] int eyeCount() const override { return 2; }
  /// Eye `index` (0 left, 1 right) for `head`, without touching GL.
  [[nodiscard]] EyeView eye(int index, const HeadPose& head) const;
  EyeView begin(int index, const HeadPose& head) override;
  void end(int index) override;
  [[nodiscard]] int width() const override { return width_; }
  [[nodiscard]] int height() const override { return height_; }
  [[nodiscard]] double interpupillaryMetres() const { return ipd_; }

 private:
  int width_, height_;
  double ipd_, verticalFovDeg_;
};

}  // namespace standee::render
