// Outward outlines (issue 17 item 6): a drawing's mesh covers the whole square of every pixel at
// least half opaque, on pixel art at 1x too, with a thin rim and the triangle quality kept.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "shapes.h"
#include "standee/authoring/mesh/alpha_mesh.h"
#include "standee/authoring/mesh/contours.h"

namespace standee::authoring {
namespace {

// A treasure chest, 20 px wide, as pixel art is drawn at 1x: a one-pixel dark outline, a lid
// rounded by staircases of slope 1:2 and 1:1, a lock.
const std::vector<std::string> kChest = {
    "......XXXXXXXX......",  //
    "....XXooooooooXX....",  //
    "...XooooooooooooX...",  //
    "..XooooooooooooooX..",  //
    ".XooooooooooooooooX.",  //
    ".XXXXXXXXXXXXXXXXXX.",  //
    "XooooooooXXooooooooX",  //
    "XooooooooXyXoooooooX",  //
    "XXXXXXXXXXyXXXXXXXXX",  //
    "XooooooooXXooooooooX",  //
    "XooooooooooooooooooX",  //
    "XooooooooooooooooooX",  //
    ".XooooooooooooooooX.",  //
    "..XXXXXXXXXXXXXXXX..",
};

// Pixel art from rows of characters ('.' transparent), each pixel `scale` x `scale` (nearest
// neighbour), on a transparent border of `margin` pixels.
Image pixelArt(const std::vector<std::string>& rows, int scale, int margin = 2) {
  std::size_t width = 0;
  for (const auto& row : rows) width = std::max(width, row.size());
  Image image(static_cast<int>(width) * scale + 2 * margin, static_cast<int>(rows.size()) * scale + 2 * margin);
  for (std::size_t j = 0; j < rows.size(); ++j) {
    for (std::size_t i = 0; i < rows[j].size(); ++i) {
      const char c = rows[j][i];
      if (c == '.') continue;
      for (int y = 0; y < scale; ++y) {
        for (int x = 0; x < scale; ++x) {
          std::uint8_t* p =
              image.pixel(margin + static_cast<int>(i) * scale + x, margin + static_cast<int>(j) * scale + y);
          p[0] = c == 'X' ? 40 : 170;
          p[1] = c == 'X' ? 25 : 110;
          p[2] = c == 'X' ? 15 : 50;
          p[3] = 255;
        }
      }
    }
  }
  return image;
}

// Opaque pixels in 8-connected pieces of fewer than `minPixels` pixels.
int speckPixels(const Image& image, int minPixels) {
  std::vector<int> seen(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height), 0);
  int specks = 0;
  for (int y0 = 0; y0 < image.height; ++y0) {
    for (int x0 = 0; x0 < image.width; ++x0) {
      if (image.alpha(x0, y0) < 128 || seen[static_cast<std::size_t>(y0 * image.width + x0)]) continue;
      std::vector<std::pair<int, int>> stack{{x0, y0}}, piece;
      seen[static_cast<std::size_t>(y0 * image.width + x0)] = 1;
      while (!stack.empty()) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        piece.emplace_back(x, y);
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= image.width || ny >= image.height || image.alpha(nx, ny) < 128) continue;
            if (seen[static_cast<std::size_t>(ny * image.width + nx)]) continue;
            seen[static_cast<std::size_t>(ny * image.width + nx)] = 1;
            stack.emplace_back(nx, ny);
          }
        }
      }
      if (static_cast<int>(piece.size()) < minPixels) specks += static_cast<int>(piece.size());
    }
  }
  return specks;
}

void expectCoverAndQuality(const MeshResult& m, const std::string& what) {
  EXPECT_GE(m.stats.cover, 0.99) << what;
  EXPECT_EQ(m.stats.uncoveredPixels, 0) << what;
  EXPECT_LE(m.stats.spill, 0.10) << what;
  EXPECT_GE(m.stats.minAngleP5Deg, 20.0) << what;
  EXPECT_EQ(m.stats.invertedTriangles, 0) << what;
  EXPECT_EQ(m.stats.degenerateTriangles, 0) << what;
}

TEST(OutwardOutline, ChestAt1xAnd4xIsCoveredWithAThinRim) {
  for (int scale : {1, 4}) {
    const Image chest = pixelArt(kChest, scale);
    auto meshed = meshDrawing(chest, {nullptr, nullptr}, AlphaMeshParams{}, "chest");
    ASSERT_TRUE(meshed.ok()) << meshed.error().message();
    expectCoverAndQuality(*meshed, "chest at " + std::to_string(scale) + "x");
    EXPECT_EQ(meshed->stats.components, 1);
  }
}

