// Import of the folder layout of product.md §2.1: DIR/<part>/<view>.png, full-canvas layers, with
// optional joint masks DIR/<part>/<view>.joint-<neighbour>.png.
#pragma once

#include <filesystem>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

struct FolderImport {
  Project project;
  std::vector<Warning> warnings;  ///< Unknown files, views without a drawing (marked absent)...
};

/// Reads the layer folder (without changing it): every part subfolder, every view PNG; checks
/// that all layers share one canvas size. Trims each layer, writes drawings and masks under
/// the output project's folder (drawings/<part>/...) and the project JSON itself, atomically.
/// Nothing is written when the input has an error; no input file is ever overwritten.
Expected<FolderImport> importFolder(const std::filesystem::path& folder, const std::filesystem::path& projectFile);

}  // namespace standee::authoring
