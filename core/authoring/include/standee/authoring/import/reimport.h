// Re-import of changed art into an existing project, keeping what the artist did: λ, draw order,
// overrides and settings are untouched; joint masks and pins (drawing pixels) are moved with the
// drawing when its trim rectangle moves on the canvas; parts and views the new art lacks are
// kept as they were (with a warning). One undo step in the editor (ReplaceArt).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "standee/authoring/document/edit_document.h"
#include "standee/authoring/document/history.h"
#include "standee/authoring/import/import_art.h"

namespace standee::authoring {

/// The images of one part-view before and after a re-import.
struct ArtSlotChange {
  std::size_t part = 0;
  View view = View::Front;
  std::optional<Image> drawingBefore, drawingAfter;
  std::array<std::optional<Image>, 2> masksBefore, masksAfter;
};

struct ReimportPlan {
  Project projectBefore, projectAfter;
  std::vector<ArtSlotChange> changes;
  /// New drawing (and frame mask) files to write before the step is applied: (path relative to
  /// the project, image). Content-addressed names, so the files of the previous art stay for
  /// undo and backups.
  std::vector<std::pair<std::string, Image>> newFiles;
  std::vector<Warning> warnings;
  int partsAdded = 0, viewsUpdated = 0, viewsUnchanged = 0, viewsKept = 0, masksMoved = 0, masksImported = 0,
      pinsMoved = 0, framesUpdated = 0, framesRemoved = 0;
  int lambdaUpdated = 0;  ///< Part views whose automatic λ or draw order the new drawings changed.
  [[nodiscard]] std::string summary() const;
};

/// What re-importing `art` into the document would change (nothing is written or applied).
/// Refused for a document without a file (its drawings would have nowhere to go).
Expected<ReimportPlan> planReimport(const EditDocument& document, const ArtSet& art);

/// Writes the plan's new drawing files beside the project, then applies it as one undo step.
Status applyReimport(EditDocument& document, ReimportPlan plan);

/// The re-import step: project data and the images of every changed part-view.
class ReplaceArt final : public Command {
 public:
  ReplaceArt(Project before, Project after, std::vector<ArtSlotChange> changes);
  [[nodiscard]] std::string label() const override { return "Re-import art"; }
  void apply(EditDocument& document) override;
  void revert(EditDocument& document) override;

 private:
  void put(EditDocument& document, bool after);
  Project before_, after_;
  std::vector<ArtSlotChange> changes_;
};

}  // namespace standee::authoring
