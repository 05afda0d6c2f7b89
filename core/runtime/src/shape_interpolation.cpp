#include "standee/runtime/shape_interpolation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <queue>
#include <unordered_map>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace standee {

using Complex = std::complex<double>;

// [SECTION] Method names ------------------------------------------------------------------------

std::string_view methodName(InterpolationMethod method) {
  switch (method) {
    case InterpolationMethod::kLinear:
      return "linear";
    case InterpolationMethod::kArap:
      return "arap";
    case InterpolationMethod::kBdhNu:
      return "bdh-nu";
    case InterpolationMethod::kBdhEta:
      return "bdh-eta";
    case InterpolationMethod::kBdhMetric:
      return "bdh";
  }
  return "?";
}

bool parseMethodName(std::string_view name, InterpolationMethod& method) {
  for (auto m : {InterpolationMethod::kLinear, InterpolationMethod::kArap, InterpolationMethod::kBdhNu,
                 InterpolationMethod::kBdhEta, InterpolationMethod::kBdhMetric}) {
    if (methodName(m) == name) {
      method = m;
      return true;
    }
  }
  return false;
}

// [SECTION] Sparse SPD solver -------------------------------------------------------------------

bool SparseSpdSolver::factor(int n, const std::vector<Entry>& entries) {
  n_ = n;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(entries.size());
  for (const Entry& e : entries) {
    if (e.row >= e.col) triplets.emplace_back(e.row, e.col, e.value);
  }
  Eigen::SparseMatrix<double> matrix(n, n);
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt(matrix);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::VectorXd d = ldlt.vectorD();
  if (!(d.array() > 0.0).all()) return false;
  // Keep our own copy of the factor: Eigen's solve() creates temporaries, and the per-frame path
  // must not allocate. Two right-hand sides (x, y) are solved together as one complex vector.
  const Eigen::SparseMatrix<double>& l = ldlt.matrixL().nestedExpression();
  colStart_.assign(static_cast<std::size_t>(n) + 1, 0);
  rowIndex_.clear();
  value_.clear();
  for (int j = 0; j < n; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it) {
      if (it.row() > j) {
        rowIndex_.push_back(static_cast<int>(it.row()));
        value_.push_back(it.value());
      }
    }
    colStart_[static_cast<std::size_t>(j) + 1] = static_cast<int>(rowIndex_.size());
  }
  // Row-oriented copy (CSR) of the same factor for the forward sweep.
  rowStart_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int r : rowIndex_) ++rowStart_[static_cast<std::size_t>(r) + 1];
  for (int i = 0; i < n; ++i) rowStart_[static_cast<std::size_t>(i) + 1] += rowStart_[static_cast<std::size_t>(i)];
  colIndex_.resize(rowIndex_.size());
  rowValue_.resize(rowIndex_.size());
  {
    std::vector<int> fill(rowStart_.begin(), rowStart_.end() - 1);
    for (int j = 0; j < n; ++j) {
      for (int p = colStart_[static_cast<std::size_t>(j)]; p < colStart_[static_cast<std::size_t>(j) + 1]; ++p) {
        const int r = rowIndex_[static_cast<std::size_t>(p)];
        const auto q = static_cast<std::size_t>(fill[static_cast<std::size_t>(r)]++);
        colIndex_[q] = j;
        rowValue_[q] = value_[static_cast<std::size_t>(p)];
      }
    }
  }
  invDiag_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) invDiag_[static_cast<std::size_t>(i)] = 1.0 / d[i];
  perm_.resize(static_cast<std::size_t>(n));
  const auto& indices = ldlt.permutationP().indices();
  if (indices.size() == n) {
    for (int i = 0; i < n; ++i) perm_[static_cast<std::size_t>(i)] = indices[i];
  } else {
    for (int i = 0; i < n; ++i) perm_[static_cast<std::size_t>(i)] = i;
  }
  return true;
}

void SparseSpdSolver::solveInPlace(Complex* rhs, Complex* work) const {
  // Both sweeps are gathers (dot products over a row of L, then over a column of L = row of
  // L^T), which pipeline far better than the scatter form of the column-oriented forward sweep.
  const int n = n_;
  double* y = reinterpret_cast<double*>(work);  // interleaved re, im
  const double* b = reinterpret_cast<const double*>(rhs);
  const int* perm = perm_.data();
  for (int i = 0; i < n; ++i) {
    y[2 * perm[i]] = b[2 * i];
    y[2 * perm[i] + 1] = b[2 * i + 1];
  }
  const int* rowStart = rowStart_.data();
  const int* colIndex = colIndex_.data();
  const double* rowValue = rowValue_.data();
  for (int i = 0; i < n; ++i) {  // L y = P b, row i of the unit lower factor
    double sr = y[2 * i], si = y[2 * i + 1];
    for (int p = rowStart[i]; p < rowStart[i + 1]; ++p) {
      const int j = colIndex[p];
      sr -= rowValue[p] * y[2 * j];
      si -= rowValue[p] * y[2 * j + 1];
    }
    y[2 * i] = sr;
    y[2 * i + 1] = si;
  }
  for (int i = 0; i < n; ++i) {  // D^-1
    y[2 * i] *= invDiag_[static_cast<std::size_t>(i)];
    y[2 * i + 1] *= invDiag_[static_cast<std::size_t>(i)];
  }
  const int* start = colStart_.data();
  const int* row = rowIndex_.data();
  const double* val = value_.data();
  for (int j = n - 1; j >= 0; --j) {  // L^T x = y, column j of L
    double sr = y[2 * j], si = y[2 * j + 1];
    for (int p = start[j]; p < start[j + 1]; ++p) {
      const int r = row[p];
      sr -= val[p] * y[2 * r];
      si -= val[p] * y[2 * r + 1];
    }
    y[2 * j] = sr;
    y[2 * j + 1] = si;
  }
  double* x = reinterpret_cast<double*>(rhs);
  for (int i = 0; i < n; ++i) {
    x[2 * i] = y[2 * perm[i]];
    x[2 * i + 1] = y[2 * perm[i] + 1];
  }
}

// [SECTION] Linear ------------------------------------------------------------------------------

LinearInterpolator::LinearInterpolator(Eigen::MatrixX2d y0, Eigen::MatrixX2d y1)
    : y0_(std::move(y0)), y1_(std::move(y1)) {
  STANDEE_ASSERT(y0_.rows() == y1_.rows(), "standee::LinearInterpolator(): keyframes have different vertex counts");
}

void LinearInterpolator::evaluate(double t, Eigen::Ref<Eigen::MatrixX2d> positions) {
  STANDEE_ASSERT(positions.rows() == y0_.rows() && positions.cols() == 2,
                 "standee::LinearInterpolator::evaluate(): positions must be #V x 2");
  t = std::clamp(t, 0.0, 1.0);
  positions.noalias() = (1.0 - t) * y0_ + t * y1_;
}

// [SECTION] Shared helpers ----------------------------------------------------------------------

namespace {

/// Whole turns k that make the weighted mean of `angle - 2 pi k` smallest in magnitude.
int nearestTurns(const Eigen::VectorXd& angle, const Eigen::VectorXd& weight) {
  const double mean = angle.dot(weight) / weight.sum();
  return static_cast<int>(std::lround(mean / (2.0 * std::numbers::pi)));
}

}  // namespace

// [SECTION] Acceleration bounds ------------------------------------------------------------------

