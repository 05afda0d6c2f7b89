#include "standee/authoring/document/document_commands.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "standee/authoring/document/animation_authoring.h"
#include "standee/authoring/import/layers.h"

namespace standee::authoring {

// ---- EditProject ------------------------------------------------------------------------------

EditProject::EditProject(std::string label, Project before, Project after, std::string mergeKey)
    : label_(std::move(label)), mergeKey_(std::move(mergeKey)), before_(std::move(before)), after_(std::move(after)) {}

void EditProject::apply(EditDocument& document) { document.mutableProject() = after_; }
void EditProject::revert(EditDocument& document) { document.mutableProject() = before_; }

bool EditProject::mergeWith(const Command& next) {
  const auto* other = dynamic_cast<const EditProject*>(&next);
  if (!other || mergeKey_.empty() || other->mergeKey_ != mergeKey_) return false;
  after_ = other->after_;
  return true;
}

bool editProject(EditDocument& document, std::string label, const std::function<bool(Project&)>& change,
                 std::string mergeKey) {
  Project after = document.project();
  if (!change(after) || after == document.project()) return false;
  document.apply(
      std::make_unique<EditProject>(std::move(label), document.project(), std::move(after), std::move(mergeKey)));
  return true;
}

// ---- Mask files ----------------------------------------------------------------------------------

namespace {

/// The file a mask painted in the editor is saved to: drawing 0's by part and view, a frame's
/// beside its drawing with the frame's index (frame drawings are named by their content, so a
/// replaced frame's masks do not take the old frame's file, and two frames that repeat one drawing
/// still have masks of their own).
std::string paintedMaskFileName(const std::string& part, View view, const PartView& pv, int drawing, int slot) {
  const View toward = slot == 0 ? previousView(view) : nextView(view);
  if (drawing == 0) return jointMaskFileName(part, view, toward);
  std::string stem = pv.drawingFile(drawing);
  if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".png") == 0) stem.resize(stem.size() - 4);
  return stem + ".frame-" + std::to_string(drawing) + ".joint-" + std::string(viewName(toward)) + ".png";
}

/// The file a mask painted or re-fitted in the editor is saved to. Drawing 0's: the one the
/// project names, or the usual name. A frame's: always the name beside its drawing, as the other
/// files a frame's masks name are named by their content (propagateFrameMasks, re-import): frames
/// with the same mask pixels share one, and an existing name is taken to hold those pixels, so
/// other pixels must never be written there.
std::string maskFileToWrite(const std::string& part, View view, const PartView& pv, int drawing, int slot) {
  const std::string& named = pv.jointMasksOf(drawing)[static_cast<std::size_t>(slot)];
  if (drawing == 0 && !named.empty()) return named;
  return paintedMaskFileName(part, view, pv, drawing, slot);
}

}  // namespace

// ---- PaintMask ---------------------------------------------------------------------------------

PaintMask::PaintMask(std::string label, std::size_t part, View view, int drawing, int slot, bool created, Pixels pixels,
                     Project projectBefore, Project projectAfter)
    : label_(std::move(label)),
      part_(part),
      view_(view),
      drawing_(drawing),
      slot_(slot),
      created_(created),
      pixels_(std::move(pixels)),
      projectBefore_(std::move(projectBefore)),
      projectAfter_(std::move(projectAfter)) {}

void PaintMask::put(EditDocument& document, const Image& crop, bool afterState) {
  const DrawingImages& images = document.images(part_, view_, drawing_);
  const auto& current = images.jointMasks[static_cast<std::size_t>(slot_)];
  const Image* drawing = images.drawing ? &*images.drawing : nullptr;
  if (!afterState && created_) {
    document.setMask(part_, view_, slot_, std::nullopt, drawing_);
    return;
  }
  Image mask =
      current ? *current : Image(drawing ? drawing->width : crop.width, drawing ? drawing->height : crop.height);
  const PixelRect& r = pixels_.rect;
  for (int y = 0; y < r.height; ++y) {
    std::copy_n(crop.pixel(0, y), static_cast<std::size_t>(r.width) * 4, mask.pixel(r.x, r.y + y));
  }
  document.setMask(part_, view_, slot_, std::move(mask), drawing_);
}

void PaintMask::apply(EditDocument& document) {
  if (projectAfter_ != document.project()) document.mutableProject() = projectAfter_;
  put(document, pixels_.after, true);
}

void PaintMask::revert(EditDocument& document) {
  if (projectBefore_ != document.project()) document.mutableProject() = projectBefore_;
  put(document, pixels_.before, false);
}

// ---- MaskStroke --------------------------------------------------------------------------------

