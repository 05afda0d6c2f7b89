#include "standee/authoring/mesh/alpha_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numbers>
#include <random>

#include "shapes.h"

namespace standee::authoring {
namespace {

double area(const DrawingMesh& mesh, int f) {
  const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
  const Vec2 a = mesh.vertices[static_cast<std::size_t>(t[0])], b = mesh.vertices[static_cast<std::size_t>(t[1])],
             c = mesh.vertices[static_cast<std::size_t>(t[2])];
  return ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)) / 2;
}

Vec2 centroid(const DrawingMesh& mesh, int f) {
  const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
  Vec2 c;
  for (int k : t) {
    c.x += mesh.vertices[static_cast<std::size_t>(k)].x / 3;
    c.y += mesh.vertices[static_cast<std::size_t>(k)].y / 3;
  }
  return c;
}

bool hasIssue(const MeshResult& result, const std::string& fragment) {
  for (const Warning& w : result.issues) {
    if (w.what.find(fragment) != std::string::npos) return true;
  }
  return false;
}

void expectQuality(const MeshResult& result, const AlphaMeshParams& params, const std::string& what) {
  EXPECT_EQ(result.stats.invertedTriangles, 0) << what;
  EXPECT_EQ(result.stats.degenerateTriangles, 0) << what;
  EXPECT_GE(result.stats.minAngleDeg, params.minAngleDeg - 1e-6) << what;
  // The outward outline runs at most the spill past the pixel squares, whose own outline lies
  // at most twice that inside it.
  EXPECT_LE(result.stats.outlineDistancePx, 2 * params.contour.outwardSpillPx + 1e-6) << what;
  EXPECT_EQ(result.stats.uncoveredPixels, 0) << what;
  for (int f = 0; f < result.stats.triangles; ++f) EXPECT_GT(area(result.mesh, f), 0) << what;
}

double longestEdge(const DrawingMesh& mesh) {
  double longest = 0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Vec2 a = mesh.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
      const Vec2 b = mesh.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>((k + 1) % 3)])];
      longest = std::max(longest, std::hypot(b.x - a.x, b.y - a.y));
    }
  }
  return longest;
}

TEST(AlphaMesh, DiscMeetsTheQualityBoundsAndTheDensity) {
  AlphaMeshParams params;
  params.maxEdgePx = 6;
  auto meshed = meshDrawing(test::disc(80, 30), {nullptr, nullptr}, params, "disc");
  ASSERT_TRUE(meshed.ok()) << meshed.error().message();
  expectQuality(*meshed, params, "disc");
  double total = 0;
  for (int f = 0; f < meshed->stats.triangles; ++f) total += area(meshed->mesh, f);
  // Every pixel at least half opaque is covered, plus a rim thinner than 3/4 px on average.
  EXPECT_NEAR(meshed->stats.opaquePixels, std::numbers::pi * 30 * 30, 0.02 * std::numbers::pi * 30 * 30);
  EXPECT_GE(total, meshed->stats.opaquePixels);
  EXPECT_LE(total, meshed->stats.opaquePixels + 0.75 * 2 * std::numbers::pi * 30);
  // Edges respect the density bound (within the refinement's own slack on constrained edges).
  EXPECT_LE(longestEdge(meshed->mesh), params.maxEdgePx * 1.01);
  // Without a mask the whole mesh is one joint.
  for (Region r : meshed->mesh.regions[1].triangleRegion) EXPECT_EQ(r, Region::Joint);
}

