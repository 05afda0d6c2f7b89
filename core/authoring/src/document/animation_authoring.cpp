#include "standee/authoring/document/animation_authoring.h"

#include <algorithm>
#include <cmath>

#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/project_json.h"

namespace standee::authoring {

namespace {

constexpr double kTimeEpsilon = 1e-9;
constexpr int kMaskSearchRadiusPx = 8;

Part* findPart(Project& project, std::string_view name) {
  for (Part& part : project.parts) {
    if (part.name == name) return &part;
  }
  return nullptr;
}

// Writes `image` as <folder>/<hash>.png under the project and returns the path relative to it.
Expected<std::string> writeContentNamed(const std::filesystem::path& projectFile, const std::string& folder,
                                        const Image& image) {
  const std::vector<std::uint8_t> png = encodePng(image);
  ContentHash h;
  h.add(png.data(), png.size());
  const std::string relative = folder + "/" + h.hex() + ".png";
  const std::filesystem::path path = projectFile.parent_path() / relative;
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return relative;  // same name, same bytes
  std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) return Error{displayPath(path.parent_path()), "", "cannot create the folder: " + ec.message()};
  if (Status s = writeFileAtomic(path, png); !s) return s.error();
  return relative;
}

bool samePixels(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

bool maskSet(const Image& mask, int x, int y) {
  return x >= 0 && y >= 0 && x < mask.width && y < mask.height && mask.alpha(x, y) >= kMaskAlphaThreshold;
}

}  // namespace

Image refitFrameMask(const Image& drawing0, Vec2 placement0, const Image& mask0, const Image& frame, Vec2 placement) {
  Image out(frame.width, frame.height);
  const int dx = static_cast<int>(std::lround(placement.x - placement0.x));
  const int dy = static_cast<int>(std::lround(placement.y - placement0.y));
  auto opaque0 = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < drawing0.width && y < drawing0.height && drawing0.alpha(x, y) > 0;
  };
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      if (frame.alpha(x, y) == 0) continue;
      const int x0 = x + dx, y0 = y + dy;
      bool set = false;
      if (opaque0(x0, y0)) {
        set = maskSet(mask0, x0, y0);
      } else {
        // Outside drawing 0's silhouette: the nearest opaque drawing-0 pixel decides.
        int best = kMaskSearchRadiusPx * kMaskSearchRadiusPx + 1;
        for (int oy = -kMaskSearchRadiusPx; oy <= kMaskSearchRadiusPx; ++oy) {
          for (int ox = -kMaskSearchRadiusPx; ox <= kMaskSearchRadiusPx; ++ox) {
            const int d = ox * ox + oy * oy;
            if (d < best && opaque0(x0 + ox, y0 + oy)) {
              best = d;
              set = maskSet(mask0, x0 + ox, y0 + oy);
            }
          }
        }
      }
      if (set) {
        std::uint8_t* p = out.pixel(x, y);
        p[0] = 255;
        p[3] = 255;
      }
    }
  }
  return out;
}

namespace {

bool validName(std::string_view name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-' || c == '.'; });
}

}  // namespace

Status setPartViewDrawings(Project& project, const std::filesystem::path& projectFile, std::string_view partName,
                           View view, const std::vector<FrameImage>& drawings) {
  Part* part = findPart(project, partName);
  const std::string where = std::string(partName) + "/" + std::string(viewName(view));
  if (!part) return Error{displayPath(projectFile), where, "no part is named '" + std::string(partName) + "'"};
  if (drawings.empty()) return Error{displayPath(projectFile), where, "no drawings given"};
  if (drawings.size() > static_cast<std::size_t>(limits::kMaxDrawingsPerPartView)) {
    return Error{displayPath(projectFile), where,
                 std::to_string(drawings.size()) + " drawings; at most " +
                     std::to_string(limits::kMaxDrawingsPerPartView) + " per part view"};
  }
  for (std::size_t k = 0; k < drawings.size(); ++k) {
    const Image& image = drawings[k].image;
    if (image.width <= 0 || image.height <= 0 || image.width > limits::kMaxImageSide ||
        image.height > limits::kMaxImageSide) {
      return Error{
          displayPath(projectFile), where + " drawing " + std::to_string(k),
          "an empty or oversized image (" + std::to_string(image.width) + "x" + std::to_string(image.height) + ")"};
    }
  }
  PartView& pv = part->view(view);
  const std::string folder = "frames/" + part->name + "/" + std::string(viewName(view));
  // The drawings as they are now, to keep what does not change.
  std::vector<DrawingFrame> current;
  if (!pv.absent) {
    current.push_back({pv.drawing, pv.placement, pv.jointMasks, pv.jointMaskProposed});
    current.insert(current.end(), pv.frames.begin(), pv.frames.end());
  }
  std::vector<DrawingFrame> next(drawings.size());
  for (std::size_t k = 0; k < drawings.size(); ++k) {
    if (k < current.size() && current[k].placement == drawings[k].placement) {
      auto existing = loadPng(projectFile.parent_path() / current[k].drawing);
      if (existing && samePixels(*existing, drawings[k].image)) {
        next[k] = current[k];
        continue;
      }
    }
    auto written = writeContentNamed(projectFile, folder, drawings[k].image);
    if (!written) return written.error();
    next[k].drawing = *written;
    next[k].placement = drawings[k].placement;
  }
  pv.absent = false;
  pv.drawing = next[0].drawing;
  pv.placement = next[0].placement;
  pv.jointMasks = next[0].jointMasks;
  pv.jointMaskProposed = next[0].jointMaskProposed;
  pv.frames.assign(next.begin() + 1, next.end());
  return Done{};
}

