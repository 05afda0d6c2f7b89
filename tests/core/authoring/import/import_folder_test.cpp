#include "standee/authoring/import/import_folder.h"

#include <gtest/gtest.h>

#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project_json.h"
#include "test_support.h"

namespace standee::authoring {
namespace {

constexpr int kCanvasW = 64, kCanvasH = 48;

// A full-canvas layer with an opaque rectangle.
Image layer(int x, int y, int w, int h, std::uint8_t red = 180) {
  Image image(kCanvasW, kCanvasH);
  for (int j = y; j < y + h; ++j) {
    for (int i = x; i < x + w; ++i) {
      std::uint8_t* p = image.pixel(i, j);
      p[0] = red;
      p[3] = 255;
    }
  }
  return image;
}

void writePng(const std::filesystem::path& path, const Image& image) {
  std::filesystem::create_directories(path.parent_path());
  ASSERT_TRUE(writeFileAtomic(path, encodePng(image)).ok());
}

// art/body/<every view>.png, art/hat/<all but rear>.png, one joint mask and one stray file.
void makeArtFolder(const std::filesystem::path& art) {
  for (View view : kAllViews) {
    writePng(art / "body" / (std::string(viewName(view)) + ".png"), layer(10 + viewIndex(view), 12, 20, 30));
    if (view != View::Rear) writePng(art / "hat" / (std::string(viewName(view)) + ".png"), layer(14, 2, 12, 9, 90));
  }
  writePng(art / "body" / "front.joint-front_right.png", layer(12, 12, 10, 30));
  test::writeText(art / "body" / "notes.txt", "not art");
}

TEST(ImportFolder, TrimsLayersKeepsPlacementsAndMarksMissingViewsAbsent) {
  test::TempDir dir;
  makeArtFolder(dir / "art");
  auto imported = importFolder(dir / "art", dir / "out" / "character.json");
  ASSERT_TRUE(imported.ok()) << imported.error().message();
  const Project& project = imported->project;
  EXPECT_EQ(project.canvasWidth, kCanvasW);
  EXPECT_EQ(project.canvasHeight, kCanvasH);
  ASSERT_EQ(project.parts.size(), 2u);
  const Part& body = project.parts[0];
  EXPECT_EQ(body.name, "body");
  EXPECT_EQ(body.view(View::Right).placement, (Vec2{12, 12}));
  EXPECT_EQ(body.view(View::Front).jointMasks[1], "drawings/body/front.joint-front_right.png");
  EXPECT_TRUE(body.view(View::Front).jointMasks[0].empty());
  EXPECT_TRUE(project.parts[1].view(View::Rear).absent);
  auto drawing = loadPng(dir / "out" / body.view(View::Front).drawing);
  ASSERT_TRUE(drawing.ok());
  EXPECT_EQ(drawing->width, 20);
  EXPECT_EQ(drawing->height, 30);
  // The mask is cropped to the drawing's rectangle: its set pixels start at x = 12 - 10 = 2.
  auto mask = loadPng(dir / "out" / body.view(View::Front).jointMasks[1]);
  ASSERT_TRUE(mask.ok());
  EXPECT_EQ(mask->width, 20);
  EXPECT_EQ(mask->alpha(1, 5), 0);
  EXPECT_EQ(mask->alpha(2, 5), 255);
  // Warnings name the stray file and the missing view.
  bool strayWarned = false, rearWarned = false;
  for (const Warning& w : imported->warnings) {
    strayWarned = strayWarned || w.file.ends_with("body/notes.txt");
    rearWarned = rearWarned || (w.file.ends_with("hat/rear.png") && w.what.find("absent") != std::string::npos);
  }
  EXPECT_TRUE(strayWarned);
  EXPECT_TRUE(rearWarned);
  // What was written validates and reloads to the same project.
  const auto validated = validateProjectFile(dir / "out" / "character.json");
  EXPECT_TRUE(validated.ok()) << (validated.ok() ? "" : validated.errors[0].message());
  auto reloaded = loadProject(dir / "out" / "character.json");
  ASSERT_TRUE(reloaded.ok());
  EXPECT_EQ(reloaded->project, project);
}

TEST(ImportFolder, MismatchedCanvasNamesBothFilesAndWritesNothing) {
  test::TempDir dir;
  makeArtFolder(dir / "art");
  Image odd(32, 32);
  odd.pixel(1, 1)[3] = 255;
  writePng(dir / "art" / "hat" / "left.png", odd);
  auto imported = importFolder(dir / "art", dir / "out" / "c.json");
  ASSERT_FALSE(imported.ok());
  EXPECT_TRUE(imported.error().file.ends_with("hat/left.png")) << imported.error().message();
  EXPECT_NE(imported.error().what.find("32x32"), std::string::npos) << imported.error().message();
  EXPECT_NE(imported.error().what.find("share one canvas"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(ImportFolder, CorruptLayerIsNamed) {
  test::TempDir dir;
  makeArtFolder(dir / "art");
  test::writeText(dir / "art" / "body" / "rear.png", "definitely not a png");
  auto imported = importFolder(dir / "art", dir / "c.json");
  ASSERT_FALSE(imported.ok());
  EXPECT_TRUE(imported.error().file.ends_with("body/rear.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "c.json"));
}

TEST(ImportFolder, NeverOverwritesAnInput) {
  test::TempDir dir;
  makeArtFolder(dir / "art");
  // Output project in the art folder itself would put drawings/ beside body/ and hat/ (fine), but
  // naming an input layer as the project file must be refused.
  const auto before = test::readText(dir / "art" / "body" / "front.png");
  auto imported = importFolder(dir / "art", dir / "art" / "body" / "front.png");
  ASSERT_FALSE(imported.ok());
  EXPECT_EQ(test::readText(dir / "art" / "body" / "front.png"), before);
}

TEST(ImportFolder, EmptyOrMissingFolders) {
  test::TempDir dir;
  auto missing = importFolder(dir / "nothing", dir / "c.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().what, "not a folder");
  std::filesystem::create_directories(dir / "empty");
  auto empty = importFolder(dir / "empty", dir / "c.json");
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().what.find("no part folders"), std::string::npos);
}

}  // namespace
}  // namespace standee::authoring
