// The OpenRaster importer (readOpenRasterBytes: the zip container and its central directory,
// entry names, deflate, stack.xml, the layer PNGs). Built when core/authoring has import_art.h.
#include <cstdint>
#include <vector>

#include "fuzz_support.h"
#include "standee/authoring/import/import_art.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace standee;
  auto art = authoring::readOpenRasterBytes(std::vector<std::uint8_t>(data, data + size), "fuzz.ora");
  if (!art) {
    fuzz::require(!art.error().message().empty(), "a refused OpenRaster file says why");
    return 0;
  }
  fuzz::require(art->drawingsFound() >= 0, "an imported set counts its drawings");
  return 0;
}
