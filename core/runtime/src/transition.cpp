#include "standee/runtime/transition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

#include "standee/runtime/limits.h"

namespace standee {

using Complex = std::complex<double>;

std::string_view transitionKindName(TransitionKind kind) {
  switch (kind) {
    case TransitionKind::Morph:
      return "morph";
    case TransitionKind::CrossFade:
      return "cross-fade";
    case TransitionKind::FadeOut:
      return "fade-out";
    case TransitionKind::FadeIn:
      return "fade-in";
    case TransitionKind::Hidden:
      return "hidden";
  }
  return "?";
}

// [SECTION] Validation --------------------------------------------------------------------------

namespace {

template <class Matrix>
bool allFinite(const Matrix& m) {
  return m.size() == 0 || m.allFinite();
}

// Index arrays of a triangle list: every index in [0, count).
bool trianglesInRange(const Eigen::MatrixX3i& triangles, int count) {
  return triangles.size() == 0 || (triangles.minCoeff() >= 0 && triangles.maxCoeff() < count);
}

// True if the edges connect all `count` vertices.
bool connected(const Eigen::MatrixX2i& edges, int count) {
  DisjointSets sets(count);
  int pieces = count;
  for (Eigen::Index e = 0; e < edges.rows(); ++e) pieces -= sets.unite(edges(e, 0), edges(e, 1)) ? 1 : 0;
  return pieces == 1;
}

Status checkBdh(const BdhTransition& b, int vertexCount, const std::string& file) {
  auto bad = [&](const std::string& what) { return Error{file, "morph", what}; };
  const int nv = b.vertexCount;
  if (nv != vertexCount)
    return bad("the BDH data has " + std::to_string(nv) + " vertices, the morph mesh " + std::to_string(vertexCount));
  if (nv < 3) return bad("the morph has fewer than 3 vertices");
  const Eigen::Index ns = b.sampleLogAbs0.size();
  if (b.vertexWeight.size() != nv || b.keyframe0.size() != nv || b.keyframe1.size() != nv ||
      b.edgeDelta.size() != b.edges.rows() || b.second0.size() != nv || b.second1.size() != nv ||
      b.sampleSecond0.size() != ns || b.sampleSecond1.size() != ns || b.sampleLogAbs1.size() != ns) {
    return bad("array sizes of the BDH data do not match");
  }
  if (b.rhoTable.size() == 1 || b.rhoTable.size() > limits::kMaxRhoTableSize || !allFinite(b.rhoTable) ||
      (b.rhoTable.size() > 0 && (b.rhoTable.minCoeff() < 0.0 || b.rhoTable.maxCoeff() > 1.0))) {
    return bad("the rho table is malformed");
  }
  if (b.useRho && ns == 0 && b.rhoTable.size() == 0) return bad("rho needs its table or the boundary samples");
  if (b.variant == BdhVariant::kMetric) {
    if (b.segments < 1 || b.segments > 4096 || b.degree < 1 || b.degree >= kMaxBdhNodesPerSegment) {
      return bad("metric interpolation grid out of range");
    }
    const Eigen::Index nodes = static_cast<Eigen::Index>(b.segments) * b.degree + 1;
    if (b.logNodes.rows() != nv || b.logNodes.cols() != nodes || b.sampleLogAbsNodes.rows() != ns ||
        b.sampleLogAbsNodes.cols() != nodes) {
      return bad("metric node arrays have the wrong size");
    }
  } else if (b.log0.size() != nv || b.log1.size() != nv) {
    return bad("log arrays have the wrong size");
  }
  // Field derivatives of the tree integration: all present with the right sizes, or none.
  const bool metric = b.variant == BdhVariant::kMetric;
  const bool hasSecond = b.dsecond0.size() == nv && b.dsecond1.size() == nv;
  const bool hasLog = metric ? b.dlogNodes.rows() == nv && b.dlogNodes.cols() == 2 * b.segments + 1
                             : b.dlog0.size() == nv && b.dlog1.size() == nv;
  const bool none = b.dsecond0.size() == 0 && b.dsecond1.size() == 0 && b.dlog0.size() == 0 && b.dlog1.size() == 0 &&
                    b.dlogNodes.size() == 0;
  if (!((hasSecond && hasLog) || none)) return bad("field derivative arrays have the wrong size");
  if (!allFinite(b.dlog0) || !allFinite(b.dlog1) || !allFinite(b.dsecond0) || !allFinite(b.dsecond1) ||
      !allFinite(b.dlogNodes)) {
    return bad("a BDH value is not a finite number");
  }
  if (b.edges.rows() < nv - 1 || (b.edges.size() > 0 && (b.edges.minCoeff() < 0 || b.edges.maxCoeff() >= nv))) {
    return bad("edge indices out of range");
  }
  for (Eigen::Index e = 0; e < b.edges.rows(); ++e) {
    if (b.edges(e, 0) == b.edges(e, 1)) return bad("an edge joins a vertex to itself");
  }
  if (!connected(b.edges, nv)) return bad("the morph mesh is not connected");
  if (b.edgeWeight.size() != 0 &&
      (b.edgeWeight.size() != b.edges.rows() || !b.edgeWeight.allFinite() || b.edgeWeight.minCoeff() <= 0.0)) {
    return bad("the edge weights are malformed");
  }
  if (!allFinite(b.edgeDelta) || !allFinite(b.vertexWeight) || !allFinite(b.log0) || !allFinite(b.log1) ||
      !allFinite(b.second0) || !allFinite(b.second1) || !allFinite(b.logNodes) || !allFinite(b.sampleLogAbs0) ||
      !allFinite(b.sampleLogAbs1) || !allFinite(b.sampleSecond0) || !allFinite(b.sampleSecond1) ||
      !allFinite(b.sampleLogAbsNodes) || !allFinite(b.keyframe0) || !allFinite(b.keyframe1) ||
      !std::isfinite(b.boundK) || !std::isfinite(b.boundSigma1) || !std::isfinite(b.boundSigma2)) {
    return bad("a BDH value is not a finite number");
  }
  return Done{};
}

Status checkMargin(const MarginLayer& m, const std::vector<bool>& onOutline, const std::string& file,
                   const std::string& where) {
  auto bad = [&](const std::string& what) { return Error{file, where, what}; };
  const int n = m.vertexCount();
  if (n == 0 && m.triangles.rows() == 0) return Done{};  // no such layer
  const int morphVertices = static_cast<int>(onOutline.size());
  if (m.uv.rows() != n || m.cut.size() != n || m.glue.size() != n || m.anchors.rows() != n ||
      m.anchors.cols() != kMarginAnchors || m.anchorWeights.rows() != n || m.anchorWeights.cols() != kMarginAnchors) {
    return bad("array sizes do not match");
  }
  if (!trianglesInRange(m.triangles, n)) return bad("a triangle index is out of range");
  if (!allFinite(m.rest) || !allFinite(m.uv) || !allFinite(m.cut) || !allFinite(m.anchorWeights)) {
    return bad("a value is not a finite number");
  }
  for (int v = 0; v < n; ++v) {
    if (m.glue[v] < -1 || m.glue[v] >= morphVertices) return bad("a seam vertex is glued to no morph vertex");
    double sum = 0;
    for (int k = 0; k < kMarginAnchors; ++k) {
      const int a = m.anchors(v, k);
      if (a < -1 || a >= morphVertices || (a >= 0 && !onOutline[static_cast<std::size_t>(a)])) {
        return bad("an anchor is not a morph outline vertex");
      }
      if (a >= 0) sum += m.anchorWeights(v, k);
    }
    if (std::abs(sum - 1.0) > 1e-6) return bad("anchor weights do not sum to 1");
  }
  return Done{};
}

}  // namespace

Status validateTransition(const TransitionData& d, const std::string& file) {
  if (static_cast<int>(d.kind) > static_cast<int>(TransitionKind::Hidden)) return Error{file, "kind", "unknown kind"};
  const bool needSource = d.kind != TransitionKind::FadeIn && d.kind != TransitionKind::Hidden;
  const bool needTarget = d.kind != TransitionKind::FadeOut && d.kind != TransitionKind::Hidden;
  if ((needSource && (d.sourceWidth <= 0 || d.sourceHeight <= 0)) ||
      (needTarget && (d.targetWidth <= 0 || d.targetHeight <= 0))) {
    return Error{file, "drawings", "a drawing size is not positive"};
  }
  if (!std::isfinite(d.sourcePlacement.x) || !std::isfinite(d.sourcePlacement.y) ||
      !std::isfinite(d.targetPlacement.x) || !std::isfinite(d.targetPlacement.y)) {
    return Error{file, "drawings", "a placement is not a finite number"};
  }
  if (d.kind != TransitionKind::Morph) return Done{};
  const int nv = d.morphVertexCount();
  if (d.morphUvTarget.rows() != nv || d.morphTriangles.rows() == 0 || !trianglesInRange(d.morphTriangles, nv) ||
      !allFinite(d.morphUvSource) || !allFinite(d.morphUvTarget)) {
    return Error{file, "morph", "the morph mesh is malformed"};
  }
  if (d.pieces.empty() || d.pieces.size() > static_cast<std::size_t>(nv)) {
    return Error{file, "morph", "the morph has no pieces"};
  }
  // The pieces partition the morph vertices and the outline in order; each outline loop stays
  // within its piece's vertices.
  std::vector<bool> onOutline(static_cast<std::size_t>(nv), false);
  int vertexEnd = 0;
  Eigen::Index outlineEnd = 0;
  for (std::size_t k = 0; k < d.pieces.size(); ++k) {
    const MorphPiece& piece = d.pieces[k];
    const std::string where = "morph piece " + std::to_string(k);
    if (piece.firstVertex != vertexEnd || piece.vertexCount < 3 || piece.vertexCount > nv - vertexEnd ||
        piece.firstOutline != outlineEnd || piece.outlineCount < 3 ||
        piece.outlineCount > d.morphOutline.size() - outlineEnd) {
      return Error{file, where, "the pieces do not partition the morph"};
    }
    if (piece.interpolation == PieceInterpolation::kBdh) {
      if (Status s = checkBdh(piece.bdh, piece.vertexCount, file); !s) return s;
      if (piece.arapWeights.size() != 0) return Error{file, where, "a BDH piece has ARAP triangle weights"};
    } else if (piece.interpolation == PieceInterpolation::kArap) {
      // What ArapModel::create() needs: a disk mesh at t = 0 and finite positions at t = 1.
      const TriMesh2 rest = morphPieceMesh(d, piece, 0);
      auto disk = checkDiskMesh(rest, file);
      if (!disk) return Error{file, where, "the ARAP piece is not a disk mesh (" + disk.error().what + ")"};
      const Eigen::VectorXd& w = piece.arapWeights;
      if (w.size() != 0 && (w.size() != rest.triangleCount() || !w.allFinite() || !(w.array() > 0).all())) {
        return Error{file, where, "the ARAP triangle weights are malformed"};
      }
    } else {
      return Error{file, where, "unknown piece interpolation"};
    }
    for (Eigen::Index i = piece.firstOutline; i < piece.firstOutline + piece.outlineCount; ++i) {
      const int v = d.morphOutline[i];
      if (v < piece.firstVertex || v >= piece.firstVertex + piece.vertexCount ||
          onOutline[static_cast<std::size_t>(v)]) {
        return Error{file, where, "the morph outline is malformed"};
      }
      onOutline[static_cast<std::size_t>(v)] = true;
    }
    vertexEnd += piece.vertexCount;
    outlineEnd += piece.outlineCount;
  }
  if (vertexEnd != nv || outlineEnd != d.morphOutline.size()) {
    return Error{file, "morph", "the pieces do not partition the morph"};
  }
  if (Status s = checkMargin(d.sourceMargin, onOutline, file, "source margin"); !s) return s;
  if (Status s = checkMargin(d.targetMargin, onOutline, file, "target margin"); !s) return s;
  if (Status s = checkMargin(d.sourceFade, onOutline, file, "source fade"); !s) return s;
  if (Status s = checkMargin(d.targetFade, onOutline, file, "target fade"); !s) return s;
  return Done{};
}

ArapParams arapParamsOf(const MorphPiece& piece) {
  ArapParams params;
  params.triangleWeights = piece.arapWeights;
  return params;
}

TriMesh2 morphPieceMesh(const TransitionData& data, const MorphPiece& piece, int key) {
  const Eigen::MatrixX2d& uv = key == 0 ? data.morphUvSource : data.morphUvTarget;
  const Vec2 placement = key == 0 ? data.sourcePlacement : data.targetPlacement;
  TriMesh2 mesh;
  mesh.vertices = uv.middleRows(piece.firstVertex, piece.vertexCount);
  mesh.vertices.col(0).array() += placement.x;
  mesh.vertices.col(1).array() += placement.y;
  // The piece's triangles are those on its first vertex's range (a triangle reaching another
  // piece keeps an index out of range, which checkDiskMesh() refuses).
  std::vector<Eigen::Index> rows;
  for (Eigen::Index f = 0; f < data.morphTriangles.rows(); ++f) {
    const int v = data.morphTriangles(f, 0);
    if (v >= piece.firstVertex && v < piece.firstVertex + piece.vertexCount) rows.push_back(f);
  }
  mesh.triangles.resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    mesh.triangles.row(static_cast<Eigen::Index>(i)) = data.morphTriangles.row(rows[i]).array() - piece.firstVertex;
  }
  return mesh;
}

