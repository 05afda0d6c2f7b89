#include "standee/authoring/import/reimport.h"

#include <cmath>

#include "standee/authoring/build/auto_lambda.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/import/layers.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"

namespace standee::authoring {
namespace {

/// `drawings/<part>/<view>-<hash>.png`: a new file per new content, never over an old one.
std::string contentAddressedDrawing(std::string_view part, View view, const std::vector<std::uint8_t>& png,
                                    std::string_view kind = "") {
  ContentHash hash;
  hash.add(png.data(), png.size());
  return "drawings/" + std::string(part) + "/" + std::string(viewName(view)) + std::string(kind) + "-" +
         hash.hex().substr(0, 12) + ".png";
}

/// The mask moved by (dx, dy) drawing pixels onto a drawing of the new size; counts set pixels
/// that fell outside.
Image shiftMask(const Image& mask, int dx, int dy, int width, int height, int& lost) {
  Image out(width, height);
  for (int y = 0; y < mask.height; ++y) {
    for (int x = 0; x < mask.width; ++x) {
      const std::uint8_t* from = mask.pixel(x, y);
      if (from[3] == 0 && from[0] == 0) continue;
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= width || ny >= height) {
        ++lost;
        continue;
      }
      std::copy_n(from, 4, out.pixel(nx, ny));
    }
  }
  return out;
}

/// Share of opaque pixels the two drawings have in common when `moved` sits at `offset` from
/// `original` (intersection over union of alpha > 0).
double alphaOverlap(const Image& original, const Image& moved, int dx, int dy) {
  auto opaque = [](const Image& image) {
    long count = 0;
    for (std::size_t i = 3; i < image.rgba.size(); i += 4) count += image.rgba[i] > 0;
    return count;
  };
  long both = 0;
  for (int y = 0; y < original.height; ++y) {
    for (int x = 0; x < original.width; ++x) {
      const int nx = x + dx, ny = y + dy;
      both += original.alpha(x, y) > 0 && nx >= 0 && ny >= 0 && nx < moved.width && ny < moved.height &&
              moved.alpha(nx, ny) > 0;
    }
  }
  const long either = std::max(opaque(original) + opaque(moved) - both, 1L);
  return static_cast<double>(both) / static_cast<double>(either);
}

}  // namespace

std::string ReimportPlan::summary() const {
  return std::to_string(viewsUpdated) + " drawings updated, " + std::to_string(viewsUnchanged) + " unchanged, " +
         std::to_string(framesUpdated) + " frames new or changed, " + std::to_string(partsAdded) + " parts added, " +
         std::to_string(viewsKept) + " kept from before; " + std::to_string(masksMoved) + " masks and " +
         std::to_string(pinsMoved) + " pin ends moved with their drawing, " + std::to_string(masksImported) +
         " masks imported; " + std::to_string(lambdaUpdated) + " automatic λ or draw orders follow the new drawings";
}