TEST(OutwardOutline, AThinDiagonalKeepsItsRimWithinTheBudget) {
  // A sword blade one pixel wide at 45° (and a thicker grip): the ribbon of straight edges around
  // its pixels would be twice its area, so its outline keeps closer to the pixel edges.
  std::vector<std::string> rows;
  for (int i = 0; i < 30; ++i) rows.push_back(std::string(static_cast<std::size_t>(i), '.') + (i < 26 ? "X" : "XXX"));
  auto meshed = meshDrawing(pixelArt(rows, 1), {nullptr, nullptr}, AlphaMeshParams{}, "blade");
  ASSERT_TRUE(meshed.ok()) << meshed.error().message();
  expectCoverAndQuality(*meshed, "blade");
}

TEST(OutwardOutline, TheCentredOutlineLeavesTheChestsEdgePixelsOut) {
  // What the issue measured, and what the cover figure must see: the marching-squares outline
  // through the edge pixels erodes the dark outline of 1x art.
  AlphaMeshParams centred;
  centred.contour.mode = OutlineMode::Centred;
  auto at1x = meshDrawing(pixelArt(kChest, 1), {nullptr, nullptr}, centred, "chest");
  auto at4x = meshDrawing(pixelArt(kChest, 4), {nullptr, nullptr}, centred, "chest");
  ASSERT_TRUE(at1x.ok() && at4x.ok());
  EXPECT_LT(at1x->stats.cover, 0.95);
  EXPECT_LT(at4x->stats.cover, 0.995);
}

TEST(OutwardOutline, AntialiasedBlobsAndHardNoiseAreCovered) {
  AlphaMeshParams params;
  params.maxEdgePx = 8;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    auto blob = meshDrawing(test::blob(72, seed), {nullptr, nullptr}, params, "blob");
    ASSERT_TRUE(blob.ok()) << blob.error().message();
    expectCoverAndQuality(*blob, "blob " + std::to_string(seed));
    // Hard-edged art with diagonal contacts, one-pixel gaps and holes: a jittered blob.
    std::mt19937 random(seed);
    std::uniform_int_distribution<int> coin(0, 99);
    Image art = test::blob(48, seed + 100);
    for (std::size_t i = 3; i < art.rgba.size(); i += 4) {
      art.rgba[i] = art.rgba[i] >= 128 && coin(random) >= 8 ? 255 : (coin(random) < 3 ? 255 : 0);
    }
    auto noisy = meshDrawing(art, {nullptr, nullptr}, params, "noisy");
    ASSERT_TRUE(noisy.ok()) << noisy.error().message();
    // Specks under 4 px² are dropped (and count against the cover): every other pixel is covered.
    EXPECT_EQ(noisy->stats.uncoveredPixels, speckPixels(art, 4)) << "noisy " << seed;
    EXPECT_EQ(noisy->stats.invertedTriangles, 0) << "noisy " << seed;
    EXPECT_EQ(noisy->stats.degenerateTriangles, 0) << "noisy " << seed;
  }
}

std::vector<const Ring*> allRings(const std::vector<ContourComponent>& components) {
  std::vector<const Ring*> rings;
  for (const auto& c : components) {
    rings.push_back(&c.outer);
    for (const auto& h : c.holes) rings.push_back(&h);
  }
  return rings;
}

TEST(OutwardOutline, DiagonalContactsBecomeOneSimpleRing) {
  // Two squares touching at one corner, and a one-pixel diagonal line.
  const Image art = pixelArt({"XXX.......",  //
                              "XXX.......",  //
                              "XXX.......",  //
                              "...XXX...X",  //
                              "...XXX..X.",  //
                              "...XXX.X..",  //
                              "......X...",  //
                              ".....X...."},
                             3);
  ContourParams params;
  params.mode = OutlineMode::Outward;
  const auto components = traceAlphaContours(art, params);
  ASSERT_EQ(components.size(), 1u);
  EXPECT_TRUE(ringsAreSimple(allRings(components)));
  const Image at1x = pixelArt({"XX....", "XX....", "..XX.X", "..XXX.", "....X."}, 1);
  const auto small = traceAlphaContours(at1x, params);
  ASSERT_EQ(small.size(), 1u);
  EXPECT_TRUE(ringsAreSimple(allRings(small)));
  auto meshed = meshDrawing(at1x, {nullptr, nullptr}, AlphaMeshParams{}, "contacts");
  ASSERT_TRUE(meshed.ok()) << meshed.error().message();
  EXPECT_EQ(meshed->stats.uncoveredPixels, 0);
  EXPECT_EQ(meshed->stats.invertedTriangles, 0);
}

