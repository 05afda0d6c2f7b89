// The one save routine of Standee: projects, masks, packages and the autosave all go through it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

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

}  // namespace standee::authoring