namespace {

// For every output vertex u, the row u of solve(S) for a linear model p = K S phi(t) whose
// factored matrix K^-1 pins vertex 0 (so p_0 = 0 and reduced index u - 1 is vertex u): `row`
// receives K e_u over all vertices (0 at the pinned one; K is symmetric, so the row is the solve of
// the unit vector) and `accumulate(u, row)` turns it into the bound of vertex u.
template <class Accumulate>
void forEachInverseRow(const SparseSpdSolver& solver, int vertexCount, Accumulate accumulate) {
  std::vector<Complex> reduced(static_cast<std::size_t>(vertexCount)), work(static_cast<std::size_t>(vertexCount));
  std::vector<double> row(static_cast<std::size_t>(vertexCount), 0.0);
  for (int u = 1; u < vertexCount; ++u) {
    std::fill(reduced.begin(), reduced.end(), Complex(0.0, 0.0));
    reduced[static_cast<std::size_t>(u - 1)] = 1.0;
    solver.solveInPlace(reduced.data(), work.data());
    for (int v = 1; v < vertexCount; ++v)
      row[static_cast<std::size_t>(v)] = reduced[static_cast<std::size_t>(v - 1)].real();
    accumulate(u, row);
  }
}

}  // namespace

// [SECTION] ARAP --------------------------------------------------------------------------------

Expected<std::unique_ptr<const ArapModel>> ArapModel::create(const TriMesh2& keyframe0,
                                                             const Eigen::MatrixX2d& keyframe1,
                                                             const ArapParams& params, const std::string& file) {
  auto sign = checkDiskMesh(keyframe0, file);
  if (!sign) return sign.error();
  const int nv = keyframe0.vertexCount();
  const int nf = keyframe0.triangleCount();
  if (keyframe1.rows() != nv) {
    return Error{file, "",
                 "keyframes have different vertex counts (" + std::to_string(nv) + " and " +
                     std::to_string(keyframe1.rows()) + ")"};
  }
  if (!keyframe1.allFinite()) return Error{file, "keyframe 1", "a vertex coordinate is not a finite number"};
  std::unique_ptr<ArapModel> arap(new ArapModel());
  arap->vertexCount_ = nv;
  arap->triangles_ = keyframe0.triangles;
  arap->theta_.resize(nf);
  arap->stretchReal_.resize(nf);
  arap->stretchConj_.resize(nf);
  arap->areaU_.resize(nf, 3);
  arap->vertexWeight_ = Eigen::VectorXd::Zero(nv);
  const Eigen::VectorXcd x = toComplex(keyframe0.vertices);
  const Eigen::VectorXcd y = toComplex(keyframe1);
  Eigen::VectorXcd alpha(nf);
  Eigen::VectorXd area(nf);
  std::vector<SparseSpdSolver::Entry> entries;
  entries.reserve(static_cast<std::size_t>(nf) * 9);
  const Complex i(0.0, 1.0);
  for (int f = 0; f < nf; ++f) {
    const int v[3] = {keyframe0.triangles(f, 0), keyframe0.triangles(f, 1), keyframe0.triangles(f, 2)};
    const TriangleJacobian j = triangleJacobian(x[v[0]], x[v[1]], x[v[2]], y[v[0]], y[v[1]], y[v[2]]);
    // Polar decomposition in complex form: J dz = fz dz + fzbar conj(dz) = R (s dz + w conj(dz))
    // with R = fz/|fz|, s = |fz| (real, so S is symmetric) and w = conj(R) fzbar.
    const double s = std::abs(j.fz);
    const Complex r = s > 0.0 ? j.fz / s : Complex(1.0, 0.0);
    alpha[f] = r;
    arap->stretchReal_[f] = s;
    arap->stretchConj_[f] = std::conj(r) * j.fzbar;
    const double a = signedTriangleArea(keyframe0.vertices, keyframe0.triangles, f);
    area[f] = std::abs(a);
    const double weight = area[f] * (params.triangleWeights.size() == nf ? params.triangleWeights[f] : 1.0);
    const Complex e[3] = {x[v[2]] - x[v[1]], x[v[0]] - x[v[2]], x[v[1]] - x[v[0]]};
    Complex u[3];
    for (int k = 0; k < 3; ++k) u[k] = std::conj(i * e[k]) / (4.0 * a);
    for (int k = 0; k < 3; ++k) {
      arap->areaU_(f, k) = weight * u[k];
      arap->vertexWeight_[v[k]] += area[f] / 3.0;
    }
    // Energy sum_T area (|fz - alpha|^2 + |fzbar - beta|^2): matrix 2 area Re(conj(u_j) u_k).
    for (int r0 = 0; r0 < 3; ++r0) {
      for (int c0 = 0; c0 < 3; ++c0) {
        if (v[r0] == 0 || v[c0] == 0) continue;  // vertex 0 pinned
        entries.push_back({v[r0] - 1, v[c0] - 1, 2.0 * weight * (std::conj(u[r0]) * u[c0]).real()});
      }
    }
  }
  // Rotation angles: principal, or unwrapped over the triangle adjacency graph (BFS), so that
  // neighbours differ by less than pi and large rotations (more than half a turn) stay coherent.
  if (params.consistentAngles) {
    std::unordered_map<std::uint64_t, int> halfEdge;
    halfEdge.reserve(static_cast<std::size_t>(nf) * 3);
    auto key = [](int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); };
    for (int f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) halfEdge[key(keyframe0.triangles(f, k), keyframe0.triangles(f, (k + 1) % 3))] = f;
    }
    std::vector<bool> done(static_cast<std::size_t>(nf), false);
    std::queue<int> queue;
    arap->theta_[0] = std::arg(alpha[0]);
    done[0] = true;
    queue.push(0);
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop();
      for (int k = 0; k < 3; ++k) {
        const auto it = halfEdge.find(key(keyframe0.triangles(f, (k + 1) % 3), keyframe0.triangles(f, k)));
        if (it == halfEdge.end() || done[static_cast<std::size_t>(it->second)]) continue;
        const int g = it->second;
        arap->theta_[g] = arap->theta_[f] + std::arg(alpha[g] / alpha[f]);
        done[static_cast<std::size_t>(g)] = true;
        queue.push(g);
      }
    }
  } else {
    for (int f = 0; f < nf; ++f) arap->theta_[f] = std::arg(alpha[f]);
  }
  const int turns = nearestTurns(arap->theta_, area) - params.extraTurns;
  arap->theta_.array() -= 2.0 * std::numbers::pi * turns;
  arap->vertexWeight_ /= arap->vertexWeight_.sum();
  arap->centroid0_ = arap->vertexWeight_.cast<Complex>().dot(x);
  arap->centroid1_ = arap->vertexWeight_.cast<Complex>().dot(y);
  if (!arap->solver_.factor(nv - 1, entries)) {
    return Error{file, "", "the ARAP system is singular (degenerate triangles?)"};
  }
  return std::unique_ptr<const ArapModel>(std::move(arap));
}

void ArapModel::reserve(ArapScratch& scratch) const {
  if (scratch.rhs_.size() < static_cast<std::size_t>(vertexCount_)) {
    scratch.rhs_.assign(static_cast<std::size_t>(vertexCount_), Complex(0.0, 0.0));
    scratch.work_.assign(static_cast<std::size_t>(vertexCount_), Complex(0.0, 0.0));
  }
}

std::size_t ArapModel::bytes() const {
  return static_cast<std::size_t>(triangles_.size()) * sizeof(int) +
         static_cast<std::size_t>(theta_.size() + stretchReal_.size() + vertexWeight_.size()) * sizeof(double) +
         static_cast<std::size_t>(stretchConj_.size() + areaU_.size()) * sizeof(Complex) +
         static_cast<std::size_t>(solver_.factorNonZeros()) * 2 * (sizeof(int) + sizeof(double));
}