Expected<ReimportPlan> planReimport(const EditDocument& document, const ArtSet& art) {
  if (document.path().empty())
    return Error{"", "re-import", "the project has no file yet: save it first, then re-import"};
  ReimportPlan plan;
  plan.projectBefore = document.project();
  plan.projectAfter = document.project();
  Project& project = plan.projectAfter;
  const std::string projectName = displayPath(document.path());
  if (art.stack.canvasWidth != project.canvasWidth || art.stack.canvasHeight != project.canvasHeight) {
    plan.warnings.push_back({projectName, "canvas",
                             "the new art's canvas is " + std::to_string(art.stack.canvasWidth) + "x" +
                                 std::to_string(art.stack.canvasHeight) + ", the project's " +
                                 std::to_string(project.canvasWidth) + "x" + std::to_string(project.canvasHeight) +
                                 ": placements follow the new art; check the anchor"});
    project.canvasWidth = art.stack.canvasWidth;
    project.canvasHeight = art.stack.canvasHeight;
  }
  std::vector<bool> partSeen(project.parts.size(), false);
  for (const PartLayers& layers : art.stack.parts) {
    const Part* existing = project.findPart(layers.name);
    std::size_t index = 0;
    if (existing) {
      index = static_cast<std::size_t>(existing - project.parts.data());
      partSeen[index] = true;
    } else {
      Part part;
      part.name = layers.name;
      for (PartView& pv : part.views) pv.absent = true;
      index = project.parts.size();
      project.parts.push_back(std::move(part));
      ++plan.partsAdded;
    }
    Part& part = project.parts[index];
    const bool isNew = !existing;
    for (View view : kAllViews) {
      const auto& layer = layers.views[static_cast<std::size_t>(viewIndex(view))];
      PartView& pv = part.view(view);
      const std::string where = part.name + "/" + std::string(viewName(view));
      if (!layer) {
        if (!pv.absent) {
          ++plan.viewsKept;
          plan.warnings.push_back({projectName, where, "the new art has no drawing here; the previous one is kept"});
        }
        continue;
      }
      const DrawingImages* images = isNew ? nullptr : &document.images(index, view);
      const Vec2 newPlacement{static_cast<double>(layer->rect.x), static_cast<double>(layer->rect.y)};
      const bool hadDrawing = !pv.absent && images && images->drawing;
      // Frames 1, 2, ...: the art's, keeping an existing frame (file, masks) whose pixels and
      // placement are unchanged. Art without frames leaves the project's frames alone.
      const auto& artFrames = layers.frames[static_cast<std::size_t>(viewIndex(view))];
      bool framesChanged = false;
      if (!artFrames.empty()) {
        std::vector<DrawingFrame> frames;
        for (std::size_t k = 0; k < artFrames.size(); ++k) {
          const TrimmedLayer& frameArt = artFrames[k];
          const Vec2 placement{static_cast<double>(frameArt.rect.x), static_cast<double>(frameArt.rect.y)};
          if (k < pv.frames.size() && pv.frames[k].placement == placement && !frameArt.jointMasks[0] &&
              !frameArt.jointMasks[1]) {
            auto old = loadPng(document.path().parent_path() / pv.frames[k].drawing);
            if (old && *old == frameArt.drawing) {
              frames.push_back(pv.frames[k]);
              continue;
            }
          }
          DrawingFrame frame;
          frame.placement = placement;
          frame.drawing =
              contentAddressedDrawing(part.name, view, encodePng(frameArt.drawing), ".frame-" + std::to_string(k + 1));
          plan.newFiles.emplace_back(frame.drawing, frameArt.drawing);
          for (std::size_t slot = 0; slot < 2; ++slot) {
            if (!frameArt.jointMasks[slot]) continue;
            const View toward = slot == 0 ? previousView(view) : nextView(view);
            frame.jointMasks[slot] =
                contentAddressedDrawing(part.name, view, encodePng(*frameArt.jointMasks[slot]),
                                        ".frame-" + std::to_string(k + 1) + ".joint-" + std::string(viewName(toward)));
            plan.newFiles.emplace_back(frame.jointMasks[slot], *frameArt.jointMasks[slot]);
            ++plan.masksImported;
          }
          frames.push_back(std::move(frame));
          ++plan.framesUpdated;
        }
        if (pv.frames.size() > artFrames.size()) {
          plan.framesRemoved += static_cast<int>(pv.frames.size() - artFrames.size());
          plan.warnings.push_back({projectName, where,
                                   std::to_string(pv.frames.size() - artFrames.size()) +
                                       " frames beyond the new art's are removed (undo brings them back)"});
        }
        framesChanged = frames != pv.frames;
        pv.frames = std::move(frames);
      } else if (!pv.frames.empty()) {
        plan.warnings.push_back({projectName, where,
                                 "the new art has no further frames here; the project's " +
                                     std::to_string(pv.frames.size()) + " frames are kept"});
      }
      auto sameMask = [&](std::size_t slot) {
        return !layer->jointMasks[slot] || (images && images->jointMasks[slot] == layer->jointMasks[slot]);
      };
      if (hadDrawing && *images->drawing == layer->drawing && pv.placement == newPlacement && sameMask(0) &&
          sameMask(1)) {
        if (!framesChanged) ++plan.viewsUnchanged;
        continue;
      }
      ArtSlotChange change;
      change.part = index;
      change.view = view;
      if (images) {
        change.drawingBefore = images->drawing;
        change.masksBefore = images->jointMasks;
      }
      change.drawingAfter = layer->drawing;
      change.masksAfter = change.masksBefore;
      // The drawing: a new content-addressed file unless the pixels are the same as before.
      if (!hadDrawing || !(*images->drawing == layer->drawing)) {
        auto png = encodePng(layer->drawing);
        pv.drawing = contentAddressedDrawing(part.name, view, png);
        plan.newFiles.emplace_back(pv.drawing, layer->drawing);
      }
      // Masks and pins live in drawing pixels. Where the art was edited in place on the canvas,
      // they keep their canvas position (shift by the change of the trim origin); where the whole
      // drawing was moved on the canvas, they move with it (no shift). The better alpha overlap
      // of the old and new drawing says which happened.
      int dx = 0, dy = 0;
      if (hadDrawing) {
        const int canvasDx = static_cast<int>(std::lround(pv.placement.x - newPlacement.x));
        const int canvasDy = static_cast<int>(std::lround(pv.placement.y - newPlacement.y));
        if (alphaOverlap(*images->drawing, layer->drawing, canvasDx, canvasDy) >=
            alphaOverlap(*images->drawing, layer->drawing, 0, 0)) {
          dx = canvasDx;
          dy = canvasDy;
        }
      }
      for (std::size_t slot = 0; slot < 2; ++slot) {
        const View toward = slot == 0 ? previousView(view) : nextView(view);
        if (layer->jointMasks[slot] && !sameMask(slot)) {
          change.masksAfter[slot] = layer->jointMasks[slot];
          if (pv.jointMasks[slot].empty()) pv.jointMasks[slot] = jointMaskFileName(part.name, view, toward);
          pv.jointMaskProposed[slot] = false;
          ++plan.masksImported;
        } else if (change.masksBefore[slot] && !layer->jointMasks[slot]) {
          int lost = 0;
          change.masksAfter[slot] =
              shiftMask(*change.masksBefore[slot], dx, dy, layer->drawing.width, layer->drawing.height, lost);
          if (dx != 0 || dy != 0 || layer->drawing.width != change.masksBefore[slot]->width ||
              layer->drawing.height != change.masksBefore[slot]->height)
            ++plan.masksMoved;
          if (lost > 0) {
            plan.warnings.push_back({projectName, where + " joint toward " + std::string(viewName(toward)),
                                     std::to_string(lost) + " mask pixels fell outside the new drawing"});
          }
        }
      }
      if (dx != 0 || dy != 0) {
        for (std::size_t p = 0; p < part.pins.size(); ++p) {
          Pin& pin = part.pins[p];
          for (int end = 0; end < 2; ++end) {
            if (pin.views[static_cast<std::size_t>(end)] != view) continue;
            Vec2& point = pin.points[static_cast<std::size_t>(end)];
            point.x += dx;
            point.y += dy;
            ++plan.pinsMoved;
            if (point.x < 0 || point.y < 0 || point.x >= layer->drawing.width || point.y >= layer->drawing.height) {
              plan.warnings.push_back(
                  {projectName, where + " pin " + std::to_string(p + 1), "now lies outside the new drawing; check it"});
            }
          }
        }
      }
      if (pv.absent && isNew) pv.drawOrder = static_cast<int>(index);
      pv.absent = false;
      pv.placement = newPlacement;
      ++plan.viewsUpdated;
      plan.changes.push_back(std::move(change));
    }
  }
  for (std::size_t p = 0; p < partSeen.size(); ++p) {
    if (!partSeen[p]) {
      plan.warnings.push_back(
          {projectName, project.parts[p].name, "the new art has no such part; it is kept as it was"});
    }
  }
  // Automatic λ and draw order follow the new drawings, in the same step; values set by hand
  // (overridden, pinned) stay.
  PartViewDrawings drawings(project.parts.size());
  for (std::size_t p = 0; p < document.project().parts.size(); ++p)
    for (View v : kAllViews) drawings(p, v) = document.images(p, v).drawing;
  for (const ArtSlotChange& change : plan.changes) drawings(change.part, change.view) = change.drawingAfter;
  plan.lambdaUpdated = applyAutoLambda(project, computeAutoLambda(project, drawings));
  return plan;
}

