#include "standee/runtime/project.h"

#include <algorithm>
#include <string>

namespace standee {

const Part* Project::findPart(std::string_view partName) const {
  for (const Part& part : parts) {
    if (part.name == partName) return &part;
  }
  return nullptr;
}

const Clip* Project::findClip(std::string_view clipName) const {
  for (const Clip& clip : clips) {
    if (clip.name == clipName) return &clip;
  }
  return nullptr;
}

bool Project::animated() const {
  if (!clips.empty()) return true;
  for (const Part& part : parts) {
    for (const PartView& view : part.views) {
      if (!view.frames.empty()) return true;
    }
  }
  return false;
}

bool Part::hasRing() const {
  return std::any_of(ring.begin(), ring.end(), [](const auto& above) { return above.has_value(); });
}

bool Project::hasRing() const {
  return std::any_of(parts.begin(), parts.end(), [](const Part& part) { return part.hasRing(); });
}

int DrawingLayout::partFor(int part, int drawing) const {
  if (static_cast<std::size_t>(part) >= drawingCount.size()) return part;
  const int count = drawingCount[static_cast<std::size_t>(part)];
  drawing = std::clamp(drawing, 0, count - 1);
  return drawing == 0 ? part : firstFramePart[static_cast<std::size_t>(part)] + drawing - 1;
}

FrameExpansion expandDrawingFrames(const Project& project) {
  FrameExpansion out;
  out.project = project;
  out.project.clips.clear();
  const std::size_t parts = project.parts.size();
  out.layout.firstFramePart.assign(parts, -1);
  out.layout.drawingCount.assign(parts, 1);
  for (std::size_t p = 0; p < parts; ++p) {
    const Part& part = project.parts[p];
    int count = 1;
    for (const PartView& view : part.views) count = std::max(count, view.drawingCount());
    out.layout.drawingCount[p] = count;
    if (count > 1) out.layout.firstFramePart[p] = static_cast<int>(out.project.parts.size());
    for (int k = 1; k < count; ++k) {
      Part frame;
      frame.name = part.name + "#" + std::to_string(k);
      frame.overrides = part.overrides;
      for (View v : kAllViews) {
        const PartView& original = part.view(v);
        PartView& shown = frame.view(v);
        shown = original;
        shown.frames.clear();
        if (original.absent) continue;
        const int index = std::min(k, original.drawingCount() - 1);
        if (index == 0) continue;
        const DrawingFrame& d = original.frames[static_cast<std::size_t>(index - 1)];
        shown.drawing = d.drawing;
        shown.placement = d.placement;
        shown.jointMasks = d.jointMasks;
        shown.jointMaskProposed = d.jointMaskProposed;
      }
      for (const Pin& pin : part.pins) {
        if (part.view(pin.views[0]).drawingCount() <= 1 && part.view(pin.views[1]).drawingCount() <= 1) {
          frame.pins.push_back(pin);
        }
      }
      out.project.parts.push_back(std::move(frame));
    }
  }
  out.layout.ringPart.assign(parts, -1);
  for (std::size_t p = 0; p < parts; ++p) {
    const Part& part = project.parts[p];
    if (!part.hasRing()) continue;
    Part ringPart;
    ringPart.name = part.name + "@ring";
    ringPart.overrides = part.overrides;
    for (View v : kAllViews) ringPart.view(v) = part.ringView(v);
    // Pins are in drawing pixels: they hold between two views the ring shows as drawn level.
    for (const Pin& pin : part.pins) {
      if (!part.ring[static_cast<std::size_t>(viewIndex(pin.views[0]))] &&
          !part.ring[static_cast<std::size_t>(viewIndex(pin.views[1]))])
        ringPart.pins.push_back(pin);
    }
    out.layout.ringPart[p] = static_cast<int>(out.project.parts.size());
    out.project.parts.push_back(std::move(ringPart));
  }
  for (Part& part : out.project.parts) {
    for (PartView& view : part.views) view.frames.clear();
    for (auto& above : part.ring) above.reset();
  }
  return out;
}

Project withRigParameters(Project structure, const Project& parameters) {
  structure.settings = parameters.settings;
  structure.depthUnitPx = parameters.depthUnitPx;
  structure.lambdaZeroPart = parameters.lambdaZeroPart;
  structure.clips = parameters.clips;
  auto takeRigFields = [](PartView& pv, const PartView& from) {
    pv.lambda = from.lambda;
    pv.lambdaOverride = from.lambdaOverride;
    pv.drawOrder = from.drawOrder;
    pv.drawOrderOverride = from.drawOrderOverride;
    pv.jointMaskProposed = from.jointMaskProposed;
    pv.drawing = from.drawing;
    pv.jointMasks = from.jointMasks;
  };
  for (std::size_t p = 0; p < structure.parts.size() && p < parameters.parts.size(); ++p) {
    structure.parts[p].overrides = parameters.parts[p].overrides;
    for (std::size_t v = 0; v < kViewCount; ++v) {
      auto& above = structure.parts[p].ring[v];
      const auto& fromAbove = parameters.parts[p].ring[v];
      if (above && fromAbove) takeRigFields(*above, *fromAbove);
    }
    for (std::size_t v = 0; v < structure.parts[p].views.size(); ++v) {
      PartView& pv = structure.parts[p].views[v];
      const PartView& from = parameters.parts[p].views[v];
      takeRigFields(pv, from);
      if (pv.frames.size() == from.frames.size()) {
        for (std::size_t k = 0; k < pv.frames.size(); ++k) {
          pv.frames[k].drawing = from.frames[k].drawing;
          pv.frames[k].jointMasks = from.frames[k].jointMasks;
          pv.frames[k].jointMaskProposed = from.frames[k].jointMaskProposed;
        }
      }
    }
  }
  return structure;
}

bool sameStructure(const Project& a, const Project& b) {
  return a.parts.size() == b.parts.size() && withRigParameters(a, b) == b;
}

CharacterSettings effectiveSettings(const Project& project, const Part& part) {
  CharacterSettings settings = project.settings;
  if (part.overrides.zeta) settings.zeta = *part.overrides.zeta;
  if (part.overrides.xi) settings.xi = *part.overrides.xi;
  if (part.overrides.thresholdHalfWidthDeg) settings.thresholdHalfWidthDeg = *part.overrides.thresholdHalfWidthDeg;
  return settings;
}

double narrowestZoneHalfWidthDeg(const Project& project) {
  double narrowest = project.settings.thresholdHalfWidthDeg;
  if (!project.parts.empty()) narrowest = effectiveSettings(project, project.parts.front()).thresholdHalfWidthDeg;
  for (const Part& part : project.parts) {
    narrowest = std::min(narrowest, effectiveSettings(project, part).thresholdHalfWidthDeg);
  }
  return narrowest;
}

}  // namespace standee
