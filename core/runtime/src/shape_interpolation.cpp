#include "standee/runtime/shape_interpolation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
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
  work_.assign(static_cast<std::size_t>(n), Complex(0.0, 0.0));
  return true;
}

void SparseSpdSolver::solveInPlace(Complex* rhs) const {
  // Both sweeps are gathers (dot products over a row of L, then over a column of L = row of
  // L^T), which pipeline far better than the scatter form of the column-oriented forward sweep.
  const int n = n_;
  double* y = reinterpret_cast<double*>(work_.data());  // interleaved re, im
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

// [SECTION] ARAP --------------------------------------------------------------------------------

Expected<std::unique_ptr<ArapInterpolator>> ArapInterpolator::create(const TriMesh2& keyframe0,
                                                                     const Eigen::MatrixX2d& keyframe1,
                                                                     const ArapParams& params,
                                                                     const std::string& file) {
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
  std::unique_ptr<ArapInterpolator> arap(new ArapInterpolator());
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
    const Complex e[3] = {x[v[2]] - x[v[1]], x[v[0]] - x[v[2]], x[v[1]] - x[v[0]]};
    Complex u[3];
    for (int k = 0; k < 3; ++k) u[k] = std::conj(i * e[k]) / (4.0 * a);
    for (int k = 0; k < 3; ++k) {
      arap->areaU_(f, k) = area[f] * u[k];
      arap->vertexWeight_[v[k]] += area[f] / 3.0;
    }
    // Energy sum_T area (|fz - alpha|^2 + |fzbar - beta|^2): matrix 2 area Re(conj(u_j) u_k).
    for (int r0 = 0; r0 < 3; ++r0) {
      for (int c0 = 0; c0 < 3; ++c0) {
        if (v[r0] == 0 || v[c0] == 0) continue;  // vertex 0 pinned
        entries.push_back({v[r0] - 1, v[c0] - 1, 2.0 * area[f] * (std::conj(u[r0]) * u[c0]).real()});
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
  arap->rhs_ = Eigen::VectorXcd::Zero(nv);
  return arap;
}

void ArapInterpolator::evaluate(double t, Eigen::Ref<Eigen::MatrixX2d> positions) {
  STANDEE_ASSERT(positions.rows() == vertexCount_ && positions.cols() == 2,
                 "standee::ArapInterpolator::evaluate(): positions must be #V x 2");
  t = std::clamp(t, 0.0, 1.0);
  Complex* rhs = rhs_.data();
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
  solver_.solveInPlace(rhs + 1);
  Complex centroid(0.0, 0.0);
  for (int v = 0; v < vertexCount_; ++v) centroid += vertexWeight_[v] * rhs[v];
  const Complex shift = (1.0 - t) * centroid0_ + t * centroid1_ - centroid;
  for (int v = 0; v < vertexCount_; ++v) {
    const Complex p = rhs[v] + shift;
    positions(v, 0) = p.real();
    positions(v, 1) = p.imag();
  }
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

InterpolationMethod BdhInterpolator::method() const {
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

BdhInterpolator::BdhInterpolator(BdhTransition transition) : data_(std::move(transition)) {
  const int nv = data_.vertexCount;
  const Eigen::Index ns = data_.sampleLogAbs0.size();
  STANDEE_ASSERT(nv >= 3 && data_.vertexWeight.size() == nv && data_.keyframe0.size() == nv &&
                     data_.keyframe1.size() == nv && data_.edgeDelta.size() == data_.edges.rows(),
                 "standee::BdhInterpolator(): malformed transition (vertex or edge arrays)");
  STANDEE_ASSERT(data_.second0.size() == nv && data_.second1.size() == nv && data_.sampleSecond0.size() == ns &&
                     data_.sampleSecond1.size() == ns && data_.sampleLogAbs1.size() == ns,
                 "standee::BdhInterpolator(): malformed transition (second quantity or samples)");
  if (data_.variant == BdhVariant::kMetric) {
    const Eigen::Index nodes = static_cast<Eigen::Index>(data_.segments) * data_.degree + 1;
    STANDEE_ASSERT(data_.segments >= 1 && data_.degree >= 1 && data_.degree < kMaxBdhNodesPerSegment &&
                       data_.logNodes.rows() == nv && data_.logNodes.cols() == nodes &&
                       data_.sampleLogAbsNodes.rows() == ns && data_.sampleLogAbsNodes.cols() == nodes,
                   "standee::BdhInterpolator(): malformed transition (metric nodes)");
  } else {
    STANDEE_ASSERT(data_.log0.size() == nv && data_.log1.size() == nv,
                   "standee::BdhInterpolator(): malformed transition (logs)");
  }
  // Edge least squares: min sum_edges |p_e - p_s - g_e|^2, normal matrix = graph Laplacian, vertex 0 pinned.
  std::vector<SparseSpdSolver::Entry> entries;
  entries.reserve(static_cast<std::size_t>(data_.edges.rows()) * 3 + static_cast<std::size_t>(nv));
  std::vector<double> degree(static_cast<std::size_t>(nv), 0.0);
  for (Eigen::Index e = 0; e < data_.edges.rows(); ++e) {
    const int s = data_.edges(e, 0);
    const int d = data_.edges(e, 1);
    STANDEE_ASSERT(s >= 0 && s < nv && d >= 0 && d < nv && s != d, "standee::BdhInterpolator(): bad edge index");
    degree[static_cast<std::size_t>(s)] += 1.0;
    degree[static_cast<std::size_t>(d)] += 1.0;
    if (s > 0 && d > 0) entries.push_back({std::max(s, d) - 1, std::min(s, d) - 1, -1.0});
  }
  for (int v = 1; v < nv; ++v) entries.push_back({v - 1, v - 1, degree[static_cast<std::size_t>(v)]});
  const bool factored = solver_.factor(nv - 1, entries);
  STANDEE_ASSERT(factored, "standee::BdhInterpolator(): mesh graph is not connected");
  a_ = Eigen::VectorXcd::Zero(nv);
  b_ = Eigen::VectorXcd::Zero(nv);
  p_ = Eigen::VectorXcd::Zero(nv);
  correction0_ = Eigen::VectorXcd::Zero(nv);
  correction1_ = Eigen::VectorXcd::Zero(nv);
  const Eigen::VectorXcd w = data_.vertexWeight.cast<Complex>();
  centroid0_ = w.dot(data_.keyframe0);
  centroid1_ = w.dot(data_.keyframe1);
  // Endpoint calibration: the raw (centred) integration at t = 0 and 1 differs from the keyframe by
  // the quadrature error of the trapezoid increments (and, for metric, nothing else: its end nodes
  // are the keyframe logs). Blending that difference linearly makes both endpoints exact.
  integrate(0.0, false);
  correction0_ = data_.keyframe0 - Eigen::VectorXcd::Constant(nv, centroid0_) - p_;
  integrate(1.0, false);
  correction1_ = data_.keyframe1 - Eigen::VectorXcd::Constant(nv, centroid1_) - p_;
  rawEndpointError_ = std::max(correction0_.cwiseAbs().maxCoeff(), correction1_.cwiseAbs().maxCoeff());
}

std::pair<double, double> BdhInterpolator::sampleFactors(Eigen::Index s, double w0, double w1, const double* lagrange,
                                                         int firstNode, int nodeCount) const {
  double logAbs = 0.0;
  if (data_.variant == BdhVariant::kMetric) {
    const double* row = data_.sampleLogAbsNodes.data() + s * data_.sampleLogAbsNodes.cols() + firstNode;
    for (int k = 0; k < nodeCount; ++k) logAbs += lagrange[k] * row[k];
  } else {
    logAbs = w0 * data_.sampleLogAbs0[s] + w1 * data_.sampleLogAbs1[s];
  }
  return {std::exp(logAbs), std::abs(w0 * data_.sampleSecond0[s] + w1 * data_.sampleSecond1[s])};
}

double BdhInterpolator::computeRho(double w1, const double* lagrange, int firstNode, int nodeCount) const {
  const double w0 = 1.0 - w1;
  const bool nu = data_.variant == BdhVariant::kNu;
  double rho = 1.0;
  const Eigen::Index ns = data_.sampleLogAbs0.size();
  for (Eigen::Index s = 0; s < ns; ++s) {
    const auto [a, q] = sampleFactors(s, w0, w1, lagrange, firstNode, nodeCount);
    const double b = nu ? q * a : q / a;
    if (b <= 0.0) continue;
    rho = std::min(rho, data_.boundK * a / b);
    rho = std::min(rho, (data_.boundSigma1 - a) / b);
    rho = std::min(rho, (a - data_.boundSigma2) / b);
  }
  return std::clamp(rho, 0.0, 1.0);
}

void BdhInterpolator::integrate(double t, bool calibrated) {
  const int nv = data_.vertexCount;
  const double w1 = std::clamp(t, 0.0, 1.0);
  const double w0 = 1.0 - w1;
  const bool metric = data_.variant == BdhVariant::kMetric;
  const bool nu = data_.variant == BdhVariant::kNu;
  double lagrange[kMaxBdhNodesPerSegment] = {};
  int firstNode = 0;
  int nodeCount = 0;
  if (metric) nodeCount = chebyshevLobattoWeights(data_.segments, data_.degree, w1, lagrange, firstNode);
  const double rho = data_.useRho ? computeRho(w1, lagrange, firstNode, nodeCount) : 1.0;
  lastT_ = w1;
  lastRho_ = rho;
  // Hot loops in explicit real arithmetic: std::complex multiplication carries C99 NaN/Inf
  // recovery branches and, with GCC, store-forwarding stalls that cost more than the maths.
  Complex* a = a_.data();
  Complex* b = b_.data();
  const Eigen::Index nodeStride = data_.logNodes.cols();
  const Complex* log0 = data_.log0.data();
  const Complex* log1 = data_.log1.data();
  const Complex* q0 = data_.second0.data();
  const Complex* q1 = data_.second1.data();
  for (int v = 0; v < nv; ++v) {
    double lr = 0.0, li = 0.0;
    if (metric) {
      const Complex* row = data_.logNodes.data() + v * nodeStride + firstNode;
      for (int k = 0; k < nodeCount; ++k) {
        lr += lagrange[k] * row[k].real();
        li += lagrange[k] * row[k].imag();
      }
    } else {
      lr = w0 * log0[v].real() + w1 * log1[v].real();
      li = w0 * log0[v].imag() + w1 * log1[v].imag();
    }
    // a = exp(l) never vanishes: the blended map stays locally injective (bdh.md §3.2).
    const double m = std::exp(lr);
    const double c = std::cos(li);
    const double s = std::sin(li);
    const double ar = m * c, ai = m * s;
    a[v] = Complex(ar, ai);
    const double qr = w0 * q0[v].real() + w1 * q1[v].real();
    const double qi = w0 * q0[v].imag() + w1 * q1[v].imag();
    if (nu) {  // b = rho nu a
      b[v] = Complex(rho * (qr * ar - qi * ai), rho * (qr * ai + qi * ar));
    } else {  // b = rho eta / a = (rho / m) eta (c - i s)
      const double r = rho / m;
      b[v] = Complex(r * (qr * c + qi * s), r * (qi * c - qr * s));
    }
  }
  // Trapezoid increments along every edge, df = a dz + conj(b dz), scattered as G^T g.
  Complex* p = p_.data();
  std::fill(p, p + nv, Complex(0.0, 0.0));
  const Eigen::Index ne = data_.edges.rows();
  const int* edge0 = data_.edges.data();
  const int* edge1 = data_.edges.data() + ne;
  const Complex* delta = data_.edgeDelta.data();
  for (Eigen::Index e = 0; e < ne; ++e) {
    const int s = edge0[e];
    const int d = edge1[e];
    const double dx = delta[e].real(), dy = delta[e].imag();
    const double sar = a[s].real() + a[d].real(), sai = a[s].imag() + a[d].imag();
    const double sbr = b[s].real() + b[d].real(), sbi = b[s].imag() + b[d].imag();
    const double gr = 0.5 * ((sar * dx - sai * dy) + (sbr * dx - sbi * dy));
    const double gi = 0.5 * ((sar * dy + sai * dx) - (sbr * dy + sbi * dx));
    p[d] = Complex(p[d].real() + gr, p[d].imag() + gi);
    p[s] = Complex(p[s].real() - gr, p[s].imag() - gi);
  }
  p[0] = Complex(0.0, 0.0);
  solver_.solveInPlace(p + 1);
  Complex centroid(0.0, 0.0);
  for (int v = 0; v < nv; ++v) centroid += data_.vertexWeight[v] * p[v];
  if (!calibrated) {
    for (int v = 0; v < nv; ++v) p[v] -= centroid;
    return;
  }
  const Complex shift = w0 * centroid0_ + w1 * centroid1_ - centroid;
  const Complex* c0 = correction0_.data();
  const Complex* c1 = correction1_.data();
  for (int v = 0; v < nv; ++v) p[v] += shift + w0 * c0[v] + w1 * c1[v];
}

void BdhInterpolator::evaluate(double t, Eigen::Ref<Eigen::MatrixX2d> positions) {
  STANDEE_ASSERT(positions.rows() == data_.vertexCount && positions.cols() == 2,
                 "standee::BdhInterpolator::evaluate(): positions must be #V x 2");
  integrate(t, true);
  const double ySign = data_.mirrorY ? -1.0 : 1.0;
  for (int v = 0; v < data_.vertexCount; ++v) {
    positions(v, 0) = p_[v].real();
    positions(v, 1) = ySign * p_[v].imag();
  }
}

BdhFieldStats BdhInterpolator::lastFieldStats() const {
  BdhFieldStats stats;
  stats.rho = lastRho_;
  for (int v = 0; v < data_.vertexCount; ++v) stats.vertices.add(a_[v], b_[v]);
  const double w1 = lastT_;
  const double w0 = 1.0 - w1;
  double lagrange[kMaxBdhNodesPerSegment] = {};
  int firstNode = 0;
  int nodeCount = 0;
  const bool metric = data_.variant == BdhVariant::kMetric;
  if (metric) nodeCount = chebyshevLobattoWeights(data_.segments, data_.degree, w1, lagrange, firstNode);
  for (Eigen::Index s = 0; s < data_.sampleLogAbs0.size(); ++s) {
    const auto [a, q] = sampleFactors(s, w0, w1, lagrange, firstNode, nodeCount);
    const double b = lastRho_ * (data_.variant == BdhVariant::kNu ? q * a : q / a);
    stats.samples.add(Complex(a, 0.0), Complex(b, 0.0));
  }
  return stats;
}

}  // namespace standee