void ArapModel::evaluate(double t, ArapScratch& scratch, Eigen::Ref<Eigen::MatrixX2d> positions) const {
  STANDEE_ASSERT(positions.rows() == vertexCount_ && positions.cols() == 2,
                 "standee::ArapModel::evaluate(): positions must be #V x 2");
  STANDEE_ASSERT(scratch.rhs_.size() >= static_cast<std::size_t>(vertexCount_),
                 "standee::ArapModel::evaluate(): the scratch was not reserved for this model");
  t = std::clamp(t, 0.0, 1.0);
  Complex* rhs = scratch.rhs_.data();
  std::fill(rhs, rhs + vertexCount_, Complex(0.0, 0.0));
  const Eigen::Index nf = triangles_.rows();
  for (Eigen::Index f = 0; f < nf; ++f) {
    // Target Jacobian R(t theta)((1 - t) I + t S), as (alpha, beta) with J dz = alpha dz + beta conj(dz).
    // Explicit real arithmetic, as in the BDH loops (same reason: std::complex multiply overhead).
    const double angle = t * theta_[f];
    const double c = std::cos(angle), s = std::sin(angle);
    const double sa = (1.0 - t) + t * stretchReal_[f];
    const double alphaR = c * sa, alphaI = s * sa;
    const double wr = t * stretchConj_[f].real(), wi = t * stretchConj_[f].imag();
    const double betaR = c * wr - s * wi, betaI = c * wi + s * wr;
    for (int k = 0; k < 3; ++k) {
      const double ur = areaU_(f, k).real(), ui = areaU_(f, k).imag();
      // alpha conj(u) + beta u
      const double hr = alphaR * ur + alphaI * ui + betaR * ur - betaI * ui;
      const double hi = alphaI * ur - alphaR * ui + betaR * ui + betaI * ur;
      Complex& r = rhs[triangles_(f, k)];
      r = Complex(r.real() + hr, r.imag() + hi);
    }
  }
  rhs[0] = Complex(0.0, 0.0);
  solver_.solveInPlace(rhs + 1, scratch.work_.data());
  Complex centroid(0.0, 0.0);
  for (int v = 0; v < vertexCount_; ++v) centroid += vertexWeight_[v] * rhs[v];
  const Complex shift = (1.0 - t) * centroid0_ + t * centroid1_ - centroid;
  for (int v = 0; v < vertexCount_; ++v) {
    const Complex p = rhs[v] + shift;
    positions(v, 0) = p.real();
    positions(v, 1) = p.imag();
  }
}

Eigen::VectorXd ArapModel::positionAccelerationBound() const {
  // Triangle f's target Jacobian is alpha dz + beta conj(dz) with alpha = e^{i t theta}(1 + t(s - 1))
  // and beta = t w e^{i t theta}, so over t in [0, 1]
  // |alpha''| <= theta^2 max(1, s) + 2 |theta| |s - 1| and |beta''| <= |w| (2 |theta| + theta^2).
  const Eigen::Index nf = triangles_.rows();
  Eigen::VectorXd alpha(nf), beta(nf);
  for (Eigen::Index f = 0; f < nf; ++f) {
    const double theta = std::abs(theta_[f]), s = stretchReal_[f];
    alpha[f] = theta * theta * std::max(1.0, s) + 2.0 * theta * std::abs(s - 1.0);
    beta[f] = std::abs(stretchConj_[f]) * (2.0 * theta + theta * theta);
  }
  // p = K rhs, rhs_v = sum over the triangles at v of alpha conj(areaU) + beta areaU.
  Eigen::VectorXd bound = Eigen::VectorXd::Zero(vertexCount_);
  forEachInverseRow(solver_, vertexCount_, [&](int u, const std::vector<double>& row) {
    double sum = 0.0;
    for (Eigen::Index f = 0; f < nf; ++f) {
      Complex ofAlpha(0.0, 0.0), ofBeta(0.0, 0.0);
      for (int k = 0; k < 3; ++k) {
        const double c = row[static_cast<std::size_t>(triangles_(f, k))];
        ofAlpha += c * std::conj(areaU_(f, k));
        ofBeta += c * areaU_(f, k);
      }
      sum += std::abs(ofAlpha) * alpha[f] + std::abs(ofBeta) * beta[f];
    }
    bound[u] = sum;
  });
  return bound;
}

Expected<std::unique_ptr<ArapInterpolator>> ArapInterpolator::create(const TriMesh2& keyframe0,
                                                                     const Eigen::MatrixX2d& keyframe1,
                                                                     const ArapParams& params,
                                                                     const std::string& file) {
  auto model = ArapModel::create(keyframe0, keyframe1, params, file);
  if (!model) return model.error();
  std::unique_ptr<ArapInterpolator> arap(new ArapInterpolator());
  arap->model_ = std::move(*model);
  arap->model_->reserve(arap->scratch_);
  return arap;
}

void ArapInterpolator::evaluate(double t, Eigen::Ref<Eigen::MatrixX2d> positions) {
  model_->evaluate(t, scratch_, positions);
}

// [SECTION] BDH ---------------------------------------------------------------------------------

double chebyshevLobattoNodeTime(int segments, int degree, int index) {
  const int segment = std::min(index / degree, segments - 1);
  const int j = index - segment * degree;
  return (segment + 0.5 * (1.0 - std::cos(std::numbers::pi * j / degree))) / segments;
}

int chebyshevLobattoWeights(int segments, int degree, double t, double* weights, int& firstNode) {
  STANDEE_ASSERT(segments >= 1 && degree >= 1 && degree < kMaxBdhNodesPerSegment,
                 "standee::chebyshevLobattoWeights(): bad grid");
  // Barycentric form on x_j = (1 - cos(pi j / p)) / 2: weights (-1)^j, halved at both ends. Stable
  // for any degree, and exact (weight 1) on a node.
  t = std::clamp(t, 0.0, 1.0);
  const int p = degree;
  const int segment = std::min(static_cast<int>(t * segments), segments - 1);
  const double u = t * segments - segment;
  firstNode = segment * p;
  double sum = 0.0;
  for (int j = 0; j <= p; ++j) {
    const double xj = 0.5 * (1.0 - std::cos(std::numbers::pi * j / p));
    const double diff = u - xj;
    if (diff == 0.0) {
      for (int k = 0; k <= p; ++k) weights[k] = k == j ? 1.0 : 0.0;
      return p + 1;
    }
    const double wj = ((j % 2) ? -1.0 : 1.0) * ((j == 0 || j == p) ? 0.5 : 1.0);
    weights[j] = wj / diff;
    sum += weights[j];
  }
  for (int j = 0; j <= p; ++j) weights[j] /= sum;
  return p + 1;
}

InterpolationMethod BdhModel::method() const {
  switch (data_.variant) {
    case BdhVariant::kNu:
      return InterpolationMethod::kBdhNu;
    case BdhVariant::kEta:
      return InterpolationMethod::kBdhEta;
    case BdhVariant::kMetric:
      return InterpolationMethod::kBdhMetric;
  }
  return InterpolationMethod::kBdhMetric;
}

