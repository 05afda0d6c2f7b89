#include "standee/render/camera_path.h"

#include <algorithm>
#include <cmath>

#include "json_reading.h"
#include "standee/runtime/file_io.h"

namespace standee::render {

HeadPose CameraPath::at(double time) const {
  STANDEE_ASSERT(!keys.empty(), "standee::render::CameraPath::at(): the path has no keys");
  if (time <= keys.front().time) return keys.front().head;
  if (time >= keys.back().time) return keys.back().head;
  const auto next =
      std::upper_bound(keys.begin(), keys.end(), time, [](double t, const CameraKey& key) { return t < key.time; });
  const CameraKey& b = *next;
  const CameraKey& a = *(next - 1);
  const double s = (time - a.time) / (b.time - a.time);
  HeadPose head;
  head.position = glm::mix(a.head.position, b.head.position, static_cast<float>(s));
  double turn = std::fmod(b.head.yawDeg - a.head.yawDeg, 360.0);
  if (turn > 180) turn -= 360;
  if (turn < -180) turn += 360;
  head.yawDeg = a.head.yawDeg + s * turn;
  head.pitchDeg = a.head.pitchDeg + s * (b.head.pitchDeg - a.head.pitchDeg);
  return head;
}

Expected<CameraPath> loadCameraPath(const std::filesystem::path& file) {
  auto text = readFileText(file, limits::kMaxJsonFileBytes);
  if (!text) return text.error();
  return parseCameraPath(*text, displayPath(file));
}

Expected<CameraPath> parseCameraPath(const std::string& text, const std::string& file) {
  using json_reading::FieldReader;
  auto root = json_reading::parse(text, file);
  if (!root) return root.error();
  if (Status format = json_reading::checkFormat(*root, file, kCameraPathFormat, kCameraPathFormatVersion); !format) {
    return format.error();
  }
  const auto keys = root->find("keys");
  if (keys == root->end() || !keys->is_array() || keys->empty()) {
    return Error{file, "/keys", "expected a non-empty array of {\"time\": s, \"position\": [x, y, z], ...}"};
  }
  if (keys->size() > static_cast<std::size_t>(kMaxCameraPathKeys)) {
    return Error{file, "/keys", "more than " + std::to_string(kMaxCameraPathKeys) + " keys"};
  }
  CameraPath path;
  for (std::size_t i = 0; i < keys->size(); ++i) {
    const std::string pointer = "/keys/" + std::to_string(i);
    const auto& entry = (*keys)[i];
    if (!entry.is_object()) return Error{file, pointer, "expected an object"};
    FieldReader read{file, pointer, entry};
    CameraKey key;
    const auto time = read.number("time", 0, 1e7);
    const auto position = read.vector("position", 3, 1e4, glm::vec3(0.0f));
    const auto yaw = read.number("yaw", -1e6, 1e6);
    const auto pitch = read.number("pitch", -89, 89);
    const auto target = read.vector("target", 3, 1e4, glm::vec3(0.0f));
    read.rejectUnknown({"time", "position", "yaw", "pitch", "target"});
    if (!read.problem && !time) read.fail("time", "missing: expected seconds from the start");
    if (!read.problem && !position) read.fail("position", "missing: expected [x, y, z]");
    if (!read.problem && target && (yaw || pitch)) read.fail("target", "give either \"target\" or \"yaw\"/\"pitch\"");
    if (!read.problem && target && glm::length(*target - *position) < 1e-3f) {
      read.fail("target", "the target is at the position");
    }
    if (!read.problem && !path.keys.empty() && *time <= path.keys.back().time) {
      read.fail("time", "times must increase from key to key");
    }
    if (read.problem) return *read.problem;
    key.time = *time;
    if (target) {
      key.head = HeadPose::lookingAt(*position, *target);
    } else {
      key.head.position = *position;
      key.head.yawDeg = yaw.value_or(0);
      key.head.pitchDeg = pitch.value_or(0);
    }
    path.keys.push_back(key);
  }
  return path;
}

std::string cameraPathToJson(const CameraPath& path) {
  json_reading::Json keys = json_reading::Json::array();
  for (const CameraKey& key : path.keys) {
    keys.push_back({{"time", key.time},
                    {"position", {key.head.position.x, key.head.position.y, key.head.position.z}},
                    {"yaw", key.head.yawDeg},
                    {"pitch", std::clamp(key.head.pitchDeg, -89.0, 89.0)}});
  }
  json_reading::Json root = {{"format", {{"name", kCameraPathFormat}, {"version", kCameraPathFormatVersion}}},
                             {"keys", keys}};
  return root.dump(1) + "\n";
}

}  // namespace standee::render
