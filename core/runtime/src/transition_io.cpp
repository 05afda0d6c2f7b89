#include "standee/runtime/detail/transition_io.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "standee/runtime/limits.h"
#include "standee/runtime/mesh2.h"

namespace standee {

static_assert(std::endian::native == std::endian::little, "the build data format is little-endian");

namespace {

constexpr char kMagic[8] = {'S', 'T', 'D', 'T', 'R', 'A', 'N', 'S'};

// The format is written once, as the field visitors below (marginFields, bdhFields,
// transitionFields), each serving both directions: with a Writer every call appends a field, with
// a Reader it reads the same field back (checking sizes, shapes and enumerations) into the data.
// `Field<IO, T>` is `const T` when writing and `T` when reading.

// Fixed-point steps of the runtime encoding (TransitionEncoding::kRuntime), in each field's units.
// The exporter checks the result against the exact data (maxTransitionPositionChange).
constexpr double kExact = 0.0;                      // stored as f64 in either encoding
constexpr double kPixelStep = 1.0 / 1024;           // canvas and drawing pixels
constexpr double kFieldStep = 1.0 / 16384;          // log f_z, nu and eta (dimensionless)
constexpr double kDerivativeStep = 1.0 / 65536;     // their derivatives d/dz (per pixel)
constexpr double kWeightStep = 1.0 / (1ull << 32);  // centroid weights
constexpr double kFractionStep = 1.0 / (1 << 24);   // anchor weights, margin coordinates, edge weights
constexpr double kSampleStep = 1.0 / (1 << 20);     // boundary samples (statistics only)
constexpr int kMaxFixedPointBits = 52;

// Which BDH fields the runtime encoding left out because the reader derives them
// (deriveBdhFields): bit 0 the keyframes, 1 the edges, 2 the edge vectors, 3 the centroid weights.
enum DerivedField : std::uint8_t {
  kDerivedKeyframes = 1,
  kDerivedEdges = 2,
  kDerivedEdgeDelta = 4,
  kDerivedWeights = 8
};

// A real column of an array: column c of a real matrix, or component (c / 2, c % 2) of a complex one.
template <class Matrix>
constexpr int componentsOf() {
  return std::is_same_v<typename Matrix::Scalar, std::complex<double>> ? 2 : 1;
}
template <class Matrix>
double component(const Matrix& m, Eigen::Index r, Eigen::Index c) {
  if constexpr (componentsOf<Matrix>() == 2) {
    const auto& z = m(r, c / 2);
    return c % 2 == 0 ? z.real() : z.imag();
  } else {
    return static_cast<double>(m(r, c));
  }
}
template <class Matrix>
void setComponent(Matrix& m, Eigen::Index r, Eigen::Index c, double value) {
  if constexpr (componentsOf<Matrix>() == 2) {
    auto& z = m(r, c / 2);
    z = c % 2 == 0 ? std::complex<double>(value, z.imag()) : std::complex<double>(z.real(), value);
  } else {
    m(r, c) = static_cast<typename Matrix::Scalar>(value);
  }
}

class Writer {
 public:
  static constexpr bool kReading = false;
  std::string bytes;
  bool compact = false;

  template <class Stored, class T>
  void scalar(const T& value) {
    const auto stored = static_cast<Stored>(value);
    bytes.append(reinterpret_cast<const char*>(&stored), sizeof stored);
  }
  void flag(const bool& value) { scalar<std::uint8_t>(value ? 1 : 0); }
  template <class Stored, class Enum>
  void enumeration(const Enum& value, Enum /*last*/, const char* /*unknown*/) {
    scalar<Stored>(static_cast<Stored>(value));
  }
  void string(const std::string& s) {
    scalar<std::uint64_t>(s.size());
    bytes.append(s);
  }
  /// An array; in the compact encoding a real one is stored in fixed point at `step` (kExact: as
  /// f64) and an integer one in as few bits as its range needs.
  template <class Matrix>
  void matrix(const Matrix& m, double step = kExact) {
    scalar<std::uint64_t>(static_cast<std::uint64_t>(m.rows()));
    scalar<std::uint64_t>(static_cast<std::uint64_t>(m.cols()));
    constexpr bool integral = std::is_same_v<typename Matrix::Scalar, int>;
    if (compact && (integral || step > 0.0)) {
      fixedPoint(m, integral ? 1.0 : step);
      return;
    }
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      for (Eigen::Index c = 0; c < m.cols(); ++c) element(m(r, c));
    }
  }
  void at(const char* /*where*/) {}

