// The PNG decode path (decodePng: header probe and limits, then stb_image's PNG decoder).
// Properties: a decoded image is within the limits and matches its header; re-encoding it and
// decoding again gives the same pixels.
#include <cstdint>
#include <span>

#include "fuzz_support.h"
#include "standee/runtime/image.h"
#include "standee/runtime/limits.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace standee;
  const std::span<const std::uint8_t> bytes(data, size);
  auto image = decodePng(bytes, "fuzz.png");
  if (!image) return 0;
  auto header = probePng(bytes, "fuzz.png");
  standee::fuzz::require(header.ok() && header->width == image->width && header->height == image->height,
                         "the decoded size is the header's");
  standee::fuzz::require(image->width <= limits::kMaxImageSide && image->height <= limits::kMaxImageSide &&
                             image->rgba.size() <= limits::kMaxDecodedImageBytes,
                         "a decoded image is within the limits");
  auto again = decodePng(encodePng(*image), "again.png");
  standee::fuzz::require(again.ok() && *again == *image, "encode then decode gives the same pixels");
  return 0;
}
