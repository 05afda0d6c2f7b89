// Tests of core/authoring/src/fit/bdh_build.cpp: keyframe fit and certification, the BDH transition
// build and the interpolator factory, run end to end through the runtime interpolators.
#include "standee/authoring/fit/bdh_build.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <string>
#include <vector>

#include "standee/authoring/reports/interpolation_report.h"

namespace {

using namespace standee;
using namespace standee::authoring;
using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;

Eigen::MatrixX2d mapped(const TriMesh2& mesh, const std::function<Complex(Complex)>& f) {
  Eigen::MatrixX2d out(mesh.vertexCount(), 2);
  for (int v = 0; v < mesh.vertexCount(); ++v) {
    const Complex w = f(Complex(mesh.vertices(v, 0), mesh.vertices(v, 1)));
    out.row(v) << w.real(), w.imag();
  }
  return out;
}

TriMesh2 blob(int vertices = 900) { return makeShapePair("blob-stretch", vertices).a; }

struct AffineCase {
  const char* name;
  Complex alpha, beta, shift;  // f = alpha z + beta conj(z) + shift
};

TEST(FitKeyframe, AffineMapsAreRecoveredWithExactBounds) {
  const TriMesh2 mesh = blob();
  const AffineCase cases[] = {
      {"identity", 1.0, 0.0, 0.0}, {"rotation", std::exp(Complex(0, 0.7)), 0.0, Complex(3, -1)},
      {"scaling", 2.0, 0.0, 0.0},  {"affine", Complex(1.1, 0.2), Complex(0.2, -0.15), Complex(-2, 5)},
      {"k = 0.5", 1.0, 0.5, 0.0},
  };
  for (const auto& c : cases) {
    const Eigen::MatrixX2d target =
        mapped(mesh, [&](Complex z) { return c.alpha * z + c.beta * std::conj(z) + c.shift; });
    auto fit = fitKeyframe(mesh, target, {}, "B.obj");
    ASSERT_TRUE(fit.ok()) << c.name << ": " << fit.error().message();
    const double a = std::abs(c.alpha), b = std::abs(c.beta);
    const MapCertificate& cert = fit->keyframe.certificate;
    EXPECT_TRUE(cert.ok) << c.name;
    EXPECT_EQ(cert.winding, 0) << c.name;
    EXPECT_LT(fit->keyframe.residual.max, 1e-9) << c.name;
    EXPECT_NEAR(cert.boundary.maxK, b / a, 1e-7) << c.name;
    EXPECT_NEAR(cert.boundary.maxSigma1, a + b, 1e-7) << c.name;
    EXPECT_NEAR(cert.boundary.minSigma2, a - b, 1e-7) << c.name;
    EXPECT_LT(fit->partitionOfUnityError, 1e-9) << c.name;  // sum C_j = 1 at every vertex
  }
}

TEST(FitKeyframe, ANonInjectiveTargetIsRefusedWithItsLocation) {
  const TriMesh2 mesh = blob();
  // A mirror image: every triangle reversed, f_z = 0.
  const Eigen::MatrixX2d mirror = mapped(mesh, [](Complex z) { return std::conj(z); });
  auto fit = fitKeyframe(mesh, mirror, {}, "B.obj");
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.error().file, "B.obj");
  EXPECT_NE(fit.error().where.find("boundary near"), std::string::npos) << fit.error().message();
  EXPECT_NE(fit.error().what.find("not locally injective"), std::string::npos) << fit.error().message();
  // A crease: the right half folded back over the left one.
  const Eigen::MatrixX2d crease = mapped(mesh, [](Complex z) { return Complex(-std::abs(z.real()), z.imag()); });
  auto folded = buildBdhTransition(mesh, mesh.vertices, crease, {}, "A.obj", "B.obj");
  ASSERT_FALSE(folded.ok());
  EXPECT_EQ(folded.error().file, "B.obj");
  EXPECT_NE(folded.error().what.find("not locally injective"), std::string::npos) << folded.error().message();
  // The line-search repair was tried and says how far it got (too far from the crease to count).
  EXPECT_NE(folded.error().what.find("line search"), std::string::npos) << folded.error().message();
}

// z + c z^2 (turned) has f_z = 0 at x0 = 1.09, just inside the blob's outline (radius 1.1 there):
// the target folds there, and so does its harmonic fit. No regularisation retries, which would
// smooth the fold away at a residual of ~8 % of the shape size.
Eigen::MatrixX2d foldNearTheOutline(const TriMesh2& mesh) {
  const double c = -0.5 / 1.09;
  return mapped(mesh, [&](Complex z) { return std::exp(Complex(0.0, 0.5)) * (z + c * z * z); });
}

