// The import dialog: choose the art (layer folder, sprite sheets, atlas, OpenRaster, PSD) with a file
// browser or by dropping it on the window, see what will be imported before anything is
// written (format, parts x views, masks, missing views, warnings), then import it as a new
// project or re-import it into the open one (keeping masks, pins and settings; one undo step).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "standee/authoring/document/edit_document.h"
#include "standee/authoring/import/import_art.h"
#include "standee/authoring/import/reimport.h"

namespace standee::ui {

class ImportDialog {
 public:
  enum class Mode { NewProject, Reimport };
  struct Choice {
    Mode mode = Mode::NewProject;
    std::filesystem::path source, target;
    authoring::ImportOptions options;
  };

  /// Opens the dialog on `source` (may be empty). `reimport`: start in re-import mode. `sheets`:
  /// these sprite sheets of the folder `source` only (several files dropped at once).
  void open(const std::filesystem::path& source, const authoring::EditDocument* document, bool reimport,
            std::vector<std::filesystem::path> sheets = {});
  /// Draws it (every frame); returns the artist's choice once confirmed.
  std::optional<Choice> draw(const authoring::EditDocument* document, double now);
  [[nodiscard]] bool isOpen() const { return visible_; }

 private:
  void refresh(const authoring::EditDocument* document);

  bool openRequested_ = false, visible_ = false;
  Mode mode_ = Mode::NewProject;
  char source_[1024] = {};
  char target_[1024] = {};
  char pattern_[256] = {};
  int gridColumns_ = 0;
  std::vector<std::filesystem::path> sheets_;  // several sheets dropped: only these of the folder
  // The preview, recomputed when the inputs have been stable for a moment.
  std::string previewKey_;
  std::string pendingKey_;
  double pendingSince_ = 0;
  std::optional<Expected<authoring::ArtSet>> art_;
  std::optional<Expected<authoring::ReimportPlan>> plan_;
  std::uint64_t planForVersion_ = ~std::uint64_t{0};
};

}  // namespace standee::ui
