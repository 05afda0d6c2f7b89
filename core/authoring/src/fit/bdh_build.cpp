#include "standee/authoring/fit/bdh_build.h"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <queue>
#include <set>

namespace standee::authoring {

using Complex = std::complex<double>;

namespace {

constexpr double kPi = std::numbers::pi;

std::string formatPoint(Complex z) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.6g, %.6g)", z.real(), z.imag());
  return text;
}

std::string formatNumber(double v) {
  char text[48];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

// [SECTION] Domain and cage setup ---------------------------------------------------------------

struct WorkingDomain {
  Eigen::VectorXcd x;  // working frame (mirrored in y if the domain is negatively oriented)
  bool mirror = false;
  double size = 0.0;
  Eigen::VectorXd weights;  // lumped areas, sum 1
  std::vector<int> loop;    // boundary vertices, CCW in the working frame
  Eigen::MatrixX3i triangles;
  Eigen::VectorXcd outline;
  Eigen::MatrixX2i edges;
};

Complex toUser(Complex z, bool mirror) { return mirror ? std::conj(z) : z; }

Expected<WorkingDomain> prepareDomain(const TriMesh2& domain, const std::string& file) {
  auto sign = checkDiskMesh(domain, file);
  if (!sign) return sign.error();
  WorkingDomain d;
  d.mirror = *sign < 0;
  d.x = toComplex(domain.vertices);
  if (d.mirror) d.x = d.x.conjugate();
  d.size = boundingBoxDiagonal(domain.vertices);
  const int nv = domain.vertexCount();
  d.weights = lumpedAreaWeights(domain);
  // boundaryLoop() is topological: the loop runs along the triangles' own half-edge direction,
  // which is CCW in the working frame (where every triangle is positive).
  d.loop = boundaryLoop(domain.triangles, nv);
  d.outline.resize(static_cast<Eigen::Index>(d.loop.size()));
  for (std::size_t i = 0; i < d.loop.size(); ++i) d.outline[static_cast<Eigen::Index>(i)] = d.x[d.loop[i]];
  d.edges = uniqueEdges(domain.triangles, nv);
  d.triangles = domain.triangles;
  return d;
}

// Points along the closed outline, about `total` of them spread by arc length, always including the
// outline vertices. outlineIndex[s] = index (in the outline) of the start of the edge sample s is on.
// With `maxSpacing` (#outline, optional), edge i gets samples at most maxSpacing[i] apart (denser
// where the cage comes close: bdh.md §1.4, sampling must follow the local offset).
Eigen::VectorXcd sampleOutline(const Eigen::VectorXcd& outline, int total, std::vector<int>& outlineIndex,
                               const Eigen::VectorXd* maxSpacing = nullptr) {
  const Eigen::Index n = outline.size();
  double perimeter = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) perimeter += std::abs(outline[(i + 1) % n] - outline[i]);
  std::vector<Complex> points;
  outlineIndex.clear();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex a = outline[i];
    const Complex b = outline[(i + 1) % n];
    int pieces = std::max(1, static_cast<int>(std::lround(std::abs(b - a) / perimeter * total)));
    if (maxSpacing) pieces = std::max(pieces, static_cast<int>(std::ceil(std::abs(b - a) / (*maxSpacing)[i])));
    for (int k = 0; k < pieces; ++k) {
      points.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
      outlineIndex.push_back(static_cast<int>(i));
    }
  }
  Eigen::VectorXcd out(static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) out[static_cast<Eigen::Index>(i)] = points[i];
  return out;
}

struct CageSetup {
  double offsetFraction = 0.0;
  int refinement = 1;
  Eigen::VectorXcd cage;
  Eigen::VectorXcd samples, dense;
  std::vector<int> samplesOutline, denseOutline;
  CauchyMatrices atVertices;  // C and D at the vertices
  Eigen::MatrixXcd eSamples, dSamples, dDense;
  double partitionOfUnityError = 0.0;
};

Expected<CageSetup> prepareCage(const WorkingDomain& d, double offsetFraction, int refinement,
                                const BdhBuildParams& params) {
  CageSetup c;
  c.offsetFraction = offsetFraction;
  c.refinement = std::max(1, refinement);
  VirtualCageParams cageParams = params.cage;
  cageParams.offsetFraction = offsetFraction;
  Eigen::VectorXd outlineOffsets;
  auto cage = buildVirtualCage(d.outline, d.size, cageParams, &outlineOffsets);
  if (!cage) return cage.error();
  c.cage = c.refinement > 1 ? subdividePolygon(*cage, c.refinement) : std::move(*cage);
  const int n = static_cast<int>(c.cage.size());
  // Sample spacing at most a quarter of the local offset for the interpolation samples (rho and
  // the metric fit) and an eighth for the certification (real-art.md §5, conditioning).
  const Eigen::Index outlineSize = d.outline.size();
  Eigen::VectorXd edgeOffset(outlineSize);
  for (Eigen::Index i = 0; i < outlineSize; ++i) {
    edgeOffset[i] = std::min(outlineOffsets[i], outlineOffsets[(i + 1) % outlineSize]);
  }
  const Eigen::VectorXd sampleSpacing = 0.25 * edgeOffset, denseSpacing = 0.125 * edgeOffset;
  const bool local = params.sampleByLocalOffset;
  c.samples =
      sampleOutline(d.outline, params.samplesPerCageEdge * n, c.samplesOutline, local ? &sampleSpacing : nullptr);
  c.dense =
      sampleOutline(d.outline, params.certifySamplesPerCageEdge * n, c.denseOutline, local ? &denseSpacing : nullptr);
  // Every sample must keep a clear distance from the cage's singularities (bdh.md §1.4): a fifth of
  // the local offset (smaller in narrow gaps, real-art.md §5).
  for (Eigen::Index s = 0; s < c.dense.size(); ++s) {
    const double localOffset = edgeOffset[c.denseOutline[static_cast<std::size_t>(s)]];
    if (distanceToPolygon(c.cage, c.dense[s]) < 0.2 * localOffset) {
      return Error{"", "outline near " + formatPoint(toUser(c.dense[s], d.mirror)),
                   "the virtual cage passes too close to the outline"};
    }
  }
  c.atVertices = cauchyCoordinates(c.cage, d.x, kCauchyC | kCauchyD);
  // Self-check sum C_j = 1: a vertex outside the cage has sum 0.
  const Eigen::VectorXcd sums = c.atVertices.c.rowwise().sum();
  for (Eigen::Index v = 0; v < sums.size(); ++v) {
    if (std::abs(sums[v] - 1.0) > 1e-6) {
      return Error{
          "", "vertex " + std::to_string(v) + " at " + formatPoint(toUser(d.x[v], d.mirror)),
          "vertex lies outside the virtual cage (sum of Cauchy coordinates " + formatNumber(std::abs(sums[v])) + ")"};
    }
  }
  c.partitionOfUnityError = cauchyPartitionOfUnityError(c.atVertices.c);
  CauchyMatrices atSamples = cauchyCoordinates(c.cage, c.samples, kCauchyD | kCauchyE);
  c.dSamples = std::move(atSamples.d);
  c.eSamples = std::move(atSamples.e);
  c.dDense = cauchyCoordinates(c.cage, c.dense, kCauchyD).d;
  return c;
}