BdhModel::BdhModel(const BdhTransition& transition) : data_(transition) {
  const int nv = data_.vertexCount;
  const Eigen::Index ns = data_.sampleLogAbs0.size();
  STANDEE_ASSERT(nv >= 3 && data_.vertexWeight.size() == nv && data_.keyframe0.size() == nv &&
                     data_.keyframe1.size() == nv && data_.edgeDelta.size() == data_.edges.rows(),
                 "standee::BdhModel(): malformed transition (vertex or edge arrays)");
  STANDEE_ASSERT(data_.second0.size() == nv && data_.second1.size() == nv && data_.sampleSecond0.size() == ns &&
                     data_.sampleSecond1.size() == ns && data_.sampleLogAbs1.size() == ns,
                 "standee::BdhModel(): malformed transition (second quantity or samples)");
  const bool metric = data_.variant == BdhVariant::kMetric;
  if (metric) {
    const Eigen::Index nodes = static_cast<Eigen::Index>(data_.segments) * data_.degree + 1;
    STANDEE_ASSERT(data_.segments >= 1 && data_.degree >= 1 && data_.degree < kMaxBdhNodesPerSegment &&
                       data_.logNodes.rows() == nv && data_.logNodes.cols() == nodes &&
                       data_.sampleLogAbsNodes.rows() == ns && data_.sampleLogAbsNodes.cols() == nodes,
                   "standee::BdhModel(): malformed transition (metric nodes)");
  } else {
    STANDEE_ASSERT(data_.log0.size() == nv && data_.log1.size() == nv,
                   "standee::BdhModel(): malformed transition (logs)");
  }
  for (Eigen::Index e = 0; e < data_.edges.rows(); ++e) {
    const int s = data_.edges(e, 0);
    const int d = data_.edges(e, 1);
    STANDEE_ASSERT(s >= 0 && s < nv && d >= 0 && d < nv && s != d, "standee::BdhModel(): bad edge index");
  }
  // The tree integration needs every derivative array. A transition without any (built for least
  // squares, or stored before they existed) is integrated by least squares; anything in between is
  // malformed.
  const bool hasSecond = data_.dsecond0.size() == nv && data_.dsecond1.size() == nv;
  const bool hasLog = metric ? data_.dlogNodes.rows() == nv && data_.dlogNodes.cols() == 2 * data_.segments + 1
                             : data_.dlog0.size() == nv && data_.dlog1.size() == nv;
  const bool noDerivatives = data_.dsecond0.size() == 0 && data_.dsecond1.size() == 0 && data_.dlog0.size() == 0 &&
                             data_.dlog1.size() == 0 && data_.dlogNodes.size() == 0;
  STANDEE_ASSERT((hasSecond && hasLog) || noDerivatives,
                 "standee::BdhModel(): malformed transition (field derivatives)");
  integration_ = data_.integration == BdhIntegration::kTree && hasSecond && hasLog ? BdhIntegration::kTree
                                                                                   : BdhIntegration::kLeastSquares;
  slot_.resize(static_cast<std::size_t>(nv));
  std::iota(slot_.begin(), slot_.end(), 0);
  if (integration_ == BdhIntegration::kTree) {
    buildTree();
  } else {
    // Edge least squares: min sum_edges |p_e - p_s - g_e|^2, normal matrix = graph Laplacian,
    // vertex 0 pinned.
    std::vector<SparseSpdSolver::Entry> entries;
    entries.reserve(static_cast<std::size_t>(data_.edges.rows()) + static_cast<std::size_t>(nv));
    std::vector<double> degree(static_cast<std::size_t>(nv), 0.0);
    STANDEE_ASSERT(data_.edgeWeight.size() == 0 || data_.edgeWeight.size() == data_.edges.rows(),
                   "standee::BdhModel(): malformed transition (edge weights)");
    for (Eigen::Index e = 0; e < data_.edges.rows(); ++e) {
      const int s = data_.edges(e, 0);
      const int d = data_.edges(e, 1);
      const double w = data_.edgeWeight.size() > 0 ? data_.edgeWeight[e] : 1.0;
      degree[static_cast<std::size_t>(s)] += w;
      degree[static_cast<std::size_t>(d)] += w;
      if (s > 0 && d > 0) entries.push_back({std::max(s, d) - 1, std::min(s, d) - 1, -w});
    }
    for (int v = 1; v < nv; ++v) entries.push_back({v - 1, v - 1, degree[static_cast<std::size_t>(v)]});
    const bool factored = solver_.factor(nv - 1, entries);
    STANDEE_ASSERT(factored, "standee::BdhModel(): mesh graph is not connected");
  }
  if (data_.useRho) {
    STANDEE_ASSERT(data_.rhoTable.size() == 0 || data_.rhoTable.size() >= 2,
                   "standee::BdhModel(): malformed transition (rho table)");
    rhoTable_ = data_.rhoTable.size() > 0 ? data_.rhoTable : tabulateRho(data_);
  }
  BdhScratch scratch;
  reserve(scratch);
  const Eigen::VectorXcd w = data_.vertexWeight.cast<Complex>();
  centroid0_ = w.dot(data_.keyframe0);
  centroid1_ = w.dot(data_.keyframe1);
  // Endpoint calibration: the raw (centred) integration at t = 0 and 1 differs from the keyframe by
  // the quadrature error of the increments (for metric nothing else: its end nodes are the keyframe
  // logs), plus the fit residual if the keyframes are the input meshes. Blending that difference
  // linearly makes both endpoints exact. (Raw positions are by slot.)
  auto centred = [&](Complex centroid) {
    Eigen::VectorXcd out(nv);
    for (int v = 0; v < nv; ++v)
      out[v] = scratch.p_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(v)])] - centroid;
    return out;
  };
  Complex centroid = integrate(prepareFrame(0.0, scratch), scratch);
  correction0_ = data_.keyframe0 - Eigen::VectorXcd::Constant(nv, centroid0_) - centred(centroid);
  centroid = integrate(prepareFrame(1.0, scratch), scratch);
  correction1_ = data_.keyframe1 - Eigen::VectorXcd::Constant(nv, centroid1_) - centred(centroid);
  rawEndpointError_ = std::max(correction0_.cwiseAbs().maxCoeff(), correction1_.cwiseAbs().maxCoeff());
}