 private:
  // Per real column: its origin (the minimum), step and bit count (f64, f64, u8; integers: i64
  // origin, u8 bits, step 1); then every value as an unsigned offset from its column's origin in
  // its column's bits, row by row, least significant bit first, padded to a byte.
  template <class Matrix>
  void fixedPoint(const Matrix& m, double step) {
    constexpr bool integral = std::is_same_v<typename Matrix::Scalar, int>;
    const Eigen::Index columns = m.cols() * componentsOf<Matrix>();
    // Offsets by row, then column; each column's bits are those of its largest offset actually
    // used, so that decoding and encoding again gives the same bytes.
    std::vector<std::uint64_t> offsets(static_cast<std::size_t>(m.rows() * columns));
    std::vector<int> bits(static_cast<std::size_t>(columns));
    for (Eigen::Index c = 0; c < columns; ++c) {
      double lo = 0.0, hi = 0.0;
      for (Eigen::Index r = 0; r < m.rows(); ++r) {
        const double v = component(m, r, c);
        STANDEE_ASSERT(std::isfinite(v), "standee::encodeTransition(): a value is not finite");
        lo = r == 0 ? v : std::min(lo, v);
        hi = r == 0 ? v : std::max(hi, v);
      }
      const double most = std::ldexp(1.0, kMaxFixedPointBits) - 1.0;
      const double columnStep = std::ceil((hi - lo) / step) > most ? (hi - lo) / most : step;
      std::uint64_t largest = 0;
      for (Eigen::Index r = 0; r < m.rows(); ++r) {
        const double offset = std::clamp(std::round((component(m, r, c) - lo) / columnStep), 0.0, most);
        largest =
            std::max(largest, offsets[static_cast<std::size_t>(r * columns + c)] = static_cast<std::uint64_t>(offset));
      }
      bits[static_cast<std::size_t>(c)] = std::bit_width(largest);
      if (integral) {
        scalar<std::int64_t>(static_cast<std::int64_t>(lo));
      } else {
        scalar<double>(lo);
        scalar<double>(columnStep);
      }
      scalar<std::uint8_t>(bits[static_cast<std::size_t>(c)]);
    }
    // At most 52 bits join fewer than 8 pending ones, so the 64-bit buffer never overflows.
    std::uint64_t buffer = 0;
    int pending = 0;
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      buffer |= offsets[i] << pending;
      pending += bits[i % static_cast<std::size_t>(columns)];
      for (; pending >= 8; pending -= 8, buffer >>= 8) scalar<std::uint8_t>(static_cast<std::uint8_t>(buffer & 0xff));
    }
    if (pending > 0) scalar<std::uint8_t>(static_cast<std::uint8_t>(buffer & 0xff));
  }

  void element(double v) { scalar<double>(v); }
  void element(int v) { scalar<std::int32_t>(v); }
  void element(std::complex<double> v) {
    scalar<double>(v.real());
    scalar<double>(v.imag());
  }
};

class Reader {
 public:
  static constexpr bool kReading = true;
  Reader(std::string_view bytes, const std::string& file) : bytes_(bytes), file_(file) {}

  [[nodiscard]] bool failed() const { return !problem_.empty(); }
  [[nodiscard]] Error error() const { return Error{file_, where_, problem_}; }
  void at(const char* where) {
    if (!failed()) where_ = where;
  }
  void fail(std::string what) {
    if (problem_.empty()) problem_ = std::move(what);
  }