// [SECTION] Evaluation --------------------------------------------------------------------------

namespace {

void appendQuad(TransitionFrame& f, LayerKind kind, Vec2 placement, int width, int height) {
  const auto base = static_cast<std::uint32_t>(f.vertices.size());
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  const float x = static_cast<float>(placement.x), y = static_cast<float>(placement.y);
  for (auto [u, v] : {std::pair{0.f, 0.f}, {w, 0.f}, {w, h}, {0.f, h}})
    f.vertices.push_back({x + u, y + v, u, v, u, v, 0.f});
  TransitionLayer layer;
  layer.kind = kind;
  layer.firstIndex = static_cast<int>(f.indices.size());
  layer.indexCount = 6;
  for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) f.indices.push_back(base + i);
  f.layers.push_back(layer);
}

void appendTriangles(TransitionFrame& f, LayerKind kind, const Eigen::MatrixX3i& triangles, std::uint32_t base) {
  TransitionLayer layer;
  layer.kind = kind;
  layer.firstIndex = static_cast<int>(f.indices.size());
  layer.indexCount = static_cast<int>(triangles.size());
  for (Eigen::Index r = 0; r < triangles.rows(); ++r) {
    for (int c = 0; c < 3; ++c) f.indices.push_back(base + static_cast<std::uint32_t>(triangles(r, c)));
  }
  f.layers.push_back(layer);
}

