// The real editor and viewer, run under a virtual X server (xvfb-run, Mesa llvmpipe); their
// screenshots are read back and checked pixel by pixel.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <functional>

#include "screenshot_checks.h"
#include "standee/runtime/image.h"
#include "standee/standee.h"
#include "test_support.h"

namespace standee {
namespace {

const std::filesystem::path kEditor = test::binaryDir() / "app" / "standee";
const std::filesystem::path kViewer = test::binaryDir() / "app" / "standee-viewer";

// Runs a GUI program in its own virtual display and returns its screenshot.
Image screenshotOf(const std::filesystem::path& program, const std::string& args, const test::TempDir& dir,
                   int* exitCode = nullptr) {
  const auto shot = dir / "shot.png";
  std::filesystem::remove(shot);
  const std::string command = "xvfb-run -a -s '-screen 0 1600x1200x24' " + test::quoted(program) + " " + args +
                              " --screenshot " + test::quoted(shot);
  const auto result = test::run(command);
  if (exitCode) *exitCode = result.exitCode;
  EXPECT_EQ(result.exitCode, 0) << command << "\n" << result.output;
  auto image = loadPng(shot);
  EXPECT_TRUE(image.ok()) << command << "\n" << result.output;
  return image.ok() ? *image : Image();
}

using test::countPixels;
using test::jointRed;
using test::leftArmBlue;
using test::meanX;
using test::near;
using test::Region;
using test::rightArmRed;
using test::sky;
using test::torsoTeal;

TEST(EditorGui, OpensTheSampleShowingCoverageCanvasAndPreview) {
  test::TempDir dir;
  const auto sampleFile = test::sampleCopy(dir.path());  // the editor builds beside it
  test::seedBuildCache(sampleFile);
  const std::string sample = test::quoted(sampleFile);
  const Image shot = screenshotOf(kEditor, sample + " --size 1280x720 --select torso/front --frames 4", dir);
  ASSERT_EQ(shot.width, 1280);
  ASSERT_EQ(shot.height, 720);
  const Region coverage{0, 20, 420, 320}, canvas{430, 60, 860, 610}, preview{875, 90, 1275, 445};
  // Coverage matrix: green cells (drawn, both joints painted) and grey ones (absent views).
  const long long green =
      countPixels(shot, coverage, [](int r, int g, int b) { return near(r, g, b, 56, 140, 77, 30); });
  const long long grey = countPixels(shot, coverage, [](int r, int g, int b) { return near(r, g, b, 77, 77, 82, 10); });
  EXPECT_GT(green, 10000) << "coverage matrix cells";
  EXPECT_GT(grey, 1000) << "absent cells";
  // Canvas: the torso drawings of the pair (teal stripes) under their joint masks (red).
  EXPECT_GT(countPixels(shot, canvas, torsoTeal), 2000) << "torso drawings in the canvas";
  EXPECT_GT(countPixels(shot, canvas, jointRed), 20000) << "joint overlays in the canvas";
  // Preview: sky, ground and the character standing in it.
  EXPECT_GT(countPixels(shot, preview, sky), 20000) << "sky in the 3D preview";
  EXPECT_GT(countPixels(shot, preview, torsoTeal), 800) << "character in the 3D preview";
  // Once built (--wait-build), the preview runs the rig: mid-transition the character is whole and
  // the build wrote its folder beside the project.
  auto at = [&](double azimuth) {
    return screenshotOf(
        kEditor, sample + " --size 1280x720 --azimuth " + std::to_string(azimuth) + " --wait-build --frames 3", dir);
  };
  const Image built = at(22.5);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "mannequin.build" / "index.json"));
  EXPECT_GT(countPixels(built, preview, torsoTeal), 800) << "character in the 3D preview, mid-transition";
  EXPECT_GT(countPixels(built, preview, sky), 20000);
  // And it morphs: the preview changes as much over the degree across the sector boundary (t 0.47
  // to 0.53) as over the degrees before and after it (the camera turns with the azimuth, so the
  // ground moves in every step). Showing the nearest view instead would also switch from the front
  // to the front_right drawing across the boundary.
  const Image a21 = at(21.0), a22 = at(22.0), a23 = at(23.0), a24 = at(24.0);
  const long long before = test::differingPixels(a21, a22, preview), across = test::differingPixels(a22, a23, preview),
                  after = test::differingPixels(a23, a24, preview);
  EXPECT_GT(std::min(before, after), 1000) << "the preview follows the azimuth";
  EXPECT_LT(across, 1.3 * static_cast<double>(std::max(before, after)))
      << "mid-transition the preview jumps between views (" << before << ", " << across << ", " << after
      << " pixels change over the three degrees)";
}