TEST(OutwardOutline, NeighbouringPiecesKeepApart) {
  // Two pieces facing each other with staircases, one pixel apart along the diagonal.
  const Image art = pixelArt({"XXXX..XXXXX",  //
                              "XXXXX..XXXX",  //
                              "XXXXXX..XXX",  //
                              "XXXXXXX..XX",  //
                              "XXXXXXXX..X"},
                             1);
  ContourParams params;
  params.mode = OutlineMode::Outward;
  const auto components = traceAlphaContours(art, params);
  ASSERT_EQ(components.size(), 2u);
  EXPECT_TRUE(ringsAreSimple(allRings(components)));
  // Each outline takes at most 0.45 of the gap between the pieces' pixels.
  const RingDistanceIndex second({components[1].outer});
  double closest = std::numeric_limits<double>::infinity();
  const auto& pts = components[0].outer.points;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 a = pts[i], b = pts[(i + 1) % pts.size()];
    for (int s = 0; s <= 20; ++s) {
      const double t = s / 20.0;
      closest = std::min(closest, second.nearest({a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t}).first);
    }
  }
  EXPECT_GE(closest, 0.05);
  auto meshed = meshDrawing(art, {nullptr, nullptr}, AlphaMeshParams{}, "pieces");
  ASSERT_TRUE(meshed.ok()) << meshed.error().message();
  EXPECT_EQ(meshed->stats.components, 2);
  EXPECT_EQ(meshed->stats.uncoveredPixels, 0);
}

TEST(OutwardOutline, JointMaskPaintedOnThePixelsSplitsTheMeshCleanly) {
  // A proposal-style mask: set on the chest's own opaque pixels of its right part only.
  const Image chest = pixelArt(kChest, 1);
  Image mask(chest.width, chest.height);
  for (int y = 0; y < chest.height; ++y) {
    for (int x = 0; x < chest.width; ++x) {
      if (chest.alpha(x, y) == 0 || x < 9) continue;
      mask.pixel(x, y)[0] = 255;
      mask.pixel(x, y)[3] = 255;
    }
  }
  auto meshed = meshDrawing(chest, {nullptr, &mask}, AlphaMeshParams{}, "chest");
  ASSERT_TRUE(meshed.ok()) << meshed.error().message();
  EXPECT_TRUE(meshed->issues.empty()) << meshed->issues.front().message();
  EXPECT_EQ(meshed->stats.uncoveredPixels, 0);
  // The rim over transparent pixels goes with the pixels beside it: every triangle left of the
  // seam is margin, right of it joint.
  const RegionSplit& split = meshed->mesh.regions[1];
  double agree = 0, total = 0;
  for (std::size_t f = 0; f < meshed->mesh.triangles.size(); ++f) {
    const auto& t = meshed->mesh.triangles[f];
    Vec2 c;
    for (int k : t) {
      c.x += meshed->mesh.vertices[static_cast<std::size_t>(k)].x / 3;
      c.y += meshed->mesh.vertices[static_cast<std::size_t>(k)].y / 3;
    }
    const Vec2 a = meshed->mesh.vertices[static_cast<std::size_t>(t[0])],
               b = meshed->mesh.vertices[static_cast<std::size_t>(t[1])],
               d = meshed->mesh.vertices[static_cast<std::size_t>(t[2])];
    const double area = ((b.x - a.x) * (d.y - a.y) - (b.y - a.y) * (d.x - a.x)) / 2;
    total += area;
    const bool joint = split.triangleRegion[f] == Region::Joint;
    agree += joint == (c.x > 9) ? area : 0;
  }
  EXPECT_GT(agree / total, 0.95);
}

TEST(MeshCover, RasterisesTrianglesOntoThePixelSquares) {
  // 3 x 3 image: three opaque pixels in the top-left 2 x 2 block, one in the far corner; the
  // mesh covers the 2 x 2 block exactly.
  Image image(3, 3);
  for (auto [x, y] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{0, 1}, std::pair{2, 2}}) image.pixel(x, y)[3] = 200;
  DrawingMesh mesh;
  mesh.vertices = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  const MeshCover cover = measureCover(mesh, image, 128);
  EXPECT_EQ(cover.opaquePixels, 4);
  EXPECT_EQ(cover.uncoveredPixels, 1);
  EXPECT_DOUBLE_EQ(cover.cover, 0.75);
  EXPECT_NEAR(cover.meshArea, 4.0, 1e-12);
  EXPECT_NEAR(cover.spill, 0.25, 1e-12);  // pixel (1, 1) is transparent
  // Half a pixel short of the edge: that pixel is not covered, and off the image counts as spill.
  mesh.vertices = {{0, 0}, {1.5, 0}, {1.5, 2}, {0, 2}};
  EXPECT_EQ(measureCover(mesh, image, 128).uncoveredPixels, 2);
  mesh.vertices = {{-1, 0}, {2, 0}, {2, 2}, {-1, 2}};
  EXPECT_NEAR(measureCover(mesh, image, 128).spill, 3.0 / 6.0, 1e-12);
}

}  // namespace
}  // namespace standee::authoring