TransitionFrame frameTemplateOf(const TransitionData& d) {
  TransitionFrame f;
  switch (d.kind) {
    case TransitionKind::Morph: {
      const int nv = d.morphVertexCount();
      const MarginLayer* layers[4] = {&d.sourceMargin, &d.targetMargin, &d.sourceFade, &d.targetFade};
      int total = nv;
      for (const MarginLayer* m : layers) total += m->vertexCount();
      f.vertices.resize(static_cast<std::size_t>(total));
      // Static attributes: UVs and margin coordinates.
      for (int v = 0; v < nv; ++v) {
        f.vertices[static_cast<std::size_t>(v)] = {0.f,
                                                   0.f,
                                                   static_cast<float>(d.morphUvSource(v, 0)),
                                                   static_cast<float>(d.morphUvSource(v, 1)),
                                                   static_cast<float>(d.morphUvTarget(v, 0)),
                                                   static_cast<float>(d.morphUvTarget(v, 1)),
                                                   0.f};
      }
      std::array<std::uint32_t, 4> base{};
      std::uint32_t next = static_cast<std::uint32_t>(nv);
      for (std::size_t l = 0; l < 4; ++l) {
        const MarginLayer* m = layers[l];
        base[l] = next;
        for (int v = 0; v < m->vertexCount(); ++v) {
          const float u = static_cast<float>(m->uv(v, 0)), w = static_cast<float>(m->uv(v, 1));
          f.vertices[next + static_cast<std::uint32_t>(v)] = {0.f, 0.f, u, w, u, w, static_cast<float>(m->cut[v])};
        }
        next += static_cast<std::uint32_t>(m->vertexCount());
      }
      appendTriangles(f, LayerKind::SourceMargin, d.sourceMargin.triangles, base[0]);
      appendTriangles(f, LayerKind::TargetMargin, d.targetMargin.triangles, base[1]);
      appendTriangles(f, LayerKind::Morph, d.morphTriangles, 0);
      // Unpartnered pieces, when there are any: layers 3 and 4 (their opacity fades them).
      if (d.sourceFade.triangles.rows() > 0 || d.targetFade.triangles.rows() > 0) {
        appendTriangles(f, LayerKind::SourceMargin, d.sourceFade.triangles, base[2]);
        appendTriangles(f, LayerKind::TargetMargin, d.targetFade.triangles, base[3]);
      }
      break;
    }
    case TransitionKind::CrossFade:
      appendQuad(f, LayerKind::SourceDrawing, d.sourcePlacement, d.sourceWidth, d.sourceHeight);
      appendQuad(f, LayerKind::TargetDrawing, d.targetPlacement, d.targetWidth, d.targetHeight);
      break;
    case TransitionKind::FadeOut:
      appendQuad(f, LayerKind::SourceDrawing, d.sourcePlacement, d.sourceWidth, d.sourceHeight);
      break;
    case TransitionKind::FadeIn:
      appendQuad(f, LayerKind::TargetDrawing, d.targetPlacement, d.targetWidth, d.targetHeight);
      break;
    case TransitionKind::Hidden:
      break;
  }
  return f;
}

}  // namespace