// Residual against the target and the certificate of `map` on the cage setup (analytic on the dense
// boundary samples and at the vertices, and per triangle of the mapped mesh).
KeyframeReport certifyOn(const WorkingDomain& d, const CageSetup& c, const Eigen::VectorXcd& target, HarmonicMap map,
                         const BdhBuildParams& params) {
  KeyframeReport report;
  report.map = std::move(map);
  const Eigen::VectorXcd fitted = evaluateHarmonicMap(c.atVertices.c, report.map);
  const Eigen::VectorXd error = (fitted - target).cwiseAbs();
  report.residual.max = error.maxCoeff() / d.size;
  report.residual.rms = std::sqrt(error.squaredNorm() / static_cast<double>(error.size())) / d.size;
  report.certificate = certifyHarmonicMap(c.dDense, c.dense, c.atVertices.d, report.map, params.certify);
  // The smooth map may be certified while its piecewise-linear restriction to a coarse mesh still
  // folds a triangle where sigma2 is close to 0: what the user sees is the mesh, so check it too.
  TriMesh2 working{fromComplex(d.x), d.triangles};
  report.certificate.mesh = triangleDistortion(working, fromComplex(fitted));
  if (report.certificate.ok && report.certificate.mesh.flipped > 0) {
    report.certificate.ok = false;
    report.certificate.problem = "the map folds " + std::to_string(report.certificate.mesh.flipped) +
                                 " triangle(s) of the mesh (its distortion is too strong for the mesh resolution)";
  }
  return report;
}

// The least-squares fits of all targets on one cage: one normal matrix, one right-hand side per
// target, one factorisation per regularisation weight.
class CageFits {
 public:
  CageFits(const WorkingDomain& d, const CageSetup& c, const std::vector<Eigen::VectorXcd>& targets,
           const std::vector<Eigen::VectorXcd>& targetA, const std::vector<Eigen::VectorXcd>& targetB,
           const BdhBuildParams& params)
      : system_(c.atVertices.c, d.weights, c.eSamples, d.size, &c.atVertices.d, params.derivativeWeight) {
    const bool derivative = params.derivativeWeight > 0.0;
    for (std::size_t k = 0; k < targets.size(); ++k) {
      rhs_.push_back(system_.rhs(targets[k], derivative ? &targetA[k] : nullptr, derivative ? &targetB[k] : nullptr));
    }
  }
  void factor(double lambda) { system_.factor(lambda); }
  [[nodiscard]] HarmonicMap fit(std::size_t k) const { return system_.solve(rhs_[k]); }

 private:
  HarmonicFitSystem system_;
  std::vector<Eigen::VectorXd> rhs_;
};

// Per-triangle distortion of the targets on the working domain, merged: the envelope the fits
// should respect.
DistortionStats inputEnvelope(const WorkingDomain& d, const std::vector<Eigen::VectorXcd>& targets) {
  const TriMesh2 working{fromComplex(d.x), d.triangles};
  DistortionStats e;
  for (const Eigen::VectorXcd& y : targets) e.merge(triangleDistortion(working, fromComplex(y)));
  return e;
}

// How far a fit's per-triangle distortion leaves the input envelope: k in absolute terms (it is
// dimensionless), sigma1 and sigma2 relative. 0 inside, and when the inputs themselves fold.
double envelopeExcess(const DistortionStats& fit, const DistortionStats& input) {
  if (input.flipped > 0 || !(input.minSigma2 > 0.0) || !(input.maxSigma1 > 0.0)) return 0.0;
  return std::max(
      {0.0, fit.maxK - input.maxK, fit.maxSigma1 / input.maxSigma1 - 1.0, 1.0 - fit.minSigma2 / input.minSigma2});
}

struct SearchResult {
  CageSetup setup;
  std::vector<KeyframeReport> keyframes;
  double lambda = 0.0;
  int attempts = 0;
  DistortionStats inputEnvelope;
};

Error fitFailure(const WorkingDomain& d, const CageSetup& c, const MapCertificate& cert, const std::string& file) {
  const int outlineIndex = cert.worstSample >= 0 ? c.denseOutline[static_cast<std::size_t>(cert.worstSample)] : 0;
  return Error{file,
               "boundary near " + formatPoint(toUser(cert.worstPoint, d.mirror)) + " (vertex " +
                   std::to_string(d.loop[static_cast<std::size_t>(outlineIndex)]) + ")",
               "the fitted harmonic map is not locally injective: " + cert.problem};
}

// The best similarity z -> alpha z + beta to the target (weighted least squares), as a harmonic map
// on the cage (sum C_j = 1, sum C_j v_j = z). Empty if the target has no orientation-preserving
// similarity part (alpha ~ 0, e.g. a mirror image).
std::optional<HarmonicMap> bestSimilarity(const WorkingDomain& d, const CageSetup& c, const Eigen::VectorXcd& target) {
  const Complex xm = d.weights.cast<Complex>().dot(d.x);  // dot() conjugates the first: weights are real
  const Complex ym = d.weights.cast<Complex>().dot(target);
  Complex cross(0.0, 0.0);
  double spread = 0.0;
  for (Eigen::Index v = 0; v < d.x.size(); ++v) {
    cross += d.weights[v] * std::conj(d.x[v] - xm) * (target[v] - ym);
    spread += d.weights[v] * std::norm(d.x[v] - xm);
  }
  if (!(spread > 0.0)) return std::nullopt;
  const Complex alpha = cross / spread;
  double targetSpread = 0.0;
  for (Eigen::Index v = 0; v < d.x.size(); ++v) targetSpread += d.weights[v] * std::norm(target[v] - ym);
  if (!(std::norm(alpha) * spread > 1e-6 * targetSpread)) return std::nullopt;
  HarmonicMap g;
  g.phi = alpha * c.cage.array() + (ym - alpha * xm);
  g.psi = Eigen::VectorXcd::Zero(c.cage.size());
  return g;
}

// Line search from the best similarity g towards the (uncertified) fit f: the largest certified
// s in (0, 1) of f_s = (1 - s) g + s f found by bisection (the blend is linear in the harmonic
// coefficients). Empty if g itself does not certify or no s > 0 does.
std::optional<KeyframeReport> repairByLineSearch(const WorkingDomain& d, const CageSetup& c,
                                                 const Eigen::VectorXcd& target, const HarmonicMap& fit,
                                                 const BdhBuildParams& params) {
  const std::optional<HarmonicMap> g = bestSimilarity(d, c, target);
  if (!g) return std::nullopt;
  auto blend = [&](double s) {
    HarmonicMap m;
    m.phi = (1.0 - s) * g->phi + s * fit.phi;
    m.psi = (1.0 - s) * g->psi + s * fit.psi;
    return certifyOn(d, c, target, std::move(m), params);
  };
  KeyframeReport best = blend(0.0);
  if (!best.certificate.ok) return std::nullopt;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < std::max(1, params.repairIterations); ++i) {
    const double mid = 0.5 * (lo + hi);
    KeyframeReport trial = blend(mid);
    if (trial.certificate.ok) {
      lo = mid;
      best = std::move(trial);
    } else {
      hi = mid;
    }
  }
  if (lo == 0.0) return std::nullopt;
  best.repaired = true;
  best.repairBlend = lo;
  return best;
}

