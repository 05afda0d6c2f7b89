// Fold-free maps onto concave targets (issue 17 item 4, real-art.md §4.3 route A): the harmonic
// extension where it works, the convex-polygon homeomorphism and the untangler where it folds,
// the exact outline, the refined domain's contract, and clear errors for bad target outlines.
#include "standee/authoring/fit/fold_free_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "fold_free_shapes.h"
#include "standee/authoring/fit/bdh_build.h"
#include "standee/runtime/shape_interpolation.h"

namespace standee::authoring {
namespace {

using test::DiskDomain;
using test::Outline;

Eigen::MatrixX2d targetsOn(const DiskDomain& d, const Outline& outline) {
  return test::onOutline(outline, test::loopArcLength(d));
}

// Everything a caller relies on: 0 flips, loop vertices exactly at their targets, and, when
// refined, the input vertices kept at their indices and rest positions and the loop unchanged.
void expectFoldFree(const DiskDomain& d, const Eigen::MatrixX2d& targets, const FoldFreeMap& map) {
  EXPECT_EQ(triangleDistortion(map.domain, map.target).flipped, 0);
  EXPECT_EQ(map.report.flipped, 0);
  EXPECT_GT(map.report.minDet, 0.0);
  ASSERT_EQ(map.target.rows(), map.domain.vertexCount());
  for (std::size_t k = 0; k < d.loop.size(); ++k) {
    EXPECT_EQ(map.target(d.loop[k], 0), targets(static_cast<Eigen::Index>(k), 0));
    EXPECT_EQ(map.target(d.loop[k], 1), targets(static_cast<Eigen::Index>(k), 1));
  }
  ASSERT_GE(map.domain.vertexCount(), d.mesh.vertexCount());
  EXPECT_EQ(map.refined, map.domain.vertexCount() > d.mesh.vertexCount());
  EXPECT_TRUE(map.domain.vertices.topRows(d.mesh.vertexCount()) == d.mesh.vertices);
  for (int f = 0; f < map.domain.triangleCount(); ++f) {
    EXPECT_GT(signedTriangleArea(map.domain.vertices, map.domain.triangles, f), 0.0);
  }
  std::vector<int> loop = boundaryLoop(map.domain.triangles, map.domain.vertexCount());
  ASSERT_EQ(loop.size(), d.loop.size());
  std::rotate(loop.begin(), std::find(loop.begin(), loop.end(), d.loop[0]), loop.end());
  EXPECT_EQ(loop, d.loop);
}

TEST(FoldFreeMap, ConvexTargetKeepsTheHarmonicExtension) {
  const DiskDomain d = test::meshedDisc(40, 8);
  ASSERT_GT(d.mesh.triangleCount(), 50);
  Outline ellipse;
  test::appendArc(ellipse, {0, 0}, 1, 0, 2 * std::numbers::pi, 200);
  for (auto& p : ellipse) p = Eigen::Vector2d(90 * p.x(), 30 * p.y());
  const Eigen::MatrixX2d targets = targetsOn(d, ellipse);
  auto map = foldFreeMap(d.mesh, d.loop, targets);
  ASSERT_TRUE(map) << map.error().message();
  EXPECT_EQ(map->report.method, FoldFreeMethod::kHarmonic);
  EXPECT_FALSE(map->refined);
  expectFoldFree(d, targets, *map);
  Eigen::MatrixX2d fixedValues = d.mesh.vertices;
  std::vector<bool> fixed(static_cast<std::size_t>(d.mesh.vertexCount()), false);
  for (std::size_t k = 0; k < d.loop.size(); ++k) {
    fixedValues.row(d.loop[k]) = targets.row(static_cast<Eigen::Index>(k));
    fixed[static_cast<std::size_t>(d.loop[k])] = true;
  }
  EXPECT_LT(maxVertexDistance(map->target, harmonicExtension(d.mesh, fixedValues, fixed)), 1e-9);
}

// The concave targets on which today's keyframe (the harmonic extension) folds.
struct ConcaveCase {
  const char* name;
  Outline outline;
};

class ConcaveTarget : public ::testing::TestWithParam<int> {};

std::vector<ConcaveCase> concaveCases() {
  return {{"C-shape", test::cShape()},
          {"star", test::star()},
          {"thin limb", test::lollipop()},
          {"meshed creature", test::creatureOutline()},
          {"meshed horseshoe", test::horseshoeOutline()}};
}

TEST_P(ConcaveTarget, UntanglesWhatTheHarmonicExtensionFolds) {
  const ConcaveCase c = concaveCases()[static_cast<std::size_t>(GetParam())];
  const DiskDomain d = test::meshedDisc(40, 5);
  ASSERT_GT(d.mesh.triangleCount(), 300);
  const Eigen::MatrixX2d targets = targetsOn(d, c.outline);
  FoldFreeMapParams params;
  params.deadlineMs = 5000;  // the result, not the speed (a loaded test machine)
  auto map = foldFreeMap(d.mesh, d.loop, targets, params);
  ASSERT_TRUE(map) << c.name << ": " << map.error().message();
  EXPECT_GT(map->report.harmonicFlips, 0) << c.name;
  EXPECT_NE(map->report.method, FoldFreeMethod::kHarmonic) << c.name;
  expectFoldFree(d, targets, *map);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ConcaveTarget, ::testing::Values(0, 1, 2, 3, 4));

TEST(FoldFreeMap, WithoutTheUntanglerTheSampledMapFolds) {
  const DiskDomain d = test::meshedDisc(40, 5);
  const Eigen::MatrixX2d targets = targetsOn(d, test::lollipop());
  FoldFreeMapParams params;
  params.deadlineMs = 5000;
  params.untangle = false;
  auto map = foldFreeMap(d.mesh, d.loop, targets, params);
  ASSERT_FALSE(map);
  EXPECT_NE(map.error().what.find("triangles fold"), std::string::npos) << map.error().message();
  params.untangle = true;
  auto untangled = foldFreeMap(d.mesh, d.loop, targets, params);
  ASSERT_TRUE(untangled) << untangled.error().message();
  EXPECT_EQ(untangled->report.method, FoldFreeMethod::kUntangled);
  EXPECT_GT(untangled->report.flipsBeforeUntangle, 0);
  expectFoldFree(d, targets, *untangled);
}

// A disc mesh with an ear: a bump vertex b on the outline whose only triangle is (k, b, k+1),
// so the edge (k, k+1) is a chord. The target pushes b inward (a notch): that triangle folds for
// every position of the interior, so the chord must be split.
TEST(FoldFreeMap, EarOnANotchIsRepairedBySplittingItsChord) {
  DiskDomain d = test::meshedDisc(40, 8);
  Eigen::MatrixX2d circle = targetsOn(d, [] {
    Outline c;
    test::appendArc(c, {0, 0}, 50, 0, 2 * std::numbers::pi, 400);
    return c;
  }());
  const std::size_t k = 5;
  const int a = d.loop[k], c = d.loop[k + 1];
  const Eigen::RowVector2d mid = 0.5 * (d.mesh.vertices.row(a) + d.mesh.vertices.row(c));
  const Eigen::RowVector2d edge = d.mesh.vertices.row(c) - d.mesh.vertices.row(a);
  const Eigen::RowVector2d outward(edge.y(), -edge.x());  // right of a -> c: outside
  const int b = d.mesh.vertexCount();
  d.mesh.vertices.conservativeResize(b + 1, 2);
  d.mesh.vertices.row(b) = mid + 0.4 * outward;
  d.mesh.triangles.conservativeResize(d.mesh.triangleCount() + 1, 3);
  d.mesh.triangles.row(d.mesh.triangleCount() - 1) << a, b, c;
  d.loop.insert(d.loop.begin() + static_cast<std::ptrdiff_t>(k + 1), b);
  Eigen::MatrixX2d targets(circle.rows() + 1, 2);
  targets.topRows(k + 1) = circle.topRows(k + 1);
  targets.bottomRows(circle.rows() - k - 1) = circle.bottomRows(circle.rows() - k - 1);
  const Eigen::RowVector2d targetMid = 0.5 * (circle.row(k) + circle.row(k + 1));
  targets.row(k + 1) = 0.6 * targetMid;  // deep inside: a notch
  FoldFreeMapParams params;
  params.deadlineMs = 5000;
  auto map = foldFreeMap(d.mesh, d.loop, targets, params);
  ASSERT_TRUE(map) << map.error().message();
  EXPECT_TRUE(map->refined);
  EXPECT_GE(map->report.splitChords, 1);
  expectFoldFree(d, targets, *map);
  params.splitChords = false;
  params.commonRefinement = false;
  auto unsplit = foldFreeMap(d.mesh, d.loop, targets, params);
  ASSERT_FALSE(unsplit);
  EXPECT_NE(unsplit.error().what.find("triangles fold"), std::string::npos) << unsplit.error().message();
  // The common refinement needs no chord split: its own connectivity has no such ear.
  params.commonRefinement = true;
  auto refined = foldFreeMap(d.mesh, d.loop, targets, params);
  ASSERT_TRUE(refined) << refined.error().message();
  EXPECT_EQ(refined->report.method, FoldFreeMethod::kCommonRefinement);
  expectFoldFree(d, targets, *refined);
}

TEST(FoldFreeMap, SelfIntersectingTargetIsAnError) {
  const DiskDomain d = test::meshedDisc(30, 8);
  Outline eight;  // a figure eight: one lobe counterclockwise, the other clockwise
  for (int k = 0; k < 200; ++k) {
    const double t = 2 * std::numbers::pi * k / 200;
    eight.emplace_back(60 * std::sin(t), 30 * std::sin(2 * t));
  }
  auto map = foldFreeMap(d.mesh, d.loop, targetsOn(d, eight), {}, "torso/front");
  ASSERT_FALSE(map);
  EXPECT_EQ(map.error().file, "torso/front");
  EXPECT_NE(map.error().what.find("target outline self-intersects"), std::string::npos) << map.error().message();
}

TEST(FoldFreeMap, ClockwiseTargetAndBadLoopsAreErrors) {
  const DiskDomain d = test::meshedDisc(30, 8);
  Outline reversed = test::star();
  std::reverse(reversed.begin(), reversed.end());
  auto wrongWay = foldFreeMap(d.mesh, d.loop, targetsOn(d, reversed));
  ASSERT_FALSE(wrongWay);
  EXPECT_NE(wrongWay.error().what.find("wrong way round"), std::string::npos) << wrongWay.error().message();
  const Eigen::MatrixX2d targets = targetsOn(d, test::star());
  auto tooFew = foldFreeMap(d.mesh, d.loop, targets.topRows(targets.rows() - 1));
  ASSERT_FALSE(tooFew);
  EXPECT_NE(tooFew.error().what.find("targets"), std::string::npos) << tooFew.error().message();
  std::vector<int> backwards(d.loop.rbegin(), d.loop.rend());
  auto reversedLoop = foldFreeMap(d.mesh, backwards, targets);
  ASSERT_FALSE(reversedLoop);
  EXPECT_NE(reversedLoop.error().what.find("not the mesh's boundary"), std::string::npos)
      << reversedLoop.error().message();
  std::vector<int> twice = d.loop;
  twice[1] = twice[0];
  auto repeated = foldFreeMap(d.mesh, twice, targets);
  ASSERT_FALSE(repeated);
  EXPECT_NE(repeated.error().what.find("twice"), std::string::npos) << repeated.error().message();
}

// A real pair the untangler stalls on with the input connectivity (tests/data/real_art): splitting
// the folded triangles' interior edges and untangling again finds a fold-free map.
// A joint mesh with its outline targets, as the build met it on real art (tests/data/real_art).
struct KeyframeCase {
  DiskDomain d;
  Eigen::MatrixX2d targets;
  bool ok = false;
};

KeyframeCase loadKeyframeCase(const std::string& name) {
  KeyframeCase c;
  std::ifstream in(std::string(STANDEE_TEST_DATA_DIR) + "/real_art/" + name);
  if (!in) return c;
  std::string line;
  while (in.peek() == '#') std::getline(in, line);
  int nv = 0, nf = 0, n = 0;
  in >> nv >> nf >> n;
  c.d.mesh.vertices.resize(nv, 2);
  c.d.mesh.triangles.resize(nf, 3);
  for (int v = 0; v < nv; ++v) in >> c.d.mesh.vertices(v, 0) >> c.d.mesh.vertices(v, 1);
  for (int f = 0; f < nf; ++f) in >> c.d.mesh.triangles(f, 0) >> c.d.mesh.triangles(f, 1) >> c.d.mesh.triangles(f, 2);
  c.targets.resize(n, 2);
  c.d.loop.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) in >> c.d.loop[static_cast<std::size_t>(k)] >> c.targets(k, 0) >> c.targets(k, 1);
  c.ok = static_cast<bool>(in);
  return c;
}

TEST(FoldFreeMap, AStallOnRealArtIsUntangledAfterSplittingAroundTheFolds) {
  const KeyframeCase c = loadKeyframeCase("droid-123_right_to_rear_right.keyframe");
  ASSERT_TRUE(c.ok) << "missing or truncated test data";
  const DiskDomain& d = c.d;
  const Eigen::MatrixX2d& targets = c.targets;

  FoldFreeMapParams without;
  without.refinementRounds = 0;
  without.commonRefinement = false;
  auto stalled = foldFreeMap(d.mesh, d.loop, targets, without, "droid");
  ASSERT_FALSE(stalled.ok()) << "the pair no longer stalls without refinement: pick another";
  EXPECT_NE(stalled.error().what.find("stalled"), std::string::npos) << stalled.error().what;

  auto map = foldFreeMap(d.mesh, d.loop, targets, {}, "droid");
  ASSERT_TRUE(map.ok()) << map.error().message();
  EXPECT_EQ(map->report.method, FoldFreeMethod::kUntangled);
  EXPECT_GT(map->report.splitAroundFolds, 0);
  EXPECT_TRUE(map->refined);
  expectFoldFree(d, targets, *map);
}

// Where the untangler stalls even after splitting around the folds (the connectivity admits no
// fold-free placement it can reach), the common refinement of the two outline triangulations
// carries the convex-polygon homeomorphism exactly: fold-free, with the input vertices kept.
TEST(FoldFreeMap, WhereUntanglingStallsTheCommonRefinementMapsFoldFree) {
  const KeyframeCase c = loadKeyframeCase("droid-123_left_to_front_left.keyframe");
  ASSERT_TRUE(c.ok) << "missing or truncated test data";
  FoldFreeMapParams without;
  without.commonRefinement = false;
  auto stalled = foldFreeMap(c.d.mesh, c.d.loop, c.targets, without, "droid");
  ASSERT_FALSE(stalled.ok()) << "the pair no longer stalls without the common refinement: pick another";
  EXPECT_NE(stalled.error().what.find("stalled"), std::string::npos) << stalled.error().what;

  auto map = foldFreeMap(c.d.mesh, c.d.loop, c.targets, {}, "droid");
  ASSERT_TRUE(map.ok()) << map.error().message();
  EXPECT_EQ(map->report.method, FoldFreeMethod::kCommonRefinement);
  EXPECT_STREQ(foldFreeMethodName(map->report.method), "common-refinement");
  expectFoldFree(c.d, c.targets, *map);
  // The crossings that survive the simplification stay a fraction of the mesh.
  EXPECT_LT(map->domain.vertexCount(), 2 * c.d.mesh.vertexCount());
}

// The triangles of `mesh` that fold at some of 101 t of `evaluate(t, positions)`.
template <class Evaluate>
std::vector<int> foldingAt101Times(const TriMesh2& mesh, Evaluate evaluate) {
  Eigen::MatrixX2d p(mesh.vertexCount(), 2);
  std::vector<bool> folds(static_cast<std::size_t>(mesh.triangleCount()), false);
  for (int i = 0; i <= 100; ++i) {
    evaluate(i / 100.0, p);
    for (int f = 0; f < mesh.triangleCount(); ++f) {
      if (signedTriangleArea(mesh.vertices, mesh.triangles, f) * signedTriangleArea(p, mesh.triangles, f) <= 0) {
        folds[static_cast<std::size_t>(f)] = true;
      }
    }
  }
  std::vector<int> out;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    if (folds[f]) out.push_back(static_cast<int>(f));
  }
  return out;
}