  template <class Stored, class T>
  void scalar(T& value) {
    Stored stored{};
    if (take(sizeof stored)) std::memcpy(&stored, bytes_.data() + offset_ - sizeof stored, sizeof stored);
    value = static_cast<T>(stored);
  }
  template <class Stored>
  Stored scalar() {
    Stored value{};
    scalar<Stored>(value);
    return value;
  }
  void flag(bool& value) { value = scalar<std::uint8_t>() != 0; }
  /// An enumeration stored as `Stored`, refused past `last` with "unknown ...".
  template <class Stored, class Enum>
  void enumeration(Enum& value, Enum last, const char* unknown) {
    const auto stored = scalar<Stored>();
    if (failed()) return;
    if (stored > static_cast<Stored>(last)) {
      fail(std::string(unknown) + (sizeof(Stored) == 1 ? " " + std::to_string(stored) : ""));
      return;
    }
    value = static_cast<Enum>(stored);
  }
  void string(std::string& s) {
    const auto size = count(1);
    if (failed() || !take(size)) return;
    s = std::string(bytes_.substr(offset_ - size, size));
  }
  bool compact = false;

  template <class Matrix>
  void matrix(Matrix& m, double step = kExact) {
    const auto rows = scalar<std::uint64_t>();
    const auto cols = scalar<std::uint64_t>();
    if (failed()) return;
    constexpr auto fixedCols = Matrix::ColsAtCompileTime;
    if ((fixedCols != Eigen::Dynamic && cols != static_cast<std::uint64_t>(fixedCols)) ||
        (Matrix::RowsAtCompileTime == 1 && rows != 1) || (Matrix::ColsAtCompileTime == 1 && cols != 1)) {
      fail("an array has the wrong shape");
      return;
    }
    if (rows > limits::kMaxTransitionArrayElements || cols > limits::kMaxTransitionArrayElements ||
        rows * cols > limits::kMaxTransitionArrayElements) {
      fail("an array has an absurd size (" + std::to_string(rows) + " x " + std::to_string(cols) + ")");
      return;
    }
    using Scalar = typename Matrix::Scalar;
    constexpr bool integral = std::is_same_v<Scalar, int>;
    if (compact && (integral || step > 0.0)) {
      fixedPoint(m, rows, cols);
      return;
    }
    constexpr std::size_t elementBytes = integral ? 4 : sizeof(Scalar);
    if (rows * cols * elementBytes > bytes_.size() - offset_) {
      fail("the file is truncated");
      return;
    }
    m.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      for (Eigen::Index c = 0; c < m.cols(); ++c) element(m(r, c));
    }
  }
  [[nodiscard]] bool atEnd() const { return offset_ == bytes_.size(); }

 private:
  template <class Matrix>
  void fixedPoint(Matrix& m, std::uint64_t rows, std::uint64_t cols) {
    constexpr bool integral = std::is_same_v<typename Matrix::Scalar, int>;
    const std::uint64_t columns = cols * componentsOf<Matrix>();
    std::vector<double> origin, steps;
    std::vector<int> bits;
    std::uint64_t rowBits = 0;
    for (std::uint64_t c = 0; c < columns && !failed(); ++c) {
      double lo = 0.0, step = 1.0;
      if (integral) {
        lo = static_cast<double>(scalar<std::int64_t>());
      } else {
        lo = scalar<double>();
        step = scalar<double>();
      }
      const int b = scalar<std::uint8_t>();
      if (failed()) return;
      if (b > (integral ? 32 : kMaxFixedPointBits) || !std::isfinite(lo) || !std::isfinite(step) || step <= 0.0) {
        fail("a fixed-point array is malformed");
        return;
      }
      origin.push_back(lo);
      steps.push_back(step);
      bits.push_back(b);
      rowBits += static_cast<std::uint64_t>(b);
    }
    if (failed()) return;
    if (rows > 0 && rowBits > (bytes_.size() - offset_) * 8 / rows) {
      fail("the file is truncated");
      return;
    }
    m.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    if constexpr (!integral) m.setZero();
    const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data()) + offset_;
    const std::size_t available = static_cast<std::size_t>((rows * rowBits + 7) / 8);
    std::uint64_t bit = 0;
    for (std::uint64_t r = 0; r < rows; ++r) {
      for (std::uint64_t c = 0; c < columns; ++c) {
        // At most 52 bits from any bit offset fit one 8-byte window.
        std::uint64_t window = 0;
        const std::size_t byte = static_cast<std::size_t>(bit / 8);
        if (bits[c] > 0) std::memcpy(&window, data + byte, std::min<std::size_t>(8, available - byte));
        const std::uint64_t q = bits[c] == 0 ? 0 : (window >> (bit % 8)) & ((std::uint64_t{1} << bits[c]) - 1);
        bit += static_cast<std::uint64_t>(bits[c]);
        const double value = origin[c] + static_cast<double>(q) * steps[c];
        if (integral && (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())) {
          fail("an index is out of range");
          return;
        }
        setComponent(m, static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c), value);
      }
    }
    offset_ += static_cast<std::size_t>((bit + 7) / 8);
  }

  bool take(std::size_t size) {
    if (failed()) return false;
    if (size > bytes_.size() - offset_) {
      fail("the file is truncated");
      return false;
    }
    offset_ += size;
    return true;
  }
  // An element count, bounded by the limits and by the bytes left at `elementBytes` each.
  std::uint64_t count(std::size_t elementBytes) {
    const auto n = scalar<std::uint64_t>();
    if (failed()) return 0;
    if (n > limits::kMaxTransitionArrayElements) {
      fail("an array has an absurd size (" + std::to_string(n) + ")");
      return 0;
    }
    if (n * elementBytes > bytes_.size() - offset_) {
      fail("the file is truncated");
      return 0;
    }
    return n;
  }
  void element(double& v) { scalar<double>(v); }
  void element(int& v) { scalar<std::int32_t>(v); }
  void element(std::complex<double>& v) {
    double re = 0, im = 0;
    scalar<double>(re);
    scalar<double>(im);
    v = {re, im};
  }

  std::string_view bytes_;
  std::string file_;
  std::size_t offset_ = 0;
  std::string where_ = "header";
  std::string problem_;
};