void BdhModel::buildTree() {
  const int nv = data_.vertexCount;
  const Eigen::Index ne = data_.edges.rows();
  // Adjacency (CSR) with the edge vectors towards each neighbour.
  std::vector<int> start(static_cast<std::size_t>(nv) + 1, 0);
  std::vector<int> adjacent(static_cast<std::size_t>(ne) * 2);
  std::vector<Complex> towards(static_cast<std::size_t>(ne) * 2);
  for (Eigen::Index e = 0; e < ne; ++e) {
    ++start[static_cast<std::size_t>(data_.edges(e, 0)) + 1];
    ++start[static_cast<std::size_t>(data_.edges(e, 1)) + 1];
  }
  for (std::size_t v = 0; v < static_cast<std::size_t>(nv); ++v) start[v + 1] += start[v];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (Eigen::Index e = 0; e < ne; ++e) {
      const int s = data_.edges(e, 0);
      const int d = data_.edges(e, 1);
      const auto ps = static_cast<std::size_t>(fill[static_cast<std::size_t>(s)]++);
      adjacent[ps] = d;
      towards[ps] = data_.edgeDelta[e];
      const auto pd = static_cast<std::size_t>(fill[static_cast<std::size_t>(d)]++);
      adjacent[pd] = s;
      towards[pd] = -data_.edgeDelta[e];
    }
  }
  // BFS from `from`: order and parents. Returns the number of vertices reached.
  std::vector<int> order(static_cast<std::size_t>(nv));
  std::vector<int> parent(static_cast<std::size_t>(nv));
  auto bfs = [&](int from) {
    std::fill(parent.begin(), parent.end(), -1);
    parent[static_cast<std::size_t>(from)] = from;
    order[0] = from;
    std::size_t head = 0, tail = 1;
    while (head < tail) {
      const int v = order[head++];
      for (int p = start[static_cast<std::size_t>(v)]; p < start[static_cast<std::size_t>(v) + 1]; ++p) {
        const int u = adjacent[static_cast<std::size_t>(p)];
        if (parent[static_cast<std::size_t>(u)] >= 0) continue;
        parent[static_cast<std::size_t>(u)] = v;
        order[tail++] = u;
      }
    }
    return tail;
  };
  // Root near the centre of the graph (middle of a longest BFS path), so that the paths along which
  // the quadrature error accumulates are about half as long as from an arbitrary vertex.
  const std::size_t reached = bfs(0);
  STANDEE_ASSERT(reached == static_cast<std::size_t>(nv), "standee::BdhModel(): mesh graph is not connected");
  const int far = order.back();
  bfs(far);
  int root = order.back();
  int length = 0;
  for (int v = root; v != far; v = parent[static_cast<std::size_t>(v)]) ++length;
  for (int step = 0; step < length / 2; ++step) root = parent[static_cast<std::size_t>(root)];
  bfs(root);
  // Scratch positions = BFS order, which is sorted by depth: one range of nodes_ per level.
  for (std::size_t i = 0; i < static_cast<std::size_t>(nv); ++i) {
    slot_[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
  }
  std::vector<int> depth(static_cast<std::size_t>(nv), 0);
  nodes_.assign(static_cast<std::size_t>(nv), TreeNode{});
  levelStart_.assign(1, 0);
  for (std::size_t i = 0; i < static_cast<std::size_t>(nv); ++i) {
    const auto v = static_cast<std::size_t>(order[i]);
    const auto u = static_cast<std::size_t>(parent[v]);
    if (i > 0) depth[v] = depth[u] + 1;
    if (depth[v] == static_cast<int>(levelStart_.size())) levelStart_.push_back(static_cast<int>(i));
    nodes_[i].vertex = order[i];
    nodes_[i].parent = slot_[u];  // the root is its own parent
    nodes_[i].weight = data_.vertexWeight[order[i]];
  }
  levelStart_.push_back(nv);
  // The edges each vertex is placed from: its parent edge, and near the outline all its edges to
  // earlier vertices. The fields vary fastest there (the cage's singularities lie just outside), so
  // the quadrature is least accurate, and averaging over several paths keeps neighbouring branches
  // of the tree consistent where they meet. Outline edges are found from the graph alone: the
  // endpoints of an interior edge have two common neighbours (the opposite triangle corners), those
  // of an outline edge one.
  std::vector<char> nearOutline(static_cast<std::size_t>(nv), 0);
  {
    std::vector<char> onOutline(static_cast<std::size_t>(nv), 0);
    std::vector<Eigen::Index> mark(static_cast<std::size_t>(nv), -1);
    for (Eigen::Index e = 0; e < ne; ++e) {
      const auto s = static_cast<std::size_t>(data_.edges(e, 0));
      const auto d = static_cast<std::size_t>(data_.edges(e, 1));
      for (int p = start[s]; p < start[s + 1]; ++p)
        mark[static_cast<std::size_t>(adjacent[static_cast<std::size_t>(p)])] = e;
      int common = 0;
      for (int p = start[d]; p < start[d + 1]; ++p)
        common += mark[static_cast<std::size_t>(adjacent[static_cast<std::size_t>(p)])] == e;
      if (common < 2) onOutline[s] = onOutline[d] = 1;
    }
    for (std::size_t v = 0; v < static_cast<std::size_t>(nv); ++v) {
      if (!onOutline[v]) continue;
      nearOutline[v] = 1;
      for (int p = start[v]; p < start[v + 1]; ++p)
        nearOutline[static_cast<std::size_t>(adjacent[static_cast<std::size_t>(p)])] = 1;
    }
  }
  edges_.clear();
  edges_.reserve(static_cast<std::size_t>(nv));
  for (std::size_t i = 1; i < static_cast<std::size_t>(nv); ++i) {
    const auto v = static_cast<std::size_t>(order[i]);
    TreeNode& node = nodes_[i];
    node.edgesBegin = static_cast<int>(edges_.size());
    for (int p = start[v]; p < start[v + 1]; ++p) {
      const int from = slot_[static_cast<std::size_t>(adjacent[static_cast<std::size_t>(p)])];
      if (nearOutline[v] ? from >= static_cast<int>(i) : from != node.parent) continue;
      const Complex delta = -towards[static_cast<std::size_t>(p)];  // X_v - X_from
      const Complex hermite = delta * delta / 12.0;
      edges_.push_back({from, Eigen::Vector2d(0.5 * delta.real(), 0.5 * delta.imag()),
                        Eigen::Vector2d(hermite.real(), hermite.imag())});
    }
    node.edgesEnd = static_cast<int>(edges_.size());
    node.edgeWeight = 1.0 / (node.edgesEnd - node.edgesBegin);  // the parent edge is always there
  }
}

void BdhModel::reserve(BdhScratch& s) const {
  const auto nv = static_cast<std::size_t>(data_.vertexCount);
  const Complex zero(0.0, 0.0);
  if (s.blend_.size() < nv) s.blend_.assign(nv, LogBlend{zero, zero, zero, zero});
  if (s.p_.size() < nv) s.p_.assign(nv, zero);
  if (integration_ == BdhIntegration::kTree) {
    if (s.nodeA_.size() < nv) s.nodeA_.assign(nv, zero);
    if (s.fields_.size() < nv) s.fields_.assign(nv, Fields{Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero()});
  } else {
    if (s.a_.size() < nv) s.a_.assign(nv, zero);
    if (s.b_.size() < nv) s.b_.assign(nv, zero);
    if (s.work_.size() < nv) s.work_.assign(nv, zero);
  }
}

std::size_t BdhModel::bytes() const {
  return nodes_.capacity() * sizeof(TreeNode) + levelStart_.capacity() * sizeof(int) +
         edges_.capacity() * sizeof(TreeEdge) +
         static_cast<std::size_t>(solver_.factorNonZeros()) * 2 * (sizeof(int) + sizeof(double)) +
         static_cast<std::size_t>(solver_.size()) * (3 * sizeof(int) + sizeof(double)) +
         slot_.capacity() * sizeof(int) +
         static_cast<std::size_t>(correction0_.size() + correction1_.size()) * sizeof(Complex) +
         static_cast<std::size_t>(rhoTable_.size()) * sizeof(double);
}

std::size_t BdhScratch::bytes() const {
  return blend_.capacity() * sizeof(LogBlend) + fields_.capacity() * sizeof(Fields) +
         (nodeA_.capacity() + a_.capacity() + b_.capacity() + p_.capacity() + work_.capacity()) * sizeof(Complex);
}

std::pair<double, double> BdhModel::sampleFactors(Eigen::Index s, double w0, double w1, const double* lagrange,
                                                  int firstNode, int nodeCount) const {
  double logAbs = 0.0;
  if (data_.variant == BdhVariant::kMetric) {
    const double* row = data_.sampleLogAbsNodes.data() + s * data_.sampleLogAbsNodes.cols() + firstNode;
    for (int k = 0; k < nodeCount; ++k) logAbs += lagrange[k] * row[k];
  } else {
    logAbs = w0 * data_.sampleLogAbs0[s] + w1 * data_.sampleLogAbs1[s];
  }
  const Complex q = w0 * data_.sampleSecond0[s] + w1 * data_.sampleSecond1[s];
  return {std::exp(logAbs), std::sqrt(std::norm(q))};  // |q|: hypot's care for overflow is not needed here
}

namespace {

// The exact rho at w1 = t over every boundary sample, as whole-array expressions; `a` holds #S.
// rho <= K a / b, (S1 - a) / b and (a - S2) / b with b = q a (nu) or q / a (eta, metric).
double exactRho(const BdhTransition& data, double w1, Eigen::ArrayXd& a) {
  const double w0 = 1.0 - w1;
  const Eigen::Index ns = data.sampleLogAbs0.size();
  if (ns == 0) return 1.0;
  if (data.variant == BdhVariant::kMetric) {
    double lagrange[kMaxBdhNodesPerSegment] = {};
    int firstNode = 0;
    const int nodeCount = chebyshevLobattoWeights(data.segments, data.degree, w1, lagrange, firstNode);
    const Eigen::Map<const Eigen::VectorXd> weights(lagrange, nodeCount);
    a.matrix().noalias() = data.sampleLogAbsNodes.middleCols(firstNode, nodeCount) * weights;
  } else {
    a = w0 * data.sampleLogAbs0.array() + w1 * data.sampleLogAbs1.array();
  }
  a = a.exp();
  const auto re = w0 * data.sampleSecond0.real().array() + w1 * data.sampleSecond1.real().array();
  const auto im = w0 * data.sampleSecond0.imag().array() + w1 * data.sampleSecond1.imag().array();
  const auto q = (re * re + im * im).sqrt();
  // Samples where b = 0 bound nothing.
  double rho = 1.0;
  if (data.variant == BdhVariant::kNu) {
    const auto bound = (data.boundK * a).min(data.boundSigma1 - a).min(a - data.boundSigma2) / (q * a);
    rho = (q > 0.0).select(bound, 1.0).minCoeff();
  } else {
    const auto bound = (data.boundK * a).min(data.boundSigma1 - a).min(a - data.boundSigma2) * a / q;
    rho = (q > 0.0).select(bound, 1.0).minCoeff();
  }
  // A NaN (an overflowing |f_z|, which a certified map never has) scales the anisotropy away.
  return rho >= 0.0 ? std::min(rho, 1.0) : 0.0;
}

}  // namespace