MaskStroke::MaskStroke(const EditDocument& document, std::size_t part, View view, int slot, int drawing)
    : part_(part), view_(view), slot_(slot), drawingIndex_(drawing) {
  const DrawingImages& images = document.images(part, view, drawing);
  drawing_ = images.drawing ? &*images.drawing : nullptr;
  const auto& mask = images.jointMasks[static_cast<std::size_t>(slot)];
  created_ = !mask.has_value();
  if (mask) {
    original_ = *mask;
  } else if (drawing_) {
    original_ = Image(drawing_->width, drawing_->height);
  }
  working_ = original_;
}

void MaskStroke::touch(int x, int y) {
  auto grow = [x, y](PixelRect& rect) {
    if (rect.empty()) {
      rect = {x, y, 1, 1};
      return;
    }
    const int x1 = std::max(rect.x + rect.width, x + 1), y1 = std::max(rect.y + rect.height, y + 1);
    rect.x = std::min(rect.x, x);
    rect.y = std::min(rect.y, y);
    rect.width = x1 - rect.x;
    rect.height = y1 - rect.y;
  };
  grow(dirty_);
  grow(unshown_);
}

PixelRect MaskStroke::takeUnshown() { return std::exchange(unshown_, PixelRect{}); }

bool MaskStroke::dab(double x, double y, double radius, double hardness, bool erase) {
  if (working_.empty()) return false;
  radius = std::max(radius, 0.5);
  hardness = std::clamp(hardness, 0.0, 1.0);
  last_ = std::array<double, 2>{x, y};
  const int x0 = std::max(0, static_cast<int>(std::floor(x - radius)));
  const int y0 = std::max(0, static_cast<int>(std::floor(y - radius)));
  const int x1 = std::min(working_.width - 1, static_cast<int>(std::ceil(x + radius)));
  const int y1 = std::min(working_.height - 1, static_cast<int>(std::ceil(y + radius)));
  bool inside = false;
  for (int py = y0; py <= y1; ++py) {
    for (int px = x0; px <= x1; ++px) {
      const double d = std::hypot(px + 0.5 - x, py + 0.5 - y) / radius;
      if (d > 1.0) continue;
      inside = true;
      // Full strength inside hardness * radius, falling linearly to 0 at the rim.
      const double strength = d <= hardness ? 1.0 : (1.0 - d) / std::max(1e-9, 1.0 - hardness);
      const auto amount = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(strength, 0.0, 1.0)));
      std::uint8_t* p = working_.pixel(px, py);
      const std::uint8_t alpha =
          erase ? std::min<std::uint8_t>(p[3], static_cast<std::uint8_t>(255 - amount)) : std::max(p[3], amount);
      if (alpha == p[3]) continue;
      p[0] = alpha > 0 ? 255 : 0;
      p[1] = p[2] = 0;
      p[3] = alpha;
      touch(px, py);
    }
  }
  return inside;
}

void MaskStroke::line(double x, double y, double radius, double hardness, bool erase) {
  if (!last_) {
    dab(x, y, radius, hardness, erase);
    return;
  }
  const auto [lx, ly] = *last_;
  const double length = std::hypot(x - lx, y - ly);
  const double spacing = std::max(0.5, radius * 0.25);
  const int steps = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  for (int i = 1; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    dab(lx + (x - lx) * s, ly + (y - ly) * s, radius, hardness, erase);
  }
}

bool MaskStroke::fill(int x, int y, bool erase) {
  if (working_.empty() || !drawing_ || x < 0 || y < 0 || x >= working_.width || y >= working_.height) return false;
  if (drawing_->alpha(x, y) == 0) return false;
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(working_.width) * static_cast<std::size_t>(working_.height));
  std::vector<std::array<int, 2>> stack{{x, y}};
  seen[static_cast<std::size_t>(y) * static_cast<std::size_t>(working_.width) + static_cast<std::size_t>(x)] = 1;
  while (!stack.empty()) {
    const auto [cx, cy] = stack.back();
    stack.pop_back();
    std::uint8_t* p = working_.pixel(cx, cy);
    const std::uint8_t target = erase ? 0 : 255;
    if (p[3] != target || (!erase && p[0] != 255)) {
      p[0] = erase ? 0 : 255;
      p[1] = p[2] = 0;
      p[3] = target;
      touch(cx, cy);
    }
    const int next[4][2] = {{cx + 1, cy}, {cx - 1, cy}, {cx, cy + 1}, {cx, cy - 1}};
    for (const auto& n : next) {
      if (n[0] < 0 || n[1] < 0 || n[0] >= working_.width || n[1] >= working_.height) continue;
      auto& flag = seen[static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(working_.width) +
                        static_cast<std::size_t>(n[0])];
      if (flag || drawing_->alpha(n[0], n[1]) == 0) continue;
      flag = 1;
      stack.push_back({n[0], n[1]});
    }
  }
  return true;
}

