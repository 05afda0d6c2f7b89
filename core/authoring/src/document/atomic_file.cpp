#include "standee/authoring/document/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"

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

// [SECTION] Several files as one save -----------------------------------------------------------

namespace {

std::string& crashPoint() {
  static std::string step;
  return step;
}
void maybeCrash(std::string_view step) {
  if (!crashPoint().empty() && crashPoint() == step) ::_exit(86);
}

std::filesystem::path journalPath(const std::filesystem::path& last) {
  return std::filesystem::path(last.string() + ".saving");
}
std::filesystem::path stagedPath(const std::filesystem::path& file) {
  return std::filesystem::path(file.string() + ".staged");
}
std::string hashOf(std::string_view bytes) { return ContentHash().add(bytes).hex(); }

// The staged file, moved over its target (with the target's backups), then removed.
Status moveStaged(const std::filesystem::path& target, const AtomicWriteOptions& options) {
  const auto staged = stagedPath(target);
  auto bytes = readFileBytes(staged, limits::kMaxImageFileBytes);
  if (!bytes) return bytes.error();
  if (Status s = writeFileAtomic(target, *bytes, options); !s) return s;
  ::unlink(staged.c_str());
  return Done{};
}

}  // namespace

void setSaveCrashPointForTesting(std::string_view step) { crashPoint() = step; }

Status writeFilesAtomic(const std::vector<SavedFile>& files, const std::filesystem::path& last,
                        std::string_view lastText, const AtomicWriteOptions& options) {
  if (files.empty()) return writeFileAtomic(last, lastText, options);
  // A previous save killed half-way is settled first, so its journal is not overwritten.
  if (Status s = recoverInterruptedSave(last, options); !s) return s;
  const std::filesystem::path folder = last.parent_path();
  std::string journal = hashOf(lastText) + "\n";
  for (const SavedFile& f : files)
    journal += std::filesystem::relative(f.path, folder.empty() ? "." : folder).string() + "\n";
  if (Status s = writeFileAtomic(journalPath(last), journal); !s) return s;
  maybeCrash("journal");
  for (const SavedFile& f : files) {
    if (Status s = writeFileAtomic(stagedPath(f.path), f.bytes); !s) return s;
  }
  maybeCrash("staged");
  if (Status s = writeFileAtomic(last, lastText, options); !s) return s;
  maybeCrash("last");
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (Status s = moveStaged(files[i].path, options); !s) return s;
    if (i == 0) maybeCrash("moved one");
  }
  ::unlink(journalPath(last).c_str());
  return syncFolder(last, folder);
}

Status recoverInterruptedSave(const std::filesystem::path& last, const AtomicWriteOptions& options) {
  const auto journal = journalPath(last);
  std::error_code ec;
  if (!std::filesystem::exists(journal, ec)) return Done{};
  auto text = readFileText(journal, std::uint64_t{1} << 24);
  if (!text) return text.error();
  std::istringstream lines(*text);
  std::string hash;
  std::getline(lines, hash);
  std::vector<std::filesystem::path> targets;
  const std::filesystem::path folder = last.parent_path();
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) targets.push_back(folder / line);
  }
  auto current = readFileText(last, std::uint64_t{1} << 30);
  const bool finished = current && hashOf(*current) == hash;
  for (const auto& target : targets) {
    if (!std::filesystem::exists(stagedPath(target), ec)) continue;  // moved already, or never staged
    if (finished) {
      if (Status s = moveStaged(target, options); !s) return s;
    } else {
      ::unlink(stagedPath(target).c_str());
    }
  }
  ::unlink(journal.c_str());
  return syncFolder(last, folder);
}

}  // namespace standee::authoring
