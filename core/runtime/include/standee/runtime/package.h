// Character packages: one file with everything the runtime needs (project data, drawings,
// precomputed transitions), written by `standee-cli export`, read from a path or from memory.
// The reader treats a package as hostile: bounded counts and sizes, entry names that cannot
// leave the package (no absolute paths, no "..", a small character set), newer versions refused.
//
// Layout (little-endian): magic "STDPKG\0\1", u32 version, u32 entry count, then per entry:
// u32 name length, the name (UTF-8), u64 size, the bytes. Entries: "project.json" (the
// project, drawing paths relative to the package), "drawings/<part>/<view>.png",
// "transitions/<part index>/<from view>.sdt".
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "standee/runtime/character.h"
#include "standee/runtime/expected.h"

namespace standee {

inline constexpr std::uint32_t kPackageFormatVersion = 1;

struct PackageEntry {
  std::string name;
  std::string bytes;
};

/// True if `name` is a safe entry name (relative, no "..", only [A-Za-z0-9_.-/], <= 256 bytes).
bool isSafePackageName(std::string_view name);

std::string encodePackage(const std::vector<PackageEntry>& entries);
Expected<std::vector<PackageEntry>> decodePackage(std::string_view bytes, const std::string& file);

/// Name of the transition entry of part `part` from `from`.
std::string packageTransitionName(int part, View from);

/// The character in a package (bytes in memory; `file` names it in messages).
Expected<CharacterAsset> loadCharacterPackage(std::string_view bytes, const std::string& file);

/// A built project (`.json`) or a package (any other file), by its contents.
Expected<CharacterAsset> loadCharacter(const std::filesystem::path& file);

}  // namespace standee