std::vector<int> foldingAtSampledTimes(const TriMesh2& mesh, const BdhTransition& transition) {
  const BdhModel model(transition);
  BdhScratch scratch;
  model.reserve(scratch);
  return foldingAt101Times(mesh, [&](double t, Eigen::MatrixX2d& p) { model.evaluate(t, scratch, p); });
}

// Interpolating a creased keyframe's own differentials can fold a few triangles where the blend
// is least integrable; stiffening those triangles' edges (iteratively reweighted least squares)
// moves the misfit to neighbours with slack.
TEST(OwnDifferentials, FoldingTrianglesAreMendedByStiffeningTheirEdges) {
  const KeyframeCase c = loadKeyframeCase("droid-614_front_to_front_right.keyframe");
  ASSERT_TRUE(c.ok) << "missing or truncated test data";
  auto map = foldFreeMap(c.d.mesh, c.d.loop, c.targets, {}, "droid");
  ASSERT_TRUE(map.ok()) << map.error().message();
  auto own = buildPlDifferentialsTransition(map->domain, map->target, "droid");
  ASSERT_TRUE(own.ok()) << own.error().message();
  std::vector<int> folding = foldingAtSampledTimes(map->domain, *own);
  ASSERT_GT(folding.size(), 0U) << "the keyframe's own differentials no longer fold: pick another";
  int rounds = 0;
  for (; rounds < 6 && !folding.empty(); ++rounds) {
    const Eigen::VectorXd before = own->edgeWeight;
    EXPECT_GT(stiffenEdges(*own, map->domain.triangles, folding, 4.0), 0);
    EXPECT_GT((own->edgeWeight - before).cwiseAbs().maxCoeff(), 0.0);
    folding = foldingAtSampledTimes(map->domain, *own);
  }
  EXPECT_TRUE(folding.empty()) << folding.size() << " triangles still fold after " << rounds << " rounds";
  // Nothing to stiffen in a transition integrated otherwise.
  BdhTransition tree = *own;
  tree.integration = BdhIntegration::kTree;
  EXPECT_EQ(stiffenEdges(tree, map->domain.triangles, {0}, 4.0), 0);
}