// Tries cage refinements x offsets x regularisations until every target certifies within the input
// envelope (or the envelope search is off), keeping the least excess; then, if nothing certified,
// the line search. The Error reports the first failure (the default setting), which is the most
// useful to the person who drew the keyframe, and what the repair reached.
Expected<SearchResult> searchCertifiedFit(const WorkingDomain& d, const std::vector<Eigen::VectorXcd>& targets,
                                          const std::vector<std::string>& files, const BdhBuildParams& params) {
  std::optional<Error> firstError;
  int attempts = 0;
  const DistortionStats envelope = inputEnvelope(d, targets);
  std::optional<SearchResult> best;
  double bestExcess = 0.0;
  // Target derivatives (the derivative-fit term) do not depend on the cage.
  std::vector<Eigen::VectorXcd> targetA(targets.size()), targetB(targets.size());
  if (params.derivativeWeight > 0.0) {
    for (std::size_t k = 0; k < targets.size(); ++k) {
      vertexDerivatives(d.x, targets[k], d.triangles, targetA[k], targetB[k]);
    }
  }
  std::vector<int> refinements = params.cageRefinements;
  if (refinements.empty()) refinements.push_back(1);
  // Refinements after the first are reached when nothing certified yet or the envelope search
  // goes on (the loop returns as soon as a fit is good enough).
  for (const int refinement : refinements) {
    for (double offsetFraction : params.offsetFractions) {
      auto setup = prepareCage(d, offsetFraction, refinement, params);
      if (!setup) {
        ++attempts;
        if (!firstError) {
          Error e = setup.error();
          e.file = files[0];
          firstError = e;
        }
        continue;
      }
      CageFits fits(d, *setup, targets, targetA, targetB, params);
      double lambda = params.regularization;
      for (int retry = 0; retry <= params.regularizationRetries; ++retry, lambda *= 100.0) {
        ++attempts;
        fits.factor(lambda);
        std::vector<KeyframeReport> reports;
        bool allOk = true;
        double excess = 0.0;
        for (std::size_t k = 0; k < targets.size(); ++k) {
          reports.push_back(certifyOn(d, *setup, targets[k], fits.fit(k), params));
          const MapCertificate& cert = reports.back().certificate;
          if (!cert.ok) {
            allOk = false;
            if (!firstError) firstError = fitFailure(d, *setup, cert, files[k]);
            break;
          }
          reports.back().envelopeExcess = envelopeExcess(cert.mesh, envelope);
          excess = std::max(excess, reports.back().envelopeExcess);
        }
        if (!allOk) continue;
        // The least regularised certified fit of this cage; a stronger lambda only smooths the
        // target away (larger residual, distortion further from the inputs').
        if (!best || excess < bestExcess) {
          best = SearchResult{std::move(*setup), std::move(reports), lambda, 0, envelope};
          bestExcess = excess;
        }
        break;
      }
      if (best && (params.envelopeTolerance < 0.0 || bestExcess <= params.envelopeTolerance)) {
        best->attempts = attempts;
        return std::move(*best);
      }
    }
  }
  if (best) {
    best->attempts = attempts;
    return std::move(*best);
  }
  Error e = firstError.value_or(Error{files[0], "", "no cage offset to try"});
  e.what +=
      " (no certified fit with " + std::to_string(attempts) + " cage offset / refinement / regularisation settings";
  if (params.repairByLineSearch) {
    // Line search on each offset's least regularised fit (first refinement): the candidate whose
    // worst keyframe residual is smallest, if within repairMaxResidual.
    std::optional<SearchResult> repaired;
    double repairedResidual = 0.0;
    double reached = -1.0;  // residual of the best blend found, even above the limit
    double reachedBlend = 0.0;
    bool anyBlend = false;
    for (double offsetFraction : params.offsetFractions) {
      auto setup = prepareCage(d, offsetFraction, refinements.front(), params);
      if (!setup) continue;
      CageFits fits(d, *setup, targets, targetA, targetB, params);
      fits.factor(params.regularization);
      std::vector<KeyframeReport> reports;
      double residual = 0.0;
      double blendUsed = 1.0;
      bool ok = true;
      for (std::size_t k = 0; k < targets.size(); ++k) {
        const Eigen::VectorXcd& target = targets[k];
        KeyframeReport report = certifyOn(d, *setup, target, fits.fit(k), params);
        if (!report.certificate.ok) {
          auto fixed = repairByLineSearch(d, *setup, target, report.map, params);
          if (!fixed) {
            ok = false;
            break;
          }
          report = std::move(*fixed);
          blendUsed = std::min(blendUsed, report.repairBlend);
        }
        report.envelopeExcess = envelopeExcess(report.certificate.mesh, envelope);
        residual = std::max(residual, report.residual.max);
        reports.push_back(std::move(report));
      }
      if (!ok) continue;
      anyBlend = true;
      if (reached < 0.0 || residual < reached) {
        reached = residual;
        reachedBlend = blendUsed;
      }
      if (residual <= params.repairMaxResidual && (!repaired || residual < repairedResidual)) {
        repaired = SearchResult{std::move(*setup), std::move(reports), params.regularization, attempts, envelope};
        repairedResidual = residual;
      }
    }
    if (repaired) return std::move(*repaired);
    if (anyBlend) {
      e.what += "; the line search from the best similarity map certifies at most s = " + formatNumber(reachedBlend) +
                " of the fit, which leaves a residual of " + formatNumber(reached) + " of the shape size (limit " +
                formatNumber(params.repairMaxResidual) + ")";
    } else {
      e.what += "; the line search from the best similarity map certifies no blend";
    }
  }
  e.what += ")";
  return e;
}

// Continuous log of a (nonzero) field at the vertices: integrate principal log increments of the
// ratio a_e / a_s along a BFS tree from `root`, seeded with the principal log there (bdh.md §3.1).
Eigen::VectorXcd continuousLog(const Eigen::VectorXcd& a, const Eigen::MatrixX2i& edges, int root) {
  const Eigen::Index nv = a.size();
  std::vector<int> start(static_cast<std::size_t>(nv) + 1, 0), adjacent(static_cast<std::size_t>(edges.rows()) * 2);
  for (Eigen::Index e = 0; e < edges.rows(); ++e) {
    ++start[static_cast<std::size_t>(edges(e, 0)) + 1];
    ++start[static_cast<std::size_t>(edges(e, 1)) + 1];
  }
  for (std::size_t v = 0; v < static_cast<std::size_t>(nv); ++v) start[v + 1] += start[v];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (Eigen::Index e = 0; e < edges.rows(); ++e) {
    adjacent[static_cast<std::size_t>(fill[static_cast<std::size_t>(edges(e, 0))]++)] = edges(e, 1);
    adjacent[static_cast<std::size_t>(fill[static_cast<std::size_t>(edges(e, 1))]++)] = edges(e, 0);
  }
  Eigen::VectorXcd l(nv);
  std::vector<bool> done(static_cast<std::size_t>(nv), false);
  std::queue<int> queue;
  l[root] = std::log(a[root]);
  done[static_cast<std::size_t>(root)] = true;
  queue.push(root);
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop();
    for (int p = start[static_cast<std::size_t>(v)]; p < start[static_cast<std::size_t>(v) + 1]; ++p) {
      const int u = adjacent[static_cast<std::size_t>(p)];
      if (done[static_cast<std::size_t>(u)]) continue;
      l[u] = l[v] + std::log(a[u] / a[v]);
      done[static_cast<std::size_t>(u)] = true;
      queue.push(u);
    }
  }
  return l;
}

double lagrangeAt(int segments, int degree, double t, const double* nodeValues, Eigen::Index stride) {
  double w[kMaxBdhNodesPerSegment];
  int first = 0;
  const int count = chebyshevLobattoWeights(segments, degree, t, w, first);
  double sum = 0.0;
  for (int k = 0; k < count; ++k) sum += w[k] * nodeValues[(first + k) * stride];
  return sum;
}

