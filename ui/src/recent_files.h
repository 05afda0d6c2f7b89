// The editor's own files outside any project: recent projects (config) and the recovery files
// of untitled documents (state). XDG folders, created on first use.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace standee::ui {

/// $XDG_CONFIG_HOME/standee (default ~/.config/standee).
std::filesystem::path configFolder();
/// $XDG_STATE_HOME/standee (default ~/.local/state/standee): recovery of untitled documents.
std::filesystem::path stateFolder();

/// Most recent first, at most 10, only files that still exist.
std::vector<std::filesystem::path> loadRecentFiles();
/// Moves `path` to the front of the list and saves it (atomically; failures are ignored: the
/// list is a convenience, never worth an error dialog).
void rememberRecentFile(const std::filesystem::path& path);

}  // namespace standee::ui
