#include "standee/render/view_target.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>

#include "standee/render/gl.h"
#include "standee/runtime/views.h"

namespace standee::render {
namespace {

glm::mat4 perspective(double verticalFovDeg, int width, int height) {
  return glm::perspective(static_cast<float>(verticalFovDeg * kRadiansPerDegree),
                          static_cast<float>(width) / static_cast<float>(std::max(1, height)), kNearClip, kFarClip);
}

void bindViewport(const EyeView& eye) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(eye.x, eye.y, eye.width, eye.height);
  glScissor(eye.x, eye.y, eye.width, eye.height);
  glEnable(GL_SCISSOR_TEST);  // clears stay inside the eye
}

}  // namespace

// ---- HeadPose ------------------------------------------------------------------------------
glm::vec3 HeadPose::forward() const {
  const double yaw = yawDeg * kRadiansPerDegree, pitch = pitchDeg * kRadiansPerDegree;
  return glm::vec3(static_cast<float>(-std::sin(yaw) * std::cos(pitch)), static_cast<float>(std::sin(pitch)),
                   static_cast<float>(-std::cos(yaw) * std::cos(pitch)));
}

glm::vec3 HeadPose::right() const {
  const double yaw = yawDeg * kRadiansPerDegree;
  return glm::vec3(static_cast<float>(std::cos(yaw)), 0.0f, static_cast<float>(-std::sin(yaw)));
}

glm::vec3 HeadPose::up() const { return glm::cross(right(), forward()); }

glm::mat4 HeadPose::view() const { return glm::lookAt(position, position + forward(), up()); }

HeadPose HeadPose::lookingAt(const glm::vec3& eye, const glm::vec3& target) {
  HeadPose head;
  head.position = eye;
  const glm::dvec3 d = glm::dvec3(target) - glm::dvec3(eye);
  const double ground = std::hypot(d.x, d.z);
  head.yawDeg = std::atan2(-d.x, -d.z) / kRadiansPerDegree;
  head.pitchDeg = std::clamp(std::atan2(d.y, ground) / kRadiansPerDegree, -89.0, 89.0);
  return head;
}

// ---- MonoWindowTarget ----------------------------------------------------------------------
MonoWindowTarget::MonoWindowTarget(int width, int height, double verticalFovDeg)
    : width_(width), height_(height), verticalFovDeg_(verticalFovDeg) {}

void MonoWindowTarget::resize(int width, int height) {
  width_ = width;
  height_ = height;
}

EyeView MonoWindowTarget::begin(int index, const HeadPose& head) {
  const EyeView view = eye(index, head);
  bindViewport(view);
  return view;
}

EyeView MonoWindowTarget::eye(int /*index*/, const HeadPose& head) const {
  EyeView eye;
  eye.view = head.view();
  eye.projection = perspective(verticalFovDeg_, width_, height_);
  eye.position = head.position;
  eye.width = width_;
  eye.height = height_;
  return eye;
}

void MonoWindowTarget::end(int /*index*/) { glDisable(GL_SCISSOR_TEST); }

// ---- SideBySideStereoTarget ----------------------------------------------------------------
SideBySideStereoTarget::SideBySideStereoTarget(int width, int height, double interpupillaryMetres,
                                               double verticalFovDeg)
    : width_(width), height_(height), ipd_(interpupillaryMetres), verticalFovDeg_(verticalFovDeg) {}

void SideBySideStereoTarget::resize(int width, int height) {
  width_ = width;
  height_ = height;
}

EyeView SideBySideStereoTarget::begin(int index, const HeadPose& head) {
  const EyeView view = eye(index, head);
  bindViewport(view);
  return view;
}

EyeView SideBySideStereoTarget::eye(int index, const HeadPose& head) const {
  EyeView eye;
  const float side = index == 0 ? -0.5f : 0.5f;
  eye.position = head.position + head.right() * (side * static_cast<float>(ipd_));
  eye.view = glm::lookAt(eye.position, eye.position + head.forward(), head.up());
  const int half = width_ / 2;
  eye.x = index == 0 ? 0 : half;
  eye.width = index == 0 ? half : width_ - half;
  eye.height = height_;
  eye.projection = perspective(verticalFovDeg_, eye.width, eye.height);
  return eye;
}

void SideBySideStereoTarget::end(int /*index*/) { glDisable(GL_SCISSOR_TEST); }

}  // namespace standee::render
