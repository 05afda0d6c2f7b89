// The mannequin's clips and blink frames: the animated test character (docs/animation.md).
#include <cmath>
#include <numbers>

#include "standee/authoring/document/animation_authoring.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/import/layers.h"
#include "standee/authoring/sample/mannequin.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/project_json.h"

namespace standee::authoring {

namespace {

// Canvas point of a world point in a view (orthographic, as the mannequin's drawings).
Vec2 projectPoint(Vec3 p, View view, const MannequinParams& params) {
  const double a = viewCentreDegrees(view) * std::numbers::pi / 180.0;
  const auto anchor = mannequinAnchor(params);
  return {anchor[0] + params.pixelsPerUnit * (p.x * std::cos(a) + p.z * std::sin(a)),
          anchor[1] - params.pixelsPerUnit * p.y};
}

const MannequinPart* findMannequinPart(const Mannequin& m, std::string_view name) {
  for (const MannequinPart& part : m.parts) {
    if (part.name == name) return &part;
  }
  return nullptr;
}

// How far a limb swings on the canvas in a view (degrees): the walk is in depth for the front and
// rear views, across the canvas for the side views. Views 1..3 only; 5..7 mirror them.
double swingDeg(View view) {
  switch (view) {
    case View::Front:
    case View::Rear:
      return 3;
    case View::Right:
      return 22;
    default:
      return 15;
  }
}

constexpr View kMirrored[][2] = {
    {View::Left, View::Right}, {View::FrontLeft, View::FrontRight}, {View::RearLeft, View::RearRight}};
constexpr View kOwn[] = {View::Front, View::FrontRight, View::Right, View::RearRight, View::Rear};

}  // namespace

Status addMannequinClips(const std::filesystem::path& projectFile, const MannequinParams& params) {
  auto loaded = loadProject(projectFile);
  if (!loaded) return loaded.error();
  Project project = std::move(loaded->project);
  const Mannequin mannequin = buildMannequin();
  const std::filesystem::path folder = projectFile.parent_path();

  // Blink frames: the eye drawn shut (skin-coloured lid with lashes), same silhouette as open.
  Mannequin shut = mannequin;
  for (MannequinPart& part : shut.parts) {
    if (part.name != "eye_r" && part.name != "eye_l") continue;
    part.colour = {214, 160, 130};
    part.pattern = Pattern::Stripes;
    part.patternColour = {110, 62, 52};
    part.axis = {0, 1, 0};
    part.patternScale = 0.012;
  }
  std::vector<std::pair<std::string, View>> eyeViews;
  for (std::size_t index = 0; index < shut.parts.size(); ++index) {
    const std::string& name = shut.parts[index].name;
    if (name != "eye_r" && name != "eye_l") continue;
    for (View view : kAllViews) {
      const PartView& pv = project.findPart(name)->view(view);
      if (pv.absent) continue;
      auto open = loadPng(folder / pv.drawing);
      if (!open) return open.error();
      const MannequinLayer layer = renderMannequinLayer(shut, index, view, 0, params);
      auto trimmed = trimLayer(layer.drawing, {});
      if (!trimmed) continue;
      const Vec2 placement{static_cast<double>(trimmed->rect.x), static_cast<double>(trimmed->rect.y)};
      if (Status s = setPartViewDrawings(project, projectFile, name, view,
                                         {{std::move(*open), pv.placement}, {std::move(trimmed->drawing), placement}});
          !s) {
        return s;
      }
      auto proposed = propagateFrameMasks(project, projectFile, name, view);
      if (!proposed) return proposed.error();
      eyeViews.emplace_back(name, view);
    }
  }

  const MannequinPart* torso = findMannequinPart(mannequin, "torso");
  auto pivotOf = [&](const MannequinPart& part, View view) {
    return projectPoint(part.solids.front().a, view, params);
  };
  const Vec3 ground{0, 0, 0};

  // Idle: breathing (the torso's height about its waist), the upper body rising with it, a blink.
  auto idle = addClip(project, "idle", 3.0, ClipMode::Loop);
  if (!idle) return idle.error();
  (*idle)->frameRate = 24;
  for (const Part& part : project.parts) {
    const bool legs = part.name.starts_with("upper_leg") || part.name.starts_with("lower_leg") ||
                      part.name.starts_with("foot") || part.name == "pelvis";
    if (legs) continue;
    for (View view : kAllViews) {
      if (part.view(view).absent) continue;
      const Vec3 waist{0, torso->solids.front().a.y - torso->solids.front().radii.y, 0};
      auto track =
          trackFor(project, **idle, part.name, view, projectPoint(part.name == "torso" ? waist : ground, view, params));
      if (!track) return track.error();
      const double rise = part.name == "torso" ? 0.0 : -2.0;
      for (const Key& key :
           {Key{0, 0, KeyInterpolation::Smooth}, Key{1.5, rise, KeyInterpolation::Smooth}, Key{3, 0}}) {
        if (Status s = setKey(**idle, **track, Channel::Y, key); !s) return s;
      }
      if (part.name == "torso") {
        for (const Key& key :
             {Key{0, 1, KeyInterpolation::Smooth}, Key{1.5, 1.025, KeyInterpolation::Smooth}, Key{3, 1}}) {
          if (Status s = setKey(**idle, **track, Channel::ScaleY, key); !s) return s;
        }
      }
    }
  }
  for (const auto& [name, view] : eyeViews) {
    auto track = trackFor(project, **idle, name, view);
    if (!track) return track.error();
    for (const Key& key : {Key{0, 0}, Key{2.2, 1}, Key{2.4, 0}}) {
      if (Status s = setKey(**idle, **track, Channel::Drawing, key); !s) return s;
    }
  }

  // Walk: each leg (upper, lower, foot) swings rigidly about its hip, each arm about its shoulder,
  // opposite to the leg of its side; the whole body bobs twice a cycle.
  auto walk = addClip(project, "walk", 1.0, ClipMode::Loop);
  if (!walk) return walk.error();
  for (const Part& part : project.parts) {
    std::string limb, side;
    for (const char* prefix : {"upper_leg", "lower_leg", "foot", "upper_arm", "lower_arm", "hand"}) {
      const std::string p = std::string(prefix) + "_";
      if (part.name.starts_with(p)) {
        side = part.name.substr(p.size());
        limb = std::string(prefix).find("arm") != std::string::npos || std::string(prefix) == "hand" ? "upper_arm"
                                                                                                     : "upper_leg";
      }
    }
    const MannequinPart* root = limb.empty() ? nullptr : findMannequinPart(mannequin, limb + "_" + side);
    // Left leg and right arm together, the others in opposite phase.
    const double phase = (limb == "upper_leg") == (side == "l") ? 1.0 : -1.0;
    auto pivot = [&](View view) { return root ? pivotOf(*root, view) : projectPoint(ground, view, params); };
    for (View view : kOwn) {
      auto track = trackFor(project, **walk, part.name, view, pivot(view));
      if (!track) return track.error();
      (*track)->pivotX = pivot(view).x;
      (*track)->pivotY = pivot(view).y;
      if (root) {
        const double a = phase * swingDeg(view);
        for (const Key& key :
             {Key{0, -a, KeyInterpolation::Smooth}, Key{0.5, a, KeyInterpolation::Smooth}, Key{1, -a}}) {
          if (Status s = setKey(**walk, **track, Channel::Rotation, key); !s) return s;
        }
      }
      for (const Key& key :
           {Key{0, 0, KeyInterpolation::Smooth}, Key{0.25, -4, KeyInterpolation::Smooth},
            Key{0.5, 0, KeyInterpolation::Smooth}, Key{0.75, -4, KeyInterpolation::Smooth}, Key{1, 0}}) {
        if (Status s = setKey(**walk, **track, Channel::Y, key); !s) return s;
      }
    }
    for (const auto& [view, source] : kMirrored) {
      if (Status s = shareTrack(project, **walk, part.name, view, source, true); !s) return s;
      // Each view turns about its own joint (the mirror of the other view's is close, not equal:
      // the walking pose is not symmetric).
      auto track = trackFor(project, **walk, part.name, view);
      if (!track) return track.error();
      (*track)->pivotX = pivot(view).x;
      (*track)->pivotY = pivot(view).y;
    }
  }
  if (auto problems = animationProblems(project); !problems.empty()) return problems.front();
  return writeFileAtomic(projectFile, projectToJson(project));
}

}  // namespace standee::authoring