template <class IO, class T>
using Field = std::conditional_t<IO::kReading, T, const T>;

template <class IO>
void marginFields(IO& io, Field<IO, MarginLayer>& m) {
  io.matrix(m.rest, kPixelStep);
  io.matrix(m.uv, kPixelStep);
  io.matrix(m.cut, kFractionStep);
  io.matrix(m.triangles);
  io.matrix(m.glue);
  io.matrix(m.anchors);
  io.matrix(m.anchorWeights, kFractionStep);
}

}  // namespace

DerivedBdhFields deriveBdhFields(const TransitionData& d, const MorphPiece& piece, bool mirrorY) {
  DerivedBdhFields out;
  const TriMesh2 domain = morphPieceMesh(d, piece, 0);
  out.keyframe0 = toComplex(domain.vertices);
  out.keyframe1 = toComplex(morphPieceMesh(d, piece, 1).vertices);
  if (mirrorY) {
    out.keyframe0 = out.keyframe0.conjugate();
    out.keyframe1 = out.keyframe1.conjugate();
  }
  out.edges = uniqueEdges(domain.triangles, domain.vertexCount());
  out.edgeDelta.resize(out.edges.rows());
  for (Eigen::Index e = 0; e < out.edges.rows(); ++e)
    out.edgeDelta[e] = out.keyframe0[out.edges(e, 1)] - out.keyframe0[out.edges(e, 0)];
  out.vertexWeight = lumpedAreaWeights(domain);
  return out;
}