// The editor's stroke benchmark paints through the real input path, and the stroke preview, which
// uploads only what each frame's dabs changed, shows the whole stroke so far: at frame 100 (inside
// the first stroke) the eraser's ring is missing from the torso's red joint overlay.
TEST(EditorGui, TheStrokeBenchmarkErasesAndThePreviewShowsTheWholeStroke) {
  test::TempDir dir;
  const auto sampleFile = test::sampleCopy(dir.path());
  test::seedBuildCache(sampleFile);
  const std::string args = test::quoted(sampleFile) + " --size 1280x720 --select torso/front --frames 100";
  const Image still = screenshotOf(kEditor, args, dir);
  const Image stroked = screenshotOf(kEditor, args + " --bench-frames 1000 --bench-stroke", dir);
  const Region leftDrawing{440, 240, 630, 500};
  const long long before = countPixels(still, leftDrawing, jointRed),
                  after = countPixels(stroked, leftDrawing, jointRed);
  EXPECT_GT(before, 20000);
  EXPECT_LT(after, before - 2000) << "the ring of 100 frames of dabs (not only the first dab) is erased";
}

// High-DPI: --ui-scale (by default the monitor's content scale) rasterises the font at that size
// and scales ImGui's sizes: the menu bar is twice as tall at 2 as at 1.
TEST(EditorGui, TheUiScaleEnlargesFontsAndSizes) {
  test::TempDir dir;
  const std::string sample = test::quoted(test::mannequinProject());
  // The menu bar's colour, from below its top line, in the longest run over the right-hand
  // columns: the project's path in the bar reaches there when the checkout's path is long, and
  // a column through its text is cut short.
  auto menuBarRows = [](const Image& shot) {
    int longest = 0;
    for (int x = shot.width - 300; x < shot.width - 2; ++x) {
      const std::uint8_t* colour = shot.pixel(x, 2);
      int rows = 0;
      for (int y = 2; y < shot.height && std::equal(colour, colour + 3, shot.pixel(x, y)); ++y) ++rows;
      longest = std::max(longest, rows);
    }
    return longest;
  };
  const Image one = screenshotOf(kEditor, sample + " --size 1280x720 --ui-scale 1 --frames 3", dir);
  const Image two = screenshotOf(kEditor, sample + " --size 1280x720 --ui-scale 2 --frames 3", dir);
  ASSERT_EQ(one.width, 1280);
  ASSERT_EQ(two.width, 1280);
  EXPECT_GT(menuBarRows(one), 10);
  EXPECT_NEAR(menuBarRows(two), 2 * menuBarRows(one), 3) << menuBarRows(one) << " rows at 1";
}

TEST(EditorGui, StartsWithoutAProjectAndSurvivesABrokenOne) {
  test::TempDir dir;
  const Image empty = screenshotOf(kEditor, "--size 1280x720 --frames 3", dir);
  EXPECT_GT(countPixels(empty, {850, 60, 1280, 610}, sky), 20000);
  EXPECT_EQ(countPixels(empty, {0, 0, 1280, 720}, torsoTeal), 0) << "nothing loaded, nothing drawn";
  test::writeText(dir / "broken.json", "{ \"format\": ");
  const Image broken = screenshotOf(kEditor, test::quoted(dir / "broken.json") + " --size 1280x720 --frames 3", dir);
  EXPECT_EQ(broken.width, 1280);
}

