// Raw DEFLATE decoding (zip method 8), from the runtime's stb copy: used by the OpenRaster
// importer's zip reader. Bounded: the caller states the decoded size, nothing grows past it.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "standee/runtime/expected.h"

namespace standee {

/// Inflates raw DEFLATE data that must decode to exactly `decodedSize` bytes (as a zip entry's
/// header states). Errors name `fileName`: corrupt data, or a size other than the stated one.
Expected<std::vector<std::uint8_t>> inflateRaw(std::span<const std::uint8_t> compressed, std::size_t decodedSize,
                                               std::string_view fileName);

}  // namespace standee
