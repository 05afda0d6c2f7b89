// The C ABI (standee/standee.h) over the C++ runtime. No exception crosses it: every entry point
// catches, records the message for standee_last_error() and returns a status.
#include "standee/standee.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <string>

#include "standee/runtime/character.h"
#include "standee/runtime/detail/build_inputs.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/draw_data.h"
#include "standee/runtime/frame.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"

struct StandeeCharacter {
  standee::CharacterAsset asset;
  // Atlas pages, composed from the drawings on first request (the asset keeps only the layout).
  // Sized at load and never resized, so a composed page's pixels stay where they are.
  mutable std::mutex pagesMutex;
  mutable std::vector<standee::Image> pages;
};

struct StandeeInstance {
  const StandeeCharacter* character = nullptr;
  std::unique_ptr<standee::CharacterInstance> rig;
  standee::ViewAngles angles;
  int clip = -1;
  double clipTime = 0;
  bool updated = false;
  std::vector<StandeeLayer> layers;  // per part, flattened; sized at creation
  std::vector<int> layerStart;       // per frame part
};

namespace {

thread_local std::string gLastError;

// A struct that begins with struct_size: the fields of `full` after it that fit the caller's size
// (a caller built against an older header has fewer).
template <class T>
void copyFittingFields(T* out, const T& full) {
  const std::size_t size = std::min<std::size_t>(out->struct_size, sizeof full);
  std::memcpy(reinterpret_cast<unsigned char*>(out) + sizeof out->struct_size,
              reinterpret_cast<const unsigned char*>(&full) + sizeof full.struct_size, size - sizeof full.struct_size);
}

// The log function and its argument, set together (standee_set_log_function).
struct LogTarget {
  StandeeLogFunction function = nullptr;
  void* user = nullptr;
};
std::mutex gLogMutex;
LogTarget gLog;

void logMessage(StandeeLogLevel level, const std::string& message) {
  LogTarget target;
  {
    const std::lock_guard lock(gLogMutex);
    target = gLog;
  }
  if (target.function) target.function(level, message.c_str(), target.user);
}

StandeeStatus fail(StandeeStatus status, std::string message) {
  gLastError = std::move(message);
  logMessage(STANDEE_LOG_ERROR, gLastError);
  return status;
}

StandeeStatus ok() {
  gLastError.clear();
  return STANDEE_OK;
}

template <class Body>
StandeeStatus guarded(Body&& body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return fail(STANDEE_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return fail(STANDEE_ERROR_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(STANDEE_ERROR_INTERNAL, "internal error");
  }
}

StandeeStatus loaded(standee::Expected<standee::CharacterAsset> asset, const std::string& from,
                     StandeeCharacter** out) {
  if (!asset) {
    const std::string& what = asset.error().what;
    const bool io = what.find("not found") != std::string::npos || what.find("cannot") != std::string::npos ||
                    what.find("could not") != std::string::npos;
    return fail(io ? STANDEE_ERROR_IO : STANDEE_ERROR_FORMAT, asset.error().message());
  }
  auto character = std::make_unique<StandeeCharacter>();
  character->asset = std::move(*asset);
  character->pages.resize(character->asset.atlas.pages.size());
  const standee::Project& project = character->asset.project;
  logMessage(STANDEE_LOG_INFO, "loaded " + from + ": " + std::to_string(project.parts.size()) + " parts, " +
                                   std::to_string(project.clips.size()) + " clips, " +
                                   std::to_string(character->asset.atlas.pages.size()) + " atlas pages");
  *out = character.release();
  return ok();
}

}  // namespace

extern "C" {

int32_t standee_abi_version(void) { return STANDEE_ABI_VERSION; }

int32_t standee_version(void) { return STANDEE_VERSION; }

const char* standee_version_string(void) {
#define STANDEE_TEXT(x) #x
#define STANDEE_VERSION_TEXT(a, b, c) STANDEE_TEXT(a) "." STANDEE_TEXT(b) "." STANDEE_TEXT(c)
  return STANDEE_VERSION_TEXT(STANDEE_VERSION_MAJOR, STANDEE_VERSION_MINOR, STANDEE_VERSION_PATCH);
#undef STANDEE_VERSION_TEXT
#undef STANDEE_TEXT
}

StandeeStatus standee_format_versions(StandeeFormatVersions* out) {
  if (!out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_format_versions: NULL argument");
  if (out->struct_size < offsetof(StandeeFormatVersions, package_oldest) + sizeof(int32_t)) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_format_versions: struct_size is too small");
  }
  StandeeFormatVersions versions{};
  versions.package_oldest = static_cast<int32_t>(standee::kOldestPackageFormatVersion);
  versions.package_newest = static_cast<int32_t>(standee::kPackageFormatVersion);
  versions.project_newest = standee::kProjectFormatVersion;
  versions.build_index_newest = standee::kBuildIndexVersion;
  versions.transition_newest = static_cast<int32_t>(standee::kTransitionFormatVersion);
  copyFittingFields(out, versions);
  return ok();
}

void standee_set_log_function(StandeeLogFunction function, void* user) {
  const std::lock_guard lock(gLogMutex);
  gLog = {function, user};
}

const char* standee_last_error(void) { return gLastError.c_str(); }

StandeeStatus standee_character_load_file(const char* path, StandeeCharacter** out) {
  return guarded([&] {
    if (!path || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_load_file: NULL argument");
    *out = nullptr;
    return loaded(standee::loadCharacter(path), path, out);
  });
}

StandeeStatus standee_character_load_memory(const void* data, size_t size, StandeeCharacter** out) {
  return guarded([&] {
    if (!data || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_load_memory: NULL argument");
    *out = nullptr;
    return loaded(standee::loadCharacterPackage(std::string_view(static_cast<const char*>(data), size), "(memory)"),
                  "a package in memory", out);
  });
}

void standee_character_release(StandeeCharacter* character) { delete character; }

StandeeStatus standee_character_part_count(const StandeeCharacter* character, int32_t* out) {
  if (!character || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_part_count: NULL argument");
  *out = static_cast<int32_t>(character->asset.project.parts.size());
  return ok();
}

StandeeStatus standee_character_part_name(const StandeeCharacter* character, int32_t part, const char** out) {
  if (!character || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_part_name: NULL argument");
  if (part < 0 || part >= static_cast<int32_t>(character->asset.project.parts.size())) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_part_name: part index out of range");
  }
  *out = character->asset.project.parts[static_cast<std::size_t>(part)].name.c_str();
  return ok();
}

StandeeStatus standee_character_drawing(const StandeeCharacter* character, int32_t part, int32_t view,
                                        StandeeImage* out) {
  if (!character || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_drawing: NULL argument");
  if (part < 0 || part >= static_cast<int32_t>(character->asset.project.parts.size()) || view < 0 ||
      view >= standee::kViewCount) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_drawing: part or view out of range");
  }
  const standee::Image& image = character->asset.drawing(part, standee::viewAt(view));
  out->width = image.width;
  out->height = image.height;
  out->rgba = image.rgba.empty() ? nullptr : image.rgba.data();
  return ok();
}

StandeeStatus standee_character_atlas_page_count(const StandeeCharacter* character, int32_t* out) {
  if (!character || !out) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_atlas_page_count: NULL argument");
  }
  *out = static_cast<int32_t>(character->asset.atlas.pages.size());
  return ok();
}

StandeeStatus standee_character_atlas_page(const StandeeCharacter* character, int32_t page, StandeeImage* out) {
  return guarded([&] {
    if (!character || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_atlas_page: NULL argument");
    if (page < 0 || page >= static_cast<int32_t>(character->pages.size())) {
      return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_atlas_page: page index out of range");
    }
    const std::lock_guard lock(character->pagesMutex);
    standee::Image& image = character->pages[static_cast<std::size_t>(page)];
    if (image.empty()) image = character->asset.atlasPage(page);
    out->width = image.width;
    out->height = image.height;
    out->rgba = image.rgba.data();
    return ok();
  });
}

StandeeStatus standee_character_atlas_rect(const StandeeCharacter* character, int32_t part, int32_t view,
                                           StandeeAtlasRect* out) {
  if (!character || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_atlas_rect: NULL argument");
  if (part < 0 || part >= static_cast<int32_t>(character->asset.project.parts.size()) || view < 0 ||
      view >= standee::kViewCount) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_atlas_rect: part or view out of range");
  }
  const std::size_t slot = standee::partViewSlot(part, standee::viewAt(view));
  const auto& rects = character->asset.atlas.rects;
  const standee::AtlasRect r = slot < rects.size() ? rects[slot] : standee::AtlasRect{};  // loaders fill them all
  *out = {r.page, r.x, r.y, r.width, r.height};
  return ok();
}

StandeeStatus standee_character_canvas(const StandeeCharacter* character, int32_t* width, int32_t* height,
                                       float* anchorX, float* anchorY, float* pixelsPerUnit) {
  if (!character || !width || !height || !anchorX || !anchorY || !pixelsPerUnit) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_canvas: NULL argument");
  }
  const standee::Project& p = character->asset.project;
  *width = p.canvasWidth;
  *height = p.canvasHeight;
  *anchorX = static_cast<float>(p.anchor.x);
  *anchorY = static_cast<float>(p.anchor.y);
  *pixelsPerUnit = static_cast<float>(p.pixelsPerUnit);
  return ok();
}

StandeeStatus standee_character_clip_count(const StandeeCharacter* character, int32_t* out) {
  if (!character || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_clip_count: NULL argument");
  *out = static_cast<int32_t>(character->asset.project.clips.size());
  return ok();
}

StandeeStatus standee_character_clip_info(const StandeeCharacter* character, int32_t clip, const char** name,
                                          float* durationS, int32_t* mode) {
  if (!character || !name || !durationS || !mode) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_clip_info: NULL argument");
  }
  const auto& clips = character->asset.project.clips;
  if (clip < 0 || clip >= static_cast<int32_t>(clips.size())) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_clip_info: clip index out of range");
  }
  const standee::Clip& c = clips[static_cast<std::size_t>(clip)];
  *name = c.name.c_str();
  *durationS = static_cast<float>(c.duration);
  *mode = static_cast<int32_t>(c.mode);
  return ok();
}

StandeeStatus standee_character_find_clip(const StandeeCharacter* character, const char* name, int32_t* out) {
  if (!character || !name || !out) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_find_clip: NULL argument");
  }
  const auto& clips = character->asset.project.clips;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    if (clips[i].name == name) {
      *out = static_cast<int32_t>(i);
      return ok();
    }
  }
  return guarded([&] {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT,
                std::string("standee_character_find_clip: no clip named '") + name + "'");
  });
}

