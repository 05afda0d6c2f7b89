// The grid sprite-sheet importer (readGridSheet: rows = the eight views, columns = frames) on a
// PNG decoded from the input: the grid geometry comes from whatever size the PNG has. The first
// input byte picks the column count (0: square cells). Built when core/authoring has import_art.h.
#include <cstdint>
#include <span>

#include "fuzz_support.h"
#include "standee/authoring/import/import_art.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace standee;
  if (size < 1) return 0;
  authoring::ImportOptions options;
  options.gridColumns = data[0] % 9;
  auto image = decodePng(std::span<const std::uint8_t>(data + 1, size - 1), "fuzz.png");
  if (!image) return 0;
  auto art = authoring::readGridSheet(*image, "part", "fuzz.png", nullptr, nullptr, options);
  if (!art) fuzz::require(!art.error().message().empty(), "a refused sheet says why");
  return 0;
}