TEST(AlphaMesh, SmallDrawingsGetProportionallyFinerMeshes) {
  AlphaMeshParams params;  // max edge 12 px, 10 edges across, not under 2 px
  EXPECT_DOUBLE_EQ(effectiveMaxEdgePx(params, 400.0 * 400.0), 12.0);
  EXPECT_DOUBLE_EQ(effectiveMaxEdgePx(params, 50.0 * 50.0), 5.0);
  EXPECT_DOUBLE_EQ(effectiveMaxEdgePx(params, 10.0 * 10.0), 2.0);
  AlphaMeshParams absolute = params;
  absolute.edgesAcross = 0;
  EXPECT_DOUBLE_EQ(effectiveMaxEdgePx(absolute, 50.0 * 50.0), 12.0);

  // A foot-sized drawing (radius 15 px, about 27 px across its area): 12 px edges would leave it
  // two or three triangles across.
  const Image foot = test::disc(40, 15);
  auto fine = meshDrawing(foot, {nullptr, nullptr}, params, "foot");
  auto coarse = meshDrawing(foot, {nullptr, nullptr}, absolute, "foot");
  ASSERT_TRUE(fine.ok()) << fine.error().message();
  ASSERT_TRUE(coarse.ok()) << coarse.error().message();
  expectQuality(*fine, params, "foot");
  const double bound = effectiveMaxEdgePx(params, fine->stats.opaquePixels);
  EXPECT_LT(bound, 3.0);
  EXPECT_LE(longestEdge(fine->mesh), bound * 1.01);
  EXPECT_GT(longestEdge(coarse->mesh), bound * 1.5);
  EXPECT_GT(fine->stats.vertices, 3 * coarse->stats.vertices);
}

TEST(AlphaMesh, HolesStayHolesAndComponentsStaySeparate) {
  AlphaMeshParams params;
  auto ring = meshDrawing(test::ring(80, 34, 14), {nullptr, nullptr}, params, "ring");
  ASSERT_TRUE(ring.ok());
  expectQuality(*ring, params, "ring");
  for (int f = 0; f < ring->stats.triangles; ++f) {
    const Vec2 c = centroid(ring->mesh, f);
    EXPECT_GT(std::hypot(c.x - 40, c.y - 40), 13.0) << "triangle inside the hole";
  }
  EXPECT_EQ(ring->stats.holes, 1);
  // Two eyes in one drawing.
  const Image eyes = test::paint(
      60, 30, [](double x, double y) { return std::hypot(x - 15, y - 15) < 9 || std::hypot(x - 45, y - 15) < 9; });
  auto two = meshDrawing(eyes, {nullptr, nullptr}, params, "eyes");
  ASSERT_TRUE(two.ok());
  EXPECT_EQ(two->stats.components, 2);
  for (int f = 0; f < two->stats.triangles; ++f) EXPECT_GT(std::abs(centroid(two->mesh, f).x - 30), 5.0);
}

TEST(AlphaMesh, PixelArtSpriteWithAliasedEdges) {
  // 24 x 32, hard edges: a little figure with a hole between arm and body.
  const Image sprite = test::paint(
      24, 32,
      [](double x, double y) {
        const bool head = std::hypot(x - 12, y - 6) < 5;
        const bool body = x > 7 && x < 17 && y > 11 && y < 26;
        const bool arm = x > 3 && x < 21 && y > 13 && y < 16;
        const bool legs = (x > 8 && x < 11 && y >= 26 && y < 31) || (x > 13 && x < 16 && y >= 26 && y < 31);
        return head || body || arm || legs;
      },
      false);
  AlphaMeshParams params;
  params.maxEdgePx = 3;
  auto meshed = meshDrawing(sprite, {nullptr, nullptr}, params, "sprite");
  ASSERT_TRUE(meshed.ok()) << meshed.error().message();
  expectQuality(*meshed, params, "sprite");
}

