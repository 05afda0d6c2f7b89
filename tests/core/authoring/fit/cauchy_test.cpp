// Tests of core/authoring/src/fit/cauchy.cpp: closed-form Cauchy coordinates and the virtual cage.
#include "standee/authoring/fit/cauchy.h"

#include <gtest/gtest.h>

#include <vector>

#include <numbers>

namespace {

using namespace standee::authoring;
using Complex = std::complex<double>;

Eigen::VectorXcd ellipseCage(int n) {
  Eigen::VectorXcd v(n);
  for (int j = 0; j < n; ++j) {
    const double t = 2.0 * std::numbers::pi * j / n;
    v[j] = Complex(2.0 * std::cos(t), 1.0 * std::sin(t) + 0.2 * std::sin(3 * t));
  }
  return v;
}

Eigen::VectorXcd interiorPoints() {
  Eigen::VectorXcd p(6);
  p << Complex(0, 0), Complex(1.2, 0.3), Complex(-1.5, -0.2), Complex(0.3, 0.6), Complex(-0.4, -0.5),
      Complex(1.7, 0.05);
  return p;
}

TEST(CauchyCoordinates, ReproduceAffineFunctionsInsideACcwCage) {
  const Eigen::VectorXcd cage = ellipseCage(40);
  ASSERT_GT(polygonSignedArea(cage), 0.0);
  const Eigen::VectorXcd z = interiorPoints();
  const CauchyMatrices m = cauchyCoordinates(cage, z, kCauchyC | kCauchyD | kCauchyE);
  EXPECT_LT(cauchyPartitionOfUnityError(m.c), 1e-13);  // sum C_j = 1
  for (Eigen::Index p = 0; p < z.size(); ++p) {
    EXPECT_LT(std::abs((m.c.row(p) * cage)(0) - z[p]), 1e-12);  // sum C_j v_j = z
    EXPECT_LT(std::abs(m.d.row(p).sum()), 1e-12);               // sum D_j = 0
    EXPECT_LT(std::abs((m.d.row(p) * cage)(0) - 1.0), 1e-12);   // sum D_j v_j = 1
    EXPECT_LT(std::abs((m.e.row(p) * cage)(0)), 1e-11);         // sum E_j v_j = 0
  }
}

TEST(CauchyCoordinates, DerivativesMatchFiniteDifferences) {
  const Eigen::VectorXcd cage = ellipseCage(24);
  const Complex z(0.4, 0.2);
  const double h = 1e-5;
  Eigen::VectorXcd pts(3);
  pts << z, z + h, z - h;
  const CauchyMatrices m = cauchyCoordinates(cage, pts, kCauchyC | kCauchyD | kCauchyE);
  const Eigen::RowVectorXcd dFd = (m.c.row(1) - m.c.row(2)) / (2 * h);
  const Eigen::RowVectorXcd eFd = (m.d.row(1) - m.d.row(2)) / (2 * h);
  EXPECT_LT((dFd - m.d.row(0)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((eFd - m.e.row(0)).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(CauchyCoordinates, OrientationAndOutsideAreDetectedBySumOfC) {
  Eigen::VectorXcd cage = ellipseCage(30);
  Eigen::VectorXcd inside(1), outside(1);
  inside << Complex(0.1, 0.1);
  outside << Complex(3.0, 0.0);
  EXPECT_LT(cauchyPartitionOfUnityError(cauchyCoordinates(cage, inside, kCauchyC).c), 1e-13);
  EXPECT_NEAR(cauchyPartitionOfUnityError(cauchyCoordinates(cage, outside, kCauchyC).c), 1.0, 1e-12);
  cage.reverseInPlace();  // CW: sum C_j = -1
  EXPECT_NEAR(std::abs(cauchyCoordinates(cage, inside, kCauchyC).c.sum() + 1.0), 0.0, 1e-12);
}

TEST(VirtualCage, EnclosesTheOutlineAtTheRequestedOffset) {
  // A star-like outline, densely sampled.
  const int n = 400;
  Eigen::VectorXcd outline(n);
  for (int j = 0; j < n; ++j) {
    const double t = 2.0 * std::numbers::pi * j / n;
    outline[j] = (1.0 + 0.4 * std::cos(5 * t)) * Complex(std::cos(t), std::sin(t));
  }
  VirtualCageParams params;
  params.offsetFraction = 0.01;
  const double size = 2.8;
  auto cage = buildVirtualCage(outline, size, params);
  ASSERT_TRUE(cage.ok()) << cage.error().message();
  EXPECT_GT(polygonSignedArea(*cage), 0.0);
  EXPECT_TRUE(isSimplePolygon(*cage));
  EXPECT_GE(cage->size(), params.minVertices);
  EXPECT_LE(cage->size(), 2 * params.targetVertices);
  const CauchyMatrices m = cauchyCoordinates(*cage, outline, kCauchyC);
  EXPECT_LT(cauchyPartitionOfUnityError(m.c), 1e-9);  // every outline point strictly inside
  double nearest = 1e9;
  for (int j = 0; j < n; ++j) nearest = std::min(nearest, distanceToPolygon(*cage, outline[j]));
  EXPECT_GT(nearest, 0.2 * params.offsetFraction * size);
}

// A comb: two prongs (0.9 and 1 long) with a gap of 0.01 between them, under twice the offset (0.005 of the
// size, 0.0075). A uniform offset crosses itself in the gap; the offset bounded by the local
// feature size (real-art.md §5) gives a simple cage that follows the gap and clears the outline.
TEST(VirtualCage, ANarrowGapGetsACageBoundedByTheLocalFeatureSize) {
  const double gap = 0.01;
  const std::vector<Complex> corners = {{0.0, 0.0},
                                        {0.6, 0.0},
                                        {0.6, 0.9},
                                        {0.3 + 0.5 * gap, 0.9},
                                        {0.3 + 0.5 * gap, 0.3},
                                        {0.3 - 0.5 * gap, 0.3},
                                        {0.3 - 0.5 * gap, 1.0},
                                        {0.0, 1.0}};
  // Densely resampled, as an outline from a mesh is.
  std::vector<Complex> points;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Complex a = corners[i], b = corners[(i + 1) % corners.size()];
    const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(b - a) / 0.004)));
    for (int k = 0; k < pieces; ++k) points.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
  }
  Eigen::VectorXcd outline(static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) outline[static_cast<Eigen::Index>(i)] = points[i];
  const double size = std::abs(Complex(0.6, 1.0));
  VirtualCageParams params;
  params.offsetFraction = 0.005;
  params.boundByFeatureSize = false;
  EXPECT_FALSE(buildVirtualCage(outline, size, params).ok());
  params.boundByFeatureSize = true;
  Eigen::VectorXd offsets;
  auto cage = buildVirtualCage(outline, size, params, &offsets);
  ASSERT_TRUE(cage.ok()) << cage.error().message();
  EXPECT_GT(polygonSignedArea(*cage), 0.0);
  EXPECT_TRUE(isSimplePolygon(*cage));
  ASSERT_EQ(offsets.size(), outline.size());
  EXPECT_LE(offsets.maxCoeff(), params.offsetFraction * size * (1.0 + 1e-12));
  EXPECT_LE(offsets.minCoeff(), 0.4 * gap + 1e-12);             // narrowed in the gap ...
  EXPECT_EQ(offsets.maxCoeff(), params.offsetFraction * size);  // ... and full elsewhere
  const CauchyMatrices m = cauchyCoordinates(*cage, outline, kCauchyC);
  EXPECT_LT(cauchyPartitionOfUnityError(m.c), 1e-9);  // every outline point strictly inside
  // The cage follows the gap (no bridge): a point in the gap, halfway down, lies outside it.
  Eigen::VectorXcd inGap(1);
  inGap << Complex(0.3, 0.65);
  EXPECT_NEAR(cauchyPartitionOfUnityError(cauchyCoordinates(*cage, inGap, kCauchyC).c), 1.0, 1e-9);
  for (Eigen::Index j = 0; j < outline.size(); ++j) {
    const double local = std::min(offsets[j], offsets[(j + 1) % outline.size()]);
    EXPECT_GT(distanceToPolygon(*cage, outline[j]), 0.2 * local) << j;
  }
}

TEST(VirtualCage, OffsetMovesEveryEdgeOutward) {
  Eigen::VectorXcd square(4);
  square << Complex(0, 0), Complex(1, 0), Complex(1, 1), Complex(0, 1);
  const Eigen::VectorXcd out = offsetPolygon(square, 0.1);
  ASSERT_EQ(out.size(), 4);
  EXPECT_LT(std::abs(out[0] - Complex(-0.1, -0.1)), 1e-14);
  EXPECT_LT(std::abs(out[2] - Complex(1.1, 1.1)), 1e-14);
}

}  // namespace
