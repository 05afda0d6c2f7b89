#include "native_dialog.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>

namespace standee::ui {
namespace {

std::filesystem::path onPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  const std::string folders = path;
  for (std::size_t start = 0; start <= folders.size();) {
    const std::size_t end = std::min(folders.find(':', start), folders.size());
    const auto candidate = std::filesystem::path(folders.substr(start, end - start)) / name;
    if (end > start && access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return {};
}

bool set(const char* variable) {
  const char* value = std::getenv(variable);
  return value && *value;
}

}  // namespace

std::filesystem::path nativeDialogProgram() {
  const char* choice = std::getenv("STANDEE_FILE_DIALOG");
  const std::string chosen = choice ? choice : "";
  if (chosen == "builtin") return {};
  if (chosen == "zenity" || chosen == "kdialog") return onPath(chosen);
  // A desktop session says so; a bare X server (Xvfb, a remote display) does not.
  if (!set("XDG_CURRENT_DESKTOP") && !set("WAYLAND_DISPLAY")) return {};
  const char* desktop = std::getenv("XDG_CURRENT_DESKTOP");
  const bool kde = desktop && std::string(desktop).find("KDE") != std::string::npos;
  const std::array<const char*, 2> order =
      kde ? std::array<const char*, 2>{"kdialog", "zenity"} : std::array<const char*, 2>{"zenity", "kdialog"};
  for (const char* program : order) {
    if (auto found = onPath(program); !found.empty()) return found;
  }
  return {};
}

std::vector<std::string> nativeDialogArguments(const std::filesystem::path& program,
                                               const NativeDialogRequest& request) {
  std::string patterns;
  for (const std::string& extension : request.extensions) patterns += (patterns.empty() ? "*" : " *") + extension;
  if (program.filename() == "kdialog") {
    std::vector<std::string> args = {request.save ? "--getsavefilename" : "--getopenfilename",
                                     request.start.empty() ? "." : request.start.string()};
    if (!patterns.empty()) args.push_back(patterns + "|" + request.filterName);
    args.insert(args.end(), {"--title", request.title});
    return args;
  }
  std::vector<std::string> args = {"--file-selection", "--title=" + request.title};
  if (request.save) args.insert(args.end(), {"--save", "--confirm-overwrite"});
  if (!request.start.empty()) {
    std::string start = request.start.string();
    std::error_code ec;
    if (std::filesystem::is_directory(request.start, ec) && start.back() != '/') start += '/';
    args.push_back("--filename=" + start);
  }
  if (!patterns.empty()) {
    args.push_back("--file-filter=" + request.filterName + " | " + patterns);
    args.push_back("--file-filter=All files | *");
  }
  return args;
}

NativeDialog::~NativeDialog() {
  if (child_ > 0) {
    kill(child_, SIGTERM);
    waitpid(child_, nullptr, 0);
  }
  if (output_ >= 0) close(output_);
}

bool NativeDialog::start(const std::filesystem::path& program, const NativeDialogRequest& request) {
  if (child_ > 0) return false;
  int pipeEnds[2];
  if (pipe(pipeEnds) != 0) return false;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipeEnds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipeEnds[0]);
  const std::vector<std::string> args = nativeDialogArguments(program, request);
  const std::string programPath = program.string();
  std::vector<char*> argv = {const_cast<char*>(programPath.c_str())};
  for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  pid_t child = -1;
  const int spawned = posix_spawn(&child, programPath.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipeEnds[1]);
  if (spawned != 0) {
    close(pipeEnds[0]);
    return false;
  }
  fcntl(pipeEnds[0], F_SETFL, fcntl(pipeEnds[0], F_GETFL) | O_NONBLOCK);
  child_ = child;
  output_ = pipeEnds[0];
  read_.clear();
  return true;
}

std::optional<std::filesystem::path> NativeDialog::poll() {
  if (child_ <= 0) return std::nullopt;
  char buffer[4096];
  for (ssize_t n; (n = read(output_, buffer, sizeof buffer)) > 0;) read_.append(buffer, static_cast<std::size_t>(n));
  int status = 0;
  const pid_t done = waitpid(child_, &status, WNOHANG);
  if (done == 0 || (done < 0 && errno == EINTR)) return std::nullopt;
  for (ssize_t n; (n = read(output_, buffer, sizeof buffer)) > 0;) read_.append(buffer, static_cast<std::size_t>(n));
  close(output_);
  output_ = -1;
  child_ = -1;
  // The chosen path on one line; cancelling exits non-zero (zenity 1, kdialog 1).
  while (!read_.empty() && (read_.back() == '\n' || read_.back() == '\r')) read_.pop_back();
  if (done < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || read_.empty()) return std::filesystem::path();
  return std::filesystem::path(read_);
}

}  // namespace standee::ui