TEST(AlphaMesh, MaskSplitsJointFromMarginsAlongConstrainedSeams) {
  // A rectangle; the joint is its left 60 %, so one margin on the right.
  const Image drawing = test::paint(
      100, 60, [](double x, double y) { return x > 10 && x < 90 && y > 10 && y < 50; }, false);
  const Image mask = test::mask(100, 60, [](double x, double) { return x < 58; });
  AlphaMeshParams params;
  params.maxEdgePx = 6;
  auto meshed = meshDrawing(drawing, {nullptr, &mask}, params, "box");
  ASSERT_TRUE(meshed.ok()) << meshed.error().message();
  expectQuality(*meshed, params, "box");
  EXPECT_TRUE(meshed->issues.empty()) << meshed->issues[0].message();
  const RegionSplit& split = meshed->mesh.regions[1];
  ASSERT_TRUE(split.hasMask);
  double joint = 0, right = 0, left = 0;
  for (int f = 0; f < meshed->stats.triangles; ++f) {
    const double a = area(meshed->mesh, f);
    const Vec2 c = centroid(meshed->mesh, f);
    switch (split.triangleRegion[static_cast<std::size_t>(f)]) {
      case Region::Joint:
        joint += a;
        EXPECT_LT(c.x, 58.5);
        break;
      case Region::MarginRight:
        right += a;
        EXPECT_GT(c.x, 57.5);
        break;
      case Region::MarginLeft:
        left += a;
        break;
    }
  }
  EXPECT_NEAR(joint, 47.5 * 40, 40);  // mask edge at x = 58 (pixel edge), drawing from x = 10.5
  EXPECT_NEAR(right, 31.5 * 40, 40);
  EXPECT_EQ(left, 0);
  // Margin coordinate: 0 on the seam, 1 on the far edge, linear in between along x.
  for (std::size_t v = 0; v < meshed->mesh.vertices.size(); ++v) {
    const Vec2 p = meshed->mesh.vertices[v];
    const double m = split.marginCoordinate[v];
    EXPECT_GE(m, 0.0);
    EXPECT_LE(m, 1.0);
    if (split.seamVertex[v]) {
      EXPECT_EQ(m, 0.0);
    }
    if (p.x > 89) {
      EXPECT_NEAR(m, 1.0, 1e-6) << p.x;
    }
    if (p.x > 62 && p.x < 86) {
      EXPECT_NEAR(m, (p.x - 58) / (89.5 - 58), 0.06) << p.x << ", " << p.y;
    }
  }
}

TEST(AlphaMesh, TwoMasksHonouredInOneMesh) {
  const Image drawing = test::disc(90, 40);
  const Image toPrevious = test::mask(90, 90, [](double x, double) { return x > 30; });
  const Image toNext = test::mask(90, 90, [](double x, double) { return x < 62; });
  AlphaMeshParams params;
  auto meshed = meshDrawing(drawing, {&toPrevious, &toNext}, params, "disc");
  ASSERT_TRUE(meshed.ok());
  expectQuality(*meshed, params, "two masks");
  int leftMargins = 0, rightMargins = 0;
  for (int f = 0; f < meshed->stats.triangles; ++f) {
    leftMargins += meshed->mesh.regions[0].triangleRegion[static_cast<std::size_t>(f)] == Region::MarginLeft;
    rightMargins += meshed->mesh.regions[1].triangleRegion[static_cast<std::size_t>(f)] == Region::MarginRight;
    // Each triangle lies on one side of each seam.
    const Vec2 c = centroid(meshed->mesh, f);
    if (meshed->mesh.regions[0].triangleRegion[static_cast<std::size_t>(f)] == Region::Joint) {
      EXPECT_GT(c.x, 30 - 2.5);  // seams turn to meet the outline squarely near their ends
    }
    if (meshed->mesh.regions[1].triangleRegion[static_cast<std::size_t>(f)] == Region::Joint) {
      EXPECT_LT(c.x, 62 + 2.5);
    }
  }
  EXPECT_GT(leftMargins, 0);
  EXPECT_GT(rightMargins, 0);
}

TEST(AlphaMesh, ProblemsAnArtistUnderstands) {
  AlphaMeshParams params;
  // Joint in two pieces.
  const Image bar = test::paint(
      120, 40, [](double x, double y) { return x > 5 && x < 115 && y > 5 && y < 35; }, false);
  const Image twoPieces = test::mask(120, 40, [](double x, double) { return x < 30 || x > 90; });
  auto split = meshDrawing(bar, {nullptr, &twoPieces}, params, "bar");
  ASSERT_TRUE(split.ok());
  EXPECT_TRUE(hasIssue(*split, "split into 2 pieces"));
  // A margin that does not touch the joint: two separate blobs, the mask covers one.
  const Image pair = test::paint(
      100, 40, [](double x, double y) { return std::hypot(x - 20, y - 20) < 12 || std::hypot(x - 75, y - 20) < 12; });
  const Image oneOfThem = test::mask(100, 40, [](double x, double) { return x < 50; });
  auto detached = meshDrawing(pair, {&oneOfThem, nullptr}, params, "pair");
  ASSERT_TRUE(detached.ok());
  EXPECT_TRUE(hasIssue(*detached, "does not touch the joint"));
  // A mask painted outside the drawing.
  const Image spill = test::mask(120, 40, [](double x, double) { return x < 60; });
  const Image smallBar = test::paint(
      120, 40, [](double x, double y) { return x > 40 && x < 115 && y > 5 && y < 35; }, false);
  auto outside = meshDrawing(smallBar, {&spill, nullptr}, params, "bar");
  ASSERT_TRUE(outside.ok());
  EXPECT_TRUE(hasIssue(*outside, "outside the drawing"));
  // An empty drawing is an error naming it.
  auto empty = meshDrawing(Image(20, 20), {nullptr, nullptr}, params, "head/rear");
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().file, "head/rear");
  EXPECT_NE(empty.error().what.find("no opaque pixels"), std::string::npos);
  // A mask of the wrong size.
  const Image wrong(5, 5);
  EXPECT_FALSE(meshDrawing(bar, {&wrong, nullptr}, params, "bar").ok());
}