TransitionModel::TransitionModel(const TransitionData& data) : data_(data), template_(frameTemplateOf(data)) {
  if (data_.kind != TransitionKind::Morph) return;
  for (std::size_t k = 0; k < data_.pieces.size(); ++k) {
    const MorphPiece& piece = data_.pieces[k];
    if (piece.interpolation == PieceInterpolation::kArap) {
      auto arap = ArapModel::create(morphPieceMesh(data_, piece, 0), morphPieceMesh(data_, piece, 1).vertices,
                                    arapParamsOf(piece));
      STANDEE_ASSERT(arap.ok(), "standee::TransitionModel(): an ARAP piece is not a disk mesh");
      arap_.push_back(std::move(*arap));
      bdh_.push_back(nullptr);
    } else {
      bdh_.push_back(std::make_unique<const BdhModel>(piece.bdh));
      arap_.push_back(nullptr);
      STANDEE_ASSERT(bdh_.back()->vertexCount() == piece.vertexCount,
                     "standee::TransitionModel(): the BDH data has another vertex count");
    }
  }
  prepareMarginFollow();
  TransitionScratch scratch;
  reserve(scratch);
  TransitionFrame frame = template_;
  for (int key = 0; key < 2; ++key) {
    computePositions(key, scratch, frame, nullptr);
    auto& positions = keyPositions_[static_cast<std::size_t>(key)];
    positions.resize(frame.vertices.size() * 2);
    for (std::size_t v = 0; v < frame.vertices.size(); ++v) {
      positions[2 * v] = frame.vertices[v].x;
      positions[2 * v + 1] = frame.vertices[v].y;
    }
  }
}