TEST(FitKeyframe, AFoldIsRepairedByTheLineSearchFromTheBestSimilarity) {
  const TriMesh2 mesh = blob();
  const Eigen::MatrixX2d target = foldNearTheOutline(mesh);
  ASSERT_GT(triangleDistortion(mesh, target).flipped, 0);
  BdhBuildParams params;
  params.regularizationRetries = 0;
  params.repairByLineSearch = false;
  auto direct = fitKeyframe(mesh, target, params, "B.obj");
  ASSERT_FALSE(direct.ok());
  EXPECT_NE(direct.error().what.find("zero(s) inside"), std::string::npos) << direct.error().message();
  EXPECT_NE(direct.error().where.find("boundary near"), std::string::npos) << direct.error().message();

  params.repairByLineSearch = true;
  auto repaired = fitKeyframe(mesh, target, params, "B.obj");
  ASSERT_TRUE(repaired.ok()) << repaired.error().message();
  const KeyframeReport& k = repaired->keyframe;
  EXPECT_TRUE(k.repaired);
  EXPECT_GT(k.repairBlend, 0.8);
  EXPECT_LT(k.repairBlend, 1.0);
  EXPECT_TRUE(k.certificate.ok) << k.certificate.problem;
  EXPECT_EQ(k.certificate.winding, 0);
  EXPECT_GT(k.certificate.boundary.minSigma2, 0.0);
  EXPECT_GT(k.certificate.interior.minSigma2, 0.0);
  EXPECT_EQ(k.certificate.mesh.flipped, 0);
  // An approximation: bounded, but it does not reach the target.
  EXPECT_LE(k.residual.max, params.repairMaxResidual);
  EXPECT_GT(k.residual.max, 1e-3);

  // With a tighter residual limit the repair is refused, and the error says what it reached.
  params.repairMaxResidual = 1e-3;
  auto refused = fitKeyframe(mesh, target, params, "B.obj");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().what.find("line search"), std::string::npos) << refused.error().message();
  EXPECT_NE(refused.error().what.find("limit 0.001"), std::string::npos) << refused.error().message();
}

// The repaired keyframe drives a whole transition: reported as repaired with its residual, and the
// frames stay fold-free and within the certified bounds.
TEST(BdhBuild, ARepairedKeyframeIsReportedAndInterpolatesWithoutFolds) {
  const TriMesh2 mesh = blob();
  const Eigen::MatrixX2d target = foldNearTheOutline(mesh);
  for (auto method : {InterpolationMethod::kBdhEta, InterpolationMethod::kBdhMetric}) {
    InterpolationParams params;
    params.bdh.regularizationRetries = 0;
    auto built = makeInterpolator(mesh, target, method, params);
    ASSERT_TRUE(built.ok()) << built.error().message();
    ASSERT_TRUE(built->bdh.has_value());
    EXPECT_FALSE(built->bdh->keyframes[0].repaired);
    EXPECT_TRUE(built->bdh->keyframes[1].repaired);
    EXPECT_LT(built->bdh->keyframes[1].repairBlend, 1.0);
    auto& bdh = dynamic_cast<BdhInterpolator&>(*built->interpolator);
    Eigen::MatrixX2d p(mesh.vertexCount(), 2);
    for (int i = 0; i <= 20; ++i) {
      bdh.evaluate(i / 20.0, p);
      EXPECT_EQ(triangleDistortion(mesh, p).flipped, 0) << methodName(method) << " t=" << i / 20.0;
      EXPECT_GE(bdh.lastFieldStats().samples.minSigma2, bdh.transition().boundSigma2 - 1e-9);
    }
    // t = 1 is the repaired map, off the target by its reported residual.
    const double size = boundingBoxDiagonal(mesh.vertices);
    EXPECT_NEAR(maxVertexDistance(p, target) / size, built->bdh->keyframes[1].residual.max, 1e-6);
  }
}

// The fit of a harmonic target respects the input's envelope: on the bent bar the first certified
// setting (48 cage vertices at 0.5 % offset, edges ~9 offsets long) overshoots the input's sigma1 by
// > 2 % at the corners; the envelope search finds a setting within envelopeTolerance.
TEST(BdhBuild, TheEnvelopeSearchKeepsAHarmonicFitWithinTheInputEnvelope) {
  const ShapePair pair = makeShapePair("bent-bar", 3000);
  BdhBuildParams params;
  params.variant = BdhVariant::kNu;
  params.envelopeTolerance = -1.0;  // first certified setting
  auto first = buildBdhTransition(pair.a, pair.a.vertices, pair.b, params);
  ASSERT_TRUE(first.ok()) << first.error().message();
  EXPECT_GT(first->report.keyframes[1].envelopeExcess, 0.02);
  params.envelopeTolerance = BdhBuildParams{}.envelopeTolerance;
  auto searched = buildBdhTransition(pair.a, pair.a.vertices, pair.b, params);
  ASSERT_TRUE(searched.ok()) << searched.error().message();
  const BdhBuildReport& r = searched->report;
  EXPECT_LE(r.keyframes[1].envelopeExcess, params.envelopeTolerance);
  EXPECT_LE(r.keyframes[1].certificate.mesh.maxSigma1, (1.0 + params.envelopeTolerance) * r.inputEnvelope.maxSigma1);
  EXPECT_GE(r.keyframes[1].certificate.mesh.minSigma2, (1.0 - params.envelopeTolerance) * r.inputEnvelope.minSigma2);
  EXPECT_LE(r.keyframes[1].residual.max, first->report.keyframes[1].residual.max);
  EXPECT_FALSE(r.keyframes[1].repaired);
}

