// Reading whole files with a size limit, the first step of every loader.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "standee/runtime/expected.h"

namespace standee {

/// Reads the whole file. Refuses (without reading) files larger than maxBytes, folders and
/// anything that is not a regular file. Errors name the file.
Expected<std::vector<std::uint8_t>> readFileBytes(const std::filesystem::path& path, std::uint64_t maxBytes);

/// Same as readFileBytes, as text.
Expected<std::string> readFileText(const std::filesystem::path& path, std::uint64_t maxBytes);

/// Display form of a path for messages (generic separators).
std::string displayPath(const std::filesystem::path& path);

}  // namespace standee