// Metric variant (bdh.md §3.4) with a refined harmonic-extension basis, precomputed on a
// piecewise-Chebyshev grid in t. Per frame the harmonic extension H[log|a_t|] is then a short
// linear combination of node fields instead of an n' x m and V x n' product: H is linear, so
// H[sum_k L_k(t) r_k] = sum_k L_k(t) H[r_k]. The end nodes are corrected by the holomorphic
// residuals delta_i = l_i - H[r_i], blended linearly, so t = 0 and 1 give the keyframe logs.
void buildMetric(const WorkingDomain& d, const CageSetup& c, const Eigen::VectorXcd& aS0, const Eigen::VectorXcd& bS0,
                 const Eigen::VectorXcd& aS1, const Eigen::VectorXcd& bS1, const Eigen::VectorXcd& l0,
                 const Eigen::VectorXcd& l1, const Eigen::VectorXcd* dl0, const Eigen::VectorXcd* dl1,
                 const BdhBuildParams& params, BdhTransition& t, BdhBuildReport& report) {
  // n' = metricRefinement x the unrefined cage: a cage already refined for the fit needs less.
  const int refine = std::max(1, params.metricRefinement / c.refinement);
  const Eigen::VectorXcd refined = subdividePolygon(c.cage, refine);
  const Eigen::Index np = refined.size();
  const Eigen::Index m = c.samples.size();
  const Eigen::MatrixXcd cs = cauchyCoordinates(refined, c.samples, kCauchyC).c;
  Eigen::MatrixXd fit(m, 2 * np);
  fit << cs.real(), -cs.imag();
  // Normal matrix, lower triangle only (all LLT reads): half the flops of the full product.
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(2 * np, 2 * np);
  normal.selfadjointView<Eigen::Lower>().rankUpdate(fit.transpose());
  // A tiny Tikhonov term picks (near) minimum-norm coefficients: the imaginary constant i*1 is in
  // the null space (global rotation, fixed by the end-node corrections below).
  normal.diagonal().array() += 1e-10 * normal.diagonal().mean();
  const Eigen::LLT<Eigen::MatrixXd> llt(normal);

  const Eigen::ArrayXd s1a = aS0.cwiseAbs().array() + bS0.cwiseAbs().array();
  const Eigen::ArrayXd s2a = aS0.cwiseAbs().array() - bS0.cwiseAbs().array();
  const Eigen::ArrayXd s1b = aS1.cwiseAbs().array() + bS1.cwiseAbs().array();
  const Eigen::ArrayXd s2b = aS1.cwiseAbs().array() - bS1.cwiseAbs().array();
  auto boundaryData = [&](double time) -> Eigen::VectorXd {
    const Eigen::ArrayXd big = ((1.0 - time) * s1a.square() + time * s1b.square()).sqrt();
    const Eigen::ArrayXd small = ((1.0 - time) * s2a.square() + time * s2b.square()).sqrt();
    return (0.5 * (big + small)).log().matrix();
  };
  const int p = std::clamp(params.metricDegree, 1, kMaxBdhNodesPerSegment - 1);
  // Boundary data on the grid of `count` segments (m x nodes) and the grid's interpolation error,
  // checked between consecutive nodes.
  auto sampleGrid = [&](int count, Eigen::MatrixXd& values) {
    const int nodes = count * p + 1;
    values.resize(m, nodes);
    for (int k = 0; k < nodes; ++k) values.col(k) = boundaryData(chebyshevLobattoNodeTime(count, p, k));
    double error = 0.0;
    for (int k = 0; k + 1 < nodes; ++k) {
      const double tm = 0.5 * (chebyshevLobattoNodeTime(count, p, k) + chebyshevLobattoNodeTime(count, p, k + 1));
      const Eigen::VectorXd exact = boundaryData(tm);
      for (Eigen::Index s = 0; s < m; ++s) {
        error = std::max(error, std::abs(lagrangeAt(count, p, tm, values.data() + s, m) - exact[s]));
      }
    }
    return error;
  };
  // The fewest segments that meet the tolerance: double until one does, then bisect between the
  // last count that failed and it (every node costs a column of V x n' products and storage).
  const double tolerance = params.metricTimeTolerance;
  const int maxSegments = std::max(1, params.metricMaxSegments);
  int segments = 1;
  int failing = 0;
  Eigen::MatrixXd r;
  double timeError = sampleGrid(segments, r);
  while (timeError > tolerance && segments < maxSegments) {
    failing = segments;
    segments = std::min(2 * segments, maxSegments);
    timeError = sampleGrid(segments, r);
  }
  if (timeError <= tolerance) {
    while (segments - failing > 1) {
      const int middle = (failing + segments) / 2;
      Eigen::MatrixXd trial;
      const double error = sampleGrid(middle, trial);
      if (error <= tolerance) {
        segments = middle;
        timeError = error;
        r = std::move(trial);
      } else {
        failing = middle;
      }
    }
  }
  const int nodes = segments * p + 1;
  const Eigen::MatrixXd x = llt.solve(fit.transpose() * r);  // 2n' x nodes
  const Eigen::MatrixXcd coef = x.topRows(np).cast<Complex>() + Complex(0.0, 1.0) * x.bottomRows(np).cast<Complex>();
  const Eigen::MatrixXcd hs = cs * coef;  // m x nodes
  report.metricExtensionResidual = (hs.real() - r).cwiseAbs().maxCoeff();
  report.metricTimeError = timeError;
  report.metricBasis = static_cast<int>(np);
  report.metricSegments = segments;
  t.segments = segments;
  t.degree = p;
  std::vector<double> nodeTime(static_cast<std::size_t>(nodes));
  for (int k = 0; k < nodes; ++k) nodeTime[static_cast<std::size_t>(k)] = chebyshevLobattoNodeTime(segments, p, k);
  // Samples: Re of the node fields (only |a| is needed there).
  t.sampleLogAbsNodes.resize(m, nodes);
  const Eigen::VectorXd delta0s = aS0.cwiseAbs().array().log().matrix() - hs.col(0).real();
  const Eigen::VectorXd delta1s = aS1.cwiseAbs().array().log().matrix() - hs.col(nodes - 1).real();
  for (int k = 0; k < nodes; ++k) {
    const double tk = nodeTime[static_cast<std::size_t>(k)];
    t.sampleLogAbsNodes.col(k) = hs.col(k).real() + (1.0 - tk) * delta0s + tk * delta1s;
  }
  t.sampleLogAbsNodes.col(0) = aS0.cwiseAbs().array().log().matrix();
  t.sampleLogAbsNodes.col(nodes - 1) = aS1.cwiseAbs().array().log().matrix();
  // Derivative nodes (Hermite rule of the tree integration): the same construction on the degree-2
  // grid of the same segments, differentiated in z (D = C' of the refined cage, same logs as C).
  const bool derivatives = dl0 && dl1;
  const int derivativeNodes = 2 * segments + 1;
  std::vector<double> derivativeTime(static_cast<std::size_t>(derivativeNodes));
  Eigen::MatrixXcd derivativeCoef;
  if (derivatives) {
    Eigen::MatrixXd rd(m, derivativeNodes);
    for (int k = 0; k < derivativeNodes; ++k) {
      derivativeTime[static_cast<std::size_t>(k)] = chebyshevLobattoNodeTime(segments, 2, k);
      rd.col(k) = boundaryData(derivativeTime[static_cast<std::size_t>(k)]);
    }
    const Eigen::MatrixXd xd = llt.solve(fit.transpose() * rd);
    derivativeCoef = xd.topRows(np).cast<Complex>() + Complex(0.0, 1.0) * xd.bottomRows(np).cast<Complex>();
  }
  // Vertices, in blocks so the V x n' coordinate matrix is never stored whole.
  const Eigen::Index nv = d.x.size();
  t.logNodes.resize(nv, nodes);
  if (derivatives) t.dlogNodes.resize(nv, derivativeNodes);
  constexpr Eigen::Index kBlock = 2048;
  for (Eigen::Index begin = 0; begin < nv; begin += kBlock) {
    const Eigen::Index count = std::min(kBlock, nv - begin);
    const CauchyMatrices cb =
        cauchyCoordinates(refined, d.x.segment(begin, count), derivatives ? kCauchyC | kCauchyD : kCauchyC);
    const Eigen::MatrixXcd hb = cb.c * coef;  // count x nodes
    Eigen::MatrixXcd dhb;
    if (derivatives) dhb = cb.d * derivativeCoef;  // count x derivativeNodes
    for (Eigen::Index i = 0; i < count; ++i) {
      const Eigen::Index v = begin + i;
      const Complex delta0 = l0[v] - hb(i, 0);
      const Complex delta1 = l1[v] - hb(i, nodes - 1);
      for (int k = 0; k < nodes; ++k) {
        const double tk = nodeTime[static_cast<std::size_t>(k)];
        t.logNodes(v, k) = hb(i, k) + (1.0 - tk) * delta0 + tk * delta1;
      }
      t.logNodes(v, 0) = l0[v];
      t.logNodes(v, nodes - 1) = l1[v];
      if (!derivatives) continue;
      const Complex ddelta0 = (*dl0)[v] - dhb(i, 0);
      const Complex ddelta1 = (*dl1)[v] - dhb(i, derivativeNodes - 1);
      for (int k = 0; k < derivativeNodes; ++k) {
        const double tk = derivativeTime[static_cast<std::size_t>(k)];
        t.dlogNodes(v, k) = dhb(i, k) + (1.0 - tk) * ddelta0 + tk * ddelta1;
      }
      t.dlogNodes(v, 0) = (*dl0)[v];
      t.dlogNodes(v, derivativeNodes - 1) = (*dl1)[v];
    }
  }
  // Rotation gauge of the interior nodes. The imaginary constant of each H[r_k] is free (i*1 is in
  // the fit's null space) and the solver's near-minimum-norm choice is arbitrary: it can differ
  // between the end nodes by almost a whole turn, which the end-node corrections above then ramp
  // linearly over the whole transition (a full extra circle) while the nodes next to t = 1 snap
  // back. Fix it explicitly: every node's area-weighted mean rotation is the linear blend of the
  // keyframes' (the eta and nu path, on the branch chosen for l1), so the mean of Im l_t is linear
  // in t (Lagrange weights reproduce it) and only the shape of the rotation field comes from H.
  // A constant changes neither Re l (the samples) nor d/dz l (dlogNodes).
  const double mean0 = d.weights.dot(l0.imag());
  const double mean1 = d.weights.dot(l1.imag());
  for (int k = 1; k + 1 < nodes; ++k) {
    const double tk = nodeTime[static_cast<std::size_t>(k)];
    const double shift = (1.0 - tk) * mean0 + tk * mean1 - d.weights.dot(t.logNodes.col(k).imag());
    t.logNodes.col(k).array() += Complex(0.0, shift);
  }
}

