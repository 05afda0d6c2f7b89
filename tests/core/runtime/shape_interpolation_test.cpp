// Tests of core/runtime/src/shape_interpolation.cpp: the prefactored solver, the time grid of the
// metric variant, and that per-frame evaluation allocates nothing (a counting operator new in this
// test binary). Transitions are built with the authoring library, as an engine's tools would.
#include "standee/runtime/shape_interpolation.h"

#include <gtest/gtest.h>

#include "allocation_counter.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "standee/authoring/fit/bdh_build.h"
#include "standee/authoring/reports/interpolation_report.h"

namespace {

using namespace standee;
using Complex = std::complex<double>;

TEST(SparseSpdSolver, MatchesADenseSolve) {
  // A random sparse SPD matrix: graph Laplacian of a grid plus a diagonal shift.
  const TriMesh2 mesh = authoring::rectangleMesh(0, 0, 1, 1, 6, 5);
  const int n = mesh.vertexCount();
  const Eigen::MatrixX2i edges = uniqueEdges(mesh.triangles, n);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Identity(n, n) * 0.1;
  std::vector<SparseSpdSolver::Entry> entries;
  for (int v = 0; v < n; ++v) entries.push_back({v, v, 0.1});
  for (Eigen::Index e = 0; e < edges.rows(); ++e) {
    const int a = edges(e, 0), b = edges(e, 1);
    const double w = 1.0 + 0.1 * static_cast<double>(e % 7);
    dense(a, a) += w;
    dense(b, b) += w;
    dense(a, b) -= w;
    dense(b, a) -= w;
    entries.push_back({a, a, w});
    entries.push_back({b, b, w});
    entries.push_back({std::max(a, b), std::min(a, b), -w});
  }
  SparseSpdSolver solver;
  ASSERT_TRUE(solver.factor(n, entries));
  Eigen::VectorXcd rhs(n);
  for (int i = 0; i < n; ++i) rhs[i] = Complex(std::sin(i), std::cos(3.0 * i));
  const Eigen::VectorXcd expected = dense.cast<Complex>().ldlt().solve(rhs);
  Eigen::VectorXcd x = rhs, work(n);
  solver.solveInPlace(x.data(), work.data());
  EXPECT_LT((x - expected).cwiseAbs().maxCoeff(), 1e-10);
  // Not positive definite: refused.
  SparseSpdSolver bad;
  EXPECT_FALSE(bad.factor(2, {{0, 0, 1.0}, {1, 1, -1.0}}));
}

TEST(ChebyshevLobatto, WeightsInterpolatePolynomialsExactly) {
  for (int segments : {1, 3}) {
    for (int degree : {1, 4, 8, 16}) {
      double w[kMaxBdhNodesPerSegment];
      int first = 0;
      for (double t : {0.0, 0.13, 0.5, 0.77, 1.0}) {
        const int count = chebyshevLobattoWeights(segments, degree, t, w, first);
        ASSERT_EQ(count, degree + 1);
        double sum = 0.0, poly = 0.0;
        for (int k = 0; k < count; ++k) {
          const double tk = chebyshevLobattoNodeTime(segments, degree, first + k);
          sum += w[k];
          poly += w[k] * std::pow(tk, degree);  // a degree-p polynomial is reproduced
        }
        EXPECT_NEAR(sum, 1.0, 1e-12);
        EXPECT_NEAR(poly, std::pow(t, degree), 1e-10) << segments << " " << degree << " " << t;
      }
    }
  }
  EXPECT_DOUBLE_EQ(chebyshevLobattoNodeTime(4, 8, 0), 0.0);
  EXPECT_DOUBLE_EQ(chebyshevLobattoNodeTime(4, 8, 32), 1.0);
}

TEST(LinearInterpolator, BlendsVertices) {
  Eigen::MatrixX2d a(2, 2), b(2, 2);
  a << 0, 0, 1, 0;
  b << 2, 2, 3, 4;
  LinearInterpolator linear(a, b);
  Eigen::MatrixX2d p(2, 2);
  linear.evaluate(0.25, p);
  EXPECT_NEAR(p(1, 1), 1.0, 1e-15);
  EXPECT_NEAR(p(0, 0), 0.5, 1e-15);
}

TEST(PerFrame, EvaluateDoesNotAllocate) {
  const auto pair = authoring::makeShapePair("bent-bar", 1200);
  authoring::InterpolationParams leastSquares;
  leastSquares.bdh.integration = BdhIntegration::kLeastSquares;
  using Case = std::pair<InterpolationMethod, authoring::InterpolationParams>;
  const std::vector<Case> cases = {{InterpolationMethod::kLinear, {}},
                                   {InterpolationMethod::kArap, {}},
                                   {InterpolationMethod::kBdhNu, {}},
                                   {InterpolationMethod::kBdhEta, {}},
                                   {InterpolationMethod::kBdhMetric, {}},
                                   {InterpolationMethod::kBdhNu, leastSquares},
                                   {InterpolationMethod::kBdhMetric, leastSquares}};
  for (const auto& [method, params] : cases) {
    auto built = authoring::makeInterpolator(pair.a, pair.b, method, params);
    ASSERT_TRUE(built.ok()) << built.error().message();
    Eigen::MatrixX2d positions(pair.a.vertexCount(), 2);
    MeshInterpolator& interpolator = *built->interpolator;
    interpolator.evaluate(0.5, positions);  // warm-up (nothing should be lazily allocated anyway)
    const long long before = cli::allocationCount();
    const auto* bdh = dynamic_cast<const BdhInterpolator*>(&interpolator);
    double minSigma2 = 1.0;
    for (int i = 0; i <= 16; ++i) {
      interpolator.evaluate(i / 16.0, positions);
      // BDH's field statistics are documented as allocation-free too.
      if (bdh) minSigma2 = std::min(minSigma2, bdh->lastFieldStats().vertices.minSigma2);
    }
    const long long after = cli::allocationCount();
    EXPECT_GT(minSigma2, 0.0);
    EXPECT_EQ(after - before, 0) << methodName(method) << (bdh ? " integration " : "")
                                 << (bdh ? static_cast<int>(bdh->integration()) : 0);
    // The counter works: operator new, and outside ASan malloc and Eigen's allocations, are seen.
    auto* probe = new std::vector<int>(100);
    EXPECT_GT(cli::allocationCount(), after);
    delete probe;
    EXPECT_TRUE(cli::allocationCounterWorks());
    EXPECT_TRUE(positions.allFinite());
  }
}

}  // namespace