void MaskStroke::clearAll() {
  for (int y = 0; y < working_.height; ++y) {
    for (int x = 0; x < working_.width; ++x) {
      std::uint8_t* p = working_.pixel(x, y);
      if (p[3] == 0) continue;
      p[0] = p[1] = p[2] = p[3] = 0;
      touch(x, y);
    }
  }
}

bool MaskStroke::commit(EditDocument& document, const std::string& label) {
  if (dirty_.empty()) return false;
  // A step undone while the stroke was held may have removed its part or drawing: nothing to paint.
  if (part_ >= document.project().parts.size() ||
      static_cast<std::size_t>(drawingIndex_) > document.project().parts[part_].view(view_).frames.size())
    return false;
  PaintMask::Pixels pixels{dirty_, crop(original_, dirty_), crop(working_, dirty_)};
  Project before = document.project();
  Project after = before;
  PartView& pv = after.parts[part_].view(view_);
  const auto s = static_cast<std::size_t>(slot_);
  pv.jointMasksOf(drawingIndex_)[s] = maskFileToWrite(after.parts[part_].name, view_, pv, drawingIndex_, slot_);
  pv.jointMaskProposedOf(drawingIndex_)[s] = false;  // painting over a proposal accepts it
  document.apply(std::make_unique<PaintMask>(label, part_, view_, drawingIndex_, slot_, created_, std::move(pixels),
                                             std::move(before), std::move(after)));
  dirty_ = {};
  original_ = working_;
  created_ = false;
  return true;
}

}  // namespace standee::authoring

namespace standee::authoring {

// ---- ReplaceMasks ------------------------------------------------------------------------------

ReplaceMasks::ReplaceMasks(std::string label, std::vector<Change> changes, Project projectBefore, Project projectAfter)
    : label_(std::move(label)),
      changes_(std::move(changes)),
      projectBefore_(std::move(projectBefore)),
      projectAfter_(std::move(projectAfter)) {}

void ReplaceMasks::apply(EditDocument& document) {
  document.mutableProject() = projectAfter_;
  document.syncImageSlots();
  for (const Change& c : changes_) document.setMask(c.part, c.view, c.slot, c.after, c.drawing);
}

void ReplaceMasks::revert(EditDocument& document) {
  document.mutableProject() = projectBefore_;
  document.syncImageSlots();
  for (const Change& c : changes_) document.setMask(c.part, c.view, c.slot, c.before, c.drawing);
}

int proposeFrameMasks(EditDocument& document, std::size_t part, View view) {
  const Project& project = document.project();
  if (part >= project.parts.size()) return 0;
  const PartView& pv = project.parts[part].view(view);
  const DrawingImages& first = document.images(part, view, 0);
  if (pv.absent || pv.frames.empty() || !first.drawing) return 0;
  Project after = project;
  PartView& changed = after.parts[part].view(view);
  std::vector<ReplaceMasks::Change> changes;
  for (int slot = 0; slot < 2; ++slot) {
    const auto s = static_cast<std::size_t>(slot);
    const auto& mask0 = first.jointMasks[s];
    if (!mask0 || mask0->width != first.drawing->width || mask0->height != first.drawing->height) continue;
    for (int k = 1; k < pv.drawingCount(); ++k) {
      if (!pv.jointMasksOf(k)[s].empty() && !pv.jointMaskProposedOf(k)[s]) continue;  // the artist's
      const DrawingImages& frame = document.images(part, view, k);
      if (!frame.drawing) continue;
      Image mask = refitFrameMask(*first.drawing, pv.placement, *mask0, *frame.drawing, pv.drawingPlacement(k));
      if (frame.jointMasks[s] && *frame.jointMasks[s] == mask) continue;
      changed.jointMasksOf(k)[s] = maskFileToWrite(project.parts[part].name, view, pv, k, slot);
      changed.jointMaskProposedOf(k)[s] = true;
      changes.push_back({part, view, k, slot, frame.jointMasks[s], std::move(mask)});
    }
  }
  if (changes.empty()) return 0;
  const int count = static_cast<int>(changes.size());
  document.apply(
      std::make_unique<ReplaceMasks>("propagate joint masks to frames", std::move(changes), project, std::move(after)));
  return count;
}

}  // namespace standee::authoring
