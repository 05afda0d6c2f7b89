// Per-frame shape interpolation between two keyframes of one mesh: BDH (bdh.md §3) and the two
// baselines, linear vertex blending and ARAP (Alexa et al. 2000), behind one interface.
//
// Split of work (bdh.md §3.8):
//  * precompute, once per keyframe pair: the constructors here (sparse factorization, endpoint
//    calibration) and, for BDH, standee::authoring::buildBdhTransition() (Cauchy coordinates,
//    keyframe fit and certification, continuous logs, metric harmonic extension), which needs the
//    authoring library;
//  * per frame: MeshInterpolator::evaluate(t, out), which writes into caller-provided storage and
//    performs no heap allocation (tests/core/runtime/shape_interpolation_test.cpp checks this).
// Everything here uses Eigen only, so an engine links standee_runtime alone and feeds it a
// BdhTransition built offline.
#pragma once

#include <utility>

#include <complex>
#include <memory>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "standee/runtime/expected.h"
#include "standee/runtime/mesh2.h"

namespace standee {

/// The interpolation methods, with their command-line names ("linear", "arap", "bdh-nu",
/// "bdh-eta", "bdh" = metric, the default).
enum class InterpolationMethod { kLinear, kArap, kBdhNu, kBdhEta, kBdhMetric };

std::string_view methodName(InterpolationMethod method);
/// Parses a command-line name; returns false for an unknown name.
bool parseMethodName(std::string_view name, InterpolationMethod& method);

/// Common interface of all interpolators. Time t is clamped to [0, 1]; t = 0 gives keyframe 0 and
/// t = 1 keyframe 1 (for BDH: the certified harmonic fits of the keyframes, see BdhTransition).
class MeshInterpolator {
 public:
  virtual ~MeshInterpolator() = default;
  /// Writes the #V x 2 positions at time t into `positions` (must already be #V x 2). No heap
  /// allocation. Not thread-safe on one object (it uses internal scratch buffers).
  virtual void evaluate(double t, Eigen::Ref<Eigen::MatrixX2d> positions) = 0;
  [[nodiscard]] virtual int vertexCount() const = 0;
  [[nodiscard]] virtual InterpolationMethod method() const = 0;
};

/// A symmetric positive definite sparse matrix factored once (simplicial LDL^T, AMD ordering),
/// solved for complex right-hand sides (real and imaginary parts together) without allocating.
class SparseSpdSolver {
 public:
  struct Entry {
    int row;
    int col;
    double value;
  };
  /// Factors the n x n matrix given by its entries (duplicates are summed; both triangles or only
  /// the lower one may be given, entries with row < col are ignored). Returns false if the matrix
  /// is not positive definite.
  bool factor(int n, const std::vector<Entry>& entries);
  /// Solves in place: rhs (n values) becomes the solution; `work` is n values of scratch (the
  /// factor itself is only read, so one solver serves several threads). No allocation.
  void solveInPlace(std::complex<double>* rhs, std::complex<double>* work) const;
  [[nodiscard]] int size() const { return n_; }
  [[nodiscard]] long long factorNonZeros() const { return static_cast<long long>(rowIndex_.size()); }

 private:
  int n_ = 0;
  std::vector<int> perm_;      // permuted index of original row i (Eigen's P)
  std::vector<int> colStart_;  // CSC of the strictly lower unit factor L
  std::vector<int> rowIndex_;
  std::vector<double> value_;
  std::vector<int> rowStart_;  // CSR of the same factor (forward sweep)
  std::vector<int> colIndex_;
  std::vector<double> rowValue_;
  std::vector<double> invDiag_;
};

/// Linear vertex blending (1 - t) y0 + t y1.
class LinearInterpolator final : public MeshInterpolator {
 public:
  LinearInterpolator(Eigen::MatrixX2d y0, Eigen::MatrixX2d y1);
  void evaluate(double t, Eigen::Ref<Eigen::MatrixX2d> positions) override;
  [[nodiscard]] int vertexCount() const override { return static_cast<int>(y0_.rows()); }
  [[nodiscard]] InterpolationMethod method() const override { return InterpolationMethod::kLinear; }

