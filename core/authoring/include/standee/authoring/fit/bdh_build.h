// Precompute for BDH shape interpolation (bdh.md §2.2, §3): harmonic keyframe maps fitted to
// meshes and certified, the continuous logs, the metric variant's harmonic extension, and the
// factory that builds any of the interpolators of standee/runtime/shape_interpolation.h from two
// compatible meshes.
//
// Frames: inputs are meshes in their own frame (standee::TriMesh2). Internally everything runs in
// the "working frame", which is the input frame mirrored in y when the domain's triangles are
// negatively oriented, so that the working domain is CCW (Cauchy coordinates need a CCW cage).
// Reported locations are converted back to the input frame.
#pragma once

#include <complex>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "standee/authoring/fit/cauchy.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/mesh2.h"
#include "standee/runtime/shape_interpolation.h"

namespace standee::authoring {

// [SECTION] Harmonic maps on a cage ---------------------------------------------------------------

/// f(z) = Phi(z) + conj(Psi(z)) with Phi = sum_j C_j phi_j, Psi = sum_j C_j psi_j on a cage (#n).
/// Gauge: psi_0 = 0. The identity is phi = cage, psi = 0.
struct HarmonicMap {
  Eigen::VectorXcd phi;
  Eigen::VectorXcd psi;
};

/// f at points whose Cauchy coordinates are `c` (#P x n): returns #P values.
Eigen::VectorXcd evaluateHarmonicMap(const Eigen::MatrixXcd& c, const HarmonicMap& map);

/// Regularised real-linear least squares (bdh.md §2.2):
///   min sum_v w_v |f(x_v) - y_v|^2 / size^2 + lambda size^2 / m sum_s (|E_s phi|^2 + |E_s psi|^2),
/// psi_0 = 0. `c` is #V x n at the points x_v, `weights` #V (e.g. lumped areas, any positive
/// scale), `targets` #V, `e` the second-derivative matrix at m boundary samples (m x n), `size` the
/// shape size (bbox diagonal), which makes lambda dimensionless.
///
/// Optional derivative term (bdh.md §2.2 "derivative-fit"): with `d` (#V x n, D at the vertices)
/// and per-vertex target derivatives `targetA` (f_z) and `targetB` (conj f_zbar), adds
///   mu sum_v w_v (|D_v phi - targetA_v|^2 + |D_v psi - targetB_v|^2),
/// which fits the distortion (k, sigma) of the target and not only its positions.
HarmonicMap fitHarmonicMap(const Eigen::MatrixXcd& c, const Eigen::VectorXd& weights, const Eigen::VectorXcd& targets,
                           const Eigen::MatrixXcd& e, double lambda, double size, const Eigen::MatrixXcd* d = nullptr,
                           const Eigen::VectorXcd* targetA = nullptr, const Eigen::VectorXcd* targetB = nullptr,
                           double mu = 0.0);

/// The normal equations of fitHarmonicMap() on one cage and domain, built once (the O(V n^2) part):
/// each further target costs a right-hand side (O(V n)) and each regularisation weight one
/// 4n x 4n factorisation. Keeps references to `c` and `d`, which must outlive it.
class HarmonicFitSystem {
 public:
  /// `d` and `mu`: the derivative term (nullptr or mu = 0: positions only).
  HarmonicFitSystem(const Eigen::MatrixXcd& c, const Eigen::VectorXd& weights, const Eigen::MatrixXcd& e, double size,
                    const Eigen::MatrixXcd* d = nullptr, double mu = 0.0);
  /// Right-hand side of a target (#V), with its derivatives if the system has the derivative term.
  [[nodiscard]] Eigen::VectorXd rhs(const Eigen::VectorXcd& targets, const Eigen::VectorXcd* targetA = nullptr,
                                    const Eigen::VectorXcd* targetB = nullptr) const;
  /// Factors the system for regularisation weight lambda (and the gauge psi_0 = 0).
  void factor(double lambda);
  /// The fit for a right-hand side, with the last factor().
  [[nodiscard]] HarmonicMap solve(const Eigen::VectorXd& rhs) const;