Eigen::VectorXd tabulateRho(const BdhTransition& transition) {
  if (!transition.useRho) return {};
  constexpr int n = kRhoTableIntervals;
  constexpr int sub = kRhoTableSubsamples;
  Eigen::ArrayXd buffer(transition.sampleLogAbs0.size());
  Eigen::VectorXd exact(n * sub + 1);
  for (int i = 0; i <= n * sub; ++i) exact[i] = exactRho(transition, static_cast<double>(i) / (n * sub), buffer);
  // The chord of each interval rises above rho where rho is convex (between the min's kinks, which
  // are concave, the bounds are smooth); lowering both ends of an interval by its largest excess
  // keeps the table at or under rho there. The excess is O(h^2), far below rho's change per step.
  Eigen::VectorXd excess = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) {
    for (int j = 1; j < sub; ++j) {
      const double s = static_cast<double>(j) / sub;
      const double chord = (1.0 - s) * exact[k * sub] + s * exact[(k + 1) * sub];
      excess[k] = std::max(excess[k], chord - exact[k * sub + j]);
    }
  }
  Eigen::VectorXd table(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double lower = std::max(k > 0 ? excess[k - 1] : 0.0, k < n ? excess[k] : 0.0);
    table[k] = std::max(exact[k * sub] - lower, 0.0);
  }
  return table;
}

double BdhModel::rhoAt(double w1) const {
  const auto intervals = static_cast<int>(rhoTable_.size()) - 1;
  const double x = std::clamp(w1, 0.0, 1.0) * intervals;
  const int k = std::min(static_cast<int>(x), intervals - 1);
  const double s = x - k;
  return (1.0 - s) * rhoTable_[k] + s * rhoTable_[k + 1];
}

BdhModel::Frame BdhModel::prepareFrame(double t, BdhScratch& scratch) const {
  Frame f;
  f.w1 = std::clamp(t, 0.0, 1.0);
  f.w0 = 1.0 - f.w1;
  if (data_.variant == BdhVariant::kMetric) {
    f.nodeCount = chebyshevLobattoWeights(data_.segments, data_.degree, f.w1, f.lagrange, f.firstNode);
    if (integration_ == BdhIntegration::kTree) {
      chebyshevLobattoWeights(data_.segments, 2, f.w1, f.dlagrange, f.firstDerivative);
    }
  }
  f.rho = data_.useRho ? rhoAt(f.w1) : 1.0;
  scratch.lastT_ = f.w1;
  scratch.lastRho_ = f.rho;
  return f;
}

void BdhModel::blendLogs(const Frame& f, BdhScratch& scratch) const {
  // Sequential in vertex order over the transition's arrays, written by slot. The blends run in
  // packets of (re, im) (Eigen vectorises Array2d).
  using Pair = Eigen::Array2d;
  auto load = [](const Complex* z) { return Eigen::Map<const Pair>(reinterpret_cast<const double*>(z)); };
  auto store = [](const Pair& x) { return Complex(x[0], x[1]); };
  const int nv = data_.vertexCount;
  const double w0 = f.w0, w1 = f.w1;
  const bool derivatives = integration_ == BdhIntegration::kTree;
  const int* slot = slot_.data();
  LogBlend* out = scratch.blend_.data();
  const Complex* q0 = data_.second0.data();
  const Complex* q1 = data_.second1.data();
  const Complex* dq0 = data_.dsecond0.data();
  const Complex* dq1 = data_.dsecond1.data();
  if (data_.variant == BdhVariant::kMetric) {
    const Eigen::Index stride = data_.logNodes.cols();
    const Eigen::Index derivativeStride = data_.dlogNodes.cols();
    const Complex* nodes = data_.logNodes.data() + f.firstNode;
    const Complex* derivativeNodes = data_.dlogNodes.data() + f.firstDerivative;
    const double* lagrange = f.lagrange;
    const int count = f.nodeCount;
    for (int v = 0; v < nv; ++v) {
      // Three partial sums: one chain of dependent additions would cost more than the loads.
      const Complex* row = nodes + v * stride;
      Pair l0 = Pair::Zero(), l1 = Pair::Zero(), l2 = Pair::Zero();
      int k = 0;
      for (; k + 3 <= count; k += 3) {
        l0 += lagrange[k] * load(row + k);
        l1 += lagrange[k + 1] * load(row + k + 1);
        l2 += lagrange[k + 2] * load(row + k + 2);
      }
      for (; k < count; ++k) l0 += lagrange[k] * load(row + k);
      LogBlend& o = out[slot[v]];
      o.l = store(l0 + l1 + l2);
      o.q = store(w0 * load(q0 + v) + w1 * load(q1 + v));
      if (derivatives) {
        const Complex* d = derivativeNodes + v * derivativeStride;
        o.dl = store(f.dlagrange[0] * load(d) + f.dlagrange[1] * load(d + 1) + f.dlagrange[2] * load(d + 2));
        o.dq = store(w0 * load(dq0 + v) + w1 * load(dq1 + v));
      }
    }
    return;
  }
  const Complex* log0 = data_.log0.data();
  const Complex* log1 = data_.log1.data();
  const Complex* dlog0 = data_.dlog0.data();
  const Complex* dlog1 = data_.dlog1.data();
  for (int v = 0; v < nv; ++v) {
    LogBlend& o = out[slot[v]];
    o.l = store(w0 * load(log0 + v) + w1 * load(log1 + v));
    o.q = store(w0 * load(q0 + v) + w1 * load(q1 + v));
    if (derivatives) {
      o.dl = store(w0 * load(dlog0 + v) + w1 * load(dlog1 + v));
      o.dq = store(w0 * load(dq0 + v) + w1 * load(dq1 + v));
    }
  }
}

namespace {

// exp(d) for |d| <= kShortStep by its Taylor polynomial of degree 8 in Estrin's scheme (no
// division, a short dependency chain). The truncation error is below |d|^9 / 9! < 2e-14 relative,
// far below the quadrature error, and it cannot build up along the tree (kAnchorLevels below).
constexpr double kShortStep = 0.125;
constexpr std::size_t kAnchorLevels = 32;

inline Complex shortExp(double dr, double di) {
  const double d2r = dr * dr - di * di, d2i = 2.0 * dr * di;
  const double d4r = d2r * d2r - d2i * d2i, d4i = 2.0 * d2r * d2i;
  // Pairs c_k + c_{k+1} d with c_k = 1 / k!.
  const double p01r = 1.0 + dr, p01i = di;
  const double p23r = 0.5 + dr * (1.0 / 6.0), p23i = di * (1.0 / 6.0);
  const double p45r = 1.0 / 24.0 + dr * (1.0 / 120.0), p45i = di * (1.0 / 120.0);
  const double p67r = 1.0 / 720.0 + dr * (1.0 / 5040.0), p67i = di * (1.0 / 5040.0);
  const double q0r = p01r + p23r * d2r - p23i * d2i, q0i = p01i + p23r * d2i + p23i * d2r;
  const double q1r = p45r + p67r * d2r - p67i * d2i + (1.0 / 40320.0) * d4r;  // + c_8 d^4 (times d^4)
  const double q1i = p45i + p67r * d2i + p67i * d2r + (1.0 / 40320.0) * d4i;
  return {q0r + q1r * d4r - q1i * d4i, q0i + q1r * d4i + q1i * d4r};
}

inline Complex mul(Complex x, Complex y) {
  return {x.real() * y.real() - x.imag() * y.imag(), x.real() * y.imag() + x.imag() * y.real()};
}

inline Complex expOf(Complex l) {
  const double m = std::exp(l.real());
  return {m * std::cos(l.imag()), m * std::sin(l.imag())};
}

/// Real 2 x 2 Jacobian of dz -> f dz + conj(g dz).
inline Eigen::Matrix2d jacobian(Complex f, Complex g) {
  Eigen::Matrix2d j;
  j << f.real() + g.real(), -f.imag() - g.imag(), f.imag() - g.imag(), f.real() - g.real();
  return j;
}

/// g back from the Jacobian of (f, g).
inline Complex secondOf(const Eigen::Matrix2d& j) { return {0.5 * (j(0, 0) - j(1, 1)), -0.5 * (j(0, 1) + j(1, 0))}; }

}  // namespace