 private:
  Eigen::MatrixX2d y0_, y1_;
};

struct ArapParams {
  /// Make per-triangle rotation angles consistent over the triangle adjacency graph (unwrap each
  /// angle to within pi of its neighbour's). false gives the naive principal angles, which fold
  /// under large rotations (kept for comparison only).
  bool consistentAngles = true;
  /// Whole turns added to the rotation path (0: the path whose area-weighted mean rotation has the
  /// smallest magnitude, the same rule the BDH build uses).
  int extraTurns = 0;
  /// Per triangle, a factor on its area weight in the least-squares fit (empty: 1 each): the build
  /// stiffens triangles that fold between the keyframes.
  Eigen::VectorXd triangleWeights;
};

class ArapModel;

/// Per-frame working memory of ARAP evaluation (the right-hand side and the solve). One per
/// instance or thread; ArapModel::reserve() grows it to the largest model it serves. Opaque.
class ArapScratch {
 public:
  [[nodiscard]] std::size_t bytes() const {
    return (rhs_.capacity() + work_.capacity()) * sizeof(std::complex<double>);
  }

 private:
  friend class ArapModel;
  std::vector<std::complex<double>> rhs_;   // #V
  std::vector<std::complex<double>> work_;  // #V - 1
};

/// ARAP interpolation (Alexa, Cohen-Or, Levin 2000): each triangle's Jacobian A = R(theta) S is
/// blended as R(t theta)((1 - t) I + t S) and the positions are the area-weighted least-squares
/// fit of those Jacobians (one prefactored sparse solve per frame). Translation: the area-weighted
/// centroid moves linearly between the keyframes' centroids. Keyframe 0 is the domain. t = 0 and
/// t = 1 give the keyframes (their Jacobians are integrable).
///
/// The precomputed, immutable part: every method is const, so one model serves any number of
/// instances on any number of threads, each bringing its own ArapScratch (as BdhModel).
class ArapModel {
 public:
  /// `keyframe0` gives the connectivity and keyframe-0 positions; `keyframe1` is #V x 2.
  /// Fails (Error naming `file`) if keyframe0 is not a usable disk mesh.
  static Expected<std::unique_ptr<const ArapModel>> create(const TriMesh2& keyframe0, const Eigen::MatrixX2d& keyframe1,
                                                           const ArapParams& params = {},
                                                           const std::string& file = "keyframe 0");
  ArapModel(const ArapModel&) = delete;
  ArapModel& operator=(const ArapModel&) = delete;

  /// Grows `scratch` to fit this model (no-op if it already does). Allocates.
  void reserve(ArapScratch& scratch) const;
  /// Writes the #V x 2 positions at time t into `positions`, using `scratch` (reserved for this
  /// model). No heap allocation; thread-safe for distinct scratches.
  void evaluate(double t, ArapScratch& scratch, Eigen::Ref<Eigen::MatrixX2d> positions) const;
  [[nodiscard]] int vertexCount() const { return vertexCount_; }
  /// An upper bound, per vertex, on |d^2 p / dt^2| over every t in [0, 1] of the positions that
  /// evaluate() writes, up to one translation common to all vertices (which no triangle's Jacobian
  /// sees): what a certificate of every frame needs between sampled t
  /// (standee::authoring::certifyFrames). Allocates; O(V) solves.
  [[nodiscard]] Eigen::VectorXd positionAccelerationBound() const;
  /// Heap bytes of the precomputed data.
  [[nodiscard]] std::size_t bytes() const;

 private:
  ArapModel() = default;
  int vertexCount_ = 0;
  Eigen::MatrixX3i triangles_;
  Eigen::VectorXd theta_;                                         // #F unwrapped rotation angle of keyframe 0 -> 1
  Eigen::VectorXd stretchReal_;                                   // #F: S dz = s dz + w conj(dz), s real
  Eigen::VectorXcd stretchConj_;                                  // #F: w
  Eigen::Matrix<std::complex<double>, Eigen::Dynamic, 3> areaU_;  // area * conj(i e_k) / 4A
  Eigen::VectorXd vertexWeight_;                                  // #V lumped area weights, sum 1
  std::complex<double> centroid0_, centroid1_;
  SparseSpdSolver solver_;  // pinned vertex 0
};

/// ARAP interpolation as a MeshInterpolator: one ArapModel with its own scratch.
class ArapInterpolator final : public MeshInterpolator {
 public:
  /// As ArapModel::create().
  static Expected<std::unique_ptr<ArapInterpolator>> create(const TriMesh2& keyframe0,
                                                            const Eigen::MatrixX2d& keyframe1,
                                                            const ArapParams& params = {},
                                                            const std::string& file = "keyframe 0");
  void evaluate(double t, Eigen::Ref<Eigen::MatrixX2d> positions) override;
  [[nodiscard]] int vertexCount() const override { return model_->vertexCount(); }
  [[nodiscard]] InterpolationMethod method() const override { return InterpolationMethod::kArap; }

