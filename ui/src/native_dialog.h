// The desktop's own file dialogs, shown by zenity (GNOME and most desktops) or kdialog (KDE) in
// their own process, so the editor stays a GLFW program with no toolkit and keeps drawing while
// the dialog is open. Used when one of them is installed and the editor runs on a desktop; the
// built-in browser otherwise (and under Xvfb, where the GUI tests run). STANDEE_FILE_DIALOG
// chooses: "builtin", "zenity" or "kdialog".
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace standee::ui {

/// The program that shows native dialogs here (a path), or empty: use the built-in browser.
std::filesystem::path nativeDialogProgram();

struct NativeDialogRequest {
  bool save = false;  ///< A file to write (the dialog asks before overwriting), else one to open.
  std::string title;
  std::string filterName;               ///< "Standee project".
  std::vector<std::string> extensions;  ///< {".json"}; empty: every file.
  std::filesystem::path start;          ///< The folder (or file) the dialog starts at.
};

/// The arguments `program` (zenity or kdialog, by its file name) takes for `request`.
std::vector<std::string> nativeDialogArguments(const std::filesystem::path& program,
                                               const NativeDialogRequest& request);

/// One dialog at a time, in its own process; poll() each frame.
class NativeDialog {
 public:
  NativeDialog() = default;
  ~NativeDialog();
  NativeDialog(const NativeDialog&) = delete;
  NativeDialog& operator=(const NativeDialog&) = delete;

  /// Starts `program` with the request's arguments. False when it cannot be started.
  bool start(const std::filesystem::path& program, const NativeDialogRequest& request);
  [[nodiscard]] bool running() const { return child_ > 0; }
  /// Once the dialog has closed: the chosen path, or an empty path when it was cancelled. Nullopt
  /// while it is still open (or when none was started).
  std::optional<std::filesystem::path> poll();

 private:
  pid_t child_ = -1;
  int output_ = -1;  // the read end of the child's stdout
  std::string read_;
};

}  // namespace standee::ui