Complex BdhModel::integrate(const Frame& f, BdhScratch& scratch) const {
  blendLogs(f, scratch);
  if (integration_ == BdhIntegration::kLeastSquares) return integrateLeastSquares(f, scratch);
  return data_.variant == BdhVariant::kNu ? integrateTree<true>(f, scratch) : integrateTree<false>(f, scratch);
}

template <bool kNu>
Complex BdhModel::integrateTree(const Frame& f, BdhScratch& scratch) const {
  // Three passes over the scratch arrays, which are in BFS order (sequential access; a parent or an
  // earlier neighbour is about one level back, close by). Three short loops rather than one long
  // one: the processor then overlaps several iterations, whose dependency chains are long.
  const int nv = data_.vertexCount;
  const TreeNode* nodes = nodes_.data();
  const LogBlend* blend = scratch.blend_.data();
  Complex* a = scratch.nodeA_.data();
  // 1. a = exp(l) in BFS order (the root first, as its own parent), propagated from the parent:
  //    a_v = a_u exp(l_v - l_u) by a short polynomial for short steps, much cheaper than an exp and
  //    a sincos; exactly on every kAnchorLevels-th level, so that neither rounding nor the
  //    polynomial's error can accumulate along long paths.
  for (std::size_t level = 0; level + 1 < levelStart_.size(); ++level) {
    const bool anchor = level % kAnchorLevels == 0;
    const int end = levelStart_[level + 1];
    for (int i = levelStart_[level]; i < end; ++i) {
      const Complex l = blend[i].l;
      const int u = nodes[i].parent;
      const double dr = l.real() - blend[u].l.real(), di = l.imag() - blend[u].l.imag();
      a[i] = anchor || dr * dr + di * di > kShortStep * kShortStep ? expOf(l) : mul(a[u], shortExp(dr, di));
    }
  }
  // 2. Per vertex, independent: b = rho nu a (nu) or rho eta / a (eta, metric), a' = l' a and
  //    b' = rho (nu' + nu l') a or rho (eta' - eta l') / a, as the real Jacobians of
  //    dz -> a dz + conj(b dz) and dz -> a' dz + conj(b' dz).
  const double rho = f.rho;
  Fields* fields = scratch.fields_.data();
  for (int i = 0; i < nv; ++i) {
    const LogBlend& s = blend[i];
    const double scale = kNu ? rho : rho / std::norm(a[i]);
    const Complex factor(scale * a[i].real(), (kNu ? scale : -scale) * a[i].imag());  // rho a or rho / a
    const Complex qdl = mul(s.q, s.dl);
    fields[i].j = jacobian(a[i], mul(s.q, factor));
    fields[i].k = jacobian(mul(s.dl, a[i]), mul(kNu ? s.dq + qdl : s.dq - qdl, factor));
  }
  // 3. Positions in BFS order: the mean of the predictions p_u + A dz + conj(B dz) over the edges
  //    the vertex is placed from (see buildTree), with A dz, B dz the corrected trapezoid integrals
  //    of a and b along the edge: (J_u + J_v) dz / 2 + (K_u - K_v) dz^2 / 12 in Jacobian form.
  Complex* p = scratch.p_.data();
  const TreeEdge* edges = edges_.data();
  double cr = 0.0, ci = 0.0;  // centroid, relative to the root
  for (int i = 0; i < nv; ++i) {
    const TreeNode& node = nodes[i];
    const Fields& fv = fields[i];
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int k = node.edgesBegin; k < node.edgesEnd; ++k) {
      const TreeEdge& edge = edges[k];
      const Fields& fu = fields[edge.from];
      sum += (fu.j + fv.j) * edge.halfDelta + (fu.k - fv.k) * edge.hermite;
      sum += Eigen::Map<const Eigen::Vector2d>(reinterpret_cast<const double*>(p + edge.from));
    }
    const double pr = sum[0] * node.edgeWeight, pi = sum[1] * node.edgeWeight;  // the root: 0
    p[i] = Complex(pr, pi);
    cr += node.weight * pr;
    ci += node.weight * pi;
  }
  return {cr, ci};
}

Complex BdhModel::integrateLeastSquares(const Frame& f, BdhScratch& scratch) const {
  const int nv = data_.vertexCount;
  const bool nu = data_.variant == BdhVariant::kNu;
  const LogBlend* blend = scratch.blend_.data();
  Complex* a = scratch.a_.data();
  Complex* b = scratch.b_.data();
  for (int v = 0; v < nv; ++v) {
    a[v] = expOf(blend[v].l);
    const double scale = nu ? f.rho : f.rho / std::norm(a[v]);
    b[v] = mul(blend[v].q, Complex(scale * a[v].real(), (nu ? scale : -scale) * a[v].imag()));
  }
  // Trapezoid increments along every edge, scattered as G^T g, then the prefactored solve.
  Complex* p = scratch.p_.data();
  std::fill(p, p + nv, Complex(0.0, 0.0));
  const Eigen::Index ne = data_.edges.rows();
  const int* edge0 = data_.edges.data();
  const int* edge1 = data_.edges.data() + ne;
  const Complex* delta = data_.edgeDelta.data();
  const double* edgeWeight = data_.edgeWeight.size() > 0 ? data_.edgeWeight.data() : nullptr;
  for (Eigen::Index e = 0; e < ne; ++e) {
    const int s = edge0[e];
    const int d = edge1[e];
    const double w = edgeWeight ? edgeWeight[e] : 1.0;
    const double dx = w * delta[e].real(), dy = w * delta[e].imag();
    const double sar = a[s].real() + a[d].real(), sai = a[s].imag() + a[d].imag();
    const double sbr = b[s].real() + b[d].real(), sbi = b[s].imag() + b[d].imag();
    const double gr = 0.5 * ((sar * dx - sai * dy) + (sbr * dx - sbi * dy));
    const double gi = 0.5 * ((sar * dy + sai * dx) - (sbr * dy + sbi * dx));
    p[d] = Complex(p[d].real() + gr, p[d].imag() + gi);
    p[s] = Complex(p[s].real() - gr, p[s].imag() - gi);
  }
  p[0] = Complex(0.0, 0.0);
  solver_.solveInPlace(p + 1, scratch.work_.data());
  const double* weight = data_.vertexWeight.data();
  double cr = 0.0, ci = 0.0;
  for (int v = 0; v < nv; ++v) {
    cr += weight[v] * p[v].real();
    ci += weight[v] * p[v].imag();
  }
  return {cr, ci};
}