TEST(AlphaMeshProperty, RandomBlobsWithRandomMasks) {
  AlphaMeshParams params;
  params.maxEdgePx = 8;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const Image drawing = test::blob(96, seed);
    const double cut = 30 + (seed * 7) % 36;
    const Image maskImage = test::mask(96, 96, [=](double x, double y) { return x + 0.3 * (y - 48) < cut + 20; });
    auto meshed = meshDrawing(drawing, {nullptr, &maskImage}, params, "blob");
    ASSERT_TRUE(meshed.ok()) << "seed " << seed << ": " << meshed.error().message();
    // Refinement keeps 25° everywhere except near the input angles where a seam meets the outline
    // (the mask's own geometry): there the angle is whatever the painted edge makes.
    EXPECT_EQ(meshed->stats.invertedTriangles, 0);
    EXPECT_LE(meshed->stats.outlineDistancePx, 2 * params.contour.outwardSpillPx + 1e-6);
    const RegionSplit& split = meshed->mesh.regions[1];
    std::vector<bool> boundary(meshed->mesh.vertices.size(), false);
    {
      std::map<std::pair<int, int>, int> edgeUse;
      for (const auto& t : meshed->mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
          const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
          ++edgeUse[{std::min(a, b), std::max(a, b)}];
        }
      }
      for (const auto& [edge, uses] : edgeUse) {
        if (uses == 1)
          boundary[static_cast<std::size_t>(edge.first)] = boundary[static_cast<std::size_t>(edge.second)] = true;
      }
    }
    // Junctions: where a seam meets the outline. The outline runs along pixel edges, which a
    // slanted seam may meet at a grazing angle; refinement cannot widen that input angle, and the
    // triangles beside it (within 3 px) inherit some of it.
    std::vector<Vec2> junctions;
    for (std::size_t v = 0; v < meshed->mesh.vertices.size(); ++v) {
      if (split.seamVertex[v] && boundary[v]) junctions.push_back(meshed->mesh.vertices[v]);
    }
    for (int f = 0; f < meshed->stats.triangles; ++f) {
      const auto& t = meshed->mesh.triangles[static_cast<std::size_t>(f)];
      bool atJunction = false;
      for (int k : t) {
        const Vec2 p = meshed->mesh.vertices[static_cast<std::size_t>(k)];
        for (Vec2 j : junctions) atJunction = atJunction || std::hypot(p.x - j.x, p.y - j.y) < 3.0;
      }
      const Vec2 a = meshed->mesh.vertices[static_cast<std::size_t>(t[0])],
                 b = meshed->mesh.vertices[static_cast<std::size_t>(t[1])],
                 c = meshed->mesh.vertices[static_cast<std::size_t>(t[2])];
      if (!atJunction) {
        EXPECT_GE(minAngleDeg(a, b, c), params.minAngleDeg - 1e-6) << "seed " << seed;
      }
    }
    ASSERT_EQ(meshed->mesh.regions[1].triangleRegion.size(), meshed->mesh.triangles.size());
    // Every triangle is wholly in one region: its centroid agrees with the mask (triangles
    // straddling the pixel staircase of the mask excepted, hence area share, not count).
    double agree = 0, total = 0;
    for (int f = 0; f < meshed->stats.triangles; ++f) {
      const Vec2 c = centroid(meshed->mesh, f);
      const bool inMask = maskImage.alpha(static_cast<int>(c.x), static_cast<int>(c.y)) >= 128;
      const bool joint = meshed->mesh.regions[1].triangleRegion[static_cast<std::size_t>(f)] == Region::Joint;
      const double a = area(meshed->mesh, f);
      total += a;
      agree += inMask == joint ? a : 0;
    }
    // Seams follow the mask within the 1 px simplification and turn to meet the outline: a few
    // per cent of area near them may sit on the other side of the pixel staircase.
    EXPECT_GT(agree / total, 0.93) << "seed " << seed;
    if (std::getenv("STANDEE_TEST_DUMP") && agree / total <= 0.97) {
      std::FILE* f = std::fopen(("/tmp/blob" + std::to_string(seed) + ".obj").c_str(), "w");
      for (const Vec2& v : meshed->mesh.vertices) std::fprintf(f, "v %f %f 0\n", v.x, v.y);
      for (const auto& t : meshed->mesh.triangles) std::fprintf(f, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
      std::fclose(f);
      std::FILE* r = std::fopen(("/tmp/blob" + std::to_string(seed) + ".json").c_str(), "w");
      std::fprintf(r, "{\"towardNext\": {\"triangleRegion\": [");
      for (std::size_t k = 0; k < meshed->mesh.triangles.size(); ++k) {
        const Region reg = meshed->mesh.regions[1].triangleRegion[k];
        std::fprintf(r, "%s\"%s\"", k ? "," : "",
                     reg == Region::Joint        ? "joint"
                     : reg == Region::MarginLeft ? "margin_left"
                                                 : "margin_right");
      }
      std::fprintf(r, "], \"marginCoordinate\": [");
      for (std::size_t k = 0; k < meshed->mesh.vertices.size(); ++k)
        std::fprintf(r, "%s%f", k ? "," : "", meshed->mesh.regions[1].marginCoordinate[k]);
      std::fprintf(r, "]}}\n");
      std::fclose(r);
    }
  }
}