Status applyReimport(EditDocument& document, ReimportPlan plan) {
  const std::filesystem::path folder = document.path().parent_path();
  std::error_code ec;
  for (const auto& [relative, image] : plan.newFiles) {
    const auto target = folder / relative;
    if (std::filesystem::exists(target, ec)) continue;  // same content, same name
    std::filesystem::create_directories(target.parent_path(), ec);
    if (Status s = writeFileAtomic(target, encodePng(image)); !s) return s;
  }
  if (plan.changes.empty() && plan.projectAfter == plan.projectBefore) return Done{};
  document.apply(std::make_unique<ReplaceArt>(std::move(plan.projectBefore), std::move(plan.projectAfter),
                                              std::move(plan.changes)));
  return Done{};
}

ReplaceArt::ReplaceArt(Project before, Project after, std::vector<ArtSlotChange> changes)
    : before_(std::move(before)), after_(std::move(after)), changes_(std::move(changes)) {}

void ReplaceArt::put(EditDocument& document, bool after) {
  document.mutableProject() = after ? after_ : before_;
  document.syncImageSlots();
  for (const ArtSlotChange& change : changes_) {
    if (change.part >= document.project().parts.size()) continue;  // a part this step added, now undone
    document.setDrawing(change.part, change.view, after ? change.drawingAfter : change.drawingBefore);
    const auto& masks = after ? change.masksAfter : change.masksBefore;
    const auto& other = after ? change.masksBefore : change.masksAfter;
    for (int slot = 0; slot < 2; ++slot) {
      const auto s = static_cast<std::size_t>(slot);
      if (masks[s] == other[s] && masks[s] == document.images(change.part, change.view).jointMasks[s]) continue;
      document.setMask(change.part, change.view, slot, masks[s]);
    }
  }
}

void ReplaceArt::apply(EditDocument& document) { put(document, true); }
void ReplaceArt::revert(EditDocument& document) { put(document, false); }

}  // namespace standee::authoring