namespace {

// The BDH fields of `b` that deriveBdhFields() reproduces exactly (DerivedField bits).
std::uint8_t derivableFields(const TransitionData& d, const MorphPiece& piece) {
  const BdhTransition& b = piece.bdh;
  const DerivedBdhFields derived = deriveBdhFields(d, piece, b.mirrorY);
  auto same = [](const auto& x, const auto& y) { return x.rows() == y.rows() && x.cols() == y.cols() && x == y; };
  std::uint8_t mask = 0;
  if (same(derived.keyframe0, b.keyframe0) && same(derived.keyframe1, b.keyframe1)) mask |= kDerivedKeyframes;
  if (same(derived.edges, b.edges)) mask |= kDerivedEdges;
  if ((mask & kDerivedEdges) && (mask & kDerivedKeyframes) && same(derived.edgeDelta, b.edgeDelta))
    mask |= kDerivedEdgeDelta;
  if (same(derived.vertexWeight, b.vertexWeight)) mask |= kDerivedWeights;
  return mask;
}

template <class IO>
void bdhFields(IO& io, Field<IO, BdhTransition>& b, std::uint32_t version, std::uint8_t derived = 0) {
  // The boundary samples feed only the statistics once a rho table stands in for them, so the
  // runtime encoding leaves them out.
  bool samples = !io.compact || b.rhoTable.size() == 0;
  if (io.compact) io.flag(samples);
  io.template enumeration<std::uint32_t>(b.variant, BdhVariant::kMetric, "unknown BDH variant");
  if (version >= 2) {
    io.template enumeration<std::uint32_t>(b.integration, BdhIntegration::kLeastSquares, "unknown BDH integration");
  } else if constexpr (IO::kReading) {
    b.integration = BdhIntegration::kLeastSquares;  // version 1 stored no field derivatives
  }
  io.flag(b.mirrorY);
  io.template scalar<std::int32_t>(b.vertexCount);
  if (!(derived & kDerivedEdges)) io.matrix(b.edges);
  if (!(derived & kDerivedEdgeDelta)) io.matrix(b.edgeDelta, kPixelStep);
  if (version >= 3) io.matrix(b.edgeWeight, kFractionStep);
  if (!(derived & kDerivedWeights)) io.matrix(b.vertexWeight, kWeightStep);
  io.matrix(b.log0, kFieldStep);
  io.matrix(b.log1, kFieldStep);
  io.matrix(b.second0, kFieldStep);
  io.matrix(b.second1, kFieldStep);
  if (version >= 2) {
    io.matrix(b.dlog0, kDerivativeStep);
    io.matrix(b.dlog1, kDerivativeStep);
    io.matrix(b.dsecond0, kDerivativeStep);
    io.matrix(b.dsecond1, kDerivativeStep);
  }
  io.template scalar<std::int32_t>(b.segments);
  io.template scalar<std::int32_t>(b.degree);
  io.matrix(b.logNodes, kFieldStep);
  if (version >= 2) io.matrix(b.dlogNodes, kDerivativeStep);
  if (samples) {
    io.matrix(b.sampleLogAbs0, kSampleStep);
    io.matrix(b.sampleLogAbs1, kSampleStep);
    io.matrix(b.sampleSecond0, kSampleStep);
    io.matrix(b.sampleSecond1, kSampleStep);
    io.matrix(b.sampleLogAbsNodes, kSampleStep);
  }
  io.flag(b.useRho);
  io.template scalar<double>(b.boundK);
  io.template scalar<double>(b.boundSigma1);
  io.template scalar<double>(b.boundSigma2);
  if (version >= 5) io.matrix(b.rhoTable);
  if (!(derived & kDerivedKeyframes)) {
    io.matrix(b.keyframe0, kPixelStep);
    io.matrix(b.keyframe1, kPixelStep);
  }
}

template <class IO>
void pieceFields(IO& io, Field<IO, MorphPiece>& piece, std::uint32_t version, std::uint8_t& derived) {
  io.template scalar<std::int32_t>(piece.firstVertex);
  io.template scalar<std::int32_t>(piece.vertexCount);
  io.template scalar<std::int32_t>(piece.firstOutline);
  io.template scalar<std::int32_t>(piece.outlineCount);
  if (version >= 4) {
    io.template enumeration<std::uint8_t>(piece.interpolation, PieceInterpolation::kArap,
                                          "unknown piece interpolation");
    if (piece.interpolation == PieceInterpolation::kArap) {  // its keyframes are the morph UVs
      if (version >= 6) {
        io.matrix(piece.arapWeights);
      } else if constexpr (!IO::kReading) {
        STANDEE_ASSERT(piece.arapWeights.size() == 0,
                       "standee::encodeTransition(): versions before 6 hold no ARAP triangle weights");
      }
      return;
    }
  } else if constexpr (!IO::kReading) {
    STANDEE_ASSERT(piece.interpolation == PieceInterpolation::kBdh,
                   "standee::encodeTransition(): versions before 4 hold BDH pieces only");
  }
  if (io.compact) {
    io.template scalar<std::uint8_t>(derived);
    if (derived > (kDerivedKeyframes | kDerivedEdges | kDerivedEdgeDelta | kDerivedWeights) ||
        ((derived & kDerivedEdgeDelta) &&
         (derived & (kDerivedKeyframes | kDerivedEdges)) != (kDerivedKeyframes | kDerivedEdges))) {
      if constexpr (IO::kReading) io.fail("unknown derived BDH fields");
    }
  }
  bdhFields(io, piece.bdh, version, derived);
}

/// Reading, `derived` receives each piece's DerivedField bits (to be filled in once all is read).
template <class IO>
void transitionFields(IO& io, Field<IO, TransitionData>& d, std::uint32_t version, std::vector<std::uint8_t>& derived) {
  io.at("kind");
  io.template enumeration<std::uint32_t>(d.kind, TransitionKind::Hidden, "unknown transition kind");
  io.at("drawings");
  io.string(d.reason);
  io.template scalar<double>(d.sourcePlacement.x);
  io.template scalar<double>(d.sourcePlacement.y);
  io.template scalar<double>(d.targetPlacement.x);
  io.template scalar<double>(d.targetPlacement.y);
  io.template scalar<std::int32_t>(d.sourceWidth);
  io.template scalar<std::int32_t>(d.sourceHeight);
  io.template scalar<std::int32_t>(d.targetWidth);
  io.template scalar<std::int32_t>(d.targetHeight);
  io.at("morph");
  io.matrix(d.morphTriangles);
  io.matrix(d.morphUvSource, kPixelStep);
  io.matrix(d.morphUvTarget, kPixelStep);
  if (version >= 3) {
    std::uint32_t pieces = static_cast<std::uint32_t>(d.pieces.size());
    io.template scalar<std::uint32_t>(pieces);
    if constexpr (IO::kReading) {
      if (!io.failed() && pieces > limits::kMaxTransitionArrayElements) {
        io.fail("an absurd number of morph pieces (" + std::to_string(pieces) + ")");
      }
      derived.clear();
      for (std::uint32_t k = 0; k < pieces && !io.failed(); ++k)
        pieceFields(io, d.pieces.emplace_back(), version, derived.emplace_back());
    } else {
      for (const MorphPiece& piece : d.pieces) {
        std::uint8_t mask =
            io.compact && piece.interpolation == PieceInterpolation::kBdh ? derivableFields(d, piece) : 0;
        pieceFields(io, piece, version, mask);
      }
    }
  } else if constexpr (IO::kReading) {
    // One piece, the whole morph (its outline is read below); other kinds stored an empty one.
    MorphPiece piece;
    bdhFields(io, piece.bdh, version);
    piece.vertexCount = static_cast<int>(d.morphUvSource.rows());
    if (d.kind == TransitionKind::Morph) d.pieces.push_back(std::move(piece));
  } else {
    STANDEE_ASSERT(d.pieces.size() <= 1, "standee::encodeTransition(): versions before 3 hold one morph piece");
    bdhFields(io, d.pieces.empty() ? BdhTransition{} : d.pieces[0].bdh, version);
  }
  io.matrix(d.morphOutline);
  if constexpr (IO::kReading) {
    if (version < 3 && d.pieces.size() == 1) d.pieces[0].outlineCount = static_cast<int>(d.morphOutline.size());
  }
  io.at("source margin");
  marginFields(io, d.sourceMargin);
  io.at("target margin");
  marginFields(io, d.targetMargin);
  if (version >= 3) {
    io.at("source fade");
    marginFields(io, d.sourceFade);
    io.at("target fade");
    marginFields(io, d.targetFade);
  }
}

}  // namespace

