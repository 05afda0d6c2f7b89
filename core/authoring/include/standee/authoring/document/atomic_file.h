// The one save routine of Standee: projects, masks, packages and the autosave all go through it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "standee/runtime/expected.h"

namespace standee::authoring {

struct AtomicWriteOptions {
  int keepBackups = 0;  ///< Rotate FILE.bak1..N (newest first) after the new file is complete.
};

/// Writes `bytes` to `path` so that at every instant the file is either the old or the new
/// version: temp file in the same folder, write, fsync, rename over, fsync of the folder. Backups
/// are rotated only once the new file is durable. On failure the old file is untouched, the temp
/// file is removed and the Error names the file and the failing step.
Status writeFileAtomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes,
                       const AtomicWriteOptions& options = {});
Status writeFileAtomic(const std::filesystem::path& path, std::string_view text,
                       const AtomicWriteOptions& options = {});

/// Several files saved as one: the files `last` refers to (a project's masks) and `last` itself
/// (the project). commit() writes a journal beside `last` (which files, and a hash of the new
/// `last`), then each file as "NAME.staged", then `last` atomically, then moves every staged file
/// over its target (with its backups) and removes the journal. A save killed at any point is
/// finished or undone by recoverInterruptedSave(last) before `last` is read again: finished when
/// `last` on disk is the new one (the hash matches), undone (staged files removed) when it is
/// not. So `last` never sees files from another save than its own.
struct SavedFile {
  std::filesystem::path path;
  std::vector<std::uint8_t> bytes;
};
Status writeFilesAtomic(const std::vector<SavedFile>& files, const std::filesystem::path& last,
                        std::string_view lastText, const AtomicWriteOptions& options = {});

/// Finishes or undoes a writeFilesAtomic() of `last` that was interrupted (nothing to do when it
/// was not). Errors name the file that could not be moved or read.
Status recoverInterruptedSave(const std::filesystem::path& last, const AtomicWriteOptions& options = {});

/// Test hook: a writeFilesAtomic() in this process exits at once (as if killed) after `step`
/// ("journal", "staged", "last" or "moved one") when it is set (the sanitizer-compatible
/// stand-in for kill -9 between the writes).
void setSaveCrashPointForTesting(std::string_view step);

}  // namespace standee::authoring