namespace {

// The expanded part holding drawing `drawing` of (part, view), or -1 with the failure recorded.
int framePart(const StandeeCharacter* character, int32_t part, int32_t view, int32_t drawing, const char* function) {
  if (part < 0 || part >= static_cast<int32_t>(character->asset.project.parts.size()) || view < 0 ||
      view >= standee::kViewCount || drawing < 0) {
    fail(STANDEE_ERROR_INVALID_ARGUMENT, std::string(function) + ": part, view or drawing out of range");
    return -1;
  }
  return character->asset.drawingLayout.partFor(part, drawing);
}

// Part `index` of the instance's current frame, or null with the failure recorded (not updated
// yet, or out of range).
const standee::PartState* instancePart(const StandeeInstance* instance, int32_t index, const char* function) {
  const auto& parts = instance->rig->frame().parts;
  if (!instance->updated || index < 0 || index >= static_cast<int32_t>(parts.size())) {
    fail(STANDEE_ERROR_INVALID_ARGUMENT, std::string(function) + ": index out of range (call update first)");
    return nullptr;
  }
  return &parts[static_cast<std::size_t>(index)];
}

}  // namespace

StandeeStatus standee_character_drawing_count(const StandeeCharacter* character, int32_t part, int32_t view,
                                              int32_t* out) {
  if (!character || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_drawing_count: NULL argument");
  if (framePart(character, part, view, 0, "standee_character_drawing_count") < 0) return STANDEE_ERROR_INVALID_ARGUMENT;
  *out = character->asset.project.parts[static_cast<std::size_t>(part)].view(standee::viewAt(view)).drawingCount();
  return ok();
}

StandeeStatus standee_character_frame_drawing(const StandeeCharacter* character, int32_t part, int32_t view,
                                              int32_t drawing, StandeeImage* out) {
  if (!character || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_frame_drawing: NULL argument");
  const int shown = framePart(character, part, view, drawing, "standee_character_frame_drawing");
  if (shown < 0) return STANDEE_ERROR_INVALID_ARGUMENT;
  const standee::Image& image = character->asset.drawing(shown, standee::viewAt(view));
  out->width = image.width;
  out->height = image.height;
  out->rgba = image.rgba.empty() ? nullptr : image.rgba.data();
  return ok();
}

StandeeStatus standee_character_frame_atlas_rect(const StandeeCharacter* character, int32_t part, int32_t view,
                                                 int32_t drawing, StandeeAtlasRect* out) {
  if (!character || !out) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_character_frame_atlas_rect: NULL argument");
  }
  const int shown = framePart(character, part, view, drawing, "standee_character_frame_atlas_rect");
  if (shown < 0) return STANDEE_ERROR_INVALID_ARGUMENT;
  const std::size_t slot = standee::partViewSlot(shown, standee::viewAt(view));
  const auto& rects = character->asset.atlas.rects;
  const standee::AtlasRect r = slot < rects.size() ? rects[slot] : standee::AtlasRect{};
  *out = {r.page, r.x, r.y, r.width, r.height};
  return ok();
}

StandeeStatus standee_instance_create(const StandeeCharacter* character, StandeeInstance** out) {
  return guarded([&] {
    if (!character || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_create: NULL argument");
    *out = nullptr;
    auto instance = std::make_unique<StandeeInstance>();
    instance->character = character;
    instance->rig = std::make_unique<standee::CharacterInstance>(character->asset);
    const std::size_t parts = character->asset.project.parts.size();
    instance->layers.resize(parts * 4);  // at most 3 layers per part frame
    instance->layerStart.resize(parts);
    *out = instance.release();
    return ok();
  });
}

void standee_instance_release(StandeeInstance* instance) { delete instance; }

StandeeStatus standee_instance_set_camera(StandeeInstance* instance, float x, float y, float z) {
  if (!instance) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_set_camera: NULL instance");
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_set_camera: not a finite position");
  }
  instance->angles = standee::viewAnglesFrom(x, y, z);
  return ok();
}

StandeeStatus standee_instance_set_angles(StandeeInstance* instance, float azimuthDeg, float elevationDeg) {
  if (!instance) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_set_angles: NULL instance");
  if (!std::isfinite(azimuthDeg) || !std::isfinite(elevationDeg)) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_set_angles: not finite angles");
  }
  instance->angles = {azimuthDeg, elevationDeg};
  return ok();
}

