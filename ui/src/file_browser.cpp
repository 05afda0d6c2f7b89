#include "file_browser.h"

#include "ui_scale.h"

#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

namespace standee::ui {
namespace {

bool hasExtension(const std::filesystem::path& path, const std::vector<std::string>& extensions) {
  if (extensions.empty()) return true;
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

void setBuffer(char* buffer, std::size_t size, const std::filesystem::path& path) {
  std::snprintf(buffer, size, "%s", path.c_str());
}

}  // namespace

FileBrowserResult drawFileBrowser(const char* id, char* buffer, std::size_t size,
                                  const std::vector<std::string>& extensions, bool pickFolders, float height) {
  FileBrowserResult result;
  std::error_code ec;
  std::filesystem::path typed = buffer[0] ? std::filesystem::path(buffer) : std::filesystem::current_path(ec);
  // The folder to list: a typed folder ("dir/" or, for file pickers, "dir"), else the folder of
  // the typed file (which may not exist yet, as in Save As). A folder picker shows a chosen
  // folder inside its parent, selected.
  const std::string text = buffer;
  const bool endsWithSlash = !text.empty() && text.back() == '/';
  std::filesystem::path folder;
  if (std::filesystem::is_directory(typed, ec) && (endsWithSlash || !pickFolders))
    folder = typed;
  else
    folder = typed.parent_path();
  if (folder.empty() || !std::filesystem::is_directory(folder, ec)) folder = std::filesystem::current_path(ec);
  if (endsWithSlash) typed = typed.parent_path();

  struct Entry {
    std::filesystem::path path;
    bool directory;
  };
  std::vector<Entry> entries;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.') continue;  // hidden files, the editor's own staging folders
    const bool directory = entry.is_directory(ec);
    if (directory || hasExtension(entry.path(), extensions)) entries.push_back({entry.path(), directory});
    if (entries.size() > 2000) break;
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    if (a.directory != b.directory) return a.directory;
    return a.path.filename() < b.path.filename();
  });

  ImGui::TextDisabled("%s", folder.c_str());
  if (ImGui::BeginChild(id, ImVec2(px(560), height), true)) {
    if (folder.has_parent_path() && folder != folder.root_path()) {
      if (ImGui::Selectable("../", false, ImGuiSelectableFlags_AllowDoubleClick)) {
        std::filesystem::path parent = folder.parent_path();
        setBuffer(buffer, size, parent / "");
      }
    }
    for (const Entry& entry : entries) {
      const std::string label = entry.path.filename().string() + (entry.directory ? "/" : "");
      const bool selected = typed == entry.path;
      if (ImGui::Selectable(label.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
        const bool twice = ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left);
        if (entry.directory && (twice || !pickFolders)) {
          setBuffer(buffer, size, entry.path / "");  // enter it
        } else {
          setBuffer(buffer, size, entry.path);  // a file, or a folder chosen with one click
          result.picked = twice;
        }
      }
      if (entry.directory && pickFolders && ImGui::IsItemHovered())
        ImGui::SetTooltip("Click to choose this folder, double-click to open it");
    }
    if (entries.empty()) ImGui::TextDisabled(ec ? "(cannot list this folder)" : "(nothing here)");
  }
  ImGui::EndChild();
  return result;
}

}  // namespace standee::ui
