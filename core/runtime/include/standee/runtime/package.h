// Character packages: one file with everything the runtime needs (project data, drawings,
// precomputed transitions), written by `standee-cli export`, read from a path or from memory.
// The reader treats a package as hostile: bounded counts and sizes, entry names that cannot
// leave the package (no absolute paths, no "..", a small character set), newer versions refused.
//
// Layout (little-endian): magic "STDPKG\0\1", u32 version, u32 entry count, then per entry:
// u32 name length, the name (UTF-8), u64 size, the bytes. Entries (docs/format.md, "Character
// packages"): "project.json" (the project), the drawings, "transitions/<part index>/<from
// view>.sdt". Version 2 stores the drawings as atlas pages "atlas/<page>.png" and the table
// "atlas/table.bin"; version 1 (still read) stored one "drawings/<part>/<view>.png" per drawing.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "standee/runtime/character.h"
#include "standee/runtime/expected.h"

namespace standee {

/// Version 3: the project may have clips and drawing frames; the entries of the frame parts
/// (expandDrawingFrames) follow the parts' (part index = expanded part). Version 4: its project
/// may be of project format 3. Version 5: its transitions are of transition format 5, in the
/// runtime encoding (TransitionEncoding::kRuntime), as every export since writes them. A package
/// is written in the oldest version that holds it (packageVersionFor), so older readers load what
/// they can.
inline constexpr std::uint32_t kPackageFormatVersion = 5;
/// The oldest package format version the loader reads.
inline constexpr std::uint32_t kOldestPackageFormatVersion = 1;
/// The version a package of this project is written in: 2; 3 when it is animated; 4 when the
/// project needs project format 3; 5 with `runtimeTransitions` (transitions in the runtime encoding).
std::uint32_t packageVersionFor(const Project& project, bool runtimeTransitions = false);
/// The atlas table entry, and its own format version.
inline constexpr const char* kPackageAtlasTable = "atlas/table.bin";
inline constexpr std::uint32_t kAtlasTableVersion = 1;

struct PackageEntry {
  std::string name;
  std::string bytes;
};

/// True if `name` is a safe entry name (relative, no "..", only [A-Za-z0-9_.-/], <= 256 bytes).
bool isSafePackageName(std::string_view name);

/// `version` is for tests that need a package of an older format.
std::string encodePackage(const std::vector<PackageEntry>& entries, std::uint32_t version = kPackageFormatVersion);
Expected<std::vector<PackageEntry>> decodePackage(std::string_view bytes, const std::string& file);

/// Name of the transition entry of part `part` from `from`.
std::string packageTransitionName(int part, View from);

/// Name of atlas page `page`.
std::string packageAtlasPageName(int page);
/// The atlas table of a layout of `parts` parts (rects: partViewSlot(part, view)), and back. The reader
/// checks counts against the table size, every index, and that each rect is inside its page
/// (`pages`: the page sizes read from the pages' PNG headers); `presence` (partViewSlot(part, view)) says
/// which part views must have exactly one rect, the others none.
std::string encodeAtlasTable(const AtlasLayout& layout);
Expected<AtlasLayout> decodeAtlasTable(std::string_view bytes, const std::vector<ImageSize>& pages,
                                       const std::vector<bool>& presence, const std::string& file);
/// The page count an atlas table claims (checked against the limits), read before the pages.
Expected<std::uint32_t> atlasTablePageCount(std::string_view bytes, const std::string& file);

/// The character in a package (bytes in memory; `file` names it in messages).
Expected<CharacterAsset> loadCharacterPackage(std::string_view bytes, const std::string& file);

/// A built project (`.json`) or a package (any other file), by its contents.
Expected<CharacterAsset> loadCharacter(const std::filesystem::path& file);

}  // namespace standee