 private:
  ArapInterpolator() = default;
  std::unique_ptr<const ArapModel> model_;
  ArapScratch scratch_;
};

/// Largest number of Chebyshev nodes per metric segment (degree + 1).
inline constexpr int kMaxBdhNodesPerSegment = 17;

/// Which BDH variant (bdh.md §3.2-3.4).
enum class BdhVariant { kNu, kEta, kMetric };

/// How BdhInterpolator integrates the blended derivative fields a_t, b_t to positions (bdh.md §3.6).
enum class BdhIntegration {
  /// One sweep in BFS order from a central vertex, O(V), no solve: each vertex is placed from its
  /// BFS parent (near the outline, where the fields vary fastest, from all its neighbours placed
  /// before it, averaged) by the corrected trapezoid (Hermite) rule
  /// dz/2 (f_u + f_v) + dz^2/12 (f'_u - f'_v) for f = a and f = b, fourth order. Needs the field
  /// derivatives of BdhTransition (dlog*, dsecond*, dlogNodes); a transition without them is
  /// integrated by kLeastSquares. The default.
  kTree,
  /// Edge least squares: min sum over all edges |p_e - p_s - g_e|^2 with trapezoid increments g_e
  /// (second order), one back-substitution per frame on the prefactored graph Laplacian. Slower.
  kLeastSquares,
};

/// Precomputed data of one BDH transition (keyframe pair on one domain mesh), plain data.
/// Produced by standee::authoring::buildBdhTransition(); an engine may store and reload it.
/// All complex fields live in the working frame: the domain as given, mirrored in y when the
/// domain's triangles are negatively oriented (mirrorY), so the working domain is always CCW.
/// Notation: a = f_z, b = conj(f_zbar) (both holomorphic), l = continuous log a.
struct BdhTransition {
  BdhVariant variant = BdhVariant::kMetric;
  BdhIntegration integration = BdhIntegration::kTree;
  bool mirrorY = false;
  int vertexCount = 0;
  Eigen::MatrixX2i edges;      ///< #E x 2 unique mesh edges (s, e).
  Eigen::VectorXcd edgeDelta;  ///< #E domain edge vectors X_e - X_s.
  /// #E positive weights of the edges in the least-squares integration (cotangent weights make it
  /// the area-weighted gradient fit), or empty: every edge weighs 1.
  Eigen::VectorXd edgeWeight;
  Eigen::VectorXd vertexWeight;  ///< #V lumped area weights (sum 1), for the centroid.

  // Per vertex (#V). nu and eta: l_t = (1 - t) log0 + t log1. second = nu_i = b_i / a_i (kNu)
  // or eta_i = a_i b_i (kEta, kMetric), blended linearly.
  Eigen::VectorXcd log0, log1;
  Eigen::VectorXcd second0, second1;
  // Their derivatives d/dz at the vertices (#V each; kMetric leaves dlog* empty and has dlogNodes
  // below), for BdhIntegration::kTree. All empty: the transition is integrated by least squares.
  Eigen::VectorXcd dlog0, dlog1;
  Eigen::VectorXcd dsecond0, dsecond1;

  // Metric only: l_t = sum_k L_k(t) logNodes(v, k), piecewise Chebyshev-Lobatto interpolation in t
  // (`segments` equal segments of [0, 1], `degree` per segment, nodes shared at segment ends, so
  // segments * degree + 1 columns). Column 0 is log0 and the last column is log1 exactly.
  // Every column's #V area-weighted mean of Im l (the mean rotation) is the linear blend of the
  // first and last columns', so the rotation path is the eta/nu one (same branch of log1).
  int segments = 0;
  int degree = 0;
  Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> logNodes;  ///< #V x nodes
  /// d/dz of l_t on the same segments at degree 2 (#V x (2 segments + 1): segment ends and
  /// midpoints), or empty (see dlog0). It only feeds the O(h^3) correction term of the Hermite
  /// rule, for which quadratic interpolation in t is ample.
  Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> dlogNodes;