 private:
  const Eigen::MatrixXcd& c_;
  const Eigen::MatrixXcd* d_;
  Eigen::Index n_;
  Eigen::VectorXd positionWeight_, derivativeWeight_;
  Eigen::MatrixXd normal_, regularizer_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

/// Per-vertex derivatives of the piecewise-linear map x -> y on the triangles (area-weighted mean
/// of the incident triangles' f_z and conj(f_zbar)), #V each.
void vertexDerivatives(const Eigen::VectorXcd& x, const Eigen::VectorXcd& y, const Eigen::MatrixX3i& triangles,
                       Eigen::VectorXcd& a, Eigen::VectorXcd& b);

/// Fit residual |f(x_v) - y_v| over the vertices, relative to the shape size.
struct FitResidual {
  double max = 0.0;
  double rms = 0.0;
};

struct CertifyParams {
  double maxK = 0.999;        ///< Certified only if k < maxK everywhere sampled (so sigma2 > 0).
  double maxArgStep = 0.785;  ///< Largest turn of arg f_z between consecutive samples (sampling check).
};

/// Certificate of local injectivity and the distortion bounds of one map (bdh.md §2.2 step 3).
struct MapCertificate {
  bool ok = false;
  int winding = 0;                  ///< Winding number of f_z along the boundary samples (0 = no zeros).
  double maxArgStep = 0.0;          ///< Largest arg f_z increment between consecutive samples.
  DistortionStats boundary;         ///< Dense boundary samples: the keyframe's k, sigma1, sigma2 bounds.
  DistortionStats interior;         ///< Mesh vertices (must not exceed the boundary, maximum principle).
  DistortionStats mesh;             ///< Per triangle of the mesh under the map (set by the keyframe fit).
  int worstSample = -1;             ///< Boundary sample with the smallest sigma2.
  std::complex<double> worstPoint;  ///< Its position (working frame).
  std::string problem;              ///< Empty if ok, else what fails ("not locally injective: ...").
};

/// Certifies a map from its derivative matrices: `dSamples` (#S x n) at dense boundary samples in
/// loop order, `dVertices` (#V x n) at the mesh vertices, `samples` the sample positions (#S).
MapCertificate certifyHarmonicMap(const Eigen::MatrixXcd& dSamples, const Eigen::VectorXcd& samples,
                                  const Eigen::MatrixXcd& dVertices, const HarmonicMap& map,
                                  const CertifyParams& params);

// [SECTION] Keyframe fitting and the transition build -------------------------------------------

struct BdhBuildParams {
  BdhVariant variant = BdhVariant::kMetric;
  /// Per-frame integration (BdhTransition::integration). kTree also needs the field derivatives
  /// (BdhTransition::dlog0 ...), which the build then computes: second derivatives of the keyframe
  /// maps at the vertices, and for metric the derivative of the harmonic extension.
  BdhIntegration integration = BdhIntegration::kTree;
  VirtualCageParams cage;  ///< offsetFraction there is ignored: offsetFractions below are tried.
  /// Cage offsets (fractions of the shape size) tried in order until both keyframes certify
  /// (bdh.md pitfall 11: no single offset suits every shape).
  std::vector<double> offsetFractions = {0.005, 0.01, 0.003, 0.002};
  /// Cage refinements: every virtual cage edge split into this many (more coefficients, the same
  /// cage). Tried in order, each over all offsets; later ones only by the envelope search below.
  std::vector<int> cageRefinements = {1, 2};
  double regularization = 1e-9;    ///< lambda of fitHarmonicMap; on failure retried x100 ...
  double derivativeWeight = 1e-2;  ///< mu of fitHarmonicMap (0 = fit positions only).
  int regularizationRetries = 3;   ///< ... this many times (stronger smoothing as a repair).
  /// Envelope search. A certified fit can still overshoot the distortion of the mesh it fits (the
  /// Cauchy basis ripples near the cage vertices when the cage edges are long against the offset).
  /// Unless the fit's per-triangle k, sigma1, sigma2 stay within this (relative; k absolute) of the
  /// envelope of the input meshes, the search goes on over the other cage offsets and refinements
  /// and keeps the certified fit with the least excess (KeyframeReport::envelopeExcess). Negative:
  /// the first certified fit. Inputs that fold have no envelope to respect and skip the search.
  double envelopeTolerance = 0.005;
  /// Repair by line search when no setting certifies (issue 4): f_s = (1 - s) g + s f, with g the
  /// best similarity map z -> alpha z + beta to the target (locally injective; the identity up to
  /// a rotation, scale and shift), s bisected from 1 down (repairIterations steps). The largest
  /// certified s is kept if its fit residual (max, relative to the shape size) is at most
  /// repairMaxResidual. Such a keyframe no longer reaches its target exactly: it is reported as
  /// repaired (KeyframeReport::repaired, repairBlend, residual).
  bool repairByLineSearch = true;
  double repairMaxResidual = 0.02;
  int repairIterations = 12;
  int samplesPerCageEdge = 20;  ///< Interpolation samples on the outline (rho, metric fit).
  /// Also space the samples by the local cage offset (at most 1/4 of it for the interpolation
  /// samples, 1/8 for the certification): in a narrow gap the cage comes close and the fields
  /// vary fast (bdh.md §1.4). Off: by arc length only.
  bool sampleByLocalOffset = true;
  int certifySamplesPerCageEdge = 64;  ///< Dense certification samples on the outline.
  CertifyParams certify;
  int metricRefinement = 4;           ///< Harmonic-extension basis = cage subdivided this many times.
  int metricDegree = 8;               ///< Chebyshev degree per segment in t (metric).
  double metricTimeTolerance = 1e-7;  ///< Max error of the t-interpolation of log|a| (metric).
  int metricMaxSegments = 32;
  std::optional<bool> useRho;  ///< Default: on for eta and metric, off for nu.
  double boundSlack = 0.0;     ///< Relative slack on the envelope bounds rho enforces.
  int extraTurns = 0;          ///< Whole turns added to the rotation path (0 = smallest mean rotation).
  /// Calibrate the endpoints to the input keyframe positions instead of the certified fits, so
  /// t = 0 and t = 1 reproduce the inputs exactly (the fit residual is blended out linearly; the
  /// view transitions need this to meet the drawings and margins exactly).
  bool reproduceInputKeyframes = false;
  /// Calibrate to the inputs also when the fits are close enough for it to be safe: the residuals
  /// r = input - fit have max per-triangle |J_r|_2 at most this fraction of the inputs' min sigma2,
  /// so the calibrated frames (J + (1 - t) J_r0 + t J_r1) keep sigma2 > 0 with margin by Weyl's
  /// inequality (real-art.md §4.5 step 3). t = 0 and t = 1 then meet the inputs exactly, and the
  /// frames stay in the inputs' envelope rather than the fits'. 0: only reproduceInputKeyframes.
  double reproduceInputsBelow = 0.5;
};

struct KeyframeReport {
  HarmonicMap map;
  FitResidual residual;  ///< Against the input mesh.
  MapCertificate certificate;
  /// Largest excess of certificate.mesh over the input meshes' per-triangle envelope (k absolute,
  /// sigma1 and sigma2 relative; 0 inside it, or when the inputs fold).
  double envelopeExcess = 0.0;
  /// The least-squares fit did not certify in any setting: the map is the line-search blend
  /// (1 - s) g + s f of the best similarity g and the fit f, with s = repairBlend < 1. It is
  /// certified but only approximates the target (residual).
  bool repaired = false;
  double repairBlend = 1.0;
};

struct BdhBuildReport {
  int cageVertices = 0;
  double cageOffsetFraction = 0.0;
  double regularization = 0.0;
  int cageRefinement = 1;
  int attempts = 0;  ///< Cage offset / refinement / regularisation combinations tried.
  /// Per-triangle envelope of the input meshes (what the fits are compared with).
  DistortionStats inputEnvelope;
  std::array<KeyframeReport, 2> keyframes;
  int turns = 0;  ///< Whole turns subtracted from keyframe 1's log (branch choice).
  /// Endpoints calibrated to the inputs (reproduceInputKeyframes, or reproduceInputsBelow held).
  bool reproducesInputs = false;
  double residualJacobian = 0.0;  ///< max per-triangle |J_r|_2 of the fit residuals.
  int samples = 0;                ///< Interpolation samples.
  int denseSamples = 0;           ///< Certification samples.
  int metricBasis = 0;            ///< n' (metric).
  int metricSegments = 0;
  double metricExtensionResidual = 0.0;  ///< max |Re H[r] - r| over samples and nodes (log|a| units).
  double metricTimeError = 0.0;          ///< Max error of the t-interpolation of the boundary data.
  Eigen::VectorXcd cage;                 ///< The virtual cage (working frame).
  Eigen::VectorXcd samplePoints;         ///< Interpolation samples (working frame).
};

struct BdhBuild {
  BdhTransition transition;
  BdhBuildReport report;
};

/// Builds a BDH transition on `domain` between the keyframe meshes y0 and y1 (#V x 2 each, same
/// connectivity as domain; y0 may equal domain.vertices). Fits and certifies both keyframe maps,
/// repairing by other cage offsets, refinements and stronger regularisation, then (if allowed) by
/// the line search; if nothing certifies, returns an Error (file = fileY0 or fileY1, where = the
/// boundary location of the first failure, what = which criterion fails and what was tried).
Expected<BdhBuild> buildBdhTransition(const TriMesh2& domain, const Eigen::MatrixX2d& y0, const Eigen::MatrixX2d& y1,
                                      const BdhBuildParams& params, const std::string& fileY0 = "keyframe 0",
                                      const std::string& fileY1 = "keyframe 1");

/// One-shot keyframe fit for tests and scripts: one certified map domain -> target, with the
/// same cage / repair logic as buildBdhTransition().
struct KeyframeFit {
  KeyframeReport keyframe;
  Eigen::VectorXcd cage;               ///< working frame
  Eigen::MatrixXcd cAtVertices;        ///< #V x n
  double partitionOfUnityError = 0.0;  ///< max |sum_j C_j - 1| at the vertices
  bool mirrored = false;
};
Expected<KeyframeFit> fitKeyframe(const TriMesh2& domain, const Eigen::MatrixX2d& target, const BdhBuildParams& params,
                                  const std::string& file = "keyframe");

/// The interpolation of a fold-free PL keyframe's own differentials (real-art.md §4.5 step 4;
/// the BDH release's general-map mode): per vertex a = f_z and b = conj(f_zbar) of the map
/// domain -> y1 (area-weighted over the incident triangles), keyframe 0 the identity, blended by
/// the nu variant (a_t = exp(t log a), nu_t = t b/a) and integrated by edge least squares. Not a
/// certified BDH map: every frame keeps |nu_t| < 1 at the vertices, but the blend is not
/// integrable, so the caller measures the sampled frames. The endpoints are exact (keyframe0 =
/// the domain, keyframe1 = y1). Errors name `file`.
Expected<BdhTransition> buildPlDifferentialsTransition(const TriMesh2& domain, const Eigen::MatrixX2d& y1,
                                                       const std::string& file);

/// Multiplies by `factor` the least-squares weight of every edge of the `triangles` (rows of
/// `mesh`, the transition's own vertex indices) in a least-squares transition: the blend's
/// incompatibility then goes where the weights are smaller (the build's repair of own
/// differentials that fold a few triangles, iteratively reweighted). Returns how many weights
/// changed (0 for a transition without edge weights or integrated otherwise).
int stiffenEdges(BdhTransition& transition, const Eigen::MatrixX3i& mesh, const std::vector<int>& triangles,
                 double factor);

// [SECTION] Interpolator factory ----------------------------------------------------------------

struct InterpolationParams {
  BdhBuildParams bdh;  ///< variant is set from the method.
  ArapParams arap;
};

struct InterpolatorBuild {
  std::unique_ptr<MeshInterpolator> interpolator;
  std::optional<BdhBuildReport> bdh;  ///< BDH methods only.
  double buildMilliseconds = 0.0;
};

/// Builds the interpolator of `method` between keyframe a (mesh) and keyframe b (#V x 2 positions
/// on a's connectivity). Errors name fileA / fileB.
Expected<InterpolatorBuild> makeInterpolator(const TriMesh2& a, const Eigen::MatrixX2d& b, InterpolationMethod method,
                                             const InterpolationParams& params, const std::string& fileA = "A",
                                             const std::string& fileB = "B");

}  // namespace standee::authoring
