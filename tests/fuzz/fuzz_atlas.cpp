// The JSON atlas importer (readAtlasBytes: TexturePacker / Aseprite frames, trimmed and rotated,
// in array or object layout). The sheet image it names is always one fixed, fully opaque
// 256x256 pattern, so every rectangle the JSON claims is checked against a real image. Built
// when core/authoring has import_art.h.
#include <cstdint>
#include <span>
#include <string>

#include "fuzz_support.h"
#include "standee/authoring/import/import_art.h"

namespace {

const standee::Image& sheet() {
  static const standee::Image image = [] {
    standee::Image out(256, 256);
    for (int y = 0; y < out.height; ++y) {
      for (int x = 0; x < out.width; ++x) {
        std::uint8_t* p = out.pixel(x, y);
        p[0] = static_cast<std::uint8_t>(x), p[1] = static_cast<std::uint8_t>(y), p[2] = 128, p[3] = 255;
      }
    }
    return out;
  }();
  return image;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace standee;
  auto art = authoring::readAtlasBytes(std::span<const std::uint8_t>(data, size), "fuzz.json",
                                       [](const std::string&) -> Expected<Image> { return sheet(); });
  if (!art) fuzz::require(!art.error().message().empty(), "a refused atlas says why");
  return 0;
}