const MarginLayer& TransitionModel::layerData(int layer) const {
  switch (layer) {
    case 0:
      return data_.sourceMargin;
    case 1:
      return data_.targetMargin;
    case 2:
      return data_.sourceFade;
    default:
      return data_.targetFade;
  }
}

void TransitionModel::reserve(TransitionScratch& s) const {
  if (data_.kind != TransitionKind::Morph) return;
  auto grow = [](Eigen::MatrixX2d& m, Eigen::Index rows) {
    if (m.rows() < rows) m = Eigen::MatrixX2d::Zero(rows, 2);
  };
  grow(s.morph, data_.morphVertexCount());
  for (int layer = 0; layer < 4; ++layer) grow(s.margins[layer], layerData(layer).vertexCount());
  for (const auto& model : bdh_) {
    if (model) model->reserve(s.bdh);
  }
  for (const auto& model : arap_) {
    if (model) model->reserve(s.arap);
  }
}

std::size_t TransitionModel::bytes() const {
  const std::size_t frame = template_.vertices.capacity() * sizeof(TransitionVertex) +
                            template_.indices.capacity() * sizeof(std::uint32_t) +
                            template_.layers.capacity() * sizeof(TransitionLayer);
  std::size_t models = 0;
  for (const auto& model : bdh_) models += model ? sizeof(BdhModel) + model->bytes() : 0;
  for (const auto& model : arap_) models += model ? sizeof(ArapModel) + model->bytes() : 0;
  std::size_t follow = 0;
  for (const auto& layer : follow_) follow += layer.capacity() * sizeof(MarginFollow);
  return frame + follow + models + (keyPositions_[0].capacity() + keyPositions_[1].capacity()) * sizeof(float);
}