Expected<int> propagateFrameMasks(Project& project, const std::filesystem::path& projectFile, std::string_view partName,
                                  View view) {
  Part* part = findPart(project, partName);
  const std::string where = std::string(partName) + "/" + std::string(viewName(view));
  if (!part) return Error{displayPath(projectFile), where, "no part is named '" + std::string(partName) + "'"};
  PartView& pv = part->view(view);
  if (pv.absent || pv.frames.empty()) return 0;
  const std::filesystem::path folder = projectFile.parent_path();
  auto drawing0 = loadPng(folder / pv.drawing);
  if (!drawing0) return drawing0.error();
  int proposed = 0;
  for (int slot = 0; slot < 2; ++slot) {
    if (pv.jointMasks[static_cast<std::size_t>(slot)].empty()) continue;
    auto mask0 = loadPng(folder / pv.jointMasks[static_cast<std::size_t>(slot)]);
    if (!mask0) return mask0.error();
    if (mask0->width != drawing0->width || mask0->height != drawing0->height) {
      return Error{displayPath(folder / pv.jointMasks[static_cast<std::size_t>(slot)]), where,
                   "the joint mask is not the size of its drawing"};
    }
    const View toward = slot == 0 ? previousView(view) : nextView(view);
    for (std::size_t f = 0; f < pv.frames.size(); ++f) {
      if (pv.jointMaskPainted(static_cast<int>(f) + 1, slot)) continue;  // the artist's
      DrawingFrame& frame = pv.frames[f];
      const auto s = static_cast<std::size_t>(slot);
      auto image = loadPng(folder / frame.drawing);
      if (!image) return image.error();
      const Image mask = refitFrameMask(*drawing0, pv.placement, *mask0, *image, frame.placement);
      auto written = writeContentNamed(
          projectFile,
          "frames/" + part->name + "/" + std::string(viewName(view)) + "/joint-" + std::string(viewName(toward)), mask);
      if (!written) return written.error();
      frame.jointMasks[s] = *written;
      frame.jointMaskProposed[s] = true;
      ++proposed;
    }
  }
  return proposed;
}

Expected<Clip*> addClip(Project& project, std::string_view name, double duration, ClipMode mode) {
  if (!validName(name)) {
    return Error{"", "/clips", "clip name '" + std::string(name) + "' must use only letters, digits, '_', '-' and '.'"};
  }
  for (Clip& clip : project.clips) {
    if (clip.name == name) return &clip;
  }
  if (!(duration > 0) || !std::isfinite(duration)) {
    return Error{"", "/clips", "clip '" + std::string(name) + "': the duration must be a positive number of seconds"};
  }
  if (project.clips.size() >= static_cast<std::size_t>(limits::kMaxClips)) {
    return Error{"", "/clips", "more than " + std::to_string(limits::kMaxClips) + " clips"};
  }
  Clip clip;
  clip.name = std::string(name);
  clip.duration = duration;
  clip.mode = mode;
  project.clips.push_back(std::move(clip));
  return &project.clips.back();
}

bool removeClip(Project& project, std::string_view name) {
  const auto it =
      std::find_if(project.clips.begin(), project.clips.end(), [&](const Clip& c) { return c.name == name; });
  if (it == project.clips.end()) return false;
  project.clips.erase(it);
  return true;
}

