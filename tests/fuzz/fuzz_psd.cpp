// The Photoshop importer (readPsdBytes: the header, the layer records and their extra data,
// groups, RLE, raw and ZIP channels at 8 and 16 bits). Built when core/authoring has import_art.h.
#include <cstdint>
#include <span>

#include "fuzz_support.h"
#include "standee/authoring/import/import_art.h"
#include "standee/runtime/limits.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace standee;
  auto art = authoring::readPsdBytes(std::span<const std::uint8_t>(data, size), "fuzz.psd");
  if (!art) {
    fuzz::require(!art.error().message().empty(), "a refused Photoshop file says why");
    return 0;
  }
  fuzz::require(art->stack.canvasWidth > 0 && art->stack.canvasWidth <= limits::kMaxCanvasSide &&
                    art->stack.canvasHeight > 0 && art->stack.canvasHeight <= limits::kMaxCanvasSide,
                "an imported document's canvas is within the limits");
  return 0;
}