StandeeStatus standee_instance_set_clip(StandeeInstance* instance, int32_t clip) {
  if (!instance) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_set_clip: NULL instance");
  if (clip < -1 || clip >= static_cast<int32_t>(instance->character->asset.project.clips.size())) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_set_clip: clip index out of range (-1: none)");
  }
  instance->clip = clip;
  return ok();
}

StandeeStatus standee_instance_set_clip_time(StandeeInstance* instance, double seconds) {
  if (!instance) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_set_clip_time: NULL instance");
  if (!std::isfinite(seconds))
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_set_clip_time: not a finite time");
  instance->clipTime = seconds;
  return ok();
}

StandeeStatus standee_instance_part_drawing(const StandeeInstance* instance, int32_t index, int32_t* drawing) {
  if (!instance || !drawing)
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_part_drawing: NULL argument");
  const standee::PartState* part = instancePart(instance, index, "standee_instance_part_drawing");
  if (!part) return STANDEE_ERROR_INVALID_ARGUMENT;
  *drawing = part->pose.drawing;
  return ok();
}

StandeeStatus standee_instance_update(StandeeInstance* instance) {
  if (!instance) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_update: NULL instance");
  standee::RigOptions options;
  options.clip = instance->clip;
  options.clipTime = instance->clipTime;
  const standee::CharacterFrame& frame = instance->rig->evaluate(instance->angles, options);
  std::size_t next = 0;
  for (std::size_t i = 0; i < frame.parts.size(); ++i) {
    instance->layerStart[i] = static_cast<int>(next);
    for (const standee::TransitionLayer& l : frame.parts[i].frame->layers) {
      if (next >= instance->layers.size()) break;
      instance->layers[next++] = standee::cLayer(l);
    }
  }
  instance->updated = true;
  return ok();
}