// The three programs parse their options one way: --version, typed values refused with the option
// named (before any window opens), --opt=value.
TEST(EditorGui, OptionsAreTypedAndEveryProgramHasAVersion) {
  const std::string cli = test::quoted(test::binaryDir() / "app" / "standee-cli");
  for (const auto& [program, name] :
       {std::pair{test::quoted(kEditor), "standee"}, std::pair{test::quoted(kViewer), "standee-viewer"},
        std::pair{cli, "standee-cli"}}) {
    const auto version = test::run(program + " --version");
    EXPECT_EQ(version.exitCode, 0) << version.output;
    EXPECT_EQ(version.output.rfind(std::string(name) + " " + std::to_string(STANDEE_VERSION_MAJOR) + ".", 0), 0u)
        << version.output;
  }
  const auto editor = test::run("env -u DISPLAY " + test::quoted(kEditor) + " --azimuth abc");
  EXPECT_EQ(editor.exitCode, 2);
  EXPECT_NE(editor.output.find("standee: --azimuth expects a number"), std::string::npos) << editor.output;
  const auto viewer = test::run("env -u DISPLAY " + test::quoted(kViewer) + " x.json --mode=fly");
  EXPECT_EQ(viewer.exitCode, 2);
  EXPECT_NE(viewer.output.find("--mode expects one of orbit, walk, auto, not 'fly'"), std::string::npos)
      << viewer.output;
  const auto help = test::run(test::quoted(kViewer) + " --help");
  EXPECT_EQ(help.exitCode, 0);
  EXPECT_NE(help.output.find("--record-path FILE"), std::string::npos) << help.output;
  const auto equals = test::run(cli + " render --azimuth=30");
  EXPECT_EQ(equals.exitCode, 2) << "a usage error (no character), not an unknown option";
  EXPECT_EQ(equals.output.find("unknown option"), std::string::npos) << equals.output;
}

TEST(ViewerGui, RefusesAProjectThatWasNotBuilt) {
  test::TempDir dir;
  test::sampleCopy(dir.path(), 0, "m.json");
  const auto result = test::run("xvfb-run -a -s '-screen 0 1600x1200x24' " + test::quoted(kViewer) + " " +
                                test::quoted(dir.path() / "m.json") + " --frames 1");
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_NE(result.output.find("standee-cli build"), std::string::npos) << result.output;
}

// The viewer's sky is a gradient (lighter at the horizon), not the editor preview's flat colour.
bool viewerSky(int r, int g, int b) { return b > 150 && b > r + 25 && b > g + 5; }

TEST(ViewerGui, CharacterStandsInTheSceneWithLeftAndRightInPlace) {
  test::TempDir dir;
  // The viewer shows built characters: build a copy of the sample first (reusing the fixture's
  // transitions, as a second session would).
  test::seedBuildCache(test::sampleCopy(dir.path()));
  const auto built = test::run(test::quoted(test::binaryDir() / "app" / "standee-cli") + " build " +
                               test::quoted(dir.path() / "mannequin.json"));
  ASSERT_EQ(built.exitCode, 0) << built.output;
  const std::string project = test::quoted(dir.path() / "mannequin.json");
  const Image front = screenshotOf(kViewer, project + " --size 480x640 --azimuth 0 --elevation 0", dir);
  ASSERT_EQ(front.width, 480);
  EXPECT_GT(countPixels(front, {0, 0, 480, 640}, viewerSky), 10000);
  // From the front, the character's right arm (red) is on our left of its left arm (blue).
  EXPECT_LT(meanX(front, rightArmRed), meanX(front, leftArmBlue));
  const Image rear = screenshotOf(kViewer, project + " --size 480x640 --azimuth 180 --elevation 0", dir);
  EXPECT_GT(meanX(rear, rightArmRed), meanX(rear, leftArmBlue));
  // Mid-transition (22.5 degrees, t = 1/2) the character is whole: as many character pixels as at
  // the view centres, give or take the morph.
  const Image between = screenshotOf(kViewer, project + " --size 480x640 --azimuth 22.5 --elevation 0", dir);
  const auto character = [&](const Image& image) {
    return countPixels(image, {0, 0, 480, 640},
                       [](int r, int g, int b) { return !viewerSky(r, g, b) && !(g > r && g > b); });
  };
  EXPECT_GT(character(between), character(front) * 8 / 10);
  EXPECT_LT(character(between), character(front) * 12 / 10);
}

