#include "standee/authoring/import/zip_archive.h"

#include <algorithm>
#include <array>
#include <set>

#include "standee/runtime/detail/deflate.h"
#include "standee/runtime/limits.h"

namespace standee::authoring {
namespace {

constexpr std::uint32_t kEndOfCentralDirectory = 0x06054b50;
constexpr std::uint32_t kCentralDirectoryHeader = 0x02014b50;
constexpr std::uint32_t kLocalFileHeader = 0x04034b50;
constexpr std::size_t kEndRecordSize = 22;
constexpr std::size_t kCentralHeaderSize = 46;
constexpr std::size_t kLocalHeaderSize = 30;

std::uint32_t read16(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8;
}
std::uint32_t read32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return read16(b, at) | read16(b, at + 2) << 16;
}

const std::array<std::uint32_t, 256>& crcTable() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t previous) {
  const auto& table = crcTable();
  std::uint32_t c = previous ^ 0xFFFFFFFFu;
  for (std::uint8_t byte : bytes) c = table[(c ^ byte) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string hostileEntryNameReason(std::string_view name) {
  if (name.empty()) return "has an empty name";
  if (name.size() > 1024) return "has a name longer than 1024 bytes";
  if (name.front() == '/') return "is an absolute path";
  if (name.find('\\') != std::string_view::npos) return "contains a backslash";
  if (name.size() >= 2 && name[1] == ':') return "starts with a drive letter";
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7F) return "contains a control character";
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t end = name.find('/', start);
    if (end == std::string_view::npos) end = name.size();
    const std::string_view part = name.substr(start, end - start);
    if (part == "..") return "climbs out of the archive (\"..\")";
    if (part.empty() && end != name.size()) return "has an empty path component";
    if (part == ".") return "has a \".\" path component";
    start = end + 1;
  }
  return "";
}

Expected<ZipArchive> ZipArchive::open(std::vector<std::uint8_t> bytes, std::string fileName) {
  auto fail = [&](std::string what) { return Error{fileName, "", std::move(what)}; };
  if (bytes.size() > limits::kMaxArchiveFileBytes)
    return fail("archive is larger than " + std::to_string(limits::kMaxArchiveFileBytes >> 20) + " MiB");
  if (bytes.size() < kEndRecordSize) return fail("not a zip archive (too short)");
  // The end record sits in the last 22 + 65535 (comment) bytes; search backwards.
  std::size_t end = bytes.size() - kEndRecordSize;
  const std::size_t lowest = bytes.size() > kEndRecordSize + 0xFFFF ? bytes.size() - kEndRecordSize - 0xFFFF : 0;
  while (true) {
    if (read32(bytes, end) == kEndOfCentralDirectory && end + kEndRecordSize + read16(bytes, end + 20) == bytes.size())
      break;
    if (end == lowest) return fail("not a zip archive (no end of central directory record)");
    --end;
  }
  if (read16(bytes, end + 4) != 0 || read16(bytes, end + 6) != 0) return fail("multi-volume zip archives are refused");
  const std::uint32_t count = read16(bytes, end + 10);
  const std::uint64_t directorySize = read32(bytes, end + 12);
  const std::uint64_t directoryOffset = read32(bytes, end + 16);
  if (count == 0xFFFF || directoryOffset == 0xFFFFFFFFu) return fail("ZIP64 archives are not supported");
  if (count > static_cast<std::uint32_t>(limits::kMaxArchiveEntries))
    return fail("archive has " + std::to_string(count) + " entries, more than " +
                std::to_string(limits::kMaxArchiveEntries));
  if (directoryOffset + directorySize > end) return fail("central directory lies outside the archive");

  ZipArchive archive;
  archive.fileName_ = fileName;
  std::set<std::string> names;
  std::size_t at = directoryOffset;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (at + kCentralHeaderSize > end || read32(bytes, at) != kCentralDirectoryHeader)
      return fail("central directory entry " + std::to_string(i) + " is corrupt");
    const std::uint32_t madeBy = read16(bytes, at + 4);
    const std::uint32_t flags = read16(bytes, at + 8);
    ZipEntry entry;
    entry.method = static_cast<int>(read16(bytes, at + 10));
    entry.crc32 = read32(bytes, at + 16);
    entry.compressedSize = read32(bytes, at + 20);
    entry.size = read32(bytes, at + 24);
    const std::size_t nameLength = read16(bytes, at + 28);
    const std::size_t extraLength = read16(bytes, at + 30);
    const std::size_t commentLength = read16(bytes, at + 32);
    const std::uint32_t externalAttributes = read32(bytes, at + 38);
    entry.localHeaderOffset = read32(bytes, at + 42);
    if (at + kCentralHeaderSize + nameLength + extraLength + commentLength > end)
      return fail("central directory entry " + std::to_string(i) + " runs past the directory");
    entry.name.assign(reinterpret_cast<const char*>(bytes.data() + at + kCentralHeaderSize), nameLength);
    at += kCentralHeaderSize + nameLength + extraLength + commentLength;

    auto refuse = [&](const std::string& what) { return Error{fileName, entry.name, what}; };
    if (const std::string reason = hostileEntryNameReason(entry.name); !reason.empty())
      return refuse("entry " + reason + "; the archive is refused");
    const bool unixHost = (madeBy >> 8) == 3;
    const std::uint32_t fileType = (externalAttributes >> 16) & 0170000;
    if (unixHost && fileType == 0120000) return refuse("entry is a symbolic link; the archive is refused");
    if (unixHost && fileType != 0 && fileType != 0100000 && fileType != 0040000)
      return refuse("entry is not a regular file or folder; the archive is refused");
    if (flags & 1) return refuse("entry is encrypted");
    if (entry.compressedSize == 0xFFFFFFFFu || entry.size == 0xFFFFFFFFu || entry.localHeaderOffset == 0xFFFFFFFFu)
      return refuse("ZIP64 entries are not supported");
    if (entry.method != 0 && entry.method != 8)
      return refuse("compression method " + std::to_string(entry.method) +
                    " is not supported (only stored and deflate)");
    if (entry.size > limits::kMaxArchiveEntryBytes)
      return refuse("entry decompresses to " + std::to_string(entry.size) + " bytes, more than the limit of " +
                    std::to_string(limits::kMaxArchiveEntryBytes));
    if (entry.method == 0 && entry.compressedSize != entry.size)
      return refuse("stored entry has different compressed and decompressed sizes");
    if (!names.insert(entry.name).second) return refuse("entry appears twice in the archive");
    archive.entries_.push_back(std::move(entry));
  }
  archive.bytes_ = std::move(bytes);
  return archive;
}