// Second derivatives Phi'' and Psi'' of both keyframe maps at the points (E = C''), #P x 4 columns
// (map0 phi, map0 psi, map1 phi, map1 psi), in blocks so the #P x n matrix E is never stored whole.
Eigen::MatrixXcd secondDerivatives(const Eigen::VectorXcd& cage, const Eigen::VectorXcd& points,
                                   const HarmonicMap& map0, const HarmonicMap& map1) {
  const Eigen::Index n = cage.size();
  Eigen::MatrixXcd coefficients(n, 4);
  coefficients << map0.phi, map0.psi, map1.phi, map1.psi;
  Eigen::MatrixXcd out(points.size(), 4);
  constexpr Eigen::Index kBlock = 2048;
  for (Eigen::Index begin = 0; begin < points.size(); begin += kBlock) {
    const Eigen::Index count = std::min(kBlock, points.size() - begin);
    out.middleRows(begin, count) = cauchyCoordinates(cage, points.segment(begin, count), kCauchyE).e * coefficients;
  }
  return out;
}

}  // namespace

// [SECTION] Harmonic maps -----------------------------------------------------------------------

Eigen::VectorXcd evaluateHarmonicMap(const Eigen::MatrixXcd& c, const HarmonicMap& map) {
  return c * map.phi + (c * map.psi).conjugate();
}

void vertexDerivatives(const Eigen::VectorXcd& x, const Eigen::VectorXcd& y, const Eigen::MatrixX3i& triangles,
                       Eigen::VectorXcd& a, Eigen::VectorXcd& b) {
  const Eigen::Index nv = x.size();
  a = Eigen::VectorXcd::Zero(nv);
  b = Eigen::VectorXcd::Zero(nv);
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    const int i0 = triangles(f, 0), i1 = triangles(f, 1), i2 = triangles(f, 2);
    const TriangleJacobian j = triangleJacobian(x[i0], x[i1], x[i2], y[i0], y[i1], y[i2]);
    const double area = std::abs((std::conj(x[i1] - x[i0]) * (x[i2] - x[i0])).imag());
    for (int v : {i0, i1, i2}) {
      a[v] += area * j.fz;
      b[v] += area * std::conj(j.fzbar);
      weight[v] += area;
    }
  }
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (weight[v] > 0.0) {
      a[v] /= weight[v];
      b[v] /= weight[v];
    }
  }
}

HarmonicFitSystem::HarmonicFitSystem(const Eigen::MatrixXcd& c, const Eigen::VectorXd& weights,
                                     const Eigen::MatrixXcd& e, double size, const Eigen::MatrixXcd* d, double mu)
    : c_(c), d_(mu > 0.0 ? d : nullptr), n_(c.cols()) {
  const Eigen::Index nv = c.rows();
  const Eigen::Index n = n_;
  STANDEE_ASSERT(weights.size() == nv && e.cols() == n && size > 0.0,
                 "standee::authoring::HarmonicFitSystem: inconsistent sizes");
  // Unknowns x = [Re phi, Im phi, Re psi, Im psi]. With P = [Re C, -Im C] and Q = [Im C, Re C]:
  //   Re f = P [phi] + P [psi],  Im f = Q [phi] - Q [psi],
  // so the normal matrix has blocks G1 + G2 and G1 - G2 with G1 = P^T W P, G2 = Q^T W Q.
  positionWeight_ = weights / weights.sum() / (size * size);
  const Eigen::VectorXd sw = positionWeight_.cwiseSqrt();
  Eigen::MatrixXd p(nv, 2 * n), q(nv, 2 * n);
  p << c.real(), -c.imag();
  q << c.imag(), c.real();
  p = sw.asDiagonal() * p;
  q = sw.asDiagonal() * q;
  Eigen::MatrixXd g1(2 * n, 2 * n), g2(2 * n, 2 * n);
  g1.setZero();
  g2.setZero();
  g1.selfadjointView<Eigen::Lower>().rankUpdate(p.transpose());
  g2.selfadjointView<Eigen::Lower>().rankUpdate(q.transpose());
  g1 = g1.selfadjointView<Eigen::Lower>();
  g2 = g2.selfadjointView<Eigen::Lower>();
  normal_.resize(4 * n, 4 * n);
  normal_ << g1 + g2, g1 - g2, g1 - g2, g1 + g2;
  // Second-derivative regulariser on the boundary samples, same form for phi and psi (its weight
  // lambda comes with solve()).
  if (e.rows() > 0) {
    Eigen::MatrixXd re(e.rows(), 2 * n), se(e.rows(), 2 * n);
    re << e.real(), -e.imag();
    se << e.imag(), e.real();
    regularizer_ = (size * size / static_cast<double>(e.rows())) * (re.transpose() * re + se.transpose() * se);
  }
  // Derivative term: |D phi - a|^2 is complex-linear in phi (no conjugate), so each block gets
  // R^T W R + S^T W S with R = [Re D, -Im D], S = [Im D, Re D].
  if (d_) {
    STANDEE_ASSERT(d_->rows() == nv && d_->cols() == n, "standee::authoring::HarmonicFitSystem: derivative sizes");
    derivativeWeight_ = mu * weights / weights.sum();
    const Eigen::VectorXd dw = derivativeWeight_.cwiseSqrt();
    Eigen::MatrixXd rd(nv, 2 * n), sd(nv, 2 * n);
    rd << d_->real(), -d_->imag();
    sd << d_->imag(), d_->real();
    rd = dw.asDiagonal() * rd;
    sd = dw.asDiagonal() * sd;
    Eigen::MatrixXd gd = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    gd.selfadjointView<Eigen::Lower>().rankUpdate(rd.transpose());
    gd.selfadjointView<Eigen::Lower>().rankUpdate(sd.transpose());
    gd = gd.selfadjointView<Eigen::Lower>();
    normal_.topLeftCorner(2 * n, 2 * n) += gd;
    normal_.bottomRightCorner(2 * n, 2 * n) += gd;
  }
}