class BdhVariants : public ::testing::TestWithParam<InterpolationMethod> {};

TEST_P(BdhVariants, EndpointsReproduceTheKeyframes) {
  const ShapePair pair = makeShapePair("blob-stretch", 1200);
  auto built = makeInterpolator(pair.a, pair.b, GetParam(), {});
  ASSERT_TRUE(built.ok()) << built.error().message();
  ASSERT_TRUE(built->bdh.has_value());
  Eigen::MatrixX2d p(pair.a.vertexCount(), 2);
  const double size = boundingBoxDiagonal(pair.a.vertices);
  built->interpolator->evaluate(0.0, p);
  EXPECT_LT(maxVertexDistance(p, pair.a.vertices), 1e-9 * size);
  built->interpolator->evaluate(1.0, p);
  // t = 1 is the certified fit of B: equal to B up to the fit residual.
  EXPECT_LE(maxVertexDistance(p, pair.b), built->bdh->keyframes[1].residual.max * size * (1 + 1e-6) + 1e-12);
  EXPECT_LT(built->bdh->keyframes[1].residual.max, 1e-3);
  const auto& bdh = dynamic_cast<const BdhInterpolator&>(*built->interpolator);
  EXPECT_LT(maxVertexDistance(p, fromComplex(bdh.transition().keyframe1)), 1e-9 * size);
  EXPECT_LT(bdh.rawEndpointError(), 1e-3 * size);  // the integration alone is already close
}

// bdh.md §4.3: analytic bounds on the samples at every t, 0 flipped triangles, for every pair.
TEST_P(BdhVariants, BoundsHoldAtEverySampledTimeOnTheTestPairs) {
  const InterpolationMethod method = GetParam();
  for (const std::string& name : shapePairNames()) {
    const ShapePair pair = makeShapePair(name, 1500);
    auto built = makeInterpolator(pair.a, pair.b, method, {});
    ASSERT_TRUE(built.ok()) << name << ": " << built.error().message();
    auto& bdh = dynamic_cast<BdhInterpolator&>(*built->interpolator);
    const BdhTransition& t = bdh.transition();
    Eigen::MatrixX2d p(pair.a.vertexCount(), 2);
    for (int i = 0; i <= 20; ++i) {
      bdh.evaluate(i / 20.0, p);
      const BdhFieldStats f = bdh.lastFieldStats();
      const double tol = 1e-9;
      EXPECT_LE(f.samples.maxK, t.boundK + tol) << name << " t=" << i / 20.0;
      EXPECT_GE(f.samples.minSigma2, t.boundSigma2 - tol) << name << " t=" << i / 20.0;
      if (method != InterpolationMethod::kBdhNu) {  // nu does not bound sigma1 (bdh.md §3.2)
        EXPECT_LE(f.samples.maxSigma1, t.boundSigma1 + tol) << name << " t=" << i / 20.0;
      }
      EXPECT_GT(f.vertices.minSigma2, 0.0) << name;
      EXPECT_EQ(triangleDistortion(pair.a, p).flipped, 0) << name << " t=" << i / 20.0;
    }
  }
}