TEST(AlphaMeshProperty, NoisyArtAndNoisyMasksNeverBreakTheMesher) {
  // Hostile-ish input: speckled alpha with holes everywhere and a speckled mask. The mesher must
  // either produce a valid mesh or say why; it must not crash or emit inverted triangles.
  AlphaMeshParams params;
  params.maxEdgePx = 5;
  for (unsigned seed = 1; seed <= 25; ++seed) {
    std::mt19937 random(seed);
    std::uniform_int_distribution<int> coin(0, 99);
    const int density = 40 + static_cast<int>(seed) * 2;
    Image drawing(48, 40), mask(48, 40);
    for (int y = 2; y < 38; ++y) {
      for (int x = 2; x < 46; ++x) {
        if (coin(random) < density) drawing.pixel(x, y)[3] = static_cast<std::uint8_t>(128 + coin(random));
        if (coin(random) < 50) mask.pixel(x, y)[3] = 255;
      }
    }
    auto meshed = meshDrawing(drawing, {&mask, &mask}, params, "noise");
    if (!meshed) continue;  // refusing is allowed; crashing is not
    EXPECT_EQ(meshed->stats.invertedTriangles, 0) << "seed " << seed;
    EXPECT_EQ(meshed->stats.degenerateTriangles, 0) << "seed " << seed;
    EXPECT_EQ(meshed->mesh.regions[0].triangleRegion.size(), meshed->mesh.triangles.size());
  }
}

TEST(JointProposal, TheWholeDrawingEveryPaintedPixel) {
  // Two pieces and a faint antialiased rim: the proposal is every painted pixel, so meshing with
  // it as the mask keeps the whole drawing as the joint.
  const Image drawing = test::paint(
      30, 10, [](double x, double) { return x < 10 || x >= 20; }, false);
  Image rimmed = drawing;
  rimmed.pixel(10, 5)[3] = 20;
  const Image proposal = proposeJointMask(rimmed);
  EXPECT_EQ(proposal.alpha(5, 5), 255);
  EXPECT_EQ(proposal.alpha(25, 5), 255);
  EXPECT_EQ(proposal.alpha(10, 5), 255);
  EXPECT_EQ(proposal.alpha(15, 5), 0);
  auto meshed = meshDrawing(rimmed, {&proposal, &proposal}, {}, "two pieces");
  ASSERT_TRUE(meshed.ok()) << meshed.error().message();
  for (Region region : meshed->mesh.regions[0].triangleRegion) EXPECT_EQ(region, Region::Joint);
}

}  // namespace
}  // namespace standee::authoring