// The triangles of `mesh` that fold at some of 101 t of ARAP onto `target` with `params`.
std::vector<int> arapFoldingAtSampledTimes(const TriMesh2& mesh, const Eigen::MatrixX2d& target,
                                           const ArapParams& params) {
  auto model = ArapModel::create(mesh, target, params);
  EXPECT_TRUE(model.ok());
  if (!model) return {};
  ArapScratch scratch;
  (*model)->reserve(scratch);
  return foldingAt101Times(mesh, [&](double t, Eigen::MatrixX2d& p) { (*model)->evaluate(t, scratch, p); });
}

// ARAP between a fold-free keyframe pair can fold where the per-triangle targets disagree most;
// a larger weight on the folding triangles in the fit (what the build does, MorphPiece::arapWeights)
// makes them follow their own targets, and the frames stop folding.
TEST(Arap, FoldingTrianglesAreMendedByStiffeningTheirWeights) {
  const KeyframeCase c = loadKeyframeCase("droid-red_guard_left_to_front_left.keyframe");
  ASSERT_TRUE(c.ok) << "missing or truncated test data";
  auto map = foldFreeMap(c.d.mesh, c.d.loop, c.targets, {}, "droid");
  ASSERT_TRUE(map.ok()) << map.error().message();
  ArapParams params;
  std::vector<int> folding = arapFoldingAtSampledTimes(map->domain, map->target, params);
  ASSERT_GT(folding.size(), 0U) << "ARAP no longer folds on this pair: pick another";
  params.triangleWeights = Eigen::VectorXd::Ones(map->domain.triangleCount());
  int rounds = 0;
  for (; rounds < 12 && !folding.empty(); ++rounds) {
    for (int f : folding) params.triangleWeights[f] *= 4.0;
    folding = arapFoldingAtSampledTimes(map->domain, map->target, params);
  }
  EXPECT_TRUE(folding.empty()) << folding.size() << " triangles still fold after " << rounds << " rounds";
}