// The field derivatives of the Hermite rule match the fields: along interior edges the increment of
// l (and of the second quantity) is the trapezoid integral of its derivative, up to O(h^3).
TEST_P(BdhVariants, FieldDerivativesMatchFiniteDifferences) {
  const ShapePair pair = makeShapePair("blob-stretch", 1500);
  BdhBuildParams params;
  params.variant = GetParam() == InterpolationMethod::kBdhNu    ? BdhVariant::kNu
                   : GetParam() == InterpolationMethod::kBdhEta ? BdhVariant::kEta
                                                                : BdhVariant::kMetric;
  auto built = buildBdhTransition(pair.a, pair.a.vertices, pair.b, params);
  ASSERT_TRUE(built.ok()) << built.error().message();
  const BdhTransition& t = built->transition;
  const bool metric = params.variant == BdhVariant::kMetric;
  ASSERT_EQ(t.dsecond0.size(), t.vertexCount);
  ASSERT_EQ(metric ? t.dlogNodes.rows() : t.dlog0.size(), t.vertexCount);
  std::vector<bool> outline(static_cast<std::size_t>(t.vertexCount), false);
  for (int v : boundaryLoop(pair.a.triangles, t.vertexCount)) outline[static_cast<std::size_t>(v)] = true;
  // (values, derivatives) pairs: logs at both ends (metric: end nodes; and the middle node, which
  // the degree-8 and degree-2 grids share) and the second quantity.
  std::vector<std::pair<Eigen::VectorXcd, Eigen::VectorXcd>> fields;
  if (metric) {
    ASSERT_EQ(t.degree % 2, 0);
    fields.push_back({t.logNodes.col(0), t.dlogNodes.col(0)});
    fields.push_back({t.logNodes.col(t.degree / 2), t.dlogNodes.col(1)});
    fields.push_back({t.logNodes.col(t.logNodes.cols() - 1), t.dlogNodes.col(t.dlogNodes.cols() - 1)});
  } else {
    fields.push_back({t.log0, t.dlog0});
    fields.push_back({t.log1, t.dlog1});
  }
  fields.push_back({t.second1, t.dsecond1});
  for (const auto& [value, derivative] : fields) {
    std::vector<double> residual, increment;
    for (Eigen::Index e = 0; e < t.edges.rows(); ++e) {
      const int s = t.edges(e, 0), d = t.edges(e, 1);
      if (outline[static_cast<std::size_t>(s)] || outline[static_cast<std::size_t>(d)]) continue;
      const Complex change = value[d] - value[s];
      residual.push_back(std::abs(change - 0.5 * t.edgeDelta[e] * (derivative[s] + derivative[d])));
      increment.push_back(std::abs(change));
    }
    ASSERT_FALSE(residual.empty());
    std::sort(residual.begin(), residual.end());
    std::sort(increment.begin(), increment.end());
    // A wrong derivative leaves residuals as large as the increments themselves. (Keyframe 0 is
    // the identity: its log is constant, increments and residuals vanish.)
    EXPECT_LE(residual[residual.size() / 2], 1e-3 * increment[increment.size() / 2] + 1e-12);
    EXPECT_GT(increment.back(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(All, BdhVariants,
                         ::testing::Values(InterpolationMethod::kBdhNu, InterpolationMethod::kBdhEta,
                                           InterpolationMethod::kBdhMetric),
                         [](const auto& param) {
                           std::string n(methodName(param.param));
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

// Reference positions of the nu variant at time t, up to translation: the blended fields evaluated
// exactly (Cauchy coordinates of the keyframe maps) at 5 Gauss-Legendre points on every edge of a
// BFS tree from vertex 0, integrated along it. Working frame (the test pairs are CCW).
Eigen::VectorXcd referenceNuPositions(const TriMesh2& mesh, const BdhTransition& t, const BdhBuildReport& report,
                                      double time) {
  constexpr double kNode[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  constexpr double kWeight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                 0.2369268850561891};
  const int nv = mesh.vertexCount();
  const Eigen::VectorXcd x = toComplex(mesh.vertices);
  std::vector<std::vector<int>> adjacent(static_cast<std::size_t>(nv));
  for (Eigen::Index e = 0; e < t.edges.rows(); ++e) {
    adjacent[static_cast<std::size_t>(t.edges(e, 0))].push_back(t.edges(e, 1));
    adjacent[static_cast<std::size_t>(t.edges(e, 1))].push_back(t.edges(e, 0));
  }
  std::vector<int> parent(static_cast<std::size_t>(nv), -1), order{0};
  parent[0] = 0;
  for (std::size_t head = 0; head < order.size(); ++head) {
    for (int u : adjacent[static_cast<std::size_t>(order[head])]) {
      if (parent[static_cast<std::size_t>(u)] >= 0) continue;
      parent[static_cast<std::size_t>(u)] = order[head];
      order.push_back(u);
    }
  }
  Eigen::VectorXcd points(5 * (nv - 1));
  for (int i = 1; i < nv; ++i) {
    const int v = order[static_cast<std::size_t>(i)], u = parent[static_cast<std::size_t>(v)];
    for (int g = 0; g < 5; ++g) points[5 * (i - 1) + g] = 0.5 * (x[u] + x[v]) + 0.5 * kNode[g] * (x[v] - x[u]);
  }
  const Eigen::MatrixXcd d = cauchyCoordinates(report.cage, points, kCauchyD).d;
  const HarmonicMap& m0 = report.keyframes[0].map;
  const HarmonicMap& m1 = report.keyframes[1].map;
  const Eigen::VectorXcd a0 = d * m0.phi, b0 = d * m0.psi, a1 = d * m1.phi, b1 = d * m1.psi;
  Eigen::VectorXcd p = Eigen::VectorXcd::Zero(nv);
  for (int i = 1; i < nv; ++i) {
    const int v = order[static_cast<std::size_t>(i)], u = parent[static_cast<std::size_t>(v)];
    Complex integralA(0.0, 0.0), integralB(0.0, 0.0);
    for (int g = 0; g < 5; ++g) {
      const Eigen::Index k = 5 * (i - 1) + g;
      // Continuous logs from the edge's start vertex.
      const Complex l0 = t.log0[u] + std::log(a0[k] / std::exp(t.log0[u]));
      const Complex l1 = t.log1[u] + std::log(a1[k] / std::exp(t.log1[u]));
      const Complex a = std::exp((1.0 - time) * l0 + time * l1);
      integralA += kWeight[g] * a;
      integralB += kWeight[g] * ((1.0 - time) * b0[k] / a0[k] + time * b1[k] / a1[k]) * a;
    }
    const Complex dz = x[v] - x[u];
    p[v] = p[u] + 0.5 * dz * integralA + std::conj(0.5 * dz * integralB);
  }
  return p;
}

// Largest distance between two position sets after removing their weighted mean offset.
double distanceUpToTranslation(const Eigen::VectorXcd& p, const Eigen::VectorXcd& q, const Eigen::VectorXd& weight) {
  const Complex shift = weight.cast<Complex>().dot(q - p);
  return (p.array() + shift - q.array()).abs().maxCoeff();
}

// The tree integration (Hermite rule) against edge least squares, both against the reference: it
// must be the more accurate one, in the middle of the transition and at the endpoints before
// calibration.
TEST(BdhIntegration, TreeIsMoreAccurateThanLeastSquares) {
  for (const char* name : {"bent-bar", "snake-curl"}) {
    const ShapePair pair = makeShapePair(name, 3000);
    const double size = boundingBoxDiagonal(pair.a.vertices);
    BdhBuildParams params;
    params.variant = BdhVariant::kNu;
    params.reproduceInputsBelow = 0.0;  // the reference integrates the fits' fields, endpoints included
    auto built = buildBdhTransition(pair.a, pair.a.vertices, pair.b, params);
    ASSERT_TRUE(built.ok()) << built.error().message();
    ASSERT_FALSE(built->transition.mirrorY);
    BdhTransition leastSquares = built->transition;
    leastSquares.integration = BdhIntegration::kLeastSquares;
    BdhInterpolator tree(built->transition), lsq(leastSquares);
    ASSERT_EQ(tree.integration(), BdhIntegration::kTree);
    ASSERT_EQ(lsq.integration(), BdhIntegration::kLeastSquares);
    EXPECT_LT(tree.rawEndpointError(), 0.5 * lsq.rawEndpointError()) << name;
    const Eigen::VectorXcd reference = referenceNuPositions(pair.a, built->transition, built->report, 0.5);
    Eigen::MatrixX2d p(pair.a.vertexCount(), 2);
    tree.evaluate(0.5, p);
    const double treeError = distanceUpToTranslation(toComplex(p), reference, built->transition.vertexWeight);
    lsq.evaluate(0.5, p);
    const double lsqError = distanceUpToTranslation(toComplex(p), reference, built->transition.vertexWeight);
    EXPECT_LT(treeError, 0.5 * lsqError) << name;
    EXPECT_LT(treeError, 1e-5 * size) << name;
  }
}

// Both integrations blend the same fields: a = exp(l) propagated along the tree matches the exact
// exponential, and the analytic statistics agree.
TEST(BdhIntegration, TreeAndLeastSquaresSeeTheSameFields) {
  const ShapePair pair = makeShapePair("star-twist", 1200);
  auto built = buildBdhTransition(pair.a, pair.a.vertices, pair.b, {});
  ASSERT_TRUE(built.ok()) << built.error().message();
  BdhTransition leastSquares = built->transition;
  leastSquares.integration = BdhIntegration::kLeastSquares;
  BdhInterpolator tree(built->transition), lsq(leastSquares);
  Eigen::MatrixX2d p(pair.a.vertexCount(), 2), q(pair.a.vertexCount(), 2);
  for (double t : {0.0, 0.3, 0.77, 1.0}) {
    tree.evaluate(t, p);
    lsq.evaluate(t, q);
    const Eigen::VectorXcd& a = lsq.lastFz();
    EXPECT_LT(((tree.lastFz() - a).array().abs() / a.array().abs()).maxCoeff(), 1e-11) << t;
    EXPECT_LT((tree.lastB() - lsq.lastB()).array().abs().maxCoeff(), 1e-11 * a.array().abs().maxCoeff()) << t;
    const BdhFieldStats ft = tree.lastFieldStats(), fl = lsq.lastFieldStats();
    EXPECT_NEAR(ft.vertices.maxK, fl.vertices.maxK, 1e-10) << t;
    EXPECT_NEAR(ft.vertices.minSigma2, fl.vertices.minSigma2, 1e-10) << t;
    EXPECT_EQ(ft.rho, fl.rho) << t;
    // Both reproduce the endpoints exactly.
    if (t == 0.0 || t == 1.0) {
      EXPECT_LT(maxVertexDistance(p, q), 1e-9 * boundingBoxDiagonal(pair.a.vertices)) << t;
    }
  }
}

// Least squares on request, and for transitions without field derivatives (stored before they
// existed, or built for least squares): the build then skips them.
TEST(BdhIntegration, LeastSquaresOnRequestAndWithoutDerivatives) {
  const ShapePair pair = makeShapePair("blob-stretch", 900);
  const double size = boundingBoxDiagonal(pair.a.vertices);
  for (auto variant : {BdhVariant::kNu, BdhVariant::kMetric}) {
    BdhBuildParams params;
    params.variant = variant;
    params.integration = BdhIntegration::kLeastSquares;
    auto built = buildBdhTransition(pair.a, pair.a.vertices, pair.b, params);
    ASSERT_TRUE(built.ok()) << built.error().message();
    EXPECT_EQ(built->transition.dsecond0.size(), 0);
    EXPECT_EQ(built->transition.dlog0.size() + built->transition.dlogNodes.size(), 0);
    BdhInterpolator lsq(built->transition);
    EXPECT_EQ(lsq.integration(), BdhIntegration::kLeastSquares);
    // A tree transition with its derivatives dropped falls back to least squares.
    params.integration = BdhIntegration::kTree;
    auto tree = buildBdhTransition(pair.a, pair.a.vertices, pair.b, params);
    ASSERT_TRUE(tree.ok()) << tree.error().message();
    BdhTransition stripped = tree->transition;
    stripped.dlog0.resize(0);
    stripped.dlog1.resize(0);
    stripped.dsecond0.resize(0);
    stripped.dsecond1.resize(0);
    stripped.dlogNodes.resize(0, 0);
    BdhInterpolator fallback(stripped);
    EXPECT_EQ(fallback.integration(), BdhIntegration::kLeastSquares);
    Eigen::MatrixX2d p(pair.a.vertexCount(), 2), q(pair.a.vertexCount(), 2);
    for (double t : {0.0, 0.5, 1.0}) {
      lsq.evaluate(t, p);
      fallback.evaluate(t, q);
      EXPECT_LT(maxVertexDistance(p, q), 1e-12 * size) << t;
    }
    fallback.evaluate(1.0, q);
    EXPECT_LT(maxVertexDistance(q, fromComplex(tree->transition.keyframe1)), 1e-9 * size);
  }
}

// Rotation of a triangle of the frame (arg f_z of its affine map).
double frameRotation(const TriMesh2& mesh, const Eigen::MatrixX2d& p, int f = 0) {
  auto z = [](const Eigen::MatrixX2d& m, int v) { return Complex(m(v, 0), m(v, 1)); };
  const int a = mesh.triangles(f, 0), b = mesh.triangles(f, 1), c = mesh.triangles(f, 2);
  return std::arg(
      triangleJacobian(z(mesh.vertices, a), z(mesh.vertices, b), z(mesh.vertices, c), z(p, a), z(p, b), z(p, c)).fz);
}

// Centroid with the lumped source-area weights the interpolators use.
Eigen::RowVector2d areaCentroid(const TriMesh2& mesh, const Eigen::MatrixX2d& p) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(mesh.vertexCount());
  for (int f = 0; f < mesh.triangleCount(); ++f) {
    const double a = std::abs(signedTriangleArea(mesh.vertices, mesh.triangles, f)) / 3.0;
    for (int k = 0; k < 3; ++k) w[mesh.triangles(f, k)] += a;
  }
  return (w.transpose() * p) / w.sum();
}

TEST(BdhPose, RotationFollowsTheChosenBranchAndTranslationIsInterpolated) {
  const TriMesh2 mesh = blob(700);
  const double theta = 0.9 * kPi;
  const Complex shift(10.0, 5.0);
  const Eigen::MatrixX2d target = mapped(mesh, [&](Complex z) { return std::exp(Complex(0, theta)) * z + shift; });
  for (auto method : {InterpolationMethod::kBdhNu, InterpolationMethod::kBdhMetric}) {
    for (int extra : {0, 1}) {
      InterpolationParams params;
      params.bdh.extraTurns = extra;
      auto built = makeInterpolator(mesh, target, method, params);
      ASSERT_TRUE(built.ok()) << built.error().message();
      Eigen::MatrixX2d p(mesh.vertexCount(), 2);
      built->interpolator->evaluate(0.5, p);
      // Default: the short way (+0.45 pi); one extra turn: the long way (0.45 pi - pi).
      const double expected = extra == 0 ? 0.5 * theta : 0.5 * theta - kPi;
      EXPECT_NEAR(frameRotation(mesh, p), expected, 1e-6) << methodName(method) << " extra " << extra;
      // Pure rotation: the mid frame is rigid.
      EXPECT_LT(triangleDistortion(mesh, p).maxK, 1e-6);
      // The area-weighted centroid moves linearly between the keyframes' centroids.
      const Eigen::RowVector2d mid = areaCentroid(mesh, p);
      const Eigen::RowVector2d expectedMid = 0.5 * (areaCentroid(mesh, mesh.vertices) + areaCentroid(mesh, target));
      EXPECT_LT((mid - expectedMid).norm(), 1e-6 * boundingBoxDiagonal(mesh.vertices));
    }
  }
}

// Regression: on this pair (keyframe 1 nearly degenerate, min sigma2 0.015) the metric variant
// turned a full extra circle. Each metric node's harmonic conjugate has a free imaginary constant
// (the fit's null space), which was left to the solver's minimum-norm choice; the end-node
// correction then ramped the difference between that choice and the keyframe log linearly over the
// whole interval. The rotation path must follow the same branch as eta: no step turns by more than
// 30 degrees and the total rotation matches eta's.
TEST(BdhPose, MetricRotationPathMatchesEtaOnANearlyDegeneratePair) {
  const std::string dir = std::string(STANDEE_TEST_DATA_DIR) + "/bdh/";
  auto a = readObj(dir + "lower_arm_spin_a.obj");
  auto b = readObj(dir + "lower_arm_spin_b.obj");
  ASSERT_TRUE(a.ok()) << a.error().message();
  ASSERT_TRUE(b.ok()) << b.error().message();
  // Unwrapped angle of the chord from the first to the last vertex at t = k / steps, in degrees.
  auto chordAngles = [&](InterpolationMethod method) {
    std::vector<double> angles;
    auto built = makeInterpolator(*a, b->vertices, method, {});
    EXPECT_TRUE(built.ok()) << built.error().message();
    if (!built.ok()) return angles;
    constexpr int kSteps = 16;
    const int last = a->vertexCount() - 1;
    Eigen::MatrixX2d p(a->vertexCount(), 2);
    Complex previous(1.0, 0.0);
    double angle = 0.0;
    for (int k = 0; k <= kSteps; ++k) {
      built->interpolator->evaluate(static_cast<double>(k) / kSteps, p);
      const Complex chord(p(last, 0) - p(0, 0), p(last, 1) - p(0, 1));
      angle = k == 0 ? std::arg(chord) : angle + std::arg(chord / previous);
      previous = chord;
      angles.push_back(angle * 180.0 / kPi);
    }
    return angles;
  };
  const std::vector<double> eta = chordAngles(InterpolationMethod::kBdhEta);
  const std::vector<double> metric = chordAngles(InterpolationMethod::kBdhMetric);
  ASSERT_EQ(eta.size(), 17u);
  ASSERT_EQ(metric.size(), 17u);
  for (std::size_t k = 1; k < metric.size(); ++k) {
    EXPECT_LT(std::abs(metric[k] - metric[k - 1]), 30.0) << "step " << k;
    EXPECT_LT(std::abs(eta[k] - eta[k - 1]), 30.0) << "step " << k;
  }
  EXPECT_NEAR(metric.back() - metric.front(), eta.back() - eta.front(), 3.0);
}

TEST(BdhBuild, HandlesNegativelyOrientedDomains) {
  ShapePair pair = makeShapePair("bent-bar", 800);
  pair.a.vertices.col(1) *= -1.0;  // y-down art: every triangle negative
  pair.b.col(1) *= -1.0;
  auto built = makeInterpolator(pair.a, pair.b, InterpolationMethod::kBdhMetric, {});
  ASSERT_TRUE(built.ok()) << built.error().message();
  Eigen::MatrixX2d p(pair.a.vertexCount(), 2);
  const double size = boundingBoxDiagonal(pair.a.vertices);
  built->interpolator->evaluate(1.0, p);
  EXPECT_LT(maxVertexDistance(p, pair.b), 2e-3 * size);
  built->interpolator->evaluate(0.5, p);
  EXPECT_EQ(triangleDistortion(pair.a, p).flipped, 0);
}

TEST(Baselines, EndpointsAreTheInputs) {
  const ShapePair pair = makeShapePair("snake-curl", 800);
  for (auto method : {InterpolationMethod::kLinear, InterpolationMethod::kArap}) {
    auto built = makeInterpolator(pair.a, pair.b, method, {});
    ASSERT_TRUE(built.ok()) << built.error().message();
    Eigen::MatrixX2d p(pair.a.vertexCount(), 2);
    built->interpolator->evaluate(0.0, p);
    EXPECT_LT(maxVertexDistance(p, pair.a.vertices), 1e-9);
    built->interpolator->evaluate(1.0, p);
    EXPECT_LT(maxVertexDistance(p, pair.b), 1e-9);
  }
}

// Large rotations: the star's twisted arm turns by 1.1 pi. ARAP with principal per-triangle angles
// (Alexa 2000 as written) folds; ARAP with consistent angles and BDH do not.
TEST(Baselines, PrincipalAngleArapFoldsWhereBdhDoesNot) {
  const ShapePair pair = makeShapePair("star-twist", 1500);
  auto count = [&](InterpolationMethod method, const InterpolationParams& params) {
    auto report = runInterpolationSequence(pair.a, pair.b, method, params, 20);
    EXPECT_TRUE(report.ok()) << report.error().message();
    return report.ok() ? report->overall.flipped : -1;
  };
  InterpolationParams naive;
  naive.arap.consistentAngles = false;
  EXPECT_GT(count(InterpolationMethod::kArap, naive), 0);
  EXPECT_EQ(count(InterpolationMethod::kArap, {}), 0);
  EXPECT_EQ(count(InterpolationMethod::kBdhMetric, {}), 0);
  EXPECT_GT(count(InterpolationMethod::kLinear, {}), 0);
}

TEST(MakeInterpolator, RejectsMismatchedMeshes) {
  const ShapePair pair = makeShapePair("bent-bar", 400);
  Eigen::MatrixX2d wrong = pair.b.topRows(pair.b.rows() - 1);
  auto built = makeInterpolator(pair.a, wrong, InterpolationMethod::kBdhMetric, {}, "A.obj", "B.obj");
  ASSERT_FALSE(built.ok());
  EXPECT_EQ(built.error().file, "B.obj");
}

// The animal look-alikes of the BDH examples (interpolation_report.h): the elephant's gaps between
// its legs and between tail and rump are under twice the cage offset, so a uniform offset cage is
// refused; the feature-bounded one builds. Every variant then holds the bounds of issue #17 item 5
// against the input keyframes at every step: 0 flips, max k <= 1.01 max k + 0.005, min sigma2 >=
// 0.99 min sigma2, t = 1 within 1e-3 of B's size. That needs the endpoints calibrated to the inputs
// when the fits are close (BdhBuildParams::reproduceInputsBelow; the fits alone leave the envelope
// by their residual).
TEST(BdhAnimals, NarrowGapsBuildAndEveryVariantStaysInTheInputsBounds) {
  for (const std::string& name : animalPairNames()) {
    const ShapePair pair = makeShapePair(name, 1000);
    for (const InterpolationMethod method :
         {InterpolationMethod::kBdhMetric, InterpolationMethod::kBdhEta, InterpolationMethod::kBdhNu}) {
      auto report = runInterpolationSequence(pair.a, pair.b, method, {}, 10);
      ASSERT_TRUE(report.ok()) << name << ": " << report.error().message();
      const DistortionStats& inputs = report->inputEnvelope;
      const DistortionStats& frames = report->overall;
      const std::string what = name + " " + std::string(methodName(method));
      EXPECT_EQ(frames.flipped, 0) << what;
      EXPECT_LE(frames.maxK, 1.01 * inputs.maxK + 0.005) << what;
      EXPECT_GE(frames.minSigma2, 0.99 * inputs.minSigma2) << what;
      EXPECT_LE(report->endpointError1, 1e-3) << what;
    }
  }
}

// The metric variant's harmonic extension of log|f_z| in the elephant's narrow gaps, where the
// cage comes close: with samples spaced by arc length only it overshoots (k 0.35 against the
// endpoints' 0.08); spaced by the local offset (BdhBuildParams::sampleByLocalOffset) it stays
// within the envelope of its own endpoint fits.
TEST(BdhAnimals, MetricSamplesFollowTheLocalCageOffset) {
  const ShapePair pair = makeShapePair("elephant-gaps", 1500);
  InterpolationParams params;
  params.bdh.reproduceInputsBelow = 0.0;  // the fits' endpoints: the interpolation alone
  auto report = runInterpolationSequence(pair.a, pair.b, InterpolationMethod::kBdhMetric, params, 10);
  ASSERT_TRUE(report.ok()) << report.error().message();
  DistortionStats ends = report->steps.front().triangles;
  ends.merge(report->steps.back().triangles);
  EXPECT_EQ(report->overall.flipped, 0);
  EXPECT_LE(report->overallInterior.maxK, 1.01 * ends.maxK + 0.005);
  EXPECT_GE(report->overallInterior.minSigma2, 0.99 * ends.minSigma2);
}

TEST(BdhAnimals, AUniformOffsetCageIsRefusedInTheElephantsGaps) {
  const ShapePair pair = makeShapePair("elephant-gaps", 1000);
  InterpolationParams params;
  params.bdh.cage.boundByFeatureSize = false;
  auto built = makeInterpolator(pair.a, pair.b, InterpolationMethod::kBdhNu, params);
  ASSERT_FALSE(built.ok());
  EXPECT_NE(built.error().message().find("self-intersects"), std::string::npos) << built.error().message();
}

}  // namespace
