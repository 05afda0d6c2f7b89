// Read-only zip archives, as far as OpenRaster needs them: stored and deflated entries, checked
// CRCs, and nothing hostile let in (entries with "..", absolute paths, links, encryption, ZIP64
// or sizes over limits.h are refused when the archive is opened, before anything is inflated).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "standee/runtime/expected.h"

namespace standee::authoring {

struct ZipEntry {
  std::string name;  ///< As stored, '/'-separated, relative.
  int method = 0;    ///< 0 stored, 8 deflated.
  std::uint32_t crc32 = 0;
  std::uint64_t compressedSize = 0;
  std::uint64_t size = 0;
  std::uint64_t localHeaderOffset = 0;
  [[nodiscard]] bool isDirectory() const { return !name.empty() && name.back() == '/'; }
};

class ZipArchive {
 public:
  /// Parses the central directory of `bytes` (the whole file). `fileName` names the archive in errors.
  static Expected<ZipArchive> open(std::vector<std::uint8_t> bytes, std::string fileName);

  [[nodiscard]] const std::vector<ZipEntry>& entries() const { return entries_; }
  [[nodiscard]] const ZipEntry* find(std::string_view name) const;
  /// The decoded bytes of one entry, CRC-checked. Errors read "ARCHIVE: ENTRY: what".
  [[nodiscard]] Expected<std::vector<std::uint8_t>> read(const ZipEntry& entry) const;
  [[nodiscard]] const std::string& fileName() const { return fileName_; }

 private:
  std::vector<std::uint8_t> bytes_;
  std::string fileName_;
  std::vector<ZipEntry> entries_;
};

/// CRC-32 (IEEE 802.3, as zip and PNG use it).
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t previous = 0);

/// Why a zip entry name is refused ("" = acceptable): absolute, "..", backslashes, drive letters,
/// control characters, empty components.
std::string hostileEntryNameReason(std::string_view name);

/// Writes a zip (stored entries only) — for tests and fixtures; deterministic.
std::vector<std::uint8_t> writeStoredZip(const std::vector<std::pair<std::string, std::vector<std::uint8_t>>>& files);

}  // namespace standee::authoring
