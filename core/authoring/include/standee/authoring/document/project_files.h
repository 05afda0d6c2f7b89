// Project files on disk: saving, and checking everything a project file points at.
#pragma once

#include <filesystem>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/project.h"
#include "standee/runtime/project_json.h"

namespace standee::authoring {

inline constexpr int kProjectBackups = 3;

/// Saves the project JSON atomically, keeping kProjectBackups rotated backups.
Status saveProject(const std::filesystem::path& path, const Project& project);

/// Loads a project for editing or building: an editor save of it that was interrupted (its
/// masks and the project are one save, atomic_file.h) is finished or undone first, then the
/// project is read (loadProject).
Expected<LoadedProject> openProject(const std::filesystem::path& path);

/// Checks the files a parsed project refers to (paths relative to `projectFile`'s folder):
/// drawings exist, decode, are within limits, are not fully transparent and fit the canvas;
/// joint masks decode and match their drawing's size; pins lie inside their drawings.
/// Appends to `diagnostics`; messages name the image file, the part and view, and the problem.
void checkProjectFiles(const Project& project, const std::filesystem::path& projectFile,
                       ProjectDiagnostics& diagnostics);

/// Writes `project` as `folder/<projectFile's name>` beside copies of every drawing and joint mask
/// it refers to (paths relative to `projectFile`'s folder), so that it can be built and loaded
/// elsewhere without touching the original. Returns the new project file.
Expected<std::filesystem::path> copyProject(const Project& project, const std::filesystem::path& projectFile,
                                            const std::filesystem::path& folder);

/// Parse + file checks: what `standee-cli validate` runs.
ProjectDiagnostics validateProjectFile(const std::filesystem::path& projectFile);

/// A pixel of a joint mask is set where its alpha is at least this (docs/format.md).
inline constexpr int kMaskAlphaThreshold = 128;

}  // namespace standee::authoring