  // Boundary samples (#S, the interpolation samples on the domain outline), for rho(t) and for
  // the analytic bounds. logAbs* = log|a_i|, second* as above; metric: sampleLogAbsNodes (#S x nodes).
  Eigen::VectorXd sampleLogAbs0, sampleLogAbs1;
  Eigen::VectorXcd sampleSecond0, sampleSecond1;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> sampleLogAbsNodes;

  /// Scale rho(t) (bdh.md §3.3, global form) applied to the second quantity so that, on the
  /// samples, k <= boundK, sigma1 <= boundSigma1 and sigma2 >= boundSigma2 hold wherever a
  /// scaling can achieve it. Keeps every field holomorphic (rho is a constant per frame).
  bool useRho = true;
  double boundK = 1.0;
  double boundSigma1 = 0.0;
  double boundSigma2 = 0.0;
  /// rho(t) tabulated at t = k / (size - 1) (tabulateRho()), read piecewise linearly per frame
  /// instead of evaluating every boundary sample; empty: the model tabulates it on construction
  /// (files before transition format 5). With a table the samples are needed only for
  /// BdhFieldStats, so a package may leave them out.
  Eigen::VectorXd rhoTable;

  /// Keyframe positions f_i(X) of the two certified maps (#V, working frame). Used for the pose:
  /// the evaluation is calibrated so that t = 0 and t = 1 reproduce them (the integration error
  /// at the endpoints is blended out linearly; translation follows the centroid linearly).
  Eigen::VectorXcd keyframe0, keyframe1;
};

/// Analytic distortion of the last evaluated frame: a_t, b_t at the vertices and at the boundary
/// samples, before integration.
struct BdhFieldStats {
  DistortionStats vertices;
  DistortionStats samples;
  double rho = 1.0;
};

class BdhModel;

/// Per-frame working memory of BDH evaluation (blended logs, fields, raw positions): everything
/// an evaluation writes. One per instance or thread; one scratch serves every model it was
/// reserved for (BdhModel::reserve() grows it to the largest), since it holds nothing between
/// frames. Opaque.
class BdhScratch {
 public:
  /// Heap bytes held.
  [[nodiscard]] std::size_t bytes() const;

 private:
  friend class BdhModel;
  friend class BdhInterpolator;
  /// Per-vertex blend of one frame: l, l' (tree only), the second quantity and its derivative.
  struct alignas(64) LogBlend {
    std::complex<double> l, dl, q, dq;
  };
  /// Per-vertex fields of one frame as the real Jacobians of dz -> f dz + conj(g dz): j for
  /// (f, g) = (a, b), k for (a', b').
  struct alignas(64) Fields {
    Eigen::Matrix2d j, k;
  };
  std::vector<LogBlend> blend_;              // by slot
  std::vector<std::complex<double>> nodeA_;  // a of the frame, by tree position (kTree)
  std::vector<Fields> fields_;               // by tree position (kTree)
  std::vector<std::complex<double>> a_, b_;  // fields by vertex (kLeastSquares)
  std::vector<std::complex<double>> p_;      // raw positions of the frame, by slot
  std::vector<std::complex<double>> work_;   // the least-squares solve
  double lastT_ = 0.0;
  double lastRho_ = 1.0;
};

/// The precomputed, immutable part of BDH evaluation for one BdhTransition: the integration
/// spanning tree (or the factored Laplacian) and the endpoint calibration. Built once per
/// transition (it is the asset's, not the instance's); every method is const and only reads it,
/// so one model serves any number of instances on any number of threads, each bringing its own
/// BdhScratch.
class BdhModel {
 public:
  /// Precompute: builds the spanning tree (or factors the Laplacian) and calibrates the endpoints.
  /// Asserts on malformed data (sizes that do not match); a BdhTransition from
  /// buildBdhTransition() is always well formed. `transition` must outlive the model (it is read,
  /// not copied).
  explicit BdhModel(const BdhTransition& transition);
  BdhModel(const BdhModel&) = delete;
  BdhModel& operator=(const BdhModel&) = delete;

