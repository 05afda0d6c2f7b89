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
/// 4: a piece may interpolate by ARAP (no BDH data). 5: a BDH piece's tabulated rho(t)
/// (BdhTransition::rhoTable), and with it the boundary samples may be left out.
inline constexpr std::uint32_t kTransitionFormatVersion = 6;

/// The oldest version that holds `data`: 5 with a rho table, else 4 with an ARAP piece, else 3
/// (so readers of version 3 keep reading every transition that needs nothing newer).
std::uint32_t transitionFormatVersionFor(const TransitionData& data);

/// How encodeTransition() stores a transition (version 5 on).
enum class TransitionEncoding : std::uint8_t {
  kExact = 0,  ///< Every value as built, f64 (the build cache).
  /// What the runtime needs, small (packages): real arrays in fixed point at a step per field
  /// (positions 1/1024 px), integer arrays in the bits their range needs, the BDH fields the
  /// reader derives exactly from the morph arrays (deriveBdhFields) left out, and the boundary
  /// samples left out where a rho table stands in for them.
  kRuntime = 1,
};

/// Encodes `data` (byte-stable: the same data gives the same bytes) in `version`, by default
/// transitionFormatVersionFor(data) (5 for the runtime encoding). An older `version` is for tests
/// and format samples (1 drops the BDH field derivatives and integration).
std::string encodeTransition(const TransitionData& data, std::uint32_t version = 0,
                             TransitionEncoding encoding = TransitionEncoding::kExact);

/// The BDH fields of a morph piece that follow from the morph arrays: the keyframes (the piece's
/// mesh at t = 0 and t = 1 in the working frame, y mirrored if `mirrorY`), the unique edges of
/// its triangles, the edge vectors of keyframe 0 (the domain) and its lumped area weights. The
/// build makes them so; the runtime encoding relies on it only where they match bit for bit.
struct DerivedBdhFields {
  Eigen::VectorXcd keyframe0, keyframe1;
  Eigen::MatrixX2i edges;
  Eigen::VectorXcd edgeDelta;
  Eigen::VectorXd vertexWeight;
};
DerivedBdhFields deriveBdhFields(const TransitionData& data, const MorphPiece& piece, bool mirrorY);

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
