// The commands of the editor (style.md §2): every change of an EditDocument is one of these.
// One general mechanism for the project data (before/after snapshots: parameters, λ, draw
// order, overrides, pins, absence...) and one for mask pixels (a rectangle before/after).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "standee/authoring/document/edit_document.h"
#include "standee/runtime/image.h"

namespace standee::authoring {

/// A change of the project data. Successive changes with the same non-empty merge key merge
/// into one step (typing digits into one field, nudging one value with the keyboard).
class EditProject final : public Command {
 public:
  EditProject(std::string label, Project before, Project after, std::string mergeKey = {});
  [[nodiscard]] std::string label() const override { return label_; }
  void apply(EditDocument& document) override;
  void revert(EditDocument& document) override;
  bool mergeWith(const Command& next) override;

 private:
  std::string label_, mergeKey_;
  Project before_, after_;
};

/// Runs `change` on a copy of the project and applies the result as one step; does nothing
/// (returns false) when the copy is unchanged or `change` returns false.
bool editProject(EditDocument& document, std::string label, const std::function<bool(Project&)>& change,
                 std::string mergeKey = {});

/// Pixels of one joint mask inside `rect`, before and after a stroke or a fill, plus the
/// project data before and after (a first stroke creates the mask's file entry; painting over
/// a proposal accepts it). `created`: the mask did not exist before the stroke.
class PaintMask final : public Command {
 public:
  struct Pixels {
    PixelRect rect;
    Image before, after;  ///< rect-sized crops
  };
  PaintMask(std::string label, std::size_t part, View view, int drawing, int slot, bool created, Pixels pixels,
            Project projectBefore, Project projectAfter);
  [[nodiscard]] std::string label() const override { return label_; }
  void apply(EditDocument& document) override;
  void revert(EditDocument& document) override;

 private:
  void put(EditDocument& document, const Image& crop, bool afterState);
  std::string label_;
  std::size_t part_;
  View view_;
  int drawing_;
  int slot_;
  bool created_;
  Pixels pixels_;
  Project projectBefore_, projectAfter_;
};

/// Whole masks replaced at once, with the project data before and after (masks proposed for the
/// frames of a part view, say). nullopt: no mask.
class ReplaceMasks final : public Command {
 public:
  struct Change {
    std::size_t part = 0;
    View view = View::Front;
    int drawing = 0;
    int slot = 0;
    std::optional<Image> before, after;
  };
  ReplaceMasks(std::string label, std::vector<Change> changes, Project projectBefore, Project projectAfter);
  [[nodiscard]] std::string label() const override { return label_; }
  void apply(EditDocument& document) override;
  void revert(EditDocument& document) override;

 private:
  std::string label_;
  std::vector<Change> changes_;
  Project projectBefore_, projectAfter_;
};

/// Re-fits the joint masks of drawing 0 of `part` in `view` to its frames, as
/// propagateFrameMasks() does on files, but on the document's images: one undo step, the masks
/// marked proposed and written on the next save. Returns how many masks were proposed.
int proposeFrameMasks(EditDocument& document, std::size_t part, View view);

/// A gesture on a mask in progress (a brush stroke from press to release): edits a working copy,
/// then commit() turns what changed into one PaintMask step. The mask is created (drawing-sized,
/// empty) when the slot has none.
class MaskStroke {
 public:
  MaskStroke(const EditDocument& document, std::size_t part, View view, int slot, int drawing = 0);
  /// Paints a round dab at drawing pixel (x, y): `radius` in pixels, `hardness` in [0, 1] (the
  /// share of the radius at full strength), erase or paint. Returns false outside the drawing.
  bool dab(double x, double y, double radius, double hardness, bool erase);
  /// Dabs along the segment from the last dab, spaced a quarter of the radius apart.
  void line(double x, double y, double radius, double hardness, bool erase);
  /// Flood fill from (x, y) of the region of the drawing's opaque pixels connected to it
  /// (alpha > 0), or clears it with `erase`.
  bool fill(int x, int y, bool erase);
  /// Clears the whole mask (rejecting a proposal).
  void clearAll();
  /// The working mask, to preview the stroke before it is committed.
  [[nodiscard]] const Image& mask() const { return working_; }
  [[nodiscard]] bool changed() const { return !dirty_.empty(); }
  /// The pixels changed since the last call (empty: none), so a preview uploads only those.
  PixelRect takeUnshown();
  /// Applies the stroke as one step (nothing when no pixel changed). Returns whether it did.
  bool commit(EditDocument& document, const std::string& label);

 private:
  void touch(int x, int y);
  std::size_t part_;
  View view_;
  int slot_;
  int drawingIndex_;
  bool created_;
  Image original_, working_;
  const Image* drawing_ = nullptr;
  PixelRect dirty_;
  PixelRect unshown_;  // changed since takeUnshown()
  std::optional<std::array<double, 2>> last_;
};

}  // namespace standee::authoring
