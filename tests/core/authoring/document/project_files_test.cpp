#include "standee/authoring/document/project_files.h"

#include <gtest/gtest.h>

#include "standee/authoring/document/atomic_file.h"
#include "standee/runtime/image.h"
#include "test_support.h"

namespace standee::authoring {
namespace {

Image disc(int size, std::uint8_t alpha = 255) {
  Image image(size, size);
  const double r = size / 2.0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      if ((x + 0.5 - r) * (x + 0.5 - r) + (y + 0.5 - r) * (y + 0.5 - r) <= r * r) {
        std::uint8_t* p = image.pixel(x, y);
        p[0] = 200;
        p[3] = alpha;
      }
    }
  }
  return image;
}

void writePng(const std::filesystem::path& path, const Image& image) {
  std::filesystem::create_directories(path.parent_path());
  ASSERT_TRUE(writeFileAtomic(path, encodePng(image)).ok());
}

// A one-part project whose files are all fine; tests then break one thing each.
struct Fixture {
  test::TempDir dir;
  Project project;
  Fixture() {
    project.name = "t";
    project.canvasWidth = 64;
    project.canvasHeight = 64;
    project.anchor = {32, 64};
    Part part;
    part.name = "ball";
    for (View view : kAllViews) {
      PartView& pv = part.view(view);
      pv.drawing = "d/" + std::string(viewName(view)) + ".png";
      pv.placement = {8, 8};
      pv.jointMasks[1] = "d/" + std::string(viewName(view)) + ".joint.png";
      writePng(dir / pv.drawing, disc(32));
      writePng(dir / pv.jointMasks[1], disc(32));
    }
    project.parts.push_back(part);
  }
  ProjectDiagnostics check() {
    EXPECT_TRUE(saveProject(dir / "t.json", project).ok());
    return validateProjectFile(dir / "t.json");
  }
};

std::string listed(const ProjectDiagnostics& d) {
  std::string text;
  for (const Error& e : d.errors) text += e.message() + "\n";
  return text;
}

bool mentions(const ProjectDiagnostics& d, const std::string& fileSuffix, const std::string& fragment) {
  for (const Error& e : d.errors) {
    if (e.file.ends_with(fileSuffix) && e.message().find(fragment) != std::string::npos) return true;
  }
  return false;
}

TEST(ValidateProject, AGoodProjectPasses) {
  Fixture f;
  const auto d = f.check();
  EXPECT_TRUE(d.ok()) << listed(d);
}

TEST(ValidateProject, MissingDrawingNamesFilePartAndView) {
  Fixture f;
  std::filesystem::remove(f.dir / "d/rear.png");
  const auto d = f.check();
  ASSERT_EQ(d.errors.size(), 1u) << listed(d);
  EXPECT_TRUE(mentions(d, "d/rear.png", "part 'ball', view 'rear': file not found")) << listed(d);
}

TEST(ValidateProject, CorruptPngIsNamed) {
  Fixture f;
  test::writeText(f.dir / "d/left.png", "\x89PNG\r\n\x1a\n but then garbage that is long enough to be a header");
  const auto d = f.check();
  EXPECT_TRUE(mentions(d, "d/left.png", "PNG")) << listed(d);
}

TEST(ValidateProject, MaskSizeMustMatchItsDrawing) {
  Fixture f;
  writePng(f.dir / "d/front.joint.png", disc(16));
  const auto d = f.check();
  EXPECT_TRUE(mentions(d, "d/front.joint.png", "mask is 16x16 but its drawing is 32x32")) << listed(d);
}

TEST(ValidateProject, DrawingMustFitTheCanvas) {
  Fixture f;
  f.project.parts[0].view(View::Right).placement = {40, 8};
  const auto d = f.check();
  EXPECT_TRUE(mentions(d, "d/right.png", "extends outside the 64x64 canvas")) << listed(d);
}

TEST(ValidateProject, TransparentDrawingIsAnError) {
  Fixture f;
  writePng(f.dir / "d/rear_left.png", Image(32, 32));
  writePng(f.dir / "d/rear_left.joint.png", Image(32, 32));
  const auto d = f.check();
  EXPECT_TRUE(mentions(d, "d/rear_left.png", "fully transparent")) << listed(d);
  bool warned = false;
  for (const Warning& w : d.warnings) warned = warned || w.what == "joint mask is empty";
  EXPECT_TRUE(warned);
}

TEST(ValidateProject, PinsMustLieInsideTheirDrawings) {
  Fixture f;
  f.project.parts[0].pins.push_back({{View::Front, View::FrontRight}, {Vec2{10, 10}, Vec2{100, 5}}});
  const auto d = f.check();
  EXPECT_TRUE(mentions(d, "t.json", "pin point lies outside the drawing of view 'front_right'")) << listed(d);
}

TEST(SaveProject, KeepsThreeBackups) {
  Fixture f;
  for (int i = 0; i < 5; ++i) {
    f.project.name = "v" + std::to_string(i);
    ASSERT_TRUE(saveProject(f.dir / "t.json", f.project).ok());
  }
  EXPECT_TRUE(std::filesystem::exists(f.dir / "t.json.bak3"));
  EXPECT_FALSE(std::filesystem::exists(f.dir / "t.json.bak4"));
  auto newest = loadProject(f.dir / "t.json");
  auto previous = loadProject(f.dir / "t.json.bak1");
  ASSERT_TRUE(newest.ok() && previous.ok());
  EXPECT_EQ(newest->project.name, "v4");
  EXPECT_EQ(previous->project.name, "v3");
}

}  // namespace
}  // namespace standee::authoring
