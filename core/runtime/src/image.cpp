#include "standee/runtime/image.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"
#include "stb_png.h"

namespace standee {
namespace {

constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

bool hasPngSignature(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= kPngSignature.size() && std::equal(kPngSignature.begin(), kPngSignature.end(), bytes.begin());
}

std::uint32_t be32(const std::uint8_t* at) {
  return (std::uint32_t{at[0]} << 24) | (std::uint32_t{at[1]} << 16) | (std::uint32_t{at[2]} << 8) |
         std::uint32_t{at[3]};
}

// What a walk over the chunks finds, without decoding. The walk stops at the first chunk that
// does not fit (stb reports that one itself).
struct PngChunks {
  std::uint64_t idatBytes = 0;     ///< Compressed image data, all IDAT chunks together.
  std::vector<std::uint8_t> copy;  ///< The PNG without its empty IDAT chunks; empty when it has none.
};

// Empty IDAT chunks carry nothing, but stb_image copies an empty first one with
// memcpy(nullptr, ..., 0), undefined behaviour found by fuzzing: they are dropped.
PngChunks walkChunks(std::span<const std::uint8_t> bytes) {
  PngChunks out;
  std::size_t at = kPngSignature.size();
  std::size_t copied = 0;  // bytes[0, copied) are in out.copy, or nothing while it is empty
  // stb reads a chunk's length and type (8 bytes), its data, then its CRC: an empty IDAT is
  // dropped even when its CRC is cut off (stb would copy it before finding that out).
  while (bytes.size() - at >= 8) {
    const std::uint32_t length = be32(bytes.data() + at);
    const bool idat = std::memcmp(bytes.data() + at + 4, "IDAT", 4) == 0;
    if (idat && length == 0) {
      out.copy.insert(out.copy.end(), bytes.begin() + static_cast<std::ptrdiff_t>(copied),
                      bytes.begin() + static_cast<std::ptrdiff_t>(at));
      copied = std::min(at + 12, bytes.size());
      at = copied;
      continue;
    }
    if (bytes.size() - at < 12 || length > bytes.size() - at - 12) break;
    if (idat) out.idatBytes += length;
    at += 12 + length;
  }
  if (copied > 0) out.copy.insert(out.copy.end(), bytes.begin() + static_cast<std::ptrdiff_t>(copied), bytes.end());
  return out;
}

// Deflate cannot expand data by more than about 1032 to 1: image data this short cannot fill the
// rows the header claims (at least one bit a pixel and a filter byte a row), so the PNG is refused
// before stb allocates those rows.
constexpr std::uint64_t kMaxDeflateRatio = 1100;

struct PngFree {
  void operator()(unsigned char* data) const { detail::pngFree(data); }
};

}  // namespace

Expected<ImageSize> probePng(std::span<const std::uint8_t> bytes, std::string_view fileName) {
  const std::string name(fileName);
  if (!hasPngSignature(bytes)) return Error{name, "", "not a PNG file (bad signature)"};
  // The IHDR chunk is first and fixed: width and height are big-endian at bytes 16..23.
  if (bytes.size() < 33) return Error{name, "", "PNG file is truncated (no complete header)"};
  if (std::memcmp(bytes.data() + 12, "IHDR", 4) != 0) return Error{name, "", "PNG file has no IHDR header chunk"};
  const std::uint32_t width = be32(bytes.data() + 16);
  const std::uint32_t height = be32(bytes.data() + 20);
  if (width == 0 || height == 0) return Error{name, "", "PNG header claims an empty image"};
  if (width > static_cast<std::uint32_t>(limits::kMaxImageSide) ||
      height > static_cast<std::uint32_t>(limits::kMaxImageSide)) {
    return Error{name, "",
                 "image is " + std::to_string(width) + "x" + std::to_string(height) + " pixels, over the limit of " +
                     std::to_string(limits::kMaxImageSide) + " per side"};
  }
  const std::uint64_t decoded = std::uint64_t{width} * height * 4;
  if (decoded > limits::kMaxDecodedImageBytes) {
    return Error{name, "",
                 "image is " + std::to_string(width) + "x" + std::to_string(height) + " pixels (" +
                     std::to_string(decoded >> 20) + " MiB decoded), over the limit of " +
                     std::to_string(limits::kMaxDecodedImageBytes >> 20) + " MiB"};
  }
  return ImageSize{static_cast<int>(width), static_cast<int>(height)};
}

Expected<Image> decodePng(std::span<const std::uint8_t> bytes, std::string_view fileName) {
  auto size = probePng(bytes, fileName);
  if (!size) return size.error();
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    return Error{std::string(fileName), "", "PNG file too large"};
  }
  const PngChunks chunks = walkChunks(bytes);
  const std::uint64_t minRowBytes =
      std::uint64_t(size->height) * (1 + (std::uint64_t(size->width) + 7) / 8);  // 1 bit a pixel
  if (chunks.idatBytes * kMaxDeflateRatio + 1024 < minRowBytes) {
    return Error{std::string(fileName), "",
                 "corrupt PNG: " + std::to_string(chunks.idatBytes) + " bytes of image data cannot hold " +
                     std::to_string(size->width) + "x" + std::to_string(size->height) + " pixels"};
  }
  if (!chunks.copy.empty()) bytes = chunks.copy;
  int width = 0;
  int height = 0;
  const char* reason = nullptr;
  std::unique_ptr<unsigned char, PngFree> data(detail::pngDecode(bytes.data(), static_cast<int>(bytes.size()),
                                                                 size->width, size->height, &width, &height, &reason));
  if (!data) {
    return Error{std::string(fileName), "", std::string("corrupt PNG: ") + (reason ? reason : "decoder failed")};
  }
  if (width != size->width || height != size->height) {
    return Error{std::string(fileName), "", "corrupt PNG: decoded size differs from its header"};
  }
  Image image(width, height);
  std::memcpy(image.rgba.data(), data.get(), image.rgba.size());
  return image;
}

Expected<Image> loadPng(const std::filesystem::path& path) {
  auto bytes = readFileBytes(path, limits::kMaxImageFileBytes);
  if (!bytes) return bytes.error();
  return decodePng(*bytes, displayPath(path));
}

std::vector<std::uint8_t> encodePng(const Image& image) {
  STANDEE_ASSERT(!image.empty() && image.rgba.size() == static_cast<std::size_t>(image.width) * image.height * 4,
                 "standee::encodePng(): image is empty or its pixel buffer has the wrong size");
  std::vector<std::uint8_t> out;
  detail::pngEncode(image.rgba.data(), image.width, image.height, out);
  return out;
}

PixelRect opaqueBounds(const Image& image) {
  int minX = image.width, minY = image.height, maxX = -1, maxY = -1;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.alpha(x, y) == 0) continue;
      minX = std::min(minX, x);
      maxX = std::max(maxX, x);
      minY = std::min(minY, y);
      maxY = std::max(maxY, y);
    }
  }
  if (maxX < 0) return {};
  return {minX, minY, maxX - minX + 1, maxY - minY + 1};
}

Image crop(const Image& image, const PixelRect& rect) {
  STANDEE_ASSERT(rect.x >= 0 && rect.y >= 0 && rect.x + rect.width <= image.width &&
                     rect.y + rect.height <= image.height && !rect.empty(),
                 "standee::crop(): rectangle is empty or outside the image");
  Image out(rect.width, rect.height);
  for (int y = 0; y < rect.height; ++y) {
    std::memcpy(out.pixel(0, y), image.pixel(rect.x, rect.y + y), static_cast<std::size_t>(rect.width) * 4);
  }
  return out;
}

}  // namespace standee