// A hole's outline traced from pixels has runs of points collinear up to rounding: no triangle of
// its fill may be flat (checkDiskMesh refuses those, which cross-faded two real-art transitions).
TEST(TriangulatePolygon, NearlyCollinearRunsGiveNoFlatTriangle) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 10; ++i) points.emplace_back(i, (i % 3 == 1) ? 1e-11 : 0.0);  // bottom, nearly straight
  for (int i = 1; i <= 4; ++i) points.emplace_back(10, i);
  for (int i = 9; i >= 0; --i) points.emplace_back(i, 4 - ((i % 4 == 2) ? 1e-11 : 0.0));  // top
  for (int i = 3; i >= 1; --i) points.emplace_back(0, i);
  std::vector<int> polygon(points.size());
  for (std::size_t k = 0; k < polygon.size(); ++k) polygon[k] = static_cast<int>(k);
  std::vector<std::array<int, 3>> triangles;
  ASSERT_TRUE(triangulatePolygon(points, polygon, triangles));
  ASSERT_EQ(triangles.size(), points.size() - 2);
  double total = 0;
  for (const auto& t : triangles) {
    const Eigen::Vector2d u = points[static_cast<std::size_t>(t[1])] - points[static_cast<std::size_t>(t[0])];
    const Eigen::Vector2d v = points[static_cast<std::size_t>(t[2])] - points[static_cast<std::size_t>(t[0])];
    const double area = 0.5 * (u.x() * v.y() - u.y() * v.x());
    EXPECT_GT(area, 1e-3) << t[0] << " " << t[1] << " " << t[2];
    total += area;
  }
  EXPECT_NEAR(total, 40.0, 1e-6);
}

TEST(FoldFreeMap, VertexDifferentialsOfAnAffineMapAreItsOwn) {
  const DiskDomain d = test::meshedDisc(30, 8);
  const std::complex<double> a(1.5, 0.5), b(0.25, -0.1);
  Eigen::MatrixX2d target(d.mesh.vertexCount(), 2);
  for (int v = 0; v < d.mesh.vertexCount(); ++v) {
    const std::complex<double> z(d.mesh.vertices(v, 0), d.mesh.vertices(v, 1));
    const std::complex<double> w = a * z + b * std::conj(z);  // f_z = a, f_zbar = b
    target.row(v) << w.real(), w.imag();
  }
  const VertexDifferentials diff = vertexDifferentials(d.mesh, target);
  ASSERT_EQ(diff.a.size(), d.mesh.vertexCount());
  for (int v = 0; v < d.mesh.vertexCount(); ++v) {
    EXPECT_LT(std::abs(diff.a[v] - a), 1e-9);
    EXPECT_LT(std::abs(diff.b[v] - std::conj(b)), 1e-9);
  }
}

}  // namespace
}  // namespace standee::authoring