Eigen::VectorXd HarmonicFitSystem::rhs(const Eigen::VectorXcd& targets, const Eigen::VectorXcd* targetA,
                                       const Eigen::VectorXcd* targetB) const {
  const Eigen::Index n = n_;
  STANDEE_ASSERT(targets.size() == c_.rows(), "standee::authoring::HarmonicFitSystem::rhs(): target size");
  // P^T W Re y = [Re C^T u; -Im C^T u] and Q^T W Im y = [Im C^T v; Re C^T v], u = W Re y, v = W Im y.
  const Eigen::VectorXcd cu = c_.transpose() * positionWeight_.cwiseProduct(targets.real()).cast<Complex>();
  const Eigen::VectorXcd cv = c_.transpose() * positionWeight_.cwiseProduct(targets.imag()).cast<Complex>();
  Eigen::VectorXd pr(2 * n), qi(2 * n);
  pr << cu.real(), -cu.imag();
  qi << cv.imag(), cv.real();
  Eigen::VectorXd out(4 * n);
  out << pr + qi, pr - qi;
  if (d_ && targetA && targetB) {
    STANDEE_ASSERT(targetA->size() == c_.rows() && targetB->size() == c_.rows(),
                   "standee::authoring::HarmonicFitSystem::rhs(): derivative target sizes");
    // R^T W Re t + S^T W Im t = [Re X + Im Y; -Im X + Re Y], X = D^T W Re t, Y = D^T W Im t.
    const auto block = [&](const Eigen::VectorXcd& t) {
      const Eigen::VectorXcd x = d_->transpose() * derivativeWeight_.cwiseProduct(t.real()).cast<Complex>();
      const Eigen::VectorXcd y = d_->transpose() * derivativeWeight_.cwiseProduct(t.imag()).cast<Complex>();
      Eigen::VectorXd r(2 * n);
      r << x.real() + y.imag(), -x.imag() + y.real();
      return r;
    };
    out.head(2 * n) += block(*targetA);
    out.tail(2 * n) += block(*targetB);
  }
  return out;
}

void HarmonicFitSystem::factor(double lambda) {
  const Eigen::Index n = n_;
  Eigen::MatrixXd m = normal_;
  if (lambda > 0.0 && regularizer_.size() > 0) {
    m.topLeftCorner(2 * n, 2 * n) += lambda * regularizer_;
    m.bottomRightCorner(2 * n, 2 * n) += lambda * regularizer_;
  }
  // Gauge psi_0 = 0: (phi + c, psi - conj(c)) is the same map (sum C_j = 1) and the regulariser
  // is blind to it too (sum E_j = 0), so a penalty on psi_0 selects psi_0 = 0 without bias.
  const double gauge = m.diagonal().mean();
  m(2 * n, 2 * n) += gauge;
  m(3 * n, 3 * n) += gauge;
  ldlt_.compute(m);
}

HarmonicMap HarmonicFitSystem::solve(const Eigen::VectorXd& rhs) const {
  const Eigen::Index n = n_;
  const Eigen::VectorXd x = ldlt_.solve(rhs);
  HarmonicMap map;
  map.phi = x.segment(0, n).cast<Complex>() + Complex(0.0, 1.0) * x.segment(n, n).cast<Complex>();
  map.psi = x.segment(2 * n, n).cast<Complex>() + Complex(0.0, 1.0) * x.segment(3 * n, n).cast<Complex>();
  return map;
}

HarmonicMap fitHarmonicMap(const Eigen::MatrixXcd& c, const Eigen::VectorXd& weights, const Eigen::VectorXcd& targets,
                           const Eigen::MatrixXcd& e, double lambda, double size, const Eigen::MatrixXcd* d,
                           const Eigen::VectorXcd* targetA, const Eigen::VectorXcd* targetB, double mu) {
  const bool derivative = mu > 0.0 && d && targetA && targetB;
  HarmonicFitSystem system(c, weights, e, size, derivative ? d : nullptr, derivative ? mu : 0.0);
  system.factor(lambda);
  return system.solve(system.rhs(targets, targetA, targetB));
}

MapCertificate certifyHarmonicMap(const Eigen::MatrixXcd& dSamples, const Eigen::VectorXcd& samples,
                                  const Eigen::MatrixXcd& dVertices, const HarmonicMap& map,
                                  const CertifyParams& params) {
  MapCertificate cert;
  const Eigen::VectorXcd a = dSamples * map.phi;
  const Eigen::VectorXcd b = dSamples * map.psi;
  const Eigen::Index ns = a.size();
  double turn = 0.0;
  double worst = std::numeric_limits<double>::infinity();
  bool zero = false;
  for (Eigen::Index s = 0; s < ns; ++s) {
    cert.boundary.add(a[s], b[s]);
    const double sigma2 = std::abs(a[s]) - std::abs(b[s]);
    if (sigma2 < worst) {
      worst = sigma2;
      cert.worstSample = static_cast<int>(s);
    }
    const Complex next = a[(s + 1) % ns];
    if (a[s] == 0.0 || next == 0.0) {
      zero = true;
      continue;
    }
    const double step = std::arg(next / a[s]);
    cert.maxArgStep = std::max(cert.maxArgStep, std::abs(step));
    turn += step;
  }
  cert.winding = static_cast<int>(std::lround(turn / (2.0 * kPi)));
  if (cert.worstSample >= 0) cert.worstPoint = samples[cert.worstSample];
  const Eigen::VectorXcd av = dVertices * map.phi;
  const Eigen::VectorXcd bv = dVertices * map.psi;
  for (Eigen::Index v = 0; v < av.size(); ++v) cert.interior.add(av[v], bv[v]);
  if (zero) {
    cert.problem = "f_z vanishes on the boundary";
  } else if (cert.winding != 0) {
    cert.problem = "f_z has " + std::to_string(std::abs(cert.winding)) + " zero(s) inside (winding number " +
                   std::to_string(cert.winding) + ")";
  } else if (!(cert.boundary.maxK < params.maxK) || !(cert.boundary.minSigma2 > 0.0)) {
    cert.problem = "sigma2 = " + formatNumber(cert.boundary.minSigma2) + ", k = " + formatNumber(cert.boundary.maxK) +
                   " (orientation reverses or collapses)";
  } else if (!(cert.interior.maxK < params.maxK) || !(cert.interior.minSigma2 > 0.0)) {
    cert.problem = "inside the shape: sigma2 = " + formatNumber(cert.interior.minSigma2) +
                   ", k = " + formatNumber(cert.interior.maxK);
  } else if (cert.maxArgStep > params.maxArgStep) {
    cert.problem = "boundary sampling too coarse for this map (arg f_z turns by " + formatNumber(cert.maxArgStep) +
                   " rad between samples)";
  }
  cert.ok = cert.problem.empty();
  return cert;
}

// [SECTION] Keyframes and transitions -----------------------------------------------------------

