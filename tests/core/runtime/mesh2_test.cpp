// Tests of core/runtime/src/mesh2.cpp: per-triangle Jacobians (bdh.md §4.3) and disk checks.
#include "standee/runtime/mesh2.h"

#include <gtest/gtest.h>

#include "standee/authoring/reports/interpolation_report.h"

namespace {

using standee::TriMesh2;
using Complex = std::complex<double>;

struct AnalyticCase {
  const char* name;
  Complex (*f)(Complex);
  Complex fz;
  Complex fzbar;
};

TEST(TriangleJacobian, MatchesAnalyticAffineMaps) {
  const AnalyticCase cases[] = {
      {"identity", [](Complex z) { return z; }, 1.0, 0.0},
      {"conj", [](Complex z) { return std::conj(z); }, 0.0, 1.0},
      {"2z+3", [](Complex z) { return 2.0 * z + 3.0; }, 2.0, 0.0},
      {"z+conj(z)/2", [](Complex z) { return z + 0.5 * std::conj(z); }, 1.0, 0.5},
      {"iz", [](Complex z) { return Complex(0, 1) * z; }, Complex(0, 1), 0.0},
  };
  const Complex x0(0.3, -0.2), x1(2.0, 0.1), x2(0.7, 1.4);
  for (const auto& c : cases) {
    for (bool reversed : {false, true}) {  // either source orientation
      const Complex a = reversed ? x1 : x0, b = reversed ? x0 : x1;
      const auto j = standee::triangleJacobian(a, b, x2, c.f(a), c.f(b), c.f(x2));
      EXPECT_NEAR(std::abs(j.fz - c.fz), 0.0, 1e-13) << c.name;
      EXPECT_NEAR(std::abs(j.fzbar - c.fzbar), 0.0, 1e-13) << c.name;
    }
  }
}

TEST(TriangleDistortion, CountsFlipsAndBounds) {
  TriMesh2 mesh = standee::authoring::rectangleMesh(0, 0, 2, 1, 4, 2);
  Eigen::MatrixX2d target = mesh.vertices;
  target.col(0) *= 2.0;  // k = 1/3, sigma1 = 2, sigma2 = 1
  auto s = standee::triangleDistortion(mesh, target);
  EXPECT_EQ(s.flipped, 0);
  EXPECT_NEAR(s.maxK, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.maxSigma1, 2.0, 1e-12);
  EXPECT_NEAR(s.minSigma2, 1.0, 1e-12);
  target.col(0) *= -1.0;  // mirror: every triangle flips
  s = standee::triangleDistortion(mesh, target);
  EXPECT_EQ(s.flipped, mesh.triangleCount());
}

TEST(CheckDiskMesh, AcceptsBothOrientationsAndRejectsBadMeshes) {
  TriMesh2 mesh = standee::authoring::rectangleMesh(0, 0, 3, 3, 3, 3);
  auto ok = standee::checkDiskMesh(mesh, "m.obj");
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(*ok, 1);
  TriMesh2 mirrored = mesh;
  mirrored.vertices.col(1) *= -1.0;
  ASSERT_TRUE(standee::checkDiskMesh(mirrored, "m.obj").ok());
  EXPECT_EQ(*standee::checkDiskMesh(mirrored, "m.obj"), -1);

  TriMesh2 inverted = mesh;
  std::swap(inverted.triangles(3, 0), inverted.triangles(3, 1));
  auto bad = standee::checkDiskMesh(inverted, "m.obj");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().file, "m.obj");
  EXPECT_NE(bad.error().what.find("inverted"), std::string::npos);

  // A hole: drop the two triangles of the centre cell (cell (1,1) = triangles 8 and 9).
  TriMesh2 holed = mesh;
  Eigen::MatrixX3i t(mesh.triangleCount() - 2, 3);
  for (int f = 0, g = 0; f < mesh.triangleCount(); ++f) {
    if (f != 8 && f != 9) t.row(g++) = mesh.triangles.row(f);
  }
  holed.triangles = t;
  auto hole = standee::checkDiskMesh(holed, "m.obj");
  ASSERT_FALSE(hole.ok());
  EXPECT_NE(hole.error().what.find("disk"), std::string::npos) << hole.error().message();
}

TEST(BoundaryLoop, RunsCounterClockwiseAroundADisk) {
  TriMesh2 mesh = standee::authoring::rectangleMesh(0, 0, 2, 1, 4, 2);
  const auto loop = standee::boundaryLoop(mesh.triangles, mesh.vertexCount());
  ASSERT_EQ(loop.size(), 12u);
  double twiceArea = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const auto a = mesh.vertices.row(loop[i]);
    const auto b = mesh.vertices.row(loop[(i + 1) % loop.size()]);
    twiceArea += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_NEAR(0.5 * twiceArea, 2.0, 1e-12);
}

}  // namespace