Expected<ViewTrack*> trackFor(Project& project, Clip& clip, std::string_view part, View view, Vec2 defaultPivot) {
  if (!project.findPart(part))
    return Error{"", "/clips", "clip '" + clip.name + "': no part is named '" + std::string(part) + "'"};
  for (PartTracks& tracks : clip.parts) {
    if (tracks.part == part) return &tracks.view(view);
  }
  PartTracks tracks;
  tracks.part = std::string(part);
  for (ViewTrack& track : tracks.views) {
    track.pivotX = defaultPivot.x;
    track.pivotY = defaultPivot.y;
  }
  clip.parts.push_back(std::move(tracks));
  return &clip.parts.back().view(view);
}

Status setKey(const Clip& clip, ViewTrack& track, Channel channel, Key key) {
  const std::string where = "clip '" + clip.name + "' channel " + std::string(channelName(channel));
  if (!std::isfinite(key.time) || key.time < 0 || key.time > clip.duration + kTimeEpsilon) {
    return Error{"", where,
                 "key time " + std::to_string(key.time) + " s is outside the clip (0 .. " +
                     std::to_string(clip.duration) + " s)"};
  }
  key.time = std::min(key.time, clip.duration);
  const auto [lo, hi] = channelValueRange(channel);
  if (!std::isfinite(key.value) || key.value < lo || key.value > hi) {
    return Error{
        "", where,
        "value " + std::to_string(key.value) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
  }
  if (channel == Channel::Drawing) {
    key.value = std::round(key.value);
    key.interpolation = KeyInterpolation::Step;
  }
  std::vector<Key>& keys = track.keys(channel);
  const auto at = std::lower_bound(keys.begin(), keys.end(), key.time - kTimeEpsilon,
                                   [](const Key& k, double t) { return k.time < t; });
  if (at != keys.end() && std::abs(at->time - key.time) <= kTimeEpsilon) {
    *at = key;
  } else {
    keys.insert(at, key);
  }
  return Done{};
}

bool removeKey(ViewTrack& track, Channel channel, double time) {
  std::vector<Key>& keys = track.keys(channel);
  const auto it =
      std::find_if(keys.begin(), keys.end(), [&](const Key& k) { return std::abs(k.time - time) <= kTimeEpsilon; });
  if (it == keys.end()) return false;
  keys.erase(it);
  return true;
}

const Key* findKey(const ViewTrack& track, Channel channel, double time) {
  for (const Key& k : track.keys(channel)) {
    if (std::abs(k.time - time) <= kTimeEpsilon) return &k;
  }
  return nullptr;
}

Status moveKey(const Clip& clip, ViewTrack& track, Channel channel, double from, double to) {
  const Key* key = findKey(track, channel, from);
  const std::string where = "clip '" + clip.name + "' channel " + std::string(channelName(channel));
  if (!key) return Error{"", where, "no key at " + std::to_string(from) + " s"};
  if (std::abs(to - from) <= kTimeEpsilon) return Done{};
  if (findKey(track, channel, to)) return Error{"", where, "another key is at " + std::to_string(to) + " s"};
  Key moved = *key;
  moved.time = to;
  ViewTrack trial = track;  // the track is left as it was when the new time is refused
  removeKey(trial, channel, from);
  if (Status s = setKey(clip, trial, channel, moved); !s) return s;
  track = std::move(trial);
  return Done{};
}

Status shareTrack(Project& project, Clip& clip, std::string_view part, View view, View source, bool mirrored) {
  if (view == source) return Error{"", "/clips", "a view's track cannot be the same as itself"};
  auto from = trackFor(project, clip, part, source);
  if (!from) return from.error();
  if ((*from)->sharedFrom) {
    return Error{"", "/clips", "the track of " + std::string(viewName(source)) + " is shared itself"};
  }
  const double pivotX = mirrored ? 2 * project.anchor.x - (*from)->pivotX : (*from)->pivotX;
  const double pivotY = (*from)->pivotY;
  auto to = trackFor(project, clip, part, view);
  if (!to) return to.error();
  ViewTrack& track = **to;
  track = ViewTrack{};
  track.sharedFrom = source;
  track.mirrored = mirrored;
  track.pivotX = pivotX;
  track.pivotY = pivotY;
  return Done{};
}

std::vector<Error> animationProblems(const Project& project) {
  const ProjectDiagnostics diagnostics = parseProjectDiagnostics(projectToJson(project), "(project)", nullptr);
  std::vector<Error> out;
  for (const Error& e : diagnostics.errors) {
    if (e.where.starts_with("/clips") || e.where.find("/frames") != std::string::npos) out.push_back(e);
  }
  return out;
}

}  // namespace standee::authoring