Expected<KeyframeFit> fitKeyframe(const TriMesh2& domain, const Eigen::MatrixX2d& target, const BdhBuildParams& params,
                                  const std::string& file) {
  auto d = prepareDomain(domain, file);
  if (!d) return d.error();
  if (target.rows() != domain.vertexCount()) {
    return Error{file, "",
                 "target has " + std::to_string(target.rows()) + " vertices, the domain has " +
                     std::to_string(domain.vertexCount())};
  }
  Eigen::VectorXcd y = toComplex(target);
  if (d->mirror) y = y.conjugate();
  auto found = searchCertifiedFit(*d, {y}, {file}, params);
  if (!found) return found.error();
  KeyframeFit fit;
  fit.keyframe = std::move(found->keyframes[0]);
  fit.cage = found->setup.cage;
  fit.cAtVertices = std::move(found->setup.atVertices.c);
  fit.partitionOfUnityError = found->setup.partitionOfUnityError;
  fit.mirrored = d->mirror;
  return fit;
}

Expected<BdhBuild> buildBdhTransition(const TriMesh2& domain, const Eigen::MatrixX2d& y0, const Eigen::MatrixX2d& y1,
                                      const BdhBuildParams& params, const std::string& fileY0,
                                      const std::string& fileY1) {
  auto prepared = prepareDomain(domain, fileY0);
  if (!prepared) return prepared.error();
  const WorkingDomain& d = *prepared;
  const int nv = domain.vertexCount();
  for (const auto& [y, file] : {std::pair{&y0, &fileY0}, std::pair{&y1, &fileY1}}) {
    if (y->rows() != nv) {
      return Error{*file, "",
                   "keyframe has " + std::to_string(y->rows()) + " vertices, the domain has " + std::to_string(nv) +
                       " (meshes must have the same connectivity)"};
    }
    if (!y->allFinite()) return Error{*file, "vertices", "a vertex coordinate is not a finite number"};
  }
  Eigen::VectorXcd target0 = toComplex(y0);
  Eigen::VectorXcd target1 = toComplex(y1);
  if (d.mirror) {
    target0 = target0.conjugate();
    target1 = target1.conjugate();
  }
  auto found = searchCertifiedFit(d, {target0, target1}, {fileY0, fileY1}, params);
  if (!found) return found.error();
  const CageSetup& c = found->setup;
  const HarmonicMap& map0 = found->keyframes[0].map;
  const HarmonicMap& map1 = found->keyframes[1].map;

  BdhBuild build;
  BdhTransition& t = build.transition;
  BdhBuildReport& report = build.report;
  t.variant = params.variant;
  t.mirrorY = d.mirror;
  t.vertexCount = nv;
  t.edges = d.edges;
  t.edgeDelta.resize(d.edges.rows());
  for (Eigen::Index e = 0; e < d.edges.rows(); ++e) t.edgeDelta[e] = d.x[d.edges(e, 1)] - d.x[d.edges(e, 0)];
  t.vertexWeight = d.weights;
  const Eigen::VectorXcd fit0 = evaluateHarmonicMap(c.atVertices.c, map0);
  const Eigen::VectorXcd fit1 = evaluateHarmonicMap(c.atVertices.c, map1);
  {
    const TriMesh2 working{fromComplex(d.x), d.triangles};
    report.residualJacobian = std::max(triangleDistortion(working, fromComplex(target0 - fit0)).maxSigma1,
                                       triangleDistortion(working, fromComplex(target1 - fit1)).maxSigma1);
  }
  const DistortionStats& inputs = found->inputEnvelope;
  report.reproducesInputs = params.reproduceInputKeyframes ||
                            (params.reproduceInputsBelow > 0.0 && inputs.flipped == 0 && inputs.minSigma2 > 0.0 &&
                             report.residualJacobian <= params.reproduceInputsBelow * inputs.minSigma2);
  t.keyframe0 = report.reproducesInputs ? target0 : fit0;
  t.keyframe1 = report.reproducesInputs ? target1 : fit1;

  const Eigen::VectorXcd a0 = c.atVertices.d * map0.phi;
  const Eigen::VectorXcd b0 = c.atVertices.d * map0.psi;
  const Eigen::VectorXcd a1 = c.atVertices.d * map1.phi;
  const Eigen::VectorXcd b1 = c.atVertices.d * map1.psi;
  // Continuous logs, then the explicit relative branch: keyframe 1's log is shifted by whole turns
  // so that the area-weighted mean rotation between the keyframes is smallest (plus extraTurns).
  const int root = d.loop.front();
  const Eigen::VectorXcd l0 = continuousLog(a0, d.edges, root);
  Eigen::VectorXcd l1 = continuousLog(a1, d.edges, root);
  const double meanTurn = d.weights.dot((l1 - l0).imag()) / (2.0 * kPi);
  report.turns = static_cast<int>(std::lround(meanTurn)) - params.extraTurns;
  l1.array() -= Complex(0.0, 2.0 * kPi * report.turns);

  const Eigen::VectorXcd aS0 = c.dSamples * map0.phi;
  const Eigen::VectorXcd bS0 = c.dSamples * map0.psi;
  const Eigen::VectorXcd aS1 = c.dSamples * map1.phi;
  const Eigen::VectorXcd bS1 = c.dSamples * map1.psi;
  t.sampleLogAbs0 = aS0.cwiseAbs().array().log().matrix();
  t.sampleLogAbs1 = aS1.cwiseAbs().array().log().matrix();
  if (params.variant == BdhVariant::kNu) {
    t.second0 = b0.cwiseQuotient(a0);
    t.second1 = b1.cwiseQuotient(a1);
    t.sampleSecond0 = bS0.cwiseQuotient(aS0);
    t.sampleSecond1 = bS1.cwiseQuotient(aS1);
  } else {
    t.second0 = a0.cwiseProduct(b0);
    t.second1 = a1.cwiseProduct(b1);
    t.sampleSecond0 = aS0.cwiseProduct(bS0);
    t.sampleSecond1 = aS1.cwiseProduct(bS1);
  }
  // Derivatives for the Hermite rule of the tree integration: l' = a'/a, nu' = (b' - nu a')/a,
  // eta' = a' b + a b'.
  Eigen::VectorXcd dl0, dl1;
  t.integration = params.integration;
  const bool derivatives = params.integration == BdhIntegration::kTree;
  if (derivatives) {
    const Eigen::MatrixXcd e = secondDerivatives(c.cage, d.x, map0, map1);
    dl0 = e.col(0).cwiseQuotient(a0);
    dl1 = e.col(2).cwiseQuotient(a1);
    if (params.variant == BdhVariant::kNu) {
      t.dsecond0 = (e.col(1) - t.second0.cwiseProduct(e.col(0))).cwiseQuotient(a0);
      t.dsecond1 = (e.col(3) - t.second1.cwiseProduct(e.col(2))).cwiseQuotient(a1);
    } else {
      t.dsecond0 = e.col(0).cwiseProduct(b0) + a0.cwiseProduct(e.col(1));
      t.dsecond1 = e.col(2).cwiseProduct(b1) + a1.cwiseProduct(e.col(3));
    }
  }
  // Envelope of the two keyframes over the dense certification samples and the interpolation
  // samples, so rho(0) = rho(1) = 1 exactly.
  DistortionStats envelope = found->keyframes[0].certificate.boundary;
  envelope.merge(found->keyframes[1].certificate.boundary);
  for (Eigen::Index s = 0; s < aS0.size(); ++s) {
    envelope.add(aS0[s], bS0[s]);
    envelope.add(aS1[s], bS1[s]);
  }
  t.useRho = params.useRho.value_or(params.variant != BdhVariant::kNu);
  t.boundK = envelope.maxK * (1.0 + params.boundSlack) + 1e-12;
  t.boundSigma1 = envelope.maxSigma1 * (1.0 + params.boundSlack) + 1e-12;
  t.boundSigma2 = envelope.minSigma2 * (1.0 - params.boundSlack) - 1e-12;
  if (params.variant == BdhVariant::kMetric) {
    buildMetric(d, c, aS0, bS0, aS1, bS1, l0, l1, derivatives ? &dl0 : nullptr, derivatives ? &dl1 : nullptr, params, t,
                report);
  } else {
    t.log0 = l0;
    t.log1 = l1;
    t.dlog0 = std::move(dl0);
    t.dlog1 = std::move(dl1);
  }
  t.rhoTable = tabulateRho(t);
  report.cageVertices = static_cast<int>(c.cage.size());
  report.cageOffsetFraction = c.offsetFraction;
  report.cageRefinement = c.refinement;
  report.inputEnvelope = found->inputEnvelope;
  report.regularization = found->lambda;
  report.attempts = found->attempts;
  report.keyframes[0] = std::move(found->keyframes[0]);
  report.keyframes[1] = std::move(found->keyframes[1]);
  report.samples = static_cast<int>(c.samples.size());
  report.denseSamples = static_cast<int>(c.dense.size());
  report.cage = c.cage;
  report.samplePoints = c.samples;
  return build;
}

