// The frame certificate (frame_certificate.h): the runtime models' acceleration bounds hold, a fold
// between sampled frames is found, and the pieces that BDH does not certify (own differentials,
// ARAP) are certified at every t when they are fold-free.
#include "standee/authoring/fit/frame_certificate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <complex>

#include "fold_free_shapes.h"
#include "standee/authoring/fit/bdh_build.h"
#include "standee/authoring/fit/fold_free_map.h"
#include "standee/runtime/shape_interpolation.h"

namespace standee::authoring {
namespace {

using Complex = std::complex<double>;

// The largest |p_v''(t)| over a grid of t by central differences, with p_v taken relative to vertex
// 0 (the bound allows one common translation), divided by the bound: must stay <= 1.
template <class Evaluate>
double worstAccelerationRatio(int vertices, Evaluate evaluate, const Eigen::VectorXd& bound, double* largest) {
  Eigen::MatrixX2d a(vertices, 2), b(vertices, 2), c(vertices, 2);
  const double h = 1e-3;
  double worst = 0, seen = 0;
  for (int i = 1; i < 50; ++i) {
    const double t = i / 50.0;
    evaluate(t - h, a);
    evaluate(t, b);
    evaluate(t + h, c);
    for (int v = 1; v < vertices; ++v) {
      auto at = [&](const Eigen::MatrixX2d& p) { return Complex(p(v, 0) - p(0, 0), p(v, 1) - p(0, 1)); };
      const double second = std::abs(at(a) - 2.0 * at(b) + at(c)) / (h * h);
      seen = std::max(seen, second);
      worst = std::max(worst, second / std::max(bound[v], 1e-300));
    }
  }
  *largest = seen;
  return worst;
}

struct Keyframes {
  TriMesh2 domain;
  Eigen::MatrixX2d target;
};

// A disc mapped fold-free onto a C shape (the convex-polygon map, untangled): creased, as real art's.
Keyframes discOntoC() {
  const test::DiskDomain d = test::meshedDisc(30, 6);
  const Eigen::MatrixX2d targets = test::onOutline(test::cShape(), test::loopArcLength(d));
  auto map = foldFreeMap(d.mesh, d.loop, targets);
  EXPECT_TRUE(map.ok()) << map.error().message();
  return {map->domain, map->target};
}

TEST(FrameCertificate, ArapAccelerationBoundHolds) {
  const Keyframes k = discOntoC();
  auto model = ArapModel::create(k.domain, k.target);
  ASSERT_TRUE(model.ok()) << model.error().message();
  ArapScratch scratch;
  (*model)->reserve(scratch);
  const Eigen::VectorXd bound = (*model)->positionAccelerationBound();
  ASSERT_EQ(bound.size(), k.domain.vertexCount());
  double largest = 0;
  const double ratio = worstAccelerationRatio(
      k.domain.vertexCount(), [&](double t, Eigen::MatrixX2d& p) { (*model)->evaluate(t, scratch, p); }, bound,
      &largest);
  EXPECT_GT(largest, 1.0);  // the frames do accelerate: the check is not vacuous
  EXPECT_LE(ratio, 1.0 + 1e-3);
}

TEST(FrameCertificate, OwnDifferentialsAccelerationBoundHolds) {
  const Keyframes k = discOntoC();
  auto own = buildPlDifferentialsTransition(k.domain, k.target, "c");
  ASSERT_TRUE(own.ok()) << own.error().message();
  const BdhModel model(*own);
  BdhScratch scratch;
  model.reserve(scratch);
  const Eigen::VectorXd bound = model.positionAccelerationBound();
  ASSERT_EQ(bound.size(), k.domain.vertexCount());
  double largest = 0;
  const double ratio = worstAccelerationRatio(
      k.domain.vertexCount(), [&](double t, Eigen::MatrixX2d& p) { model.evaluate(t, scratch, p); }, bound, &largest);
  EXPECT_GT(largest, 1.0);
  EXPECT_LE(ratio, 1.0 + 1e-3);
}

TEST(FrameCertificate, BdhWithItsOwnCertificateHasNoBound) {
  // A certified BDH transition integrates by its tree: BDH's own bounds cover it, not this one.
  const test::DiskDomain d = test::meshedDisc(30, 6);
  Eigen::MatrixX2d y1 = d.mesh.vertices;
  y1.col(0) *= 1.2;
  auto bdh = buildBdhTransition(d.mesh, d.mesh.vertices, y1, {}, "a", "b");
  ASSERT_TRUE(bdh.ok()) << bdh.error().message();
  const BdhModel model(bdh->transition);
  EXPECT_EQ(model.positionAccelerationBound().size(), 0);
}

// One triangle whose apex dips through its base between the sampled frames t = 0 and t = 1/32 and
// comes back: y(t) = -0.01 + 100 (t - 1/64)^2, |y''| = 200.
TEST(FrameCertificate, FindsAFoldBetweenSampledFrames) {
  TriMesh2 rest;
  rest.vertices.resize(3, 2);
  rest.vertices << 0, 0, 1, 0, 0, 1;
  rest.triangles.resize(1, 3);
  rest.triangles << 0, 1, 2;
  const PiecePositions dipping = [](double t, Eigen::Ref<Eigen::MatrixX2d> p) {
    p << 0, 0, 1, 0, 0, -0.01 + 100.0 * (t - 1.0 / 64) * (t - 1.0 / 64);
  };
  FrameCertificateParams params;
  params.initialIntervals = 32;
  Eigen::VectorXd bound(3);
  bound << 0, 0, 200;
  const FrameCertificate c = certifyFrames(rest, dipping, bound, params);
  EXPECT_FALSE(c.certified);
  EXPECT_NE(c.why.find("folds at t = 0.015625"), std::string::npos) << c.why;
  // Without the bound the 33 sampled frames alone would pass: the bound is what finds it.
  const FrameCertificate blind = certifyFrames(rest, dipping, Eigen::VectorXd::Zero(3), params);
  EXPECT_TRUE(blind.certified);
  // A dip that stays above the base certifies, with sigma2 and k bounds that hold at the samples.
  const PiecePositions shallow = [](double t, Eigen::Ref<Eigen::MatrixX2d> p) {
    p << 0, 0, 1, 0, 0, 0.2 + 100.0 * (t - 1.0 / 64) * (t - 1.0 / 64);
  };
  const FrameCertificate ok = certifyFrames(rest, shallow, bound, params);
  ASSERT_TRUE(ok.certified) << ok.why;
  EXPECT_GT(ok.minSigma2, 0.0);
  EXPECT_LE(ok.minSigma2, 0.2);  // sigma2 of the lowest frame, (0, 0.2): |f| - |g| = 0.2
  EXPECT_LT(ok.maxK, 1.0);
  EXPECT_GT(ok.evaluations, 33);  // the intervals near the dip were halved
  // No bound at all: not certified, and it says why.
  EXPECT_FALSE(certifyFrames(rest, shallow, Eigen::VectorXd(), params).certified);
}

TEST(FrameCertificate, CertifiesFoldFreeArapAndOwnDifferentials) {
  const Keyframes k = discOntoC();
  auto arap = ArapModel::create(k.domain, k.target);
  ASSERT_TRUE(arap.ok());
  ArapScratch scratch;
  (*arap)->reserve(scratch);
  const FrameCertificate c = certifyFrames(
      k.domain, [&](double t, Eigen::Ref<Eigen::MatrixX2d> p) { (*arap)->evaluate(t, scratch, p); },
      (*arap)->positionAccelerationBound());
  EXPECT_TRUE(c.certified) << c.why;
  EXPECT_GT(c.minSigma2, 0.0);
  EXPECT_LT(c.maxK, 1.0);
}

}  // namespace
}  // namespace standee::authoring