  /// Grows `scratch` to fit this model (no-op if it already does). Allocates.
  void reserve(BdhScratch& scratch) const;
  /// Writes the #V x 2 positions at time t into `positions`, using `scratch` (reserved for this
  /// model). No heap allocation; thread-safe for distinct scratches.
  void evaluate(double t, BdhScratch& scratch, Eigen::Ref<Eigen::MatrixX2d> positions) const;

  [[nodiscard]] const BdhTransition& transition() const { return data_; }
  [[nodiscard]] int vertexCount() const { return data_.vertexCount; }
  [[nodiscard]] InterpolationMethod method() const;
  /// The integration used: the transition's, or kLeastSquares if it has no field derivatives.
  [[nodiscard]] BdhIntegration integration() const { return integration_; }
  /// Largest endpoint integration error before calibration (max over both keyframes, in the
  /// units of the mesh): how far the integration alone is from reproducing the keyframes.
  [[nodiscard]] double rawEndpointError() const { return rawEndpointError_; }
  /// Heap bytes of the precomputed data (not counting the BdhTransition it reads).
  [[nodiscard]] std::size_t bytes() const;
  /// As ArapModel::positionAccelerationBound(), for least-squares nu or eta transitions without
  /// rho (the keyframe's own differentials); empty for the others.
  [[nodiscard]] Eigen::VectorXd positionAccelerationBound() const;

 private:
  friend class BdhInterpolator;
  /// One vertex of the BFS order (index = its tree position): the vertex, the tree position of its
  /// BFS parent (the root, first, is its own parent), the range of edges_ it is placed from,
  /// 1 / their number, and the vertex's centroid weight.
  struct TreeNode {
    int vertex = 0;
    int parent = 0;
    int edgesBegin = 0, edgesEnd = 0;
    double edgeWeight = 0.0;
    double weight = 0.0;
  };
  /// A mesh edge from an earlier vertex of the BFS order (tree position `from`) to a later one.
  struct TreeEdge {
    int from;
    Eigen::Vector2d halfDelta;  // (X_later - X_earlier) / 2
    Eigen::Vector2d hermite;    // (X_later - X_earlier)^2 / 12, complex square
  };
  using LogBlend = BdhScratch::LogBlend;
  using Fields = BdhScratch::Fields;
  /// Time weights of one frame.
  struct Frame {
    double w0 = 1.0, w1 = 0.0, rho = 1.0;
    double lagrange[kMaxBdhNodesPerSegment] = {};
    double dlagrange[3] = {};
    int firstNode = 0, nodeCount = 0, firstDerivative = 0;
  };
  void buildTree();
  [[nodiscard]] Frame prepareFrame(double t, BdhScratch& scratch) const;
  void blendLogs(const Frame& frame, BdhScratch& scratch) const;
  /// Raw positions (up to translation, by slot) of the frame into scratch; returns their weighted
  /// centroid.
  std::complex<double> integrate(const Frame& frame, BdhScratch& scratch) const;
  template <bool kNu>
  std::complex<double> integrateTree(const Frame& frame, BdhScratch& scratch) const;
  std::complex<double> integrateLeastSquares(const Frame& frame, BdhScratch& scratch) const;
  /// a_t and b_t of the last frame of `scratch` in vertex order.
  void vertexFields(const BdhScratch& scratch, Eigen::VectorXcd& a, Eigen::VectorXcd& b) const;
  /// Analytic field statistics of the last frame of `scratch` (a, b from vertexFields()).
  BdhFieldStats fieldStats(const BdhScratch& scratch, const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) const;
  /// rho of the frame at w1 = t, from the table.
  [[nodiscard]] double rhoAt(double w1) const;
  /// |f_z| and |eta| (unscaled) at boundary sample s for time weights w0, w1 (+ metric nodes).
  std::pair<double, double> sampleFactors(Eigen::Index s, double w0, double w1, const double* lagrange, int firstNode,
                                          int nodeCount) const;

