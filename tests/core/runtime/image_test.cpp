#include "standee/runtime/image.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstring>

#include "standee/runtime/limits.h"
#include "test_support.h"

namespace standee {
namespace {

Image gradient(int w, int h) {
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 7);
      p[1] = static_cast<std::uint8_t>(y * 13);
      p[2] = static_cast<std::uint8_t>(x ^ y);
      p[3] = static_cast<std::uint8_t>((x + y) % 2 ? 255 : 0);
    }
  }
  return image;
}

TEST(Png, EncodeDecodeRoundTripsExactly) {
  const Image image = gradient(37, 21);
  const auto bytes = encodePng(image);
  auto decoded = decodePng(bytes, "gradient.png");
  ASSERT_TRUE(decoded.ok()) << decoded.error().message();
  EXPECT_EQ(*decoded, image);
  EXPECT_EQ(encodePng(image), bytes) << "encoding must be deterministic";
}

TEST(Png, RefusesNonPngWithTheFileName) {
  const std::string text = "GIF89a not a png at all, but long enough to have a header";
  auto decoded = decodePng({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, "art/head.png");
  ASSERT_FALSE(decoded.ok());
  EXPECT_EQ(decoded.error().file, "art/head.png");
  EXPECT_NE(decoded.error().what.find("not a PNG"), std::string::npos) << decoded.error().message();
}

TEST(Png, RefusesHugeClaimsBeforeDecoding) {
  auto bytes = encodePng(gradient(4, 4));
  // Patch IHDR to claim 20000 x 20000 pixels; the probe must refuse it without decoding.
  const std::uint32_t side = 20000;
  for (int i = 0; i < 4; ++i) {
    bytes[16 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(side >> (24 - 8 * i));
    bytes[20 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(side >> (24 - 8 * i));
  }
  auto probed = probePng(bytes, "huge.png");
  ASSERT_FALSE(probed.ok());
  EXPECT_NE(probed.error().what.find("20000x20000"), std::string::npos) << probed.error().message();
  EXPECT_FALSE(decodePng(bytes, "huge.png").ok());
}

TEST(Png, RefusesDecodedSizeOverTheLimitEvenWhenSidesAreAllowed) {
  auto bytes = encodePng(gradient(4, 4));
  // 8000 x 8000 x 4 bytes = 244 MiB > the decoded limit, although each side is allowed.
  const std::uint32_t side = 8000;
  static_assert(8000 <= limits::kMaxImageSide);
  for (int i = 0; i < 4; ++i) {
    bytes[16 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(side >> (24 - 8 * i));
    bytes[20 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(side >> (24 - 8 * i));
  }
  auto probed = probePng(bytes, "big.png");
  ASSERT_FALSE(probed.ok());
  EXPECT_NE(probed.error().what.find("MiB"), std::string::npos) << probed.error().message();
}

long peakRssKb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// Small files that claim far more memory than they carry (tests/data/png/make_hostile_pngs.py):
// each is refused with an error naming it, and refusing it does not touch the memory it claims.
// (ctest runs every test in its own process, so the peak RSS starts low.)
TEST(Png, HostileFilesAreRefusedWithoutTheMemoryTheyClaim) {
  const std::filesystem::path folder = test::sourceDir() / "tests" / "data" / "png";
  const std::pair<const char*, const char*> cases[] = {
      {"bomb_16x16_inflates_64mib.png", "inflates to more than"},
      {"claims_20000x20000.png", "20000x20000"},
      {"claims_8192x4096_tiny.png", "cannot hold 8192x4096 pixels"},
      {"truncated_idat_16bit_interlaced.png", "corrupt PNG"},
  };
  for (const auto& [name, reason] : cases) {
    SCOPED_TRACE(name);
    const long before = peakRssKb();
    auto decoded = loadPng(folder / name);
    const long grownKb = peakRssKb() - before;
    EXPECT_LT(grownKb, 32 * 1024) << "loading " << name << " grew the peak RSS by " << grownKb << " KB";
    ASSERT_FALSE(decoded.ok());
    EXPECT_NE(decoded.error().file.find(name), std::string::npos) << decoded.error().message();
    EXPECT_NE(decoded.error().what.find(reason), std::string::npos) << decoded.error().message();
  }
}

// Found by fuzzing: stb_image copied an empty first IDAT chunk with memcpy(nullptr, ..., 0). Empty
// IDAT chunks carry nothing: the image decodes as if they were not there.
TEST(Png, EmptyIdatChunksAreSkipped) {
  const Image image = gradient(9, 5);
  const auto bytes = encodePng(image);
  // Insert an empty IDAT chunk (length 0, type, the CRC of the type) before the first IDAT.
  const std::uint8_t empty[12] = {0, 0, 0, 0, 'I', 'D', 'A', 'T', 0x35, 0xaf, 0x06, 0x1e};
  std::size_t idat = 8;
  while (std::memcmp(bytes.data() + idat + 4, "IDAT", 4) != 0) {
    idat += 12 + (std::size_t{bytes[idat]} << 24 | std::size_t{bytes[idat + 1]} << 16 |
                  std::size_t{bytes[idat + 2]} << 8 | bytes[idat + 3]);
  }
  std::vector<std::uint8_t> patched(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(idat));
  for (int copies = 0; copies < 2; ++copies) patched.insert(patched.end(), empty, empty + 12);
  patched.insert(patched.end(), bytes.begin() + static_cast<std::ptrdiff_t>(idat), bytes.end());
  auto decoded = decodePng(patched, "empty-idat.png");
  ASSERT_TRUE(decoded.ok()) << decoded.error().message();
  EXPECT_EQ(*decoded, image);
  // Found by fuzzing the sheet importer: an empty IDAT whose CRC is cut off at the end of the file.
  std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(idat));
  cut.insert(cut.end(), empty, empty + 11);
  auto refused = decodePng(cut, "cut.png");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().what.find("corrupt PNG"), std::string::npos) << refused.error().message();
}

TEST(Png, CorruptDataIsAnErrorNotACrash) {
  auto bytes = encodePng(gradient(16, 16));
  for (std::size_t i = 40; i < bytes.size(); i += 3) bytes[i] ^= 0x5a;
  auto decoded = decodePng(bytes, "corrupt.png");
  ASSERT_FALSE(decoded.ok());
  EXPECT_NE(decoded.error().what.find("corrupt PNG"), std::string::npos) << decoded.error().message();
  // Truncated to the signature only.
  auto truncated = decodePng(std::span<const std::uint8_t>(bytes.data(), 8), "short.png");
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.error().what.find("truncated"), std::string::npos);
}

TEST(Png, LoadNamesMissingFilesAndFolders) {
  test::TempDir dir;
  auto missing = loadPng(dir / "nope.png");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message().find("nope.png: file not found"), std::string::npos) << missing.error().message();
  auto folder = loadPng(dir.path());
  ASSERT_FALSE(folder.ok());
  EXPECT_NE(folder.error().what.find("folder"), std::string::npos);
}

TEST(ImageOps, OpaqueBoundsAndCrop) {
  Image image(10, 8);
  EXPECT_TRUE(opaqueBounds(image).empty());
  image.pixel(3, 2)[3] = 1;
  image.pixel(6, 5)[3] = 255;
  image.pixel(6, 5)[0] = 99;
  const PixelRect rect = opaqueBounds(image);
  EXPECT_EQ(rect, (PixelRect{3, 2, 4, 4}));
  const Image cropped = crop(image, rect);
  EXPECT_EQ(cropped.width, 4);
  EXPECT_EQ(cropped.height, 4);
  EXPECT_EQ(cropped.pixel(3, 3)[0], 99);
  EXPECT_EQ(cropped.alpha(0, 0), 1);
}

}  // namespace
}  // namespace standee