std::uint32_t transitionFormatVersionFor(const TransitionData& d) {
  std::uint32_t version = 3;
  for (const MorphPiece& piece : d.pieces) {
    if (piece.interpolation != PieceInterpolation::kBdh) version = std::max(version, 4u);
    if (piece.bdh.rhoTable.size() > 0) version = std::max(version, 5u);
    if (piece.arapWeights.size() > 0) version = 6;
  }
  return version;
}

std::string encodeTransition(const TransitionData& d, std::uint32_t version, TransitionEncoding encoding) {
  if (version == 0) {
    version = encoding == TransitionEncoding::kRuntime ? std::max(5u, transitionFormatVersionFor(d))
                                                       : transitionFormatVersionFor(d);
  }
  STANDEE_ASSERT(version >= 1 && version <= kTransitionFormatVersion, "standee::encodeTransition(): unknown version");
  STANDEE_ASSERT(encoding == TransitionEncoding::kExact || version >= 5,
                 "standee::encodeTransition(): the runtime encoding needs version 5");
  Writer w;
  w.compact = encoding == TransitionEncoding::kRuntime;
  w.bytes.append(kMagic, sizeof kMagic);
  w.scalar<std::uint32_t>(version);
  if (version >= 5) w.scalar<std::uint8_t>(static_cast<std::uint8_t>(encoding));
  std::vector<std::uint8_t> unused;
  transitionFields(w, d, version, unused);
  return std::move(w.bytes);
}