void BdhModel::evaluate(double t, BdhScratch& scratch, Eigen::Ref<Eigen::MatrixX2d> positions) const {
  STANDEE_ASSERT(positions.rows() == data_.vertexCount && positions.cols() == 2,
                 "standee::BdhModel::evaluate(): positions must be #V x 2");
  STANDEE_ASSERT(scratch.p_.size() >= static_cast<std::size_t>(data_.vertexCount),
                 "standee::BdhModel::evaluate(): the scratch was not reserved for this model");
  const Frame frame = prepareFrame(t, scratch);
  const Complex centroid = integrate(frame, scratch);
  // Pose: the centroid moves linearly between the keyframes' centroids, and the endpoint
  // corrections (of zero weighted mean) are blended linearly.
  const double w0 = frame.w0, w1 = frame.w1;
  const Complex shift = w0 * centroid0_ + w1 * centroid1_ - centroid;
  const double ySign = data_.mirrorY ? -1.0 : 1.0;
  const Complex* p = scratch.p_.data();
  const int* slot = slot_.data();
  const Complex* c0 = correction0_.data();
  const Complex* c1 = correction1_.data();
  for (int v = 0; v < data_.vertexCount; ++v) {
    const Complex pv = p[slot[v]];
    positions(v, 0) = pv.real() + shift.real() + w0 * c0[v].real() + w1 * c1[v].real();
    positions(v, 1) = ySign * (pv.imag() + shift.imag() + w0 * c0[v].imag() + w1 * c1[v].imag());
  }
}

Eigen::VectorXd BdhModel::positionAccelerationBound() const {
  const int nv = data_.vertexCount;
  if (integration_ != BdhIntegration::kLeastSquares || data_.variant == BdhVariant::kMetric || data_.useRho) return {};
  // a = exp(l) and b = q E with E = exp(+-l) (nu: q a; eta: q / a), l and q linear in t: a'' = dl^2 a
  // and b'' = (+-2 dq dl + q dl^2) E, where |exp(+-l)| = exp(+-Re l) is largest at an end.
  const double sign = data_.variant == BdhVariant::kNu ? 1.0 : -1.0;
  Eigen::VectorXd alpha(nv), beta(nv);
  for (int v = 0; v < nv; ++v) {
    const double dl = std::abs(data_.log1[v] - data_.log0[v]);
    const double dq = std::abs(data_.second1[v] - data_.second0[v]);
    const double q = std::max(std::abs(data_.second0[v]), std::abs(data_.second1[v]));
    const double ea = std::exp(std::max(data_.log0[v].real(), data_.log1[v].real()));
    const double eb = std::exp(std::max(sign * data_.log0[v].real(), sign * data_.log1[v].real()));
    alpha[v] = dl * dl * ea;
    beta[v] = eb * (2.0 * dq * dl + q * dl * dl);
  }
  // p = K G^T g with g_e = w_e (a_s + a_d) delta_e / 2 + conj(w_e (b_s + b_d) delta_e) / 2 added at d and
  // taken at s (integrateLeastSquares).
  const Eigen::Index ne = data_.edges.rows();
  Eigen::VectorXd bound = Eigen::VectorXd::Zero(nv);
  std::vector<Complex> ofA(static_cast<std::size_t>(nv)), ofB(static_cast<std::size_t>(nv));
  forEachInverseRow(solver_, nv, [&](int u, const std::vector<double>& row) {
    std::fill(ofA.begin(), ofA.end(), Complex(0.0, 0.0));
    std::fill(ofB.begin(), ofB.end(), Complex(0.0, 0.0));
    for (Eigen::Index e = 0; e < ne; ++e) {
      const int s = data_.edges(e, 0), d = data_.edges(e, 1);
      const double w = data_.edgeWeight.size() > 0 ? data_.edgeWeight[e] : 1.0;
      const double c = 0.5 * w * (row[static_cast<std::size_t>(d)] - row[static_cast<std::size_t>(s)]);
      const Complex delta = data_.edgeDelta[e];
      for (int end : {s, d}) {
        ofA[static_cast<std::size_t>(end)] += c * delta;
        ofB[static_cast<std::size_t>(end)] += c * std::conj(delta);
      }
    }
    double sum = 0.0;
    for (int v = 0; v < nv; ++v) {
      sum +=
          std::abs(ofA[static_cast<std::size_t>(v)]) * alpha[v] + std::abs(ofB[static_cast<std::size_t>(v)]) * beta[v];
    }
    bound[u] = sum;
  });
  return bound;
}

void BdhModel::vertexFields(const BdhScratch& scratch, Eigen::VectorXcd& a, Eigen::VectorXcd& b) const {
  const int nv = data_.vertexCount;
  if (integration_ == BdhIntegration::kLeastSquares) {
    for (int v = 0; v < nv; ++v) {
      a[v] = scratch.a_[static_cast<std::size_t>(v)];
      b[v] = scratch.b_[static_cast<std::size_t>(v)];
    }
    return;
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(nv); ++i) {
    a[nodes_[i].vertex] = scratch.nodeA_[i];
    b[nodes_[i].vertex] = secondOf(scratch.fields_[i].j);
  }
}

BdhFieldStats BdhModel::fieldStats(const BdhScratch& scratch, const Eigen::VectorXcd& fa,
                                   const Eigen::VectorXcd& fb) const {
  BdhFieldStats stats;
  stats.rho = scratch.lastRho_;
  for (int v = 0; v < data_.vertexCount; ++v) stats.vertices.add(fa[v], fb[v]);
  const double w1 = scratch.lastT_;
  const double w0 = 1.0 - w1;
  double lagrange[kMaxBdhNodesPerSegment] = {};
  int firstNode = 0;
  int nodeCount = 0;
  const bool metric = data_.variant == BdhVariant::kMetric;
  if (metric) nodeCount = chebyshevLobattoWeights(data_.segments, data_.degree, w1, lagrange, firstNode);
  for (Eigen::Index s = 0; s < data_.sampleLogAbs0.size(); ++s) {
    const auto [a, q] = sampleFactors(s, w0, w1, lagrange, firstNode, nodeCount);
    const double b = scratch.lastRho_ * (data_.variant == BdhVariant::kNu ? q * a : q / a);
    stats.samples.add(Complex(a, 0.0), Complex(b, 0.0));
  }
  return stats;
}

// [SECTION] BDH interpolator --------------------------------------------------------------------

BdhInterpolator::BdhInterpolator(BdhTransition transition)
    : owned_(std::make_unique<const BdhTransition>(std::move(transition))),
      model_(std::make_shared<const BdhModel>(*owned_)) {
  model_->reserve(scratch_);
  a_ = Eigen::VectorXcd::Zero(model_->vertexCount());
  b_ = Eigen::VectorXcd::Zero(model_->vertexCount());
}

BdhInterpolator::BdhInterpolator(std::shared_ptr<const BdhModel> model) : model_(std::move(model)) {
  STANDEE_ASSERT(model_ != nullptr, "standee::BdhInterpolator(): null model");
  model_->reserve(scratch_);
  a_ = Eigen::VectorXcd::Zero(model_->vertexCount());
  b_ = Eigen::VectorXcd::Zero(model_->vertexCount());
}

// The model may read *owned_: it goes first (members are destroyed in reverse order anyway).
BdhInterpolator::~BdhInterpolator() { model_.reset(); }

void BdhInterpolator::evaluate(double t, Eigen::Ref<Eigen::MatrixX2d> positions) {
  model_->evaluate(t, scratch_, positions);
  vertexFieldsStale_ = true;
}

void BdhInterpolator::syncVertexFields() const {
  if (!vertexFieldsStale_) return;
  model_->vertexFields(scratch_, a_, b_);
  vertexFieldsStale_ = false;
}

const Eigen::VectorXcd& BdhInterpolator::lastFz() const {
  syncVertexFields();
  return a_;
}

const Eigen::VectorXcd& BdhInterpolator::lastB() const {
  syncVertexFields();
  return b_;
}

BdhFieldStats BdhInterpolator::lastFieldStats() const {
  syncVertexFields();
  return model_->fieldStats(scratch_, a_, b_);
}

}  // namespace standee