// A scene that names a project opens on a fresh clone: the viewer builds the project first (with
// standee-cli, in its own process), then shows it.
TEST(ViewerGui, ASceneNamingAnUnbuiltProjectBuildsItAndShowsIt) {
  test::TempDir dir;
  test::seedBuildCache(test::sampleCopy(dir.path(), 0, "m.json"));  // transitions to reuse, no index: unbuilt
  ASSERT_FALSE(std::filesystem::exists(dir / "m.build" / "index.json"));
  test::writeText(dir / "scene.json", R"({"format": {"name": "standee-scene", "version": 1},
    "characters": [{"package": "m.json", "position": [0, 0]}], "camera": {"position": [0, 1, 4], "target": [0, 1, 0]}})");
  const Image shot = screenshotOf(kViewer, test::quoted(dir / "scene.json") + " --size 480x640", dir);
  EXPECT_TRUE(std::filesystem::exists(dir / "m.build" / "index.json")) << "built before it was shown";
  EXPECT_GT(countPixels(shot, {0, 0, 480, 640}, torsoTeal), 300) << "the character stands in the scene";
}

TEST(RenderGui, PerspectiveRenderIsTheSceneAndIsDeterministic) {
  test::TempDir dir;
  test::seedBuildCache(test::sampleCopy(dir.path()));
  const std::string cli = test::quoted(test::binaryDir() / "app" / "standee-cli");
  const std::string project = test::quoted(dir.path() / "mannequin.json");
  ASSERT_EQ(test::run(cli + " build " + project).exitCode, 0);
  auto render = [&](const std::string& args, const std::string& name) {
    const auto out = dir / name;
    const auto result = test::run("xvfb-run -a -s '-screen 0 640x480x24' " + cli + " render " + project + " " + args +
                                  " -o " + test::quoted(out));
    EXPECT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("perspective (OpenGL)"), std::string::npos) << result.output;
    return out;
  };
  const auto a = render("--azimuth 30 --elevation 10 --size 320x400", "a.png");
  const auto b = render("--azimuth 30 --elevation 10 --size 320x400", "b.png");
  EXPECT_EQ(test::readText(a), test::readText(b)) << "same pose, same bytes";
  auto image = loadPng(a);
  ASSERT_TRUE(image.ok());
  ASSERT_EQ(image->width, 320);
  ASSERT_EQ(image->height, 400);
  EXPECT_GT(countPixels(*image, {0, 0, 320, 40}, sky), 320 * 40 * 9 / 10) << "sky above the character";
  EXPECT_GT(countPixels(*image, {0, 0, 320, 400}, torsoTeal), 1000) << "the character is drawn";
  auto front = loadPng(render("--azimuth 0 --size 320x400", "front.png"));
  ASSERT_TRUE(front.ok());
  EXPECT_LT(meanX(*front, rightArmRed), meanX(*front, leftArmBlue));
  // Without a display the command says how to run it.
  const auto headless =
      test::run("env -u DISPLAY " + cli + " render " + project + " --azimuth 0 -o " + test::quoted(dir / "none.png"));
  EXPECT_EQ(headless.exitCode, 1);
  EXPECT_NE(headless.output.find("xvfb-run"), std::string::npos) << headless.output;
}