std::size_t TransitionScratch::bytes() const {
  std::size_t margin = 0;
  for (const auto& m : margins) margin += static_cast<std::size_t>(m.size());
  return (static_cast<std::size_t>(morph.size()) + margin) * sizeof(double) + bdh.bytes() + arap.bytes();
}

void TransitionModel::prepareMarginFollow() {
  // The outline position of each morph vertex, for the similarity of one-point anchors.
  std::vector<int> outlineIndex(static_cast<std::size_t>(data_.morphVertexCount()), -1);
  std::vector<std::pair<int, int>> neighbours(static_cast<std::size_t>(data_.morphOutline.size()));
  for (const MorphPiece& piece : data_.pieces) {
    const int n = piece.outlineCount, first = piece.firstOutline;
    for (int i = 0; i < n; ++i) {
      outlineIndex[static_cast<std::size_t>(data_.morphOutline[first + i])] = first + i;
      neighbours[static_cast<std::size_t>(first + i)] = {data_.morphOutline[first + (i + 1) % n],
                                                         data_.morphOutline[first + (i + n - 1) % n]};
    }
  }
  for (int layer = 0; layer < 4; ++layer) {
    // Reference keyframe: 0 for the source layers (margin, fade), 1 for the target layers: the
    // layer's own keyframe positions of the morph.
    const bool atEnd = layer % 2 == 1;
    const MarginLayer& m = layerData(layer);
    const Eigen::MatrixX2d& keyUv = atEnd ? data_.morphUvTarget : data_.morphUvSource;
    const Vec2 placement = atEnd ? data_.targetPlacement : data_.sourcePlacement;
    auto reference = [&](int v) { return Complex(keyUv(v, 0) + placement.x, keyUv(v, 1) + placement.y); };
    std::vector<MarginFollow>& follow = follow_[static_cast<std::size_t>(layer)];
    follow.assign(static_cast<std::size_t>(m.vertexCount()), MarginFollow{});
    for (int v = 0; v < m.vertexCount(); ++v) {
      MarginFollow& f = follow[static_cast<std::size_t>(v)];
      f.vertex.fill(-1);
      if (m.glue[v] >= 0) {
        f.glue = m.glue[v];
        continue;
      }
      // Weighted best similarity of the anchors (r_k -> now_k) about their weighted centres:
      // alpha = sum w_k conj(r_k - r) (now_k - c) / sum w_k |r_k - r|^2, linear in the now_k. With
      // the two ends of a seam edge it is exactly that edge's motion, so margin triangles hanging
      // from the seam move rigidly with it and cannot fold.
      Complex restMean;
      int first = -1;
      for (int k = 0; k < kMarginAnchors; ++k) {
        const int a = m.anchors(v, k);
        if (a < 0) continue;
        if (first < 0) first = a;
        f.vertex[static_cast<std::size_t>(k)] = a;
        f.weight[static_cast<std::size_t>(k)] = m.anchorWeights(v, k);
        restMean += m.anchorWeights(v, k) * reference(a);
      }
      double den = 0;
      Complex sum;
      for (int k = 0; k < kMarginAnchors; ++k) {
        const int a = m.anchors(v, k);
        if (a < 0) continue;
        const Complex r = reference(a) - restMean;
        const auto kk = static_cast<std::size_t>(k);
        f.coefficient[kk] = m.anchorWeights(v, k) * std::conj(r);
        sum += f.coefficient[kk];
        den += m.anchorWeights(v, k) * std::norm(r);
      }
      f.offset = Complex(m.rest(v, 0), m.rest(v, 1)) - restMean;
      if (den > 1e-12) {
        // sum_k coefficient_k (now_k - c) = sum_k (coefficient_k - sum weight_k) now_k.
        for (int k = 0; k < kMarginAnchors; ++k) {
          const auto kk = static_cast<std::size_t>(k);
          f.coefficient[kk] = (f.coefficient[kk] - sum * f.weight[kk]) / den;
        }
        continue;
      }
      // The anchors are one point: the local similarity of the outline there, from its two
      // neighbours on its piece's loop.
      f.coefficient.fill(Complex(0.0, 0.0));
      const int at = first >= 0 ? outlineIndex[static_cast<std::size_t>(first)] : -1;
      const Complex dr = at >= 0 ? reference(neighbours[static_cast<std::size_t>(at)].first) -
                                       reference(neighbours[static_cast<std::size_t>(at)].second)
                                 : Complex(0.0, 0.0);
      if (std::norm(dr) > 1e-18) {
        std::tie(f.next, f.prev) = neighbours[static_cast<std::size_t>(at)];
        f.inverse = 1.0 / dr;
      } else {
        f.constant = Complex(1.0, 0.0);
      }
    }
  }
}

