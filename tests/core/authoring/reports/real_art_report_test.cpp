#include "standee/authoring/reports/real_art_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/import/import_folder.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/image.h"
#include "test_support.h"

namespace standee::authoring {
namespace {

constexpr int kCanvasW = 72, kCanvasH = 56;

// A full-canvas layer holding a rectangle of colour (grey) and alpha.
Image rectangle(int x, int y, int w, int h, std::uint8_t alpha = 255, Image image = Image(kCanvasW, kCanvasH)) {
  for (int j = y; j < y + h; ++j) {
    for (int i = x; i < x + w; ++i) {
      std::uint8_t* p = image.pixel(i, j);
      p[0] = p[1] = p[2] = 120;
      p[3] = alpha;
    }
  }
  return image;
}

void writePng(const std::filesystem::path& path, const Image& image) {
  std::filesystem::create_directories(path.parent_path());
  ASSERT_TRUE(writeFileAtomic(path, encodePng(image)).ok());
}

TEST(RealArtGhosting, AnAntialiasedOpaqueShapeDoesNotGhost) {
  // A disk whose edge ramps alpha over 2 px: every semi-transparent pixel lies near the outline.
  Image disk(64, 64);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const double r = std::hypot(x + 0.5 - 32, y + 0.5 - 32);
      disk.pixel(x, y)[3] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(21.0 - r, 0.0, 1.0)));
    }
  }
  EXPECT_LT(ghostingShare(disk), 0.01);
  EXPECT_EQ(ghostingShare(Image(8, 8)), 0.0);
  EXPECT_EQ(ghostingShare(Image()), 0.0);
}

TEST(RealArtGhosting, ACrossFadeOfTwoOffsetShapesGhostsWhereTheyDiffer) {
  // Two 40x40 squares 20 px apart, each at a little under half alpha: the overlap is solid, the
  // rest (|A △ B| / |A ∪ B| = 2/3 of the union) semi-transparent, less the band along the
  // overlap's two vertical edges.
  Image fade(100, 60);
  for (int y = 10; y < 50; ++y) {
    for (int x = 10; x < 70; ++x) fade.pixel(x, y)[3] = (x >= 30 && x < 50) ? 230 : 110;
  }
  const double g = ghostingShare(fade);
  EXPECT_GT(g, 0.55);
  EXPECT_LE(g, 2.0 / 3.0);
}

TEST(RealArtReport, ShortenedReasonsDropNamesAndNumbers) {
  EXPECT_EQ(
      shortenedReason("feet/left (joint toward feet/rear_left): joint: no fold-free map onto the target joint was "
                      "found (94 triangles fold; add pins)"),
      "joint: no fold-free map onto the target joint was found (N triangles fold; add pins)");
  EXPECT_EQ(shortenedReason("shield/front: joint: the joint region is empty"), "joint: the joint region is empty");
  EXPECT_EQ(shortenedReason("outline near (12.5, 40): too close"), "outline near (N, N): too close");
  EXPECT_EQ(shortenedReason(""), "(no reason given)");
}

// A box turning: wide in front and rear, narrow at the sides, on its own canvas.
int boxWidth(double azimuthDeg) {
  const double a = azimuthDeg * std::numbers::pi / 180.0;
  return static_cast<int>(std::lround(12 + 24 * std::abs(std::cos(a)) + 8 * std::abs(std::sin(a))));
}

Image box(double azimuthDeg) {
  const int w = boxWidth(azimuthDeg);
  return rectangle(kCanvasW / 2 - w / 2, 12, w, 36);
}

// art/box/<view>.png built into dir/box.json; truth/box and truth/whole at the zone centres.
std::filesystem::path builtBox(const test::TempDir& dir) {
  for (View view : kAllViews)
    writePng(dir / "art" / "box" / (std::string(viewName(view)) + ".png"), box(45.0 * viewIndex(view)));
  for (int k = 0; k < kViewCount; ++k) {
    const double centre = 45.0 * k + 22.5;
    char name[32];
    std::snprintf(name, sizeof name, "%g.png", centre);
    writePng(dir / "truth" / "box" / name, box(centre));
    writePng(dir / "truth" / "whole" / name, box(centre));
  }
  const std::filesystem::path file = dir / "project" / "box.json";
  auto imported = importFolder(dir / "art", file);
  EXPECT_TRUE(imported.ok()) << imported.error().message();
  const ProjectBuild build = buildProject(imported->project, file, {});
  EXPECT_TRUE(build.errors.empty());
  return file;
}

