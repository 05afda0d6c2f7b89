// The open project as the editor shows it: the parsed project plus its decoded images.
// (Editing, commands and history come with the editor issue; this is read-only.)
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project.h"

namespace standee::ui {

struct DrawingFiles {
  std::optional<Image> drawing;                    ///< nullopt: absent, or failed (see error).
  std::array<std::optional<Image>, 2> jointMasks;  ///< [0] toward k-1, [1] toward k+1.
  std::string error;                               ///< Why a file of this part-view failed.
};

struct Document {
  std::filesystem::path path;
  Project project;
  std::vector<DrawingFiles> files;  ///< Indexed by drawingTextureIndex(part, view).
  std::vector<Error> problems;      ///< File problems found while loading (shown, not fatal).
  std::vector<Warning> warnings;

  [[nodiscard]] const DrawingFiles& at(std::size_t part, View view) const {
    return files[part * kViewCount + static_cast<std::size_t>(viewIndex(view))];
  }
};

/// Loads the project JSON (fatal errors returned) and every image it refers to (per-file
/// problems collected in Document::problems so the rest stays usable).
Expected<Document> loadDocument(const std::filesystem::path& path);

}  // namespace standee::ui