void TransitionModel::placeMargin(int layer, TransitionScratch& scratch) const {
  const std::vector<MarginFollow>& follow = follow_[static_cast<std::size_t>(layer)];
  const Eigen::MatrixX2d& morph = scratch.morph;
  Eigen::MatrixX2d& positions = scratch.margins[layer];
  auto now = [&](int v) { return Complex(morph(v, 0), morph(v, 1)); };
  for (std::size_t v = 0; v < follow.size(); ++v) {
    const MarginFollow& f = follow[v];
    const auto row = static_cast<Eigen::Index>(v);
    if (f.glue >= 0) {
      positions(row, 0) = morph(f.glue, 0);
      positions(row, 1) = morph(f.glue, 1);
      continue;
    }
    Complex mean, alpha = f.constant;
    for (std::size_t k = 0; k < kMarginAnchors; ++k) {
      if (f.vertex[k] < 0) continue;
      const Complex c = now(f.vertex[k]);
      mean += f.weight[k] * c;
      alpha += f.coefficient[k] * c;
    }
    if (f.next >= 0) alpha += f.inverse * (now(f.next) - now(f.prev));
    const Complex p = mean + alpha * f.offset;
    positions(row, 0) = p.real();
    positions(row, 1) = p.imag();
  }
}

void TransitionModel::computePositions(double t, TransitionScratch& scratch, TransitionFrame& frame,
                                       MeshInterpolator* morph) const {
  const TransitionData& d = data_;
  const int nv = d.morphVertexCount();
  STANDEE_ASSERT(scratch.morph.rows() >= nv && frame.vertices.size() == template_.vertices.size(),
                 "standee::TransitionModel::evaluate(): scratch not reserved or frame not from this model");
  auto positions = scratch.morph.topRows(nv);
  if (t == 0.0 || t == 1.0) {
    // The keyframes themselves (the interpolators reproduce them exactly).
    const Eigen::MatrixX2d& uv = t == 0.0 ? d.morphUvSource : d.morphUvTarget;
    const Vec2 placement = t == 0.0 ? d.sourcePlacement : d.targetPlacement;
    positions.col(0) = uv.col(0).array() + placement.x;
    positions.col(1) = uv.col(1).array() + placement.y;
  } else if (morph) {
    morph->evaluate(t, positions);
  } else {
    for (std::size_t k = 0; k < d.pieces.size(); ++k) {
      auto rows = positions.middleRows(d.pieces[k].firstVertex, d.pieces[k].vertexCount);
      if (bdh_[k]) {
        bdh_[k]->evaluate(t, scratch.bdh, rows);
      } else {
        arap_[k]->evaluate(t, scratch.arap, rows);
      }
    }
  }
  for (int layer = 0; layer < 4; ++layer) placeMargin(layer, scratch);
  for (int v = 0; v < nv; ++v) {
    frame.vertices[static_cast<std::size_t>(v)].x = static_cast<float>(positions(v, 0));
    frame.vertices[static_cast<std::size_t>(v)].y = static_cast<float>(positions(v, 1));
  }
  int base = nv;
  for (int layer = 0; layer < 4; ++layer) {
    const Eigen::MatrixX2d& p = scratch.margins[layer];
    const int count = layerData(layer).vertexCount();
    for (int v = 0; v < count; ++v) {
      frame.vertices[static_cast<std::size_t>(base + v)].x = static_cast<float>(p(v, 0));
      frame.vertices[static_cast<std::size_t>(base + v)].y = static_cast<float>(p(v, 1));
    }
    base += count;
  }
}

