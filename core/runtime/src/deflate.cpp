#include "standee/runtime/detail/deflate.h"

#include <climits>
#include <string>

#include "stb_png.h"

namespace standee {

Expected<std::vector<std::uint8_t>> inflateRaw(std::span<const std::uint8_t> compressed, std::size_t decodedSize,
                                               std::string_view fileName) {
  if (compressed.size() > static_cast<std::size_t>(INT_MAX) || decodedSize > static_cast<std::size_t>(INT_MAX) - 1)
    return Error{std::string(fileName), "", "compressed entry is too large"};
  // One spare byte: stb fails when the output is full before the stream ends, so a stream that
  // decodes to more than stated shows up as decodedSize + 1 bytes or as a failure.
  std::vector<std::uint8_t> out(decodedSize + 1);
  // stb 2.27 (Debian 12) fails a stream whose last codes sit in its final two bytes: it refuses to
  // read past the end even though those bits are never used (in PNGs the Adler-32 follows, so it
  // never shows there). Eight zero bytes of padding stand in for that trailer.
  std::vector<std::uint8_t> padded(compressed.begin(), compressed.end());
  padded.resize(padded.size() + 8, 0);
  const int produced =
      detail::inflateRaw(padded.data(), static_cast<int>(padded.size()), out.data(), static_cast<int>(out.size()));
  if (produced < 0) return Error{std::string(fileName), "", "compressed data is corrupt (deflate)"};
  if (static_cast<std::size_t>(produced) != decodedSize) {
    return Error{std::string(fileName), "",
                 "decompressed to " + std::string(static_cast<std::size_t>(produced) > decodedSize ? "more" : "fewer") +
                     " bytes than its header states (" + std::to_string(decodedSize) + ")"};
  }
  out.pop_back();
  return out;
}

}  // namespace standee