// A part's ξ override reaches the renderer: seen from 35 degrees above, the head alone (ξ 1: it
// faces the camera) differs from the render with the character's ξ; the legs do not move.
TEST(RenderGui, APartsXiOverrideTiltsThatPartAlone) {
  test::TempDir dir;
  test::seedBuildCache(test::sampleCopy(dir.path()));
  const std::string cli = test::quoted(test::binaryDir() / "app" / "standee-cli");
  const auto projectFile = dir.path() / "mannequin.json";
  ASSERT_EQ(test::run(cli + " build " + test::quoted(projectFile)).exitCode, 0);
  auto render = [&](const std::string& name) {
    const auto out = dir / name;
    const auto result =
        test::run("xvfb-run -a -s '-screen 0 640x480x24' " + cli + " render " + test::quoted(projectFile) +
                  " --azimuth 0 --elevation 35 --size 320x400 -o " + test::quoted(out));
    EXPECT_EQ(result.exitCode, 0) << result.output;
    auto image = loadPng(out);
    EXPECT_TRUE(image.ok());
    return image.ok() ? *image : Image{};
  };
  const Image before = render("before.png");
  auto json = nlohmann::json::parse(test::readText(projectFile));
  for (auto& part : json["parts"])
    if (part["name"] == "head") part["overrides"] = {{"xi", 1.0}};
  test::writeText(projectFile, json.dump(2));
  const Image after = render("after.png");
  ASSERT_EQ(before.rgba.size(), after.rgba.size());
  auto differing = [&](int y0, int y1) {
    int count = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < before.width; ++x) {
        const std::uint8_t* a = before.pixel(x, y);
        const std::uint8_t* b = after.pixel(x, y);
        count += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 60;
      }
    return count;
  };
  EXPECT_GT(differing(0, before.height / 3), 200) << "the head leans by its own ξ";
  EXPECT_EQ(differing(before.height / 2, before.height), 0) << "the rest keeps the character's ξ";
}

// The OpenGL renderer draws the animated draw data and the frames' textures: the walk moves the
// legs, the blink swaps the eyes' drawings (texture drawingTextureIndex(drawingPart, view)).
TEST(RenderGui, ClipsPlayInTheOpenGLRenderer) {
  test::TempDir dir;
  const std::string cli = test::quoted(test::binaryDir() / "app" / "standee-cli");
  const std::string package = test::quoted(STANDEE_ANIMATED_PACKAGE);
  auto render = [&](const std::string& args, const std::string& name) {
    const auto out = dir / name;
    const auto result = test::run("xvfb-run -a -s '-screen 0 640x480x24' " + cli + " render " + package +
                                  " --size 320x400 " + args + " -o " + test::quoted(out));
    EXPECT_EQ(result.exitCode, 0) << result.output;
    auto image = loadPng(out);
    EXPECT_TRUE(image.ok());
    return image.ok() ? *image : Image{};
  };
  auto differing = [](const Image& a, const Image& b) {
    int count = 0;
    for (std::size_t i = 0; i < a.rgba.size() && a.rgba.size() == b.rgba.size(); i += 4) {
      count += std::abs(int(a.rgba[i]) - int(b.rgba[i])) + std::abs(int(a.rgba[i + 1]) - int(b.rgba[i + 1])) +
                   std::abs(int(a.rgba[i + 2]) - int(b.rgba[i + 2])) >
               60;
    }
    return count;
  };
  const Image rest = render("--azimuth 90", "rest.png");
  const Image walking = render("--azimuth 90 --clip walk --time 0.5", "walk.png");
  EXPECT_GT(differing(rest, walking), 1500) << "the walk swings the limbs";
  const Image open = render("--azimuth 0 --elevation 0 --clip idle --time 0.75", "open.png");
  const Image shut = render("--azimuth 0 --elevation 0 --clip idle --time 2.25", "shut.png");
  const Image openAgain = render("--azimuth 0 --elevation 0 --clip idle --time 0.75", "open2.png");
  const int blink = differing(open, shut);
  EXPECT_GT(blink, 5) << "the eyes' drawings swap";
  EXPECT_LT(blink, 400) << "only the eyes change (the breath is symmetric about 1.5 s: 0.75 s and 2.25 s pose alike)";
  EXPECT_EQ(differing(open, openAgain), 0);
}

}  // namespace
}  // namespace standee
