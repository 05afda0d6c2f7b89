// A recorded head path (JSON, format "standee-camera-path" version 1; app/README.md documents
// it): keys of time, head position and orientation, played back by linear interpolation (yaw the
// short way round). The viewer replays one with --path and records one with --record-path.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "standee/render/view_target.h"
#include "standee/runtime/expected.h"

namespace standee::render {

inline constexpr const char* kCameraPathFormat = "standee-camera-path";
inline constexpr int kCameraPathFormatVersion = 1;
inline constexpr int kMaxCameraPathKeys = 1 << 20;

struct CameraKey {
  double time = 0;  ///< Seconds from the start, strictly increasing along the path.
  HeadPose head;
};

struct CameraPath {
  std::vector<CameraKey> keys;

  [[nodiscard]] double duration() const { return keys.empty() ? 0 : keys.back().time; }
  /// The head at `time` (clamped to the path). Expects at least one key.
  [[nodiscard]] HeadPose at(double time) const;
};

/// Reads a path. Each key is {"time": s, "position": [x, y, z]} and either "yaw"/"pitch"
/// (degrees, as HeadPose) or "target": [x, y, z]. Errors name the file and the key.
Expected<CameraPath> loadCameraPath(const std::filesystem::path& file);
Expected<CameraPath> parseCameraPath(const std::string& text, const std::string& file);
/// The path as JSON text (yaw/pitch form), readable by parseCameraPath.
std::string cameraPathToJson(const CameraPath& path);

}  // namespace standee::render
