// A file browser inside the editor's file dialogs: the folder of the path being typed, folders
// first, filtered by extension; click selects, double-click opens a folder (or picks a file).
// Built in ImGui: used where the desktop's dialog (native_dialog.h: zenity or kdialog) is not
// there, under Xvfb tests, and inside the import dialog (which can pick a folder).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace standee::ui {

struct FileBrowserResult {
  bool picked = false;  ///< A file (or, with `folders`, a folder) was double-clicked: confirm now.
};

/// Draws the listing for the path in `buffer` (a folder, or a file whose folder is listed) and
/// writes the artist's choice back into it. `extensions` like {".json"}; empty shows every file.
/// `pickFolders`: folders can be chosen as well as opened (import of a layer folder).
FileBrowserResult drawFileBrowser(const char* id, char* buffer, std::size_t size,
                                  const std::vector<std::string>& extensions, bool pickFolders, float height);

}  // namespace standee::ui