const ZipEntry* ZipArchive::find(std::string_view name) const {
  auto found = std::find_if(entries_.begin(), entries_.end(), [&](const ZipEntry& e) { return e.name == name; });
  return found == entries_.end() ? nullptr : &*found;
}

Expected<std::vector<std::uint8_t>> ZipArchive::read(const ZipEntry& entry) const {
  auto fail = [&](const std::string& what) { return Error{fileName_, entry.name, what}; };
  const std::uint64_t at = entry.localHeaderOffset;
  if (at + kLocalHeaderSize > bytes_.size() || read32(bytes_, static_cast<std::size_t>(at)) != kLocalFileHeader)
    return fail("local header is missing or corrupt");
  const std::size_t offset = static_cast<std::size_t>(at);
  const std::uint64_t dataStart = at + kLocalHeaderSize + read16(bytes_, offset + 26) + read16(bytes_, offset + 28);
  if (dataStart + entry.compressedSize > bytes_.size()) return fail("entry data runs past the end of the archive");
  const std::span<const std::uint8_t> data(bytes_.data() + dataStart, static_cast<std::size_t>(entry.compressedSize));
  std::vector<std::uint8_t> out;
  if (entry.method == 0) {
    out.assign(data.begin(), data.end());
  } else {
    auto inflated = inflateRaw(data, static_cast<std::size_t>(entry.size), fileName_ + ": " + entry.name);
    if (!inflated) return inflated.error();
    out = std::move(*inflated);
  }
  if (crc32(out) != entry.crc32) return fail("CRC mismatch: the entry is damaged");
  return out;
}

std::vector<std::uint8_t> writeStoredZip(const std::vector<std::pair<std::string, std::vector<std::uint8_t>>>& files) {
  std::vector<std::uint8_t> out, directory;
  auto put16 = [](std::vector<std::uint8_t>& v, std::uint32_t x) {
    v.push_back(static_cast<std::uint8_t>(x));
    v.push_back(static_cast<std::uint8_t>(x >> 8));
  };
  auto put32 = [&](std::vector<std::uint8_t>& v, std::uint32_t x) {
    put16(v, x & 0xFFFF);
    put16(v, x >> 16);
  };
  for (const auto& [name, data] : files) {
    const std::uint32_t offset = static_cast<std::uint32_t>(out.size());
    const std::uint32_t crc = crc32(data);
    const auto size = static_cast<std::uint32_t>(data.size());
    put32(out, kLocalFileHeader);
    for (std::uint32_t v : {20u, 0u, 0u, 0u, 0x21u}) put16(out, v);  // version, flags, method, time, date
    put32(out, crc);
    put32(out, size);
    put32(out, size);
    put16(out, static_cast<std::uint32_t>(name.size()));
    put16(out, 0);
    out.insert(out.end(), name.begin(), name.end());
    out.insert(out.end(), data.begin(), data.end());

    put32(directory, kCentralDirectoryHeader);
    for (std::uint32_t v : {20u, 20u, 0u, 0u, 0u, 0x21u}) put16(directory, v);
    put32(directory, crc);
    put32(directory, size);
    put32(directory, size);
    put16(directory, static_cast<std::uint32_t>(name.size()));
    for (int k = 0; k < 4; ++k) put16(directory, 0);  // extra, comment, disk, internal attributes
    put32(directory, 0);                              // external attributes
    put32(directory, offset);
    directory.insert(directory.end(), name.begin(), name.end());
  }
  const auto directoryOffset = static_cast<std::uint32_t>(out.size());
  out.insert(out.end(), directory.begin(), directory.end());
  put32(out, kEndOfCentralDirectory);
  put16(out, 0);
  put16(out, 0);
  put16(out, static_cast<std::uint32_t>(files.size()));
  put16(out, static_cast<std::uint32_t>(files.size()));
  put32(out, static_cast<std::uint32_t>(directory.size()));
  put32(out, directoryOffset);
  put16(out, 0);
  return out;
}

}  // namespace standee::authoring