void TransitionModel::evaluate(double t, TransitionScratch& scratch, TransitionFrame& frame, MeshInterpolator* morph,
                               bool fillScratch) const {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  frame.t = t;
  const auto tf = static_cast<float>(t);
  const TransitionData& d = data_;
  switch (d.kind) {
    case TransitionKind::Morph: {
      STANDEE_ASSERT(frame.vertices.size() == template_.vertices.size(),
                     "standee::TransitionModel::evaluate(): the frame is not from this model");
      if ((t == 0.0 || t == 1.0) && !morph && !fillScratch) {
        // A keyframe (the interpolators reproduce them exactly; outside the zones every part
        // sits at t = 0): the positions computed at construction.
        const std::vector<float>& key = keyPositions_[t == 0.0 ? 0 : 1];
        for (std::size_t v = 0; v < frame.vertices.size(); ++v) {
          frame.vertices[v].x = key[2 * v];
          frame.vertices[v].y = key[2 * v + 1];
        }
      } else {
        computePositions(t, scratch, frame, morph);
      }
      frame.layers[0].cutThreshold = 1.f - tf;  // source margin disappears
      frame.layers[1].cutThreshold = tf;        // target margin appears
      frame.layers[2].blend = tf;
      if (frame.layers.size() == 5) {
        frame.layers[3].opacity = 1.f - tf;  // unpartnered source pieces fade out
        frame.layers[4].opacity = tf;        // unpartnered target pieces fade in
      }
      break;
    }
    case TransitionKind::CrossFade:
      frame.layers[0].opacity = 1.f - tf;
      frame.layers[1].opacity = tf;
      break;
    case TransitionKind::FadeOut:
      frame.layers[0].opacity = 1.f - tf;
      break;
    case TransitionKind::FadeIn:
      frame.layers[0].opacity = tf;
      break;
    case TransitionKind::Hidden:
      break;
  }
}

// [SECTION] Evaluator ---------------------------------------------------------------------------

TransitionEvaluator::TransitionEvaluator(const TransitionData& data, std::unique_ptr<MeshInterpolator> morph)
    : TransitionEvaluator(std::make_shared<const TransitionModel>(data), std::move(morph)) {}

TransitionEvaluator::TransitionEvaluator(std::shared_ptr<const TransitionModel> model,
                                         std::unique_ptr<MeshInterpolator> morph)
    : model_(std::move(model)), morph_(std::move(morph)) {
  STANDEE_ASSERT(model_ != nullptr, "standee::TransitionEvaluator(): null model");
  if (model_->data().kind != TransitionKind::Morph) {
    morph_.reset();
    return;
  }
  STANDEE_ASSERT(!morph_ || morph_->vertexCount() == model_->data().morphVertexCount(),
                 "standee::TransitionEvaluator(): the morph interpolator has another vertex count");
  model_->reserve(scratch_);
  scratch_.margins[0] = model_->data().sourceMargin.rest;
  scratch_.margins[1] = model_->data().targetMargin.rest;
  scratch_.margins[2] = model_->data().sourceFade.rest;
  scratch_.margins[3] = model_->data().targetFade.rest;
}

TransitionEvaluator::~TransitionEvaluator() = default;

void TransitionEvaluator::evaluate(double t, TransitionFrame& frame) {
  model_->evaluate(t, scratch_, frame, morph_.get(), true);  // morphPositions() and marginPositions() read it
}

double maxTransitionPositionChange(const TransitionData& a, const TransitionData& b, int steps) {
  TransitionEvaluator first(a), second(b);
  TransitionFrame fa = first.makeFrame(), fb = second.makeFrame();
  if (fa.vertices.size() != fb.vertices.size() || fa.indices != fb.indices || fa.layers.size() != fb.layers.size())
    return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / std::max(steps, 1);
    first.evaluate(t, fa);
    second.evaluate(t, fb);
    for (std::size_t i = 0; i < fa.vertices.size(); ++i) {
      worst = std::max(worst, std::hypot(static_cast<double>(fa.vertices[i].x) - fb.vertices[i].x,
                                         static_cast<double>(fa.vertices[i].y) - fb.vertices[i].y));
    }
  }
  return worst;
}

}  // namespace standee
