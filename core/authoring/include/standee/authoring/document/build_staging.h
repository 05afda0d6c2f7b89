// A build reads files, so a document with edits not saved yet is built from a staged copy: the
// project and its unsaved masks in `.<stem>.editing/` beside the project file (the other paths
// through "../"), with its own build folder seeded from the project's (cache entries are keyed by
// their inputs, so the seed only saves work). What the editor builds while the artist paints.
#pragma once

#include <filesystem>

#include "standee/authoring/document/edit_document.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

struct BuildInput {
  Project project;                    ///< What to build (paths relative to projectFile).
  std::filesystem::path projectFile;  ///< Where it is saved: the document itself, or the staged copy.
  bool staged = false;
};

/// Where a document with unsaved edits is staged: `<folder>/.<stem>.editing/<stem>.json`.
std::filesystem::path stagedProjectFile(const std::filesystem::path& projectFile);

/// The input of a build of `document` as it is now (it must have been saved once): the document
/// itself when nothing is unsaved, else its staged copy. Errors name the file that could not be
/// written.
Expected<BuildInput> stageForBuild(const EditDocument& document);

}  // namespace standee::authoring
