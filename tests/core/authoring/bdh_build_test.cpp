// Tests of core/authoring/src/bdh_build.cpp: keyframe fit and certification, the BDH transition
// build and the interpolator factory, run end to end through the runtime interpolators.
#include "standee/authoring/bdh_build.h"

#include <gtest/gtest.h>

#include <numbers>

#include "standee/authoring/interpolation_report.h"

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
  EXPECT_LT(bdh.rawEndpointError(), 1e-3 * size);  // edge least squares alone is already close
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

INSTANTIATE_TEST_SUITE_P(All, BdhVariants,
                         ::testing::Values(InterpolationMethod::kBdhNu, InterpolationMethod::kBdhEta,
                                           InterpolationMethod::kBdhMetric),
                         [](const auto& param) {
                           std::string n(methodName(param.param));
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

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

}  // namespace
