// Project JSON v2: reader with JSON-pointer diagnostics and canonical writer.
#include "standee/runtime/project_json.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "standee/runtime/detail/json_reader.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"

namespace standee {
namespace {

using Json = nlohmann::ordered_json;

using json_reader::child;
using json_reader::typeName;

// The project's reads on top of the one JSON reader: points and relative file paths.
class Reader : public json_reader::Reader<Json> {
 public:
  using json_reader::Reader<Json>::Reader;

  // [x, y] with finite numbers.
  Vec2 point(const Json& value, const std::string& path) {
    if (!value.is_array() || value.size() != 2) {
      error(path, "expected [x, y], found " + std::string(typeName(value)));
      return {};
    }
    const double lim = 1e9;
    return {checkNumber(value[0], child(path, std::size_t{0}), 0, -lim, lim),
            checkNumber(value[1], child(path, std::size_t{1}), 0, -lim, lim)};
  }

  Vec2 point(const Json& parent, const std::string& path, std::string_view key, bool required) {
    const Json* value = find(parent, path, key, required);
    return value ? point(*value, child(path, key)) : Vec2{};
  }

  // A file path relative to the project file.
  std::string relativePath(const Json& parent, const std::string& path, std::string_view key, bool required) {
    std::string text = string(parent, path, key, required);
    if (text.empty()) {
      if (required && find(parent, path, key, false)) error(child(path, key), "path is empty");
      return text;
    }
    const std::filesystem::path asPath(text);
    if (asPath.is_absolute() || text.front() == '/' || text.front() == '\\' || (text.size() > 1 && text[1] == ':')) {
      error(child(path, key), "path '" + text + "' must be relative to the project file");
      return {};
    }
    return text;
  }
};

bool validPartName(const std::string& name) {
  if (name.empty()) return false;
  for (unsigned char c : name) {
    if (!(std::isalnum(c) || c == '_' || c == '-' || c == '.')) return false;
  }
  return name != "." && name != "..";
}

void readSettingsInto(Reader& reader, const Json& object, const std::string& path, CharacterSettings& settings) {
  settings.zeta = reader.number(object, path, "zeta", false, settings.zeta, 0, 1e6, true);
  settings.xi = reader.number(object, path, "xi", false, settings.xi, 0, 1);
  settings.thresholdHalfWidthDeg = reader.number(object, path, "thresholdHalfWidthDeg", false,
                                                 settings.thresholdHalfWidthDeg, 0, kMaxZoneHalfWidthDeg, true);
}

void readOverrides(Reader& reader, const Json& object, const std::string& path, PartOverrides& overrides) {
  reader.checkKeys(object, path, {"zeta", "xi", "thresholdHalfWidthDeg"});
  if (object.contains("zeta")) overrides.zeta = reader.number(object, path, "zeta", true, 1, 0, 1e6, true);
  if (object.contains("xi")) overrides.xi = reader.number(object, path, "xi", true, 0, 0, 1);
  if (object.contains("thresholdHalfWidthDeg")) {
    overrides.thresholdHalfWidthDeg =
        reader.number(object, path, "thresholdHalfWidthDeg", true, 8, 0, kMaxZoneHalfWidthDeg, true);
  }
}

// The joint masks of one drawing in `view` and which of them are proposals.
void readJointMasks(Reader& reader, const Json& object, const std::string& path, View view,
                    std::array<std::string, 2>& jointMasks, std::array<bool, 2>& jointMaskProposed) {
  if (const Json* masks = reader.object(object, path, "jointMasks", false)) {
    const std::string masksPath = child(path, "jointMasks");
    for (const auto& item : masks->items()) {
      const auto neighbour = viewFromName(item.key());
      if (!neighbour) {
        reader.error(child(masksPath, item.key()), "'" + item.key() + "' is not a view name");
      } else if (!areNeighbours(view, *neighbour)) {
        reader.error(child(masksPath, item.key()), "'" + item.key() + "' is not a neighbour of '" +
                                                       std::string(viewName(view)) + "' (joint masks face the views " +
                                                       std::string(viewName(previousView(view))) + " and " +
                                                       std::string(viewName(nextView(view))) + ")");
      } else {
        jointMasks[static_cast<std::size_t>(jointSlotToward(view, *neighbour))] =
            reader.relativePath(*masks, masksPath, item.key(), true);
      }
    }
  }
  if (const Json* proposed = reader.array(object, path, "proposedJointMasks", false)) {
    const std::string proposedPath = child(path, "proposedJointMasks");
    for (std::size_t i = 0; i < proposed->size(); ++i) {
      const Json& name = (*proposed)[i];
      const auto neighbour = name.is_string() ? viewFromName(name.get<std::string>()) : std::nullopt;
      if (!neighbour || !areNeighbours(view, *neighbour)) {
        reader.error(child(proposedPath, i), "expected the name of a neighbouring view, found " + name.dump());
        continue;
      }
      const auto slot = static_cast<std::size_t>(jointSlotToward(view, *neighbour));
      if (jointMasks[slot].empty()) {
        reader.error(child(proposedPath, i), "marks the joint mask toward '" + name.get<std::string>() +
                                                 "' as proposed, but there is no such mask in jointMasks");
        continue;
      }
      jointMaskProposed[slot] = true;
    }
  }
}

void readFrames(Reader& reader, const Json& object, const std::string& path, View view, PartView& out) {
  const Json* frames = reader.array(object, path, "frames", false);
  if (!frames) return;
  const std::string framesPath = child(path, "frames");
  if (frames->size() + 1 > static_cast<std::size_t>(limits::kMaxDrawingsPerPartView)) {
    reader.error(framesPath, "more than " + std::to_string(limits::kMaxDrawingsPerPartView) + " drawings");
    return;
  }
  out.frames.resize(frames->size());
  for (std::size_t i = 0; i < frames->size(); ++i) {
    const Json& frame = (*frames)[i];
    const std::string framePath = child(framesPath, i);
    if (!frame.is_object()) {
      reader.error(framePath, std::string("expected an object, found ") + typeName(frame));
      continue;
    }
    reader.checkKeys(frame, framePath, {"drawing", "placement", "jointMasks", "proposedJointMasks"});
    DrawingFrame& d = out.frames[i];
    d.drawing = reader.relativePath(frame, framePath, "drawing", true);
    d.placement = reader.point(frame, framePath, "placement", true);
    readJointMasks(reader, frame, framePath, view, d.jointMasks, d.jointMaskProposed);
  }
}

void readPartView(Reader& reader, const Json& object, const std::string& path, View view, PartView& out) {
  out.absent = reader.boolean(object, path, "absent", false);
  if (out.absent) {
    reader.checkKeys(object, path, {"absent"});
    return;
  }
  reader.checkKeys(object, path,
                   {"absent", "drawing", "placement", "jointMasks", "proposedJointMasks", "lambda", "lambdaOverride",
                    "drawOrder", "drawOrderOverride", "frames"});
  out.drawing = reader.relativePath(object, path, "drawing", true);
  out.placement = reader.point(object, path, "placement", true);
  readJointMasks(reader, object, path, view, out.jointMasks, out.jointMaskProposed);
  readFrames(reader, object, path, view, out);
  out.lambda = reader.number(object, path, "lambda", false, 0, -1e6, 1e6);
  out.lambdaOverride = reader.boolean(object, path, "lambdaOverride", false);
  out.drawOrder = static_cast<int>(reader.integer(object, path, "drawOrder", false, 0, -1000000, 1000000));
  out.drawOrderOverride = reader.boolean(object, path, "drawOrderOverride", false);
}

void readPin(Reader& reader, const Json& object, const std::string& path, Pin& pin) {
  if (!object.is_object()) {
    reader.error(path, std::string("expected an object, found ") + typeName(object));
    return;
  }
  reader.checkKeys(object, path, {"views", "points"});
  const Json* views = reader.array(object, path, "views", true);
  if (views) {
    const std::string viewsPath = child(path, "views");
    if (views->size() != 2) {
      reader.error(viewsPath, "expected two view names");
    } else {
      for (std::size_t i = 0; i < 2; ++i) {
        const Json& name = (*views)[i];
        const auto view = name.is_string() ? viewFromName(name.get<std::string>()) : std::nullopt;
        if (!view) {
          reader.error(child(viewsPath, i), "expected a view name, found " + name.dump());
        } else {
          pin.views[i] = *view;
        }
      }
      if (!areNeighbours(pin.views[0], pin.views[1])) {
        reader.error(viewsPath, "pins join neighbouring views; " + std::string(viewName(pin.views[0])) + " and " +
                                    std::string(viewName(pin.views[1])) + " are not neighbours");
      }
    }
  }
  const Json* points = reader.array(object, path, "points", true);
  if (points) {
    const std::string pointsPath = child(path, "points");
    if (points->size() != 2) {
      reader.error(pointsPath, "expected two points [[x, y], [x, y]]");
    } else {
      for (std::size_t i = 0; i < 2; ++i) pin.points[i] = reader.point((*points)[i], child(pointsPath, i));
    }
  }
}

void readPart(Reader& reader, const Json& object, const std::string& path, Part& part) {
  if (!object.is_object()) {
    reader.error(path, std::string("expected an object, found ") + typeName(object));
    return;
  }
  reader.checkKeys(object, path, {"name", "views", "ring", "overrides", "pins"});
  part.name = reader.string(object, path, "name", true);
  if (object.contains("name") && !validPartName(part.name)) {
    reader.error(child(path, "name"),
                 "part name '" + part.name + "' must be non-empty and use only letters, digits, '_', '-' and '.'");
  }
  if (const Json* overrides = reader.object(object, path, "overrides", false)) {
    readOverrides(reader, *overrides, child(path, "overrides"), part.overrides);
  }
  if (const Json* views = reader.object(object, path, "views", true)) {
    const std::string viewsPath = child(path, "views");
    for (const auto& item : views->items()) {
      if (!viewFromName(item.key())) {
        reader.error(child(viewsPath, item.key()),
                     "'" + item.key() +
                         "' is not a view name (expected one of front, "
                         "front_right, right, rear_right, rear, rear_left, left, front_left)");
      }
    }
    for (View view : kAllViews) {
      const std::string name(viewName(view));
      const Json* viewObject = reader.object(*views, viewsPath, name, false);
      if (!views->contains(name)) {
        reader.error(child(viewsPath, name), "missing view '" + name +
                                                 "' (mark it {\"absent\": true} if the part is "
                                                 "hidden in that view)");
      } else if (viewObject) {
        readPartView(reader, *viewObject, child(viewsPath, name), view, part.view(view));
      }
    }
  }
  if (const Json* ring = reader.object(object, path, "ring", false)) {
    // The views drawn from above; a view left out shows its level drawing from above too.
    const std::string ringPath = child(path, "ring");
    for (const auto& item : ring->items()) {
      const auto view = viewFromName(item.key());
      if (!view) {
        reader.error(child(ringPath, item.key()), "'" + item.key() + "' is not a view name");
        continue;
      }
      const std::string viewPath = child(ringPath, item.key());
      if (!item.value().is_object()) {
        reader.error(viewPath, std::string("expected an object, found ") + typeName(item.value()));
        continue;
      }
      PartView above;
      readPartView(reader, item.value(), viewPath, *view, above);
      if (!above.frames.empty()) reader.error(child(viewPath, "frames"), "a view from above has no drawing frames");
      part.ring[static_cast<std::size_t>(viewIndex(*view))] = std::move(above);
    }
  }
  if (const Json* pins = reader.array(object, path, "pins", false)) {
    if (pins->size() > static_cast<std::size_t>(limits::kMaxPinsPerPart)) {
      reader.error(child(path, "pins"), "more than " + std::to_string(limits::kMaxPinsPerPart) + " pins");
    } else {
      part.pins.resize(pins->size());
      for (std::size_t i = 0; i < pins->size(); ++i)
        readPin(reader, (*pins)[i], child(child(path, "pins"), i), part.pins[i]);
    }
  }
}

// [SECTION] Clips ---------------------------------------------------------------------------------

void readKeys(Reader& reader, const Json& keys, const std::string& path, Channel channel, double duration,
              std::vector<Key>& out) {
  if (!keys.is_array()) {
    reader.error(path, std::string("expected an array of keys [time, value] or [time, value, \"step\"|\"linear\"|"
                                   "\"smooth\"], found ") +
                           typeName(keys));
    return;
  }
  if (keys.size() > static_cast<std::size_t>(limits::kMaxKeysPerChannel)) {
    reader.error(path, "more than " + std::to_string(limits::kMaxKeysPerChannel) + " keys");
    return;
  }
  const auto [lo, hi] = channelValueRange(channel);
  out.reserve(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const Json& k = keys[i];
    const std::string keyPath = child(path, i);
    if (!k.is_array() || k.size() < 2 || k.size() > 3) {
      reader.error(keyPath, "expected a key [time, value] or [time, value, interpolation], found " + k.dump());
      continue;
    }
    Key key;
    const std::size_t errorsBefore = reader.diagnostics.errors.size();
    key.time = reader.checkNumber(k[0], child(keyPath, std::size_t{0}), 0, 0, duration);
    const bool timeValid = reader.diagnostics.errors.size() == errorsBefore;
    key.value = reader.checkNumber(k[1], child(keyPath, std::size_t{1}), channelRestValue(channel), lo, hi);
    key.interpolation = channel == Channel::Drawing ? KeyInterpolation::Step : KeyInterpolation::Linear;
    if (channel == Channel::Drawing && k[1].is_number() && !k[1].is_number_integer()) {
      reader.error(child(keyPath, std::size_t{1}), "a drawing index is a whole number, found " + k[1].dump());
    }
    if (k.size() == 3) {
      const auto interpolation = k[2].is_string() ? keyInterpolationFromName(k[2].get<std::string>()) : std::nullopt;
      if (!interpolation) {
        reader.error(child(keyPath, std::size_t{2}),
                     "expected \"step\", \"linear\" or \"smooth\", found " + k[2].dump());
      } else if (channel == Channel::Drawing && *interpolation != KeyInterpolation::Step) {
        reader.error(child(keyPath, std::size_t{2}),
                     "drawing indices step from key to key; they cannot be " + k[2].get<std::string>());
      } else {
        key.interpolation = *interpolation;
      }
    }
    if (timeValid && !out.empty() && !(key.time > out.back().time)) {
      reader.error(child(keyPath, std::size_t{0}), "key times must increase (this key is not after the one before)");
    }
    out.push_back(key);
  }
}

void readViewTrack(Reader& reader, const Json& object, const std::string& path, double duration, ViewTrack& track) {
  if (!object.is_object()) {
    reader.error(path, std::string("expected an object, found ") + typeName(object));
    return;
  }
  reader.checkKeys(object, path, {"pivot", "sameAs", "mirrored", "channels"});
  if (object.contains("pivot")) {
    const Vec2 pivot = reader.point(object, path, "pivot", true);
    track.pivotX = pivot.x;
    track.pivotY = pivot.y;
  }
  if (object.contains("sameAs")) {
    const std::string name = reader.string(object, path, "sameAs", true);
    track.sharedFrom = viewFromName(name);
    if (!track.sharedFrom) reader.error(child(path, "sameAs"), "'" + name + "' is not a view name");
  }
  track.mirrored = reader.boolean(object, path, "mirrored", false);
  if (track.mirrored && !object.contains("sameAs")) {
    reader.error(child(path, "mirrored"), "mirrored applies to a shared track; add \"sameAs\": VIEW");
  }
  if (const Json* channels = reader.object(object, path, "channels", false)) {
    const std::string channelsPath = child(path, "channels");
    if (object.contains("sameAs") && !channels->empty()) {
      reader.error(channelsPath, "a track that is the same as another view's has no channels of its own");
    }
    for (const auto& item : channels->items()) {
      const auto channel = channelFromName(item.key());
      if (!channel) {
        reader.error(child(channelsPath, item.key()),
                     "'" + item.key() + "' is not a channel (x, y, rotation, scaleX, scaleY, opacity, drawing)");
        continue;
      }
      readKeys(reader, item.value(), child(channelsPath, item.key()), *channel, duration, track.keys(*channel));
    }
  }
}

void readClip(Reader& reader, const Json& object, const std::string& path, const Project& project, Clip& clip) {
  if (!object.is_object()) {
    reader.error(path, std::string("expected an object, found ") + typeName(object));
    return;
  }
  reader.checkKeys(object, path, {"name", "duration", "frameRate", "mode", "tracks"});
  clip.name = reader.string(object, path, "name", true);
  if (object.contains("name") && !validPartName(clip.name)) {
    reader.error(child(path, "name"),
                 "clip name '" + clip.name + "' must be non-empty and use only letters, digits, '_', '-' and '.'");
  }
  clip.duration = reader.number(object, path, "duration", true, 1, 0, 1e6, true);
  clip.frameRate = reader.number(object, path, "frameRate", false, 0, 0, 1000);
  if (object.contains("mode")) {
    const std::string mode = reader.string(object, path, "mode", true);
    if (auto m = clipModeFromName(mode)) {
      clip.mode = *m;
    } else {
      reader.error(child(path, "mode"), "'" + mode + "' is not a clip mode (loop, ping_pong, once)");
    }
  }
  const Json* tracks = reader.array(object, path, "tracks", false);
  if (!tracks) return;
  const std::string tracksPath = child(path, "tracks");
  if (tracks->size() > static_cast<std::size_t>(limits::kMaxParts)) {
    reader.error(tracksPath, "more than " + std::to_string(limits::kMaxParts) + " parts");
    return;
  }
  clip.parts.resize(tracks->size());
  std::set<std::string> seen;
  for (std::size_t i = 0; i < tracks->size(); ++i) {
    const Json& entry = (*tracks)[i];
    const std::string entryPath = child(tracksPath, i);
    PartTracks& part = clip.parts[i];
    if (!entry.is_object()) {
      reader.error(entryPath, std::string("expected an object, found ") + typeName(entry));
      continue;
    }
    reader.checkKeys(entry, entryPath, {"part", "views"});
    part.part = reader.string(entry, entryPath, "part", true);
    const Part* target = project.findPart(part.part);
    if (entry.contains("part") && !target) {
      reader.error(child(entryPath, "part"), "no part is named '" + part.part + "'");
    }
    if (!part.part.empty() && !seen.insert(part.part).second) {
      reader.error(child(entryPath, "part"), "a second track set for part '" + part.part + "' in this clip");
    }
    const Json* views = reader.object(entry, entryPath, "views", true);
    if (!views) continue;
    const std::string viewsPath = child(entryPath, "views");
    for (const auto& item : views->items()) {
      const auto view = viewFromName(item.key());
      if (!view) {
        reader.error(child(viewsPath, item.key()), "'" + item.key() + "' is not a view name");
        continue;
      }
      readViewTrack(reader, item.value(), child(viewsPath, item.key()), clip.duration, part.view(*view));
    }
    // Sharing is one level deep, and drawing keys name drawings the view has.
    for (View view : kAllViews) {
      const ViewTrack& track = part.view(view);
      const std::string trackPath = child(viewsPath, viewName(view));
      if (track.sharedFrom) {
        if (*track.sharedFrom == view) {
          reader.error(child(trackPath, "sameAs"), "a view's track cannot be the same as itself");
        } else if (part.view(*track.sharedFrom).sharedFrom) {
          reader.error(child(trackPath, "sameAs"), "'" + std::string(viewName(*track.sharedFrom)) +
                                                       "' shares another view's track itself; name that view instead");
        }
      }
      if (!target) continue;
      const int drawings = target->view(view).drawingCount();
      const ViewTrack& keyed = track.sharedFrom ? part.view(*track.sharedFrom) : track;
      for (const Key& key : keyed.keys(Channel::Drawing)) {
        if (key.value >= drawings && !track.sharedFrom) {
          reader.error(child(child(trackPath, "channels"), "drawing"),
                       "drawing " + std::to_string(static_cast<int>(key.value)) + " at " + std::to_string(key.time) +
                           " s, but part '" + part.part + "' has " + std::to_string(drawings) + " drawing" +
                           (drawings == 1 ? "" : "s") + " in view '" + std::string(viewName(view)) + "'");
          break;
        }
      }
    }
  }
}

void readProject(Reader& reader, const Json& root, Project& project) {
  reader.checkKeys(root, "", {"format", "character", "parts", "clips"});
  if (const Json* character = reader.object(root, "", "character", true)) {
    const std::string path = "/character";
    reader.checkKeys(*character, path,
                     {"name", "canvas", "anchor", "pixelsPerUnit", "depthUnitPx", "lambdaZeroPart", "zeta", "xi",
                      "thresholdHalfWidthDeg", "verticalParallax", "ring"});
    project.name = reader.string(*character, path, "name", true);
    if (const Json* canvas = reader.object(*character, path, "canvas", true)) {
      const std::string canvasPath = path + "/canvas";
      reader.checkKeys(*canvas, canvasPath, {"width", "height"});
      project.canvasWidth =
          static_cast<int>(reader.integer(*canvas, canvasPath, "width", true, 0, 1, limits::kMaxCanvasSide));
      project.canvasHeight =
          static_cast<int>(reader.integer(*canvas, canvasPath, "height", true, 0, 1, limits::kMaxCanvasSide));
    }
    project.anchor = reader.point(*character, path, "anchor", true);
    project.pixelsPerUnit = reader.number(*character, path, "pixelsPerUnit", true, 100, 0, 1e6, true);
    project.depthUnitPx = reader.number(*character, path, "depthUnitPx", false, project.depthUnitPx, 0, 1e6);
    if (character->contains("lambdaZeroPart"))
      project.lambdaZeroPart = reader.string(*character, path, "lambdaZeroPart", true);
    readSettingsInto(reader, *character, path, project.settings);
    project.settings.verticalParallax = reader.boolean(*character, path, "verticalParallax", true);
    if (const Json* ring = reader.object(*character, path, "ring", false)) {
      const std::string ringPath = path + "/ring";
      reader.checkKeys(*ring, ringPath, {"elevationDeg", "zoneHalfWidthDeg"});
      CharacterSettings& s = project.settings;
      s.ringElevationDeg = reader.number(*ring, ringPath, "elevationDeg", true, s.ringElevationDeg, 1, 80);
      s.ringZoneHalfWidthDeg =
          reader.number(*ring, ringPath, "zoneHalfWidthDeg", false, s.ringZoneHalfWidthDeg, 0.5, 40, true);
      if (s.ringZoneHalfWidthDeg > 0.5 * s.ringElevationDeg) {
        reader.error(ringPath + "/zoneHalfWidthDeg", "the zone (half-width " + Json(s.ringZoneHalfWidthDeg).dump() +
                                                         "°) must fit between the level views and the ring at " +
                                                         Json(s.ringElevationDeg).dump() + "°: at most half of it");
      }
    }
  }
  if (const Json* parts = reader.array(root, "", "parts", true)) {
    if (parts->size() > static_cast<std::size_t>(limits::kMaxParts)) {
      reader.error("/parts", "more than " + std::to_string(limits::kMaxParts) + " parts");
      return;
    }
    project.parts.resize(parts->size());
    std::set<std::string> names;
    for (std::size_t i = 0; i < parts->size(); ++i) {
      const std::string path = child(std::string("/parts"), i);
      readPart(reader, (*parts)[i], path, project.parts[i]);
      const std::string& name = project.parts[i].name;
      if (!name.empty() && !names.insert(name).second)
        reader.error(path + "/name", "duplicate part name '" + name + "'");
    }
    if (!project.lambdaZeroPart.empty() && !names.contains(project.lambdaZeroPart))
      reader.error("/character/lambdaZeroPart", "no part is named '" + project.lambdaZeroPart + "'");
    int frameParts = 0;
    for (const Part& part : project.parts) {
      int count = 1;
      for (const PartView& view : part.views) count = std::max(count, view.drawingCount());
      frameParts += count - 1;
    }
    if (frameParts > limits::kMaxFrameParts) {
      reader.error("/parts", "more than " + std::to_string(limits::kMaxFrameParts) +
                                 " drawing frames in all (counting, per part, its most in any view)");
    }
  }
  if (const Json* clips = reader.array(root, "", "clips", false)) {
    if (clips->size() > static_cast<std::size_t>(limits::kMaxClips)) {
      reader.error("/clips", "more than " + std::to_string(limits::kMaxClips) + " clips");
      return;
    }
    project.clips.resize(clips->size());
    std::set<std::string> names;
    for (std::size_t i = 0; i < clips->size(); ++i) {
      const std::string path = child(std::string("/clips"), i);
      readClip(reader, (*clips)[i], path, project, project.clips[i]);
      const std::string& name = project.clips[i].name;
      if (!name.empty() && !names.insert(name).second)
        reader.error(path + "/name", "duplicate clip name '" + name + "'");
    }
  }
}

Json pointJson(const Vec2& p) { return Json::array({p.x, p.y}); }

// Joint masks in fixed order: toward the previous view, then toward the next.
Json masksJson(View view, const std::array<std::string, 2>& masks) {
  Json out = Json::object();
  if (!masks[0].empty()) out[std::string(viewName(previousView(view)))] = masks[0];
  if (!masks[1].empty()) out[std::string(viewName(nextView(view)))] = masks[1];
  return out;
}

Json proposedJson(View view, const std::array<bool, 2>& proposed) {
  Json out = Json::array();
  if (proposed[0]) out.push_back(viewName(previousView(view)));
  if (proposed[1]) out.push_back(viewName(nextView(view)));
  return out;
}

// One view of a part, level or from above.
Json partViewJson(View view, const PartView& pv) {
  Json v;
  if (pv.absent) {
    v["absent"] = true;
  } else {
    v["drawing"] = pv.drawing;
    v["placement"] = pointJson(pv.placement);
    if (Json masks = masksJson(view, pv.jointMasks); !masks.empty()) v["jointMasks"] = std::move(masks);
    if (Json proposed = proposedJson(view, pv.jointMaskProposed); !proposed.empty())
      v["proposedJointMasks"] = std::move(proposed);
    v["lambda"] = pv.lambda;
    if (pv.lambdaOverride) v["lambdaOverride"] = true;
    v["drawOrder"] = pv.drawOrder;
    if (pv.drawOrderOverride) v["drawOrderOverride"] = true;
    if (!pv.frames.empty()) {
      Json frames = Json::array();
      for (const DrawingFrame& d : pv.frames) {
        Json f;
        f["drawing"] = d.drawing;
        f["placement"] = pointJson(d.placement);
        if (Json masks = masksJson(view, d.jointMasks); !masks.empty()) f["jointMasks"] = std::move(masks);
        if (Json proposed = proposedJson(view, d.jointMaskProposed); !proposed.empty())
          f["proposedJointMasks"] = std::move(proposed);
        frames.push_back(std::move(f));
      }
      v["frames"] = std::move(frames);
    }
  }
  return v;
}

Json clipJson(const Clip& clip) {
  Json out;
  out["name"] = clip.name;
  out["duration"] = clip.duration;
  if (clip.frameRate > 0) out["frameRate"] = clip.frameRate;
  out["mode"] = std::string(clipModeName(clip.mode));
  Json tracks = Json::array();
  for (const PartTracks& part : clip.parts) {
    Json views = Json::object();
    for (View view : kAllViews) {
      const ViewTrack& track = part.view(view);
      if (track.empty() && track.pivotX == 0 && track.pivotY == 0) continue;
      Json t;
      t["pivot"] = Json::array({track.pivotX, track.pivotY});
      if (track.sharedFrom) {
        t["sameAs"] = std::string(viewName(*track.sharedFrom));
        if (track.mirrored) t["mirrored"] = true;
      } else {
        Json channels = Json::object();
        for (Channel c : kAllChannels) {
          const std::vector<Key>& keys = track.keys(c);
          if (keys.empty()) continue;
          Json list = Json::array();
          for (const Key& key : keys) {
            Json k =
                Json::array({key.time, c == Channel::Drawing ? Json(static_cast<int>(key.value)) : Json(key.value)});
            if (c != Channel::Drawing && key.interpolation != KeyInterpolation::Linear) {
              k.push_back(std::string(keyInterpolationName(key.interpolation)));
            }
            list.push_back(std::move(k));
          }
          channels[std::string(channelName(c))] = std::move(list);
        }
        if (!channels.empty()) t["channels"] = std::move(channels);
      }
      views[std::string(viewName(view))] = std::move(t);
    }
    tracks.push_back({{"part", part.part}, {"views", std::move(views)}});
  }
  out["tracks"] = std::move(tracks);
  return out;
}

}  // namespace

namespace {

// Version 2 only adds optional fields (clips, drawing frames): a version 1 document is a version 2
// document as it is.
Status migrateV1ToV2(nlohmann::ordered_json&) { return Done{}; }
// Version 3 only adds the optional `verticalParallax` (on when absent).
Status migrateV2ToV3(nlohmann::ordered_json&) { return Done{}; }

// Version 4 only adds the optional elevation ring (character "ring", part "ring").
Status migrateV3ToV4(nlohmann::ordered_json&) { return Done{}; }

constexpr MigrationStep kMigrations[] = {{1, &migrateV1ToV2}, {2, &migrateV2ToV3}, {3, &migrateV3ToV4}};

}  // namespace

std::span<const MigrationStep> projectMigrations() { return kMigrations; }

int projectFormatVersionFor(const Project& project) {
  if (project.hasRing()) return 4;
  if (!project.settings.verticalParallax) return 3;
  return project.animated() ? 2 : 1;
}

Status migrateDocument(nlohmann::ordered_json& document, int fromVersion, int toVersion,
                       std::span<const MigrationStep> steps, std::string_view fileName) {
  for (int version = fromVersion; version < toVersion; ++version) {
    const MigrationStep* step = nullptr;
    for (const MigrationStep& candidate : steps) {
      if (candidate.fromVersion == version) step = &candidate;
    }
    if (!step || !step->apply) {
      return Error{
          std::string(fileName), "/format/version",
          "no migration from format version " + std::to_string(version) + " to " + std::to_string(version + 1)};
    }
    Status result = step->apply(document);
    if (!result) return result.error();
    document["format"]["version"] = version + 1;
  }
  return Done{};
}

ProjectDiagnostics parseProjectDiagnostics(std::string_view jsonText, std::string_view fileName, Project* out) {
  Reader reader{std::string(fileName)};
  auto parsed = json_reader::parse<Json>(jsonText, reader.file());
  if (!parsed) {
    reader.diagnostics.errors.push_back(parsed.error());
    return reader.diagnostics;
  }
  Json& root = *parsed;
  const auto found = reader.formatVersion(root, kProjectFormatName, kProjectFormatVersion);
  if (!found) return reader.diagnostics;
  const long long version = *found;
  if (version < kProjectFormatVersion) {
    Status migrated =
        migrateDocument(root, static_cast<int>(version), kProjectFormatVersion, projectMigrations(), fileName);
    if (!migrated) {
      reader.diagnostics.errors.push_back(migrated.error());
      return reader.diagnostics;
    }
  }
  Project project;
  try {
    readProject(reader, root, project);
  } catch (const std::exception& e) {  // nlohmann type errors we did not anticipate
    reader.error("", std::string("unexpected content: ") + e.what());
  }
  if (reader.diagnostics.ok() && out) *out = std::move(project);
  return reader.diagnostics;
}

Expected<LoadedProject> parseProject(std::string_view jsonText, std::string_view fileName) {
  LoadedProject loaded;
  ProjectDiagnostics diagnostics = parseProjectDiagnostics(jsonText, fileName, &loaded.project);
  if (!diagnostics.ok()) return diagnostics.errors.front();
  loaded.warnings = std::move(diagnostics.warnings);
  return loaded;
}

Expected<LoadedProject> loadProject(const std::filesystem::path& path) {
  auto text = readFileText(path, limits::kMaxJsonFileBytes);
  if (!text) return text.error();
  return parseProject(*text, displayPath(path));
}

std::string projectToJson(const Project& project) {
  Json root;
  // The oldest version that holds everything the project uses (docs/format.md).
  root["format"] = {{"name", kProjectFormatName}, {"version", projectFormatVersionFor(project)}};
  Json character;
  character["name"] = project.name;
  character["canvas"] = {{"width", project.canvasWidth}, {"height", project.canvasHeight}};
  character["anchor"] = pointJson(project.anchor);
  character["pixelsPerUnit"] = project.pixelsPerUnit;
  character["depthUnitPx"] = project.depthUnitPx;
  if (!project.lambdaZeroPart.empty()) character["lambdaZeroPart"] = project.lambdaZeroPart;
  character["zeta"] = project.settings.zeta;
  character["xi"] = project.settings.xi;
  character["thresholdHalfWidthDeg"] = project.settings.thresholdHalfWidthDeg;
  if (!project.settings.verticalParallax) character["verticalParallax"] = false;
  if (project.hasRing()) {
    character["ring"] = {{"elevationDeg", project.settings.ringElevationDeg},
                         {"zoneHalfWidthDeg", project.settings.ringZoneHalfWidthDeg}};
  }
  root["character"] = std::move(character);
  Json parts = Json::array();
  for (const Part& part : project.parts) {
    Json partJson;
    partJson["name"] = part.name;
    Json overrides = Json::object();
    if (part.overrides.zeta) overrides["zeta"] = *part.overrides.zeta;
    if (part.overrides.xi) overrides["xi"] = *part.overrides.xi;
    if (part.overrides.thresholdHalfWidthDeg)
      overrides["thresholdHalfWidthDeg"] = *part.overrides.thresholdHalfWidthDeg;
    if (!overrides.empty()) partJson["overrides"] = std::move(overrides);
    Json views = Json::object();
    for (View view : kAllViews) {
      Json v = partViewJson(view, part.view(view));
      views[std::string(viewName(view))] = std::move(v);
    }
    partJson["views"] = std::move(views);
    if (part.hasRing()) {
      Json ring = Json::object();
      for (View view : kAllViews) {
        if (const auto& above = part.ring[static_cast<std::size_t>(viewIndex(view))])
          ring[std::string(viewName(view))] = partViewJson(view, *above);
      }
      partJson["ring"] = std::move(ring);
    }
    if (!part.pins.empty()) {
      Json pins = Json::array();
      for (const Pin& pin : part.pins) {
        pins.push_back({{"views", {viewName(pin.views[0]), viewName(pin.views[1])}},
                        {"points", {pointJson(pin.points[0]), pointJson(pin.points[1])}}});
      }
      partJson["pins"] = std::move(pins);
    }
    parts.push_back(std::move(partJson));
  }
  root["parts"] = std::move(parts);
  if (!project.clips.empty()) {
    Json clips = Json::array();
    for (const Clip& clip : project.clips) clips.push_back(clipJson(clip));
    root["clips"] = std::move(clips);
  }
  return root.dump(2) + "\n";
}

}  // namespace standee
