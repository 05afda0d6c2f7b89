#include "standee/authoring/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <string>

#include "standee/runtime/file_io.h"

namespace standee::authoring {
namespace {

Error ioError(const std::filesystem::path& path, std::string_view step, int error) {
  return Error{displayPath(path), "", std::string(step) + " failed: " + std::strerror(error)};
}

// Errors name the file being saved (not the folder, which may be empty for a relative path).
Status syncFolder(const std::filesystem::path& path, const std::filesystem::path& folder) {
  const int fd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return ioError(path, "opening its folder to sync it (the new version is in place)", errno);
  const int rc = ::fsync(fd);
  const int syncErrno = errno;
  ::close(fd);
  if (rc != 0) return ioError(path, "syncing its folder (the new version is in place)", syncErrno);
  return Done{};
}

std::filesystem::path backupPath(const std::filesystem::path& path, int index) {
  return std::filesystem::path(path.string() + ".bak" + std::to_string(index));
}

// The process id in `rest` ("PID" or "PID-RANDOM"), or 0 when it does not start with digits.
pid_t leadingPid(std::string_view rest) {
  pid_t pid = 0;
  std::size_t i = 0;
  for (; i < rest.size() && rest[i] >= '0' && rest[i] <= '9' && i < 9; ++i) pid = pid * 10 + (rest[i] - '0');
  if (i == 0 || (i < rest.size() && rest[i] != '-')) return 0;
  return pid;
}

bool processIsGone(pid_t pid) { return pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH; }

// A save killed half-way leaves its temp file (.NAME.tmp-PID-RANDOM) or its pending backup link
// (.NAME.bak-pending-PID) beside the file. Those of processes that no longer run are removed;
// a live process's (another editor saving the same file) are left alone.
void removeStaleLeftovers(const std::filesystem::path& path, const std::filesystem::path& folder) {
  const std::string temp = "." + path.filename().string() + ".tmp-";
  const std::string pending = "." + path.filename().string() + ".bak-pending-";
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder.empty() ? "." : folder, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    for (const std::string& prefix : {temp, pending}) {
      if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string_view rest = std::string_view(name).substr(prefix.size());
      if (prefix == pending && rest.find('-') != std::string_view::npos) continue;
      if (processIsGone(leadingPid(rest))) ::unlink(it->path().c_str());
    }
  }
}

}  // namespace

Status writeFileAtomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes,
                       const AtomicWriteOptions& options) {
  const std::filesystem::path folder = path.parent_path();
  std::random_device entropy;
  const std::filesystem::path temp = folder / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                                               "-" + std::to_string(entropy()));
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return ioError(path, "creating a temporary file beside it", errno);
  auto fail = [&](std::string_view step, int error) -> Status {
    ::close(fd);
    ::unlink(temp.c_str());
    return ioError(path, step, error);
  };
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("writing", errno);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) return fail("flushing to disk (fsync)", errno);
  if (::close(fd) != 0) {
    const int closeErrno = errno;
    ::unlink(temp.c_str());
    return ioError(path, "closing", closeErrno);
  }
  // Keep the previous version as .bak1 before replacing it: hard-link it so the old file stays in
  // place until the rename swaps in the new one.
  std::error_code ec;
  const bool hadOld = options.keepBackups > 0 && std::filesystem::is_regular_file(path, ec);
  std::filesystem::path pendingBackup;
  if (hadOld) {
    pendingBackup = folder / ("." + path.filename().string() + ".bak-pending-" + std::to_string(::getpid()));
    ::unlink(pendingBackup.c_str());
    if (::link(path.c_str(), pendingBackup.c_str()) != 0) pendingBackup.clear();  // backups are best effort
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int renameErrno = errno;
    ::unlink(temp.c_str());
    if (!pendingBackup.empty()) ::unlink(pendingBackup.c_str());
    return ioError(path, "replacing the file (rename)", renameErrno);
  }
  // The rename has happened: whatever the folder sync says, finish the backup rotation so that no
  // pending link is left behind, then report.
  Status synced = syncFolder(path, folder);
  if (!pendingBackup.empty()) {
    for (int i = options.keepBackups; i > 1; --i) {
      std::filesystem::rename(backupPath(path, i - 1), backupPath(path, i), ec);  // missing ones are fine
    }
    std::filesystem::rename(pendingBackup, backupPath(path, 1), ec);
    if (ec) ::unlink(pendingBackup.c_str());
  }
  removeStaleLeftovers(path, folder);
  return synced;
}

Status writeFileAtomic(const std::filesystem::path& path, std::string_view text, const AtomicWriteOptions& options) {
  return writeFileAtomic(
      path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), options);
}

}  // namespace standee::authoring