namespace {

// Fills in the BDH fields the runtime encoding left out, once the morph arrays they come from are
// read (and checked: the pieces' meshes are taken from them).
Status fillDerivedFields(TransitionData& d, const std::vector<std::uint8_t>& derived, const std::string& file) {
  const Eigen::Index morphVertices = d.morphUvSource.rows();
  for (std::size_t k = 0; k < d.pieces.size() && k < derived.size(); ++k) {
    if (derived[k] == 0) continue;
    MorphPiece& piece = d.pieces[k];
    if (piece.firstVertex < 0 || piece.vertexCount < 3 || piece.firstVertex > morphVertices - piece.vertexCount ||
        d.morphUvTarget.rows() != morphVertices) {
      return Error{file, "morph", "a morph piece's vertex range is out of range"};
    }
    for (Eigen::Index f = 0; f < d.morphTriangles.rows(); ++f) {
      const auto inPiece = [&](int v) { return v >= piece.firstVertex && v < piece.firstVertex + piece.vertexCount; };
      if (inPiece(d.morphTriangles(f, 0)) && !(inPiece(d.morphTriangles(f, 1)) && inPiece(d.morphTriangles(f, 2))))
        return Error{file, "morph", "a triangle reaches outside its morph piece"};
    }
    DerivedBdhFields fields = deriveBdhFields(d, piece, piece.bdh.mirrorY);
    BdhTransition& b = piece.bdh;
    if (derived[k] & kDerivedKeyframes) {
      b.keyframe0 = std::move(fields.keyframe0);
      b.keyframe1 = std::move(fields.keyframe1);
    }
    if (derived[k] & kDerivedEdges) b.edges = std::move(fields.edges);
    if (derived[k] & kDerivedEdgeDelta) b.edgeDelta = std::move(fields.edgeDelta);
    if (derived[k] & kDerivedWeights) b.vertexWeight = std::move(fields.vertexWeight);
  }
  return Done{};
}

}  // namespace

Expected<TransitionData> decodeTransition(std::string_view bytes, const std::string& file) {
  if (bytes.size() < sizeof kMagic + 4 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return Error{file, "header", "not a Standee transition file"};
  }
  Reader r(bytes.substr(sizeof kMagic), file);
  const auto version = r.scalar<std::uint32_t>();
  if (version > kTransitionFormatVersion) {
    return Error{file, "header",
                 "written by a newer Standee (transition format " + std::to_string(version) +
                     ", this one reads up to " + std::to_string(kTransitionFormatVersion) +
                     "); rebuild the project or update Standee"};
  }
  if (version < 1) return Error{file, "header", "unknown transition format version 0"};
  if (version >= 5) {
    TransitionEncoding encoding = TransitionEncoding::kExact;
    r.enumeration<std::uint8_t>(encoding, TransitionEncoding::kRuntime, "unknown transition encoding");
    r.compact = encoding == TransitionEncoding::kRuntime;
  }
  TransitionData d;
  std::vector<std::uint8_t> derived;
  transitionFields(r, d, version, derived);
  if (r.failed()) return r.error();
  if (!r.atEnd()) return Error{file, "end", "unexpected bytes after the transition data"};
  if (Status filled = fillDerivedFields(d, derived, file); !filled) return filled.error();
  if (Status valid = validateTransition(d, file); !valid) return valid.error();
  return d;
}

ContentHash& ContentHash::add(std::string_view bytes) {
  for (unsigned char c : bytes) {
    state_ ^= c;
    state_ *= 0x100000001b3ull;
  }
  return *this;
}

ContentHash& ContentHash::addString(std::string_view text) {
  add(static_cast<std::int64_t>(text.size()));
  return add(text);
}

std::string ContentHash::hex() const {
  static constexpr char digits[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 0; i < 16; ++i) out[static_cast<std::size_t>(15 - i)] = digits[(state_ >> (4 * i)) & 0xf];
  return out;
}

}  // namespace standee