// [SECTION] Interpolation of a PL map's own differentials ---------------------------------------

Expected<BdhTransition> buildPlDifferentialsTransition(const TriMesh2& domain, const Eigen::MatrixX2d& y1,
                                                       const std::string& file) {
  auto prepared = prepareDomain(domain, file);
  if (!prepared) return prepared.error();
  const WorkingDomain& d = *prepared;
  const int nv = domain.vertexCount();
  if (y1.rows() != nv || y1.cols() != 2) return Error{file, "keyframe", "the keyframe has another vertex count"};
  Eigen::VectorXcd target1 = toComplex(y1);
  if (d.mirror) target1 = target1.conjugate();
  Eigen::VectorXcd a1, b1;
  vertexDerivatives(d.x, target1, d.triangles, a1, b1);
  if (!a1.allFinite() || !b1.allFinite() || (a1.cwiseAbs().array() <= 0.0).any()) {
    return Error{file, "keyframe", "the keyframe collapses a vertex neighbourhood (f_z = 0)"};
  }
  BdhTransition t;
  t.variant = BdhVariant::kNu;
  t.integration = BdhIntegration::kLeastSquares;
  t.mirrorY = d.mirror;
  t.vertexCount = nv;
  t.edges = d.edges;
  t.edgeDelta.resize(d.edges.rows());
  for (Eigen::Index e = 0; e < d.edges.rows(); ++e) t.edgeDelta[e] = d.x[d.edges(e, 1)] - d.x[d.edges(e, 0)];
  // Cotangent weights (clamped positive, as the harmonic extension's): the edge least squares is
  // then the area-weighted fit of the gradient to the blended differentials (real-art.md §4.5).
  t.edgeWeight.resize(d.edges.rows());
  {
    std::map<std::pair<int, int>, double> cotangent;
    for (Eigen::Index f = 0; f < d.triangles.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const int i = d.triangles(f, k), j = d.triangles(f, (k + 1) % 3), o = d.triangles(f, (k + 2) % 3);
        const Complex u = d.x[i] - d.x[o], v = d.x[j] - d.x[o];
        const double area2 = std::abs(u.real() * v.imag() - u.imag() * v.real());
        cotangent[{std::min(i, j), std::max(i, j)}] += 0.5 * (u * std::conj(v)).real() / std::max(area2, 1e-12);
      }
    }
    for (Eigen::Index e = 0; e < d.edges.rows(); ++e) {
      const auto it = cotangent.find({std::min(d.edges(e, 0), d.edges(e, 1)), std::max(d.edges(e, 0), d.edges(e, 1))});
      t.edgeWeight[e] = std::max(it == cotangent.end() ? 0.0 : it->second, 1e-3);
    }
  }
  t.vertexWeight = d.weights;
  t.keyframe0 = d.x;
  t.keyframe1 = target1;
  // Keyframe 0 is the identity (log 0, nu 0); keyframe 1's log is continuous over the edges, on
  // the branch of the smallest mean rotation.
  t.log0 = Eigen::VectorXcd::Zero(nv);
  t.second0 = Eigen::VectorXcd::Zero(nv);
  t.log1 = continuousLog(a1, d.edges, d.loop.front());
  const double meanTurn = d.weights.dot(t.log1.imag()) / (2.0 * kPi);
  t.log1.array() -= Complex(0.0, 2.0 * kPi * std::round(meanTurn));
  t.second1 = b1.cwiseQuotient(a1);
  // No boundary samples: nothing for rho to bound (the blend keeps |nu_t| <= |nu_1| < 1 anyway).
  t.useRho = false;
  return t;
}

int stiffenEdges(BdhTransition& transition, const Eigen::MatrixX3i& mesh, const std::vector<int>& triangles,
                 double factor) {
  BdhTransition& b = transition;
  if (b.integration != BdhIntegration::kLeastSquares || b.edgeWeight.size() != b.edges.rows()) return 0;
  std::map<std::pair<int, int>, Eigen::Index> edgeOf;
  for (Eigen::Index e = 0; e < b.edges.rows(); ++e) {
    edgeOf[{std::min(b.edges(e, 0), b.edges(e, 1)), std::max(b.edges(e, 0), b.edges(e, 1))}] = e;
  }
  std::set<Eigen::Index> stiffened;
  for (int f : triangles) {
    if (f < 0 || f >= mesh.rows()) continue;
    for (int k = 0; k < 3; ++k) {
      const int u = mesh(f, k), v = mesh(f, (k + 1) % 3);
      const auto it = edgeOf.find({std::min(u, v), std::max(u, v)});
      if (it != edgeOf.end()) stiffened.insert(it->second);
    }
  }
  for (Eigen::Index e : stiffened) b.edgeWeight[e] *= factor;
  return static_cast<int>(stiffened.size());
}

// [SECTION] Factory -----------------------------------------------------------------------------

Expected<InterpolatorBuild> makeInterpolator(const TriMesh2& a, const Eigen::MatrixX2d& b, InterpolationMethod method,
                                             const InterpolationParams& params, const std::string& fileA,
                                             const std::string& fileB) {
  const auto start = std::chrono::steady_clock::now();
  InterpolatorBuild out;
  if (b.rows() != a.vertexCount()) {
    return Error{fileB, "",
                 "mesh has " + std::to_string(b.rows()) + " vertices, " + fileA + " has " +
                     std::to_string(a.vertexCount()) + " (meshes must have the same connectivity)"};
  }
  switch (method) {
    case InterpolationMethod::kLinear: {
      auto checked = checkDiskMesh(a, fileA);
      if (!checked) return checked.error();
      out.interpolator = std::make_unique<LinearInterpolator>(a.vertices, b);
      break;
    }
    case InterpolationMethod::kArap: {
      auto arap = ArapInterpolator::create(a, b, params.arap, fileA);
      if (!arap) return arap.error();
      out.interpolator = std::move(*arap);
      break;
    }
    case InterpolationMethod::kBdhNu:
    case InterpolationMethod::kBdhEta:
    case InterpolationMethod::kBdhMetric: {
      BdhBuildParams bdh = params.bdh;
      bdh.variant = method == InterpolationMethod::kBdhNu    ? BdhVariant::kNu
                    : method == InterpolationMethod::kBdhEta ? BdhVariant::kEta
                                                             : BdhVariant::kMetric;
      auto built = buildBdhTransition(a, a.vertices, b, bdh, fileA, fileB);
      if (!built) return built.error();
      out.bdh = std::move(built->report);
      out.interpolator = std::make_unique<BdhInterpolator>(std::move(built->transition));
      break;
    }
  }
  out.buildMilliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace standee::authoring
