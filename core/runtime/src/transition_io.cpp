#include "standee/runtime/transition_io.h"

#include <bit>
#include <cstring>

#include "standee/runtime/limits.h"

namespace standee {

static_assert(std::endian::native == std::endian::little, "the build data format is little-endian");

namespace {

constexpr char kMagic[8] = {'S', 'T', 'D', 'T', 'R', 'A', 'N', 'S'};

class Writer {
 public:
  std::string bytes;

  template <class T>
  void scalar(T value) {
    bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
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

 private:
  void element(double v) { scalar(v); }
  void element(int v) { scalar<std::int32_t>(v); }
  void element(std::complex<double> v) {
    scalar(v.real());
    scalar(v.imag());
  }
};

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& file) : bytes_(bytes), file_(file) {}

  [[nodiscard]] bool failed() const { return !problem_.empty(); }
  [[nodiscard]] Error error() const { return Error{file_, where_, problem_}; }
  void at(const char* where) { where_ = where; }

  template <class T>
  T scalar() {
    T value{};
    if (!take(sizeof value)) return value;
    std::memcpy(&value, bytes_.data() + offset_ - sizeof value, sizeof value);
    return value;
  }
  std::string string() {
    const auto size = count(1);
    if (failed() || !take(size)) return {};
    return std::string(bytes_.substr(offset_ - size, size));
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
  void fail(std::string what) {
    if (problem_.empty()) problem_ = std::move(what);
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
  void element(double& v) { v = scalar<double>(); }
  void element(int& v) { v = scalar<std::int32_t>(); }
  void element(std::complex<double>& v) {
    const double re = scalar<double>();
    v = {re, scalar<double>()};
  }

  std::string_view bytes_;
  std::string file_;
  std::size_t offset_ = 0;
  std::string where_ = "header";
  std::string problem_;
};

void writeMargin(Writer& w, const MarginLayer& m) {
  w.matrix(m.rest);
  w.matrix(m.uv);
  w.matrix(m.cut);
  w.matrix(m.triangles);
  w.matrix(m.glue);
  w.matrix(m.anchors);
  w.matrix(m.anchorWeights);
}

void readMargin(Reader& r, MarginLayer& m) {
  r.matrix(m.rest);
  r.matrix(m.uv);
  r.matrix(m.cut);
  r.matrix(m.triangles);
  r.matrix(m.glue);
  r.matrix(m.anchors);
  r.matrix(m.anchorWeights);
}

void writeBdh(Writer& w, const BdhTransition& b, std::uint32_t version) {
  w.scalar<std::uint32_t>(static_cast<std::uint32_t>(b.variant));
  if (version >= 2) w.scalar<std::uint32_t>(static_cast<std::uint32_t>(b.integration));
  w.scalar<std::uint8_t>(b.mirrorY ? 1 : 0);
  w.scalar<std::int32_t>(b.vertexCount);
  w.matrix(b.edges);
  w.matrix(b.edgeDelta);
  if (version >= 3) w.matrix(b.edgeWeight);
  w.matrix(b.vertexWeight);
  w.matrix(b.log0);
  w.matrix(b.log1);
  w.matrix(b.second0);
  w.matrix(b.second1);
  if (version >= 2) {
    w.matrix(b.dlog0);
    w.matrix(b.dlog1);
    w.matrix(b.dsecond0);
    w.matrix(b.dsecond1);
  }
  w.scalar<std::int32_t>(b.segments);
  w.scalar<std::int32_t>(b.degree);
  w.matrix(b.logNodes);
  if (version >= 2) w.matrix(b.dlogNodes);
  w.matrix(b.sampleLogAbs0);
  w.matrix(b.sampleLogAbs1);
  w.matrix(b.sampleSecond0);
  w.matrix(b.sampleSecond1);
  w.matrix(b.sampleLogAbsNodes);
  w.scalar<std::uint8_t>(b.useRho ? 1 : 0);
  for (double v : {b.boundK, b.boundSigma1, b.boundSigma2}) w.scalar(v);
  w.matrix(b.keyframe0);
  w.matrix(b.keyframe1);
}

Status readBdh(Reader& r, BdhTransition& b, std::uint32_t version, const std::string& file) {
  const auto variant = r.scalar<std::uint32_t>();
  if (variant > static_cast<std::uint32_t>(BdhVariant::kMetric)) return Error{file, "morph", "unknown BDH variant"};
  b.variant = static_cast<BdhVariant>(variant);
  if (version >= 2) {
    const auto integration = r.scalar<std::uint32_t>();
    if (integration > static_cast<std::uint32_t>(BdhIntegration::kLeastSquares)) {
      return Error{file, "morph", "unknown BDH integration"};
    }
    b.integration = static_cast<BdhIntegration>(integration);
  } else {
    b.integration = BdhIntegration::kLeastSquares;  // version 1 stored no field derivatives
  }
  b.mirrorY = r.scalar<std::uint8_t>() != 0;
  b.vertexCount = r.scalar<std::int32_t>();
  r.matrix(b.edges);
  r.matrix(b.edgeDelta);
  if (version >= 3) r.matrix(b.edgeWeight);
  r.matrix(b.vertexWeight);
  r.matrix(b.log0);
  r.matrix(b.log1);
  r.matrix(b.second0);
  r.matrix(b.second1);
  if (version >= 2) {
    r.matrix(b.dlog0);
    r.matrix(b.dlog1);
    r.matrix(b.dsecond0);
    r.matrix(b.dsecond1);
  }
  b.segments = r.scalar<std::int32_t>();
  b.degree = r.scalar<std::int32_t>();
  r.matrix(b.logNodes);
  if (version >= 2) r.matrix(b.dlogNodes);
  r.matrix(b.sampleLogAbs0);
  r.matrix(b.sampleLogAbs1);
  r.matrix(b.sampleSecond0);
  r.matrix(b.sampleSecond1);
  r.matrix(b.sampleLogAbsNodes);
  b.useRho = r.scalar<std::uint8_t>() != 0;
  b.boundK = r.scalar<double>();
  b.boundSigma1 = r.scalar<double>();
  b.boundSigma2 = r.scalar<double>();
  r.matrix(b.keyframe0);
  r.matrix(b.keyframe1);
  return Done{};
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
  w.scalar<std::uint32_t>(static_cast<std::uint32_t>(d.kind));
  w.string(d.reason);
  for (double v : {d.sourcePlacement.x, d.sourcePlacement.y, d.targetPlacement.x, d.targetPlacement.y}) w.scalar(v);
  for (int v : {d.sourceWidth, d.sourceHeight, d.targetWidth, d.targetHeight}) w.scalar<std::int32_t>(v);
  w.matrix(d.morphTriangles);
  w.matrix(d.morphUvSource);
  w.matrix(d.morphUvTarget);
  if (version >= 3) {
    w.scalar<std::uint32_t>(static_cast<std::uint32_t>(d.pieces.size()));
    for (const MorphPiece& piece : d.pieces) {
      for (int v : {piece.firstVertex, piece.vertexCount, piece.firstOutline, piece.outlineCount}) {
        w.scalar<std::int32_t>(v);
      }
      if (version >= 4) {
        w.scalar<std::uint8_t>(static_cast<std::uint8_t>(piece.interpolation));
        if (piece.interpolation == PieceInterpolation::kArap) continue;  // its keyframes are the morph UVs
      } else {
        STANDEE_ASSERT(piece.interpolation == PieceInterpolation::kBdh,
                       "standee::encodeTransition(): versions before 4 hold BDH pieces only");
      }
      writeBdh(w, piece.bdh, version);
    }
  } else {
    STANDEE_ASSERT(d.pieces.size() <= 1, "standee::encodeTransition(): versions before 3 hold one morph piece");
    writeBdh(w, d.pieces.empty() ? BdhTransition{} : d.pieces[0].bdh, version);
  }
  w.matrix(d.morphOutline);
  writeMargin(w, d.sourceMargin);
  writeMargin(w, d.targetMargin);
  if (version >= 3) {
    writeMargin(w, d.sourceFade);
    writeMargin(w, d.targetFade);
  }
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
  r.at("drawings");
  const auto kind = r.scalar<std::uint32_t>();
  if (kind > static_cast<std::uint32_t>(TransitionKind::Hidden)) return Error{file, "kind", "unknown transition kind"};
  d.kind = static_cast<TransitionKind>(kind);
  d.reason = r.string();
  d.sourcePlacement.x = r.scalar<double>();
  d.sourcePlacement.y = r.scalar<double>();
  d.targetPlacement.x = r.scalar<double>();
  d.targetPlacement.y = r.scalar<double>();
  d.sourceWidth = r.scalar<std::int32_t>();
  d.sourceHeight = r.scalar<std::int32_t>();
  d.targetWidth = r.scalar<std::int32_t>();
  d.targetHeight = r.scalar<std::int32_t>();
  r.at("morph");
  r.matrix(d.morphTriangles);
  r.matrix(d.morphUvSource);
  r.matrix(d.morphUvTarget);
  if (version >= 3) {
    const auto pieces = r.scalar<std::uint32_t>();
    if (!r.failed() && pieces > limits::kMaxTransitionArrayElements) {
      return Error{file, "morph", "an absurd number of morph pieces (" + std::to_string(pieces) + ")"};
    }
    for (std::uint32_t k = 0; k < pieces && !r.failed(); ++k) {
      MorphPiece piece;
      piece.firstVertex = r.scalar<std::int32_t>();
      piece.vertexCount = r.scalar<std::int32_t>();
      piece.firstOutline = r.scalar<std::int32_t>();
      piece.outlineCount = r.scalar<std::int32_t>();
      if (version >= 4) {
        const auto interpolation = r.scalar<std::uint8_t>();
        if (interpolation > static_cast<std::uint8_t>(PieceInterpolation::kArap)) {
          return Error{file, "morph", "unknown piece interpolation " + std::to_string(interpolation)};
        }
        piece.interpolation = static_cast<PieceInterpolation>(interpolation);
      }
      if (piece.interpolation == PieceInterpolation::kBdh) {
        if (Status s = readBdh(r, piece.bdh, version, file); !s) return s.error();
      }
      d.pieces.push_back(std::move(piece));
    }
  } else {
    // One piece, the whole morph (its outline is read below); other kinds stored an empty one.
    MorphPiece piece;
    if (Status s = readBdh(r, piece.bdh, version, file); !s) return s.error();
    piece.vertexCount = static_cast<int>(d.morphUvSource.rows());
    if (d.kind == TransitionKind::Morph) d.pieces.push_back(std::move(piece));
  }
  r.matrix(d.morphOutline);
  if (version < 3 && d.pieces.size() == 1) d.pieces[0].outlineCount = static_cast<int>(d.morphOutline.size());
  r.at("source margin");
  readMargin(r, d.sourceMargin);
  r.at("target margin");
  readMargin(r, d.targetMargin);
  if (version >= 3) {
    r.at("source fade");
    readMargin(r, d.sourceFade);
    r.at("target fade");
    readMargin(r, d.targetFade);
  }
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