  const BdhTransition& data_;
  BdhIntegration integration_ = BdhIntegration::kTree;
  // kTree
  std::vector<TreeNode> nodes_;
  std::vector<int> levelStart_;  // first tree position of each BFS depth, and the end
  std::vector<TreeEdge> edges_;
  // kLeastSquares
  SparseSpdSolver solver_;
  // Both
  std::vector<int> slot_;  // scratch position of each vertex: tree position (kTree) or itself
  Eigen::VectorXcd correction0_, correction1_;
  Eigen::VectorXd rhoTable_;  // the transition's, or tabulated on construction when it has none
  std::complex<double> centroid0_, centroid1_;
  double rawEndpointError_ = 0.0;
};

/// The per-frame BDH evaluator as a MeshInterpolator: a BdhModel (its own or a shared one) and
/// its own scratch.
class BdhInterpolator final : public MeshInterpolator {
 public:
  /// Precompute (see BdhModel) on its own copy of the transition.
  explicit BdhInterpolator(BdhTransition transition);
  /// Shares `model` (kept alive by the interpolator; the transition it reads must outlive it).
  explicit BdhInterpolator(std::shared_ptr<const BdhModel> model);
  ~BdhInterpolator() override;
  void evaluate(double t, Eigen::Ref<Eigen::MatrixX2d> positions) override;
  [[nodiscard]] int vertexCount() const override { return model_->vertexCount(); }
  [[nodiscard]] InterpolationMethod method() const override { return model_->method(); }

  /// Analytic field statistics of the last evaluate() call. No allocation.
  [[nodiscard]] BdhFieldStats lastFieldStats() const;
  /// rho used by the last evaluate() call.
  [[nodiscard]] double lastRho() const { return scratch_.lastRho_; }
  /// See BdhModel::rawEndpointError().
  [[nodiscard]] double rawEndpointError() const { return model_->rawEndpointError(); }
  /// The integration used: the transition's, or kLeastSquares if it has no field derivatives.
  [[nodiscard]] BdhIntegration integration() const { return model_->integration(); }
  [[nodiscard]] const BdhTransition& transition() const { return model_->transition(); }
  [[nodiscard]] const BdhModel& model() const { return *model_; }
  /// Fields of the last frame (#V): a_t and b_t at the vertices (working frame).
  [[nodiscard]] const Eigen::VectorXcd& lastFz() const;
  [[nodiscard]] const Eigen::VectorXcd& lastB() const;

 private:
  void syncVertexFields() const;

  std::unique_ptr<const BdhTransition> owned_;  // when constructed from a transition
  std::shared_ptr<const BdhModel> model_;
  BdhScratch scratch_;
  // Fields of the last frame in vertex order (lastFz(), lastB()), gathered on request.
  mutable Eigen::VectorXcd a_, b_;
  mutable bool vertexFieldsStale_ = false;
};

/// Time of node `index` (0 .. segments * degree) of the piecewise Chebyshev-Lobatto grid on [0, 1]
/// used by the metric variant: `segments` equal segments, nodes (1 - cos(pi j / degree)) / 2 in each.
double chebyshevLobattoNodeTime(int segments, int degree, int index);
/// Barycentric Lagrange weights at time t (clamped to [0, 1]) on that grid: writes degree + 1
/// weights for nodes firstNode .. firstNode + degree and returns degree + 1. No allocation.
/// Precondition: 1 <= degree < kMaxBdhNodesPerSegment, segments >= 1.
int chebyshevLobattoWeights(int segments, int degree, double t, double* weights, int& firstNode);

/// Intervals and points per interval of tabulateRho().
inline constexpr int kRhoTableIntervals = 64;
inline constexpr int kRhoTableSubsamples = 8;

/// rho(t) of `transition` (its scale of the second quantity, bdh.md §3.3) at t = k / 64, k = 0..64,
/// for BdhTransition::rhoTable: the exact rho at each node, lowered where rho is convex so that the
/// piecewise-linear table is at most the exact rho at the 8 points of every interval (the frame
/// then never scales the anisotropy more than the bounds allow there). Empty when !useRho.
/// Evaluates every boundary sample 513 times; allocates.
Eigen::VectorXd tabulateRho(const BdhTransition& transition);

}  // namespace standee