TEST(RealArtReport, MeasuresGhostingAndIoUAgainstTheTruthAndDrawsTheStrips) {
  test::TempDir dir;
  const std::filesystem::path file = builtBox(dir);
  const RealArtParams params;
  auto report = measureRealArt({{file, dir / "truth"}}, params);
  ASSERT_TRUE(report.ok()) << report.error().message();
  ASSERT_EQ(report->characters.size(), 1u);
  const RealArtCharacterReport& box = report->characters[0];
  EXPECT_EQ(box.name, "box");
  EXPECT_EQ(box.presentTransitions, 8);
  ASSERT_EQ(box.truthRows, (std::vector<std::string>{"box", "whole"}));
  ASSERT_EQ(box.ghosting.size(), kRealArtMethods.size());
  ASSERT_EQ(box.iou.size(), kRealArtMethods.size());
  for (std::size_t m = 0; m < kRealArtMethods.size(); ++m) {
    ASSERT_EQ(box.ghosting[m].size(), 8u);
    for (std::size_t row = 0; row < 2; ++row) {
      ASSERT_EQ(box.iou[m][row].size(), 8u);
      for (double iou : box.iou[m][row]) {
        EXPECT_GT(iou, 0.5);
        EXPECT_LE(iou, 1.0);
      }
    }
  }
  // The part alone and the whole character are the same picture here.
  for (std::size_t m = 0; m < kRealArtMethods.size(); ++m) {
    for (std::size_t z = 0; z < 8; ++z) EXPECT_NEAR(box.iou[m][0][z], box.iou[m][1][z], 1e-9);
  }
  // Cross-fading boxes of different widths ghosts at every zone centre; the morphs and the nearest
  // view do not.
  EXPECT_EQ(box.morphs, 8);
  EXPECT_EQ(box.certifiedMorphs, 8);  // from the build's reports: boxes fit BDH
  EXPECT_EQ(box.certifiedFrameByFrame, 0);
  EXPECT_TRUE(box.fallbackReasons.empty());
  for (std::size_t z = 0; z < 8; ++z) {
    EXPECT_GT(box.ghosting[1][z], 0.05) << z;
    EXPECT_LT(box.ghosting[0][z], 0.05) << z;
    EXPECT_NEAR(box.ghosting[2][z], 0.0, 1e-9) << z;
  }
  // Strips: two method rows and the truth row (4 px apart), 5 frames each side of each of the two
  // zones (2 px apart, 12 px between the zones).
  EXPECT_EQ((box.strip.height + 4) % 3, 0);
  EXPECT_EQ(((box.strip.width - 12) / 2 + 2) % 5, 0);
  EXPECT_GT(box.strip.width, 10 * ((box.strip.width - 12) / 2 + 2) / 5 - 1);

  auto page = writeRealArtPage(*report, dir / "docs" / "real_art.md", params);
  ASSERT_TRUE(page.ok()) << page.error().message();
  EXPECT_NE(page->find("![box turning](real_art_box.png)"), std::string::npos);
  EXPECT_NE(page->find("| whole | "), std::string::npos);
  auto strip = loadPng(dir / "docs" / "real_art_box.png");
  ASSERT_TRUE(strip.ok());
  EXPECT_EQ(*strip, box.strip);
  // The contact sheet of the direction convention is shown when it lies beside the page.
  EXPECT_EQ(page->find("real_art_directions.png"), std::string::npos);
  writePng(dir / "docs" / "real_art_directions.png", Image(4, 4));
  page = writeRealArtPage(*report, dir / "docs" / "real_art.md", params);
  ASSERT_TRUE(page.ok());
  EXPECT_NE(page->find("(real_art_directions.png)"), std::string::npos);
}

TEST(RealArtReport, RefusesMissingOrMismatchedTruth) {
  test::TempDir dir;
  const std::filesystem::path file = builtBox(dir);
  auto missing = measureRealArt({{file, dir / "nowhere"}}, {});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message().find("not a folder"), std::string::npos) << missing.error().message();
  writePng(dir / "odd" / "whole" / "22.5.png", Image(10, 10));
  auto wrongSize = measureRealArt({{file, dir / "odd"}}, {});
  ASSERT_FALSE(wrongSize.ok());
  EXPECT_NE(wrongSize.error().message().find("22.5.png"), std::string::npos) << wrongSize.error().message();
  EXPECT_NE(wrongSize.error().message().find("not the character's canvas 72x56"), std::string::npos);
  std::filesystem::create_directories(dir / "unrelated" / "hat");
  auto noRows = measureRealArt({{file, dir / "unrelated"}}, {});
  ASSERT_FALSE(noRows.ok());
  EXPECT_NE(noRows.error().message().find("holds no folder"), std::string::npos);
  auto unbuilt = measureRealArt({{dir / "absent.json", {}}}, {});
  EXPECT_FALSE(unbuilt.ok());
}

}  // namespace
}  // namespace standee::authoring