StandeeStatus standee_instance_part_count(const StandeeInstance* instance, int32_t* out) {
  if (!instance || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_part_count: NULL argument");
  *out = instance->updated ? static_cast<int32_t>(instance->rig->frame().parts.size()) : 0;
  return ok();
}

StandeeStatus standee_instance_part(const StandeeInstance* instance, int32_t index, StandeePart* out) {
  if (!instance || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_part: NULL argument");
  const standee::PartState* part = instancePart(instance, index, "standee_instance_part");
  if (!part) return STANDEE_ERROR_INVALID_ARGUMENT;
  *out = standee::cPart(*part, instance->layers.data() + instance->layerStart[static_cast<std::size_t>(index)]);
  return ok();
}

StandeeStatus standee_instance_billboard(const StandeeInstance* instance, float right[3], float up[3]) {
  if (!instance || !right || !up)
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_billboard: NULL argument");
  const standee::BillboardBasis basis = standee::billboardBasis(
      instance->angles.azimuthDeg, instance->character->asset.project.settings.xi * instance->angles.elevationDeg);
  std::copy(basis.right.begin(), basis.right.end(), right);
  std::copy(basis.up.begin(), basis.up.end(), up);
  return ok();
}

StandeeStatus standee_instance_part_billboard(const StandeeInstance* instance, int32_t index, float right[3],
                                              float up[3]) {
  if (!instance || !right || !up)
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_part_billboard: NULL argument");
  const standee::PartState* part = instancePart(instance, index, "standee_instance_part_billboard");
  if (!part) return STANDEE_ERROR_INVALID_ARGUMENT;
  const standee::BillboardBasis basis = standee::billboardBasis(instance->angles.azimuthDeg, part->tiltDeg);
  std::copy(basis.right.begin(), basis.right.end(), right);
  std::copy(basis.up.begin(), basis.up.end(), up);
  return ok();
}

StandeeStatus standee_instance_part_plane(const StandeeInstance* instance, int32_t index, StandeePartPlane* out) {
  if (!instance || !out) return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_part_plane: NULL argument");
  if (out->struct_size < offsetof(StandeePartPlane, shift_y_px) + sizeof(float)) {
    return fail(STANDEE_ERROR_INVALID_ARGUMENT, "standee_instance_part_plane: struct_size is too small");
  }
  const standee::PartState* part = instancePart(instance, index, "standee_instance_part_plane");
  if (!part) return STANDEE_ERROR_INVALID_ARGUMENT;
  const standee::BillboardBasis basis = standee::billboardBasis(instance->angles.azimuthDeg, part->tiltDeg);
  StandeePartPlane plane{};
  plane.struct_size = sizeof plane;
  std::copy(basis.right.begin(), basis.right.end(), plane.right);
  // A drawing from above is longer on its plane than on its canvas (PartState::verticalScale).
  const auto stretch = static_cast<float>(part->verticalScale);
  for (int k = 0; k < 3; ++k) plane.up[k] = basis.up[static_cast<std::size_t>(k)] * stretch;
  plane.shift_x_px = static_cast<float>(part->parallaxPx);
  plane.shift_y_px = static_cast<float>(part->verticalParallaxPx);
  copyFittingFields(out, plane);
  return ok();
}

}  // extern "C"
