#include "standee/runtime/detail/transition_io.h"

#include <bit>
#include <cstring>

#include "standee/runtime/limits.h"

namespace standee {

static_assert(std::endian::native == std::endian::little, "the build data format is little-endian");

namespace {

constexpr char kMagic[8] = {'S', 'T', 'D', 'T', 'R', 'A', 'N', 'S'};

// The format is written once, as the field visitors below (marginFields, bdhFields,
// transitionFields), each serving both directions: with a Writer every call appends a field, with
// a Reader it reads the same field back (checking sizes, shapes and enumerations) into the data.
// `Field<IO, T>` is `const T` when writing and `T` when reading.

class Writer {
 public:
  static constexpr bool kReading = false;
  std::string bytes;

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
  template <class Matrix>
  void matrix(const Matrix& m) {
    scalar<std::uint64_t>(static_cast<std::uint64_t>(m.rows()));
    scalar<std::uint64_t>(static_cast<std::uint64_t>(m.cols()));
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      for (Eigen::Index c = 0; c < m.cols(); ++c) element(m(r, c));
    }
  }
  void at(const char* /*where*/) {}

 private:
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
  template <class Matrix>
  void matrix(Matrix& m) {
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
    constexpr std::size_t elementBytes = std::is_same_v<Scalar, int> ? 4 : sizeof(Scalar);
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
  io.matrix(m.rest);
  io.matrix(m.uv);
  io.matrix(m.cut);
  io.matrix(m.triangles);
  io.matrix(m.glue);
  io.matrix(m.anchors);
  io.matrix(m.anchorWeights);
}

template <class IO>
void bdhFields(IO& io, Field<IO, BdhTransition>& b, std::uint32_t version) {
  io.template enumeration<std::uint32_t>(b.variant, BdhVariant::kMetric, "unknown BDH variant");
  if (version >= 2) {
    io.template enumeration<std::uint32_t>(b.integration, BdhIntegration::kLeastSquares, "unknown BDH integration");
  } else if constexpr (IO::kReading) {
    b.integration = BdhIntegration::kLeastSquares;  // version 1 stored no field derivatives
  }
  io.flag(b.mirrorY);
  io.template scalar<std::int32_t>(b.vertexCount);
  io.matrix(b.edges);
  io.matrix(b.edgeDelta);
  if (version >= 3) io.matrix(b.edgeWeight);
  io.matrix(b.vertexWeight);
  io.matrix(b.log0);
  io.matrix(b.log1);
  io.matrix(b.second0);
  io.matrix(b.second1);
  if (version >= 2) {
    io.matrix(b.dlog0);
    io.matrix(b.dlog1);
    io.matrix(b.dsecond0);
    io.matrix(b.dsecond1);
  }
  io.template scalar<std::int32_t>(b.segments);
  io.template scalar<std::int32_t>(b.degree);
  io.matrix(b.logNodes);
  if (version >= 2) io.matrix(b.dlogNodes);
  io.matrix(b.sampleLogAbs0);
  io.matrix(b.sampleLogAbs1);
  io.matrix(b.sampleSecond0);
  io.matrix(b.sampleSecond1);
  io.matrix(b.sampleLogAbsNodes);
  io.flag(b.useRho);
  io.template scalar<double>(b.boundK);
  io.template scalar<double>(b.boundSigma1);
  io.template scalar<double>(b.boundSigma2);
  io.matrix(b.keyframe0);
  io.matrix(b.keyframe1);
}

template <class IO>
void pieceFields(IO& io, Field<IO, MorphPiece>& piece, std::uint32_t version) {
  io.template scalar<std::int32_t>(piece.firstVertex);
  io.template scalar<std::int32_t>(piece.vertexCount);
  io.template scalar<std::int32_t>(piece.firstOutline);
  io.template scalar<std::int32_t>(piece.outlineCount);
  if (version >= 4) {
    io.template enumeration<std::uint8_t>(piece.interpolation, PieceInterpolation::kArap,
                                          "unknown piece interpolation");
    if (piece.interpolation == PieceInterpolation::kArap) return;  // its keyframes are the morph UVs
  } else if constexpr (!IO::kReading) {
    STANDEE_ASSERT(piece.interpolation == PieceInterpolation::kBdh,
                   "standee::encodeTransition(): versions before 4 hold BDH pieces only");
  }
  bdhFields(io, piece.bdh, version);
}

template <class IO>
void transitionFields(IO& io, Field<IO, TransitionData>& d, std::uint32_t version) {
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
  io.matrix(d.morphUvSource);
  io.matrix(d.morphUvTarget);
  if (version >= 3) {
    std::uint32_t pieces = static_cast<std::uint32_t>(d.pieces.size());
    io.template scalar<std::uint32_t>(pieces);
    if constexpr (IO::kReading) {
      if (!io.failed() && pieces > limits::kMaxTransitionArrayElements) {
        io.fail("an absurd number of morph pieces (" + std::to_string(pieces) + ")");
      }
      for (std::uint32_t k = 0; k < pieces && !io.failed(); ++k) pieceFields(io, d.pieces.emplace_back(), version);
    } else {
      for (const MorphPiece& piece : d.pieces) pieceFields(io, piece, version);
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
  for (const MorphPiece& piece : d.pieces) {
    if (piece.interpolation != PieceInterpolation::kBdh) return 4;
  }
  return 3;
}

std::string encodeTransition(const TransitionData& d, std::uint32_t version) {
  if (version == 0) version = transitionFormatVersionFor(d);
  STANDEE_ASSERT(version >= 1 && version <= kTransitionFormatVersion, "standee::encodeTransition(): unknown version");
  Writer w;
  w.bytes.append(kMagic, sizeof kMagic);
  w.scalar<std::uint32_t>(version);
  transitionFields(w, d, version);
  return std::move(w.bytes);
}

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
  TransitionData d;
  transitionFields(r, d, version);
  if (r.failed()) return r.error();
  if (!r.atEnd()) return Error{file, "end", "unexpected bytes after the transition data"};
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
