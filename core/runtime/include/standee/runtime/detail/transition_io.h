// Binary form of TransitionData (the build data `standee-cli build` caches beside a project and
// a package carries), and the content hash that keys it. The reader treats its input as hostile:
// every count is bounded (limits.h) and checked against the bytes left, and the result is
// validated (validateTransition) before it is returned.
//
// Layout (little-endian): magic "STDTRANS", u32 version, then the fields in declaration order;
// an array is a u64 element count followed by its elements (f64, i32 or complex as two f64).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "standee/runtime/expected.h"
#include "standee/runtime/transition.h"

namespace standee {

/// 2: the BDH field derivatives of the tree integration (version 1 files still load and are
/// integrated by least squares). 3: a morph of several pieces, each with its own BDH data, and
/// the fade layers of unpartnered pieces (version 1 and 2 files load as one piece, no fades).
/// 4: a piece may interpolate by ARAP (no BDH data).
inline constexpr std::uint32_t kTransitionFormatVersion = 4;

/// The oldest version that holds `data`: 4 with an ARAP piece, else 3 (so readers of version 3
/// keep reading every transition that needs nothing newer).
std::uint32_t transitionFormatVersionFor(const TransitionData& data);

/// Encodes `data` (byte-stable: the same data gives the same bytes) in `version`, by default
/// transitionFormatVersionFor(data). An older `version` is for tests and format samples (1 drops
/// the BDH field derivatives and integration).
std::string encodeTransition(const TransitionData& data, std::uint32_t version = 0);

/// Decodes and validates; errors name `file` and say what is wrong (truncated, newer version...).
Expected<TransitionData> decodeTransition(std::string_view bytes, const std::string& file);

/// 64-bit FNV-1a content hash, for cache keys (not for security).
class ContentHash {
 public:
  ContentHash& add(std::string_view bytes);
  ContentHash& add(const void* data, std::size_t size) {
    return add(std::string_view(static_cast<const char*>(data), size));
  }
  ContentHash& add(double value) { return add(&value, sizeof value); }
  ContentHash& add(std::int64_t value) { return add(&value, sizeof value); }
  /// Adds a string with its length, so ("ab","c") and ("a","bc") differ.
  ContentHash& addString(std::string_view text);
  [[nodiscard]] std::uint64_t value() const { return state_; }
  /// 16 lowercase hex digits.
  [[nodiscard]] std::string hex() const;

 private:
  std::uint64_t state_ = 0xcbf29ce484222325ull;
};

}  // namespace standee
