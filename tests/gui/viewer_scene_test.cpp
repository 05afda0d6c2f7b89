// standee-viewer on scene files, run under a virtual X server (xvfb-run, Mesa llvmpipe): golden
// screenshots of a three-character scene (two camera positions and the headset view), depth and
// draw order against props and between characters, the stereo eyes, deterministic path replay,
// and a scene with a missing and a corrupt package. Uses the mannequin package of the
// mannequin_package fixture. Re-baseline the goldens: STANDEE_REBASELINE=1 ctest -R ViewerScene.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "image_compare.h"
#include "screenshot_checks.h"
#include "standee/runtime/image.h"
#include "test_support.h"

namespace standee {
namespace {

const std::filesystem::path kViewer = test::binaryDir() / "app" / "standee-viewer";
const std::filesystem::path kPackage = STANDEE_VIEWER_PACKAGE;
const std::filesystem::path kGolden = std::filesystem::path(STANDEE_TEST_DATA_DIR) / "golden";
const std::filesystem::path kOut = test::binaryDir() / "tests" / "viewer_golden_out";

using test::countPixels;
using test::leftArmBlue;
using test::Region;
using test::rightArmRed;
using test::torsoTeal;

bool bluishSky(int r, int g, int b) { return b > 150 && b > r + 25 && b > g + 5; }
bool crateBrown(int r, int g, int b) { return r > 60 && r > g + 15 && g > b + 10 && r < 200; }

struct ViewerRun {
  int exitCode = -1;
  std::string output;
  Image shot;
};

ViewerRun viewer(const std::string& args, const test::TempDir& dir, const std::string& name = "shot.png") {
  const auto shot = dir / name;
  std::filesystem::remove(shot);
  const std::string command = "xvfb-run -a -s '-screen 0 1600x1200x24' " + test::quoted(kViewer) + " " + args +
                              " --screenshot " + test::quoted(shot);
  const auto result = test::run(command);
  ViewerRun run{result.exitCode, command + "\n" + result.output, Image()};
  if (auto image = loadPng(shot); image.ok()) run.shot = *image;
  return run;
}

std::string sceneText(const std::string& props, const std::string& characters) {
  return R"({"format": {"name": "standee-scene", "version": 1}, "props": [)" + props + R"(], "characters": [)" +
         characters + "]}";
}

std::string character(double x, double z, double facing) {
  return R"({"package": ")" + kPackage.string() + R"(", "position": [)" + std::to_string(x) + ", " + std::to_string(z) +
         R"(], "facing": )" + std::to_string(facing) + "}";
}

// The golden scene: three characters among a crate, two columns and a tree.
std::filesystem::path goldenScene(const test::TempDir& dir) {
  const std::string props = R"(
    {"type": "box", "position": [1.3, 1.0], "size": [0.8, 0.8, 0.8], "rotation": 20},
    {"type": "column", "position": [-1.5, -2.0], "size": [0.45, 3.0, 0.45]},
    {"type": "column", "position": [1.5, -2.5], "size": [0.45, 3.0, 0.45]},
    {"type": "tree", "position": [-4.0, -4.0], "size": [2.4, 4.8, 2.4]})";
  const auto file = dir / "golden.json";
  test::writeText(
      file, sceneText(props, character(0, 0, 0) + ", " + character(-1.8, -0.6, 60) + ", " + character(2.2, -1.4, 210)));
  return file;
}

void savePng(const std::filesystem::path& path, const Image& image) {
  const std::vector<std::uint8_t> bytes = encodePng(image);
  test::writeText(path, std::string(bytes.begin(), bytes.end()));
}

void expectMatchesGolden(const Image& actual, const std::string& name) {
  ASSERT_GT(actual.width, 0) << "no screenshot for " << name;
  std::filesystem::create_directories(kOut);
  const auto out = kOut / (name + ".png");
  savePng(out, actual);
  const auto golden = kGolden / (name + ".png");
  if (std::getenv("STANDEE_REBASELINE")) {
    std::filesystem::copy_file(out, golden, std::filesystem::copy_options::overwrite_existing);
    std::printf("rebaselined %s\n", golden.string().c_str());
    return;
  }
  auto expected = loadPng(golden);
  ASSERT_TRUE(expected.ok()) << expected.error().message();
  ASSERT_EQ(expected->width, actual.width);
  ASSERT_EQ(expected->height, actual.height);
  // Tolerant: llvmpipe versions and processors round edges differently; a moved prop or character,
  // a wrong draw order or a missing shadow changes far more than 1 % of the pixels.
  const test::ImageComparison c = test::compareImages(*expected, actual, 32);
  const auto diff = kOut / (name + ".diff.png");
  savePng(diff, c.diff);
  EXPECT_LE(c.differingFraction, 0.01) << name << ": " << c.differingFraction * 100 << " % of the pixels differ; see "
                                       << out << " and " << diff;
  EXPECT_GE(c.psnrDb, 28.0) << name << ": PSNR " << c.psnrDb << " dB; see " << out << " and " << diff;
}

TEST(ViewerScene, ThreeCharactersMatchTheGoldenFromTwoCameraPositions) {
  test::TempDir dir;
  const auto scene = test::quoted(goldenScene(dir));
  const ViewerRun front =
      viewer(scene + " --size 640x360 --azimuth 15 --elevation 10 --distance 6 --frames 2", dir, "a.png");
  ASSERT_EQ(front.exitCode, 0) << front.output;
  EXPECT_TRUE(front.output.find("left out") == std::string::npos) << front.output;
  // What the golden shows, checked on its own: sky, the crate, and the three characters' torsos.
  EXPECT_GT(countPixels(front.shot, {0, 0, 640, 60}, bluishSky), 640 * 60 / 2) << "sky";
  EXPECT_GT(countPixels(front.shot, {0, 0, 640, 360}, crateBrown), 1500) << "the crate";
  const long long left = countPixels(front.shot, {0, 0, 213, 360}, torsoTeal);
  const long long middle = countPixels(front.shot, {213, 0, 426, 360}, torsoTeal);
  const long long right = countPixels(front.shot, {426, 0, 640, 360}, torsoTeal);
  EXPECT_GT(left, 100) << "character 1";
  EXPECT_GT(middle, 300) << "character 0";
  // The farthest is drawn from a coarser mipmap level: its teal and white stripes blend.
  EXPECT_GT(right, 40) << "character 2";
  expectMatchesGolden(front.shot, "viewer_three_front");

  const ViewerRun behind =
      viewer(scene + " --size 640x360 --azimuth 200 --elevation 18 --distance 7 --frames 2", dir, "b.png");
  ASSERT_EQ(behind.exitCode, 0) << behind.output;
  expectMatchesGolden(behind.shot, "viewer_three_behind");
}

TEST(ViewerScene, StereoMatchesTheGoldenAndTheEyesSeeTheSameCardFromTwoPlaces) {
  test::TempDir dir;
  const auto scene = test::quoted(goldenScene(dir));
  const std::string args = scene + " --size 640x360 --stereo --azimuth 15 --elevation 10 --distance 4 --frames 2";
  const ViewerRun stereo = viewer(args, dir, "s.png");
  ASSERT_EQ(stereo.exitCode, 0) << stereo.output;
  expectMatchesGolden(stereo.shot, "viewer_three_stereo");
  // One character 2.5 m ahead: the nearer an object the more it shifts between the eyes, so its
  // torso sits further right in the left eye than in the right one (about f * ipd / d pixels).
  test::writeText(dir / "one.json", sceneText("", character(0, 0, 0)));
  const std::string one =
      test::quoted(dir / "one.json") + " --size 640x360 --stereo --azimuth 0 --elevation 0 --distance 2.5 --frames 2";
  const auto centreOfTeal = [&](const Image& image, int x0) {
    double sum = 0;
    long long n = 0;
    for (int y = 0; y < image.height; ++y) {
      for (int x = x0; x < x0 + 320; ++x) {
        const std::uint8_t* p = image.pixel(x, y);
        if (torsoTeal(p[0], p[1], p[2])) sum += x - x0, ++n;
      }
    }
    EXPECT_GT(n, 200) << "the character in the eye at x " << x0;
    return n ? sum / static_cast<double>(n) : 0;
  };
  const ViewerRun near = viewer(one, dir, "n.png");
  ASSERT_EQ(near.exitCode, 0) << near.output;
  const double disparity = centreOfTeal(near.shot, 0) - centreOfTeal(near.shot, 320);
  const double expected = 180.0 * 0.063 / 2.5;  // focal length 180 px at 90 degrees over 360 px
  EXPECT_NEAR(disparity, expected, 1.5) << "disparity of the character";
  // With no interpupillary distance the two halves are the same picture (give or take rounding).
  const ViewerRun flat = viewer(one + " --ipd 0", dir, "f.png");
  ASSERT_EQ(flat.exitCode, 0) << flat.output;
  long long differing = 0;
  for (int y = 0; y < 360; ++y) {
    for (int x = 0; x < 320; ++x) {
      const std::uint8_t* a = flat.shot.pixel(x, y);
      const std::uint8_t* b = flat.shot.pixel(x + 320, y);
      differing += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 24;
    }
  }
  EXPECT_LT(differing, 320 * 360 / 500) << "ipd 0: both eyes the same";
  EXPECT_NEAR(centreOfTeal(flat.shot, 0), centreOfTeal(flat.shot, 320), 0.5);
}

TEST(ViewerScene, PropsHideCharactersBehindThemAndNearCharactersCoverFarOnes) {
  test::TempDir dir;
  // A wall between the camera (in front, at 5 m) and the character hides it; behind it does not.
  const std::string wall =
      R"({"type": "box", "position": [0, %Z], "size": [1.6, 2.6, 0.2], "colour": [0.5, 0.5, 0.5]})";
  auto wallAt = [&](const std::string& z) {
    std::string text = wall;
    text.replace(text.find("%Z"), 2, z);
    return text;
  };
  test::writeText(dir / "front.json", sceneText(wallAt("2.0"), character(0, 0, 0)));
  test::writeText(dir / "back.json", sceneText(wallAt("-1.0"), character(0, 0, 0)));
  const std::string camera = " --size 400x400 --azimuth 0 --elevation 0 --distance 5 --frames 2";
  const ViewerRun hidden = viewer(test::quoted(dir / "front.json") + camera, dir, "h.png");
  const ViewerRun shown = viewer(test::quoted(dir / "back.json") + camera, dir, "v.png");
  ASSERT_EQ(hidden.exitCode, 0) << hidden.output;
  ASSERT_EQ(shown.exitCode, 0) << shown.output;
  const Region all{0, 0, 400, 400};
  EXPECT_GT(countPixels(shown.shot, all, torsoTeal), 500) << "the character in front of the wall";
  EXPECT_LT(countPixels(hidden.shot, all, torsoTeal), 20) << "the wall hides the character";

  // Two characters one behind the other, the far one turned away: from the front the near one's
  // face shows, and under its chin the near neck and torso; were the far one drawn last, the back
  // of its head (hair, lower on screen because it is further away) would cover the chin.
  test::writeText(dir / "pair.json", sceneText("", character(0, 0, 0) + ", " + character(0, -1.2, 180)));
  const ViewerRun pair = viewer(test::quoted(dir / "pair.json") + camera, dir, "p.png");
  ASSERT_EQ(pair.exitCode, 0) << pair.output;
  const Region face{190, 112, 206, 126}, chin{192, 138, 208, 150};
  const auto skin = [](int r, int g, int b) { return r > 170 && g > 110 && r > g + 15 && g > b && r - b > 40; };
  const auto hair = [](int r, int g, int b) { return r > 50 && r < 150 && r > g + 15 && g > b; };
  EXPECT_GT(countPixels(pair.shot, face, skin), 100) << "the near face";
  EXPECT_LT(countPixels(pair.shot, chin, hair), 25) << "no far hair over the near chin";
}

TEST(ViewerScene, APathReplaysTheSameFramesEveryTime) {
  test::TempDir dir;
  const auto scene = test::quoted(goldenScene(dir));
  test::writeText(dir / "path.json", R"({"format": {"name": "standee-camera-path", "version": 1}, "keys": [
    {"time": 0, "position": [0, 1.6, 6], "target": [0, 1, 0]},
    {"time": 0.5, "position": [4, 1.7, 4], "target": [0, 1, 0]},
    {"time": 1.0, "position": [5, 2.5, -2], "target": [0, 1, 0]}]})");
  const std::string args = scene + " --size 320x240 --path " + test::quoted(dir / "path.json");
  const ViewerRun a = viewer(args + " --frames 40", dir, "a.png");
  const ViewerRun b = viewer(args + " --frames 40", dir, "b.png");
  const ViewerRun early = viewer(args + " --frames 5", dir, "c.png");
  ASSERT_EQ(a.exitCode, 0) << a.output;
  EXPECT_EQ(test::readText(dir / "a.png"), test::readText(dir / "b.png")) << "same path, same frame, same bytes";
  EXPECT_NE(test::readText(dir / "a.png"), test::readText(dir / "c.png")) << "the path moves the head";
  // A recorded automatic orbit replays to the same picture.
  const ViewerRun recorded = viewer(
      scene + " --size 320x240 --mode auto --orbit 90 --frames 30 --record-path " + test::quoted(dir / "rec.json"), dir,
      "r.png");
  ASSERT_EQ(recorded.exitCode, 0) << recorded.output;
  const ViewerRun replayed =
      viewer(scene + " --size 320x240 --frames 30 --path " + test::quoted(dir / "rec.json"), dir, "p.png");
  ASSERT_EQ(replayed.exitCode, 0) << replayed.output;
  EXPECT_EQ(test::readText(dir / "r.png"), test::readText(dir / "p.png")) << "recorded and replayed";
  // A bad path is refused with its file and key named.
  test::writeText(dir / "bad.json", R"({"format": {"name": "standee-camera-path", "version": 1}, "keys": [
    {"time": 1, "position": [0, 1, 0]}, {"time": 0.5, "position": [0, 1, 1]}]})");
  const ViewerRun bad = viewer(scene + " --frames 1 --path " + test::quoted(dir / "bad.json"), dir, "x.png");
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.output.find("bad.json: /keys/1/time: times must increase"), std::string::npos) << bad.output;
}

TEST(ViewerScene, EachCharacterPlaysItsSceneClipTheSameWayEveryRun) {
  // The animated mannequin walking, seen from a fixed camera: frames at different times differ
  // (the legs swing), the same frame twice gives the same bytes, and without a clip it stands.
  test::TempDir dir;
  const std::string animated = STANDEE_VIEWER_ANIMATED_PACKAGE;
  auto scene = [&](const std::string& clip) {
    const auto file = dir / ("scene-" + (clip.empty() ? std::string("rest") : clip) + ".json");
    const std::string clipField = clip.empty() ? std::string() : ", \"clip\": \"" + clip + "\"";
    test::writeText(file, sceneText("", "{\"package\": \"" + animated + "\", \"position\": [0, 0], \"facing\": 0" +
                                            clipField + "}"));
    return test::quoted(file) + " --size 320x240 --mode orbit --orbit 0 --azimuth 90 --distance 4";
  };
  const ViewerRun early = viewer(scene("walk") + " --frames 10", dir, "walk10.png");
  const ViewerRun later = viewer(scene("walk") + " --frames 25", dir, "walk25.png");
  const ViewerRun again = viewer(scene("walk") + " --frames 25", dir, "walk25b.png");
  ASSERT_EQ(early.exitCode, 0) << early.output;
  EXPECT_NE(test::readText(dir / "walk10.png"), test::readText(dir / "walk25.png")) << "the walk moves the legs";
  EXPECT_EQ(test::readText(dir / "walk25.png"), test::readText(dir / "walk25b.png")) << "playback is deterministic";
  const ViewerRun rest10 = viewer(scene("") + " --frames 10", dir, "rest10.png");
  const ViewerRun rest25 = viewer(scene("") + " --frames 25", dir, "rest25.png");
  ASSERT_EQ(rest10.exitCode, 0) << rest10.output;
  EXPECT_EQ(test::readText(dir / "rest10.png"), test::readText(dir / "rest25.png")) << "no clip: it stands still";
  // A clip the package lacks is named, and the character stands at rest.
  const ViewerRun missing = viewer(scene("dance") + " --frames 10", dir, "dance.png");
  ASSERT_EQ(missing.exitCode, 0) << missing.output;
  EXPECT_NE(missing.output.find("has no clip 'dance'"), std::string::npos) << missing.output;
  EXPECT_EQ(test::readText(dir / "dance.png"), test::readText(dir / "rest10.png"));
}

TEST(ViewerScene, AMissingOrCorruptPackageIsNamedAndTheRestOfTheSceneLoads) {
  test::TempDir dir;
  test::writeText(dir / "corrupt.stdpkg", "STDPKG\0\1 not really a package");
  const std::string characters = character(-1.2, 0, 0) + R"(, {"package": "missing.stdpkg", "position": [0, 0]})" +
                                 R"(, {"package": "corrupt.stdpkg", "position": [1.2, 0]})" + R"(, {"position": 4})";
  test::writeText(dir / "scene.json", sceneText("", characters));
  const ViewerRun run =
      viewer(test::quoted(dir / "scene.json") + " --size 400x300 --azimuth 0 --elevation 5 --frames 2", dir);
  EXPECT_EQ(run.exitCode, 0) << run.output;
  const std::string scene = (dir / "scene.json").string();
  EXPECT_NE(run.output.find(scene + ": characters[1] (package 'missing.stdpkg'): the character is left out"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find(scene + ": characters[2] (package 'corrupt.stdpkg'): the character is left out"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find(scene + ": /characters/3/package: missing"), std::string::npos) << run.output;
  EXPECT_GT(countPixels(run.shot, {0, 0, 200, 300}, torsoTeal), 150) << "the character that loads is shown";
  EXPECT_GT(countPixels(run.shot, {0, 0, 400, 60}, bluishSky), 400 * 60 / 2) << "and the scene around it";
  // A scene that is not valid JSON is refused whole, naming the file and the line.
  test::writeText(dir / "broken.json",
                  "{\"format\": {\"name\": \"standee-scene\", \"version\": 1},\n  \"characters\": [");
  const ViewerRun broken = viewer(test::quoted(dir / "broken.json") + " --frames 1", dir);
  EXPECT_EQ(broken.exitCode, 1);
  EXPECT_NE(broken.output.find("broken.json"), std::string::npos) << broken.output;
}

TEST(ViewerScene, BenchModePrintsTheMedianFrameAndTheRuntimeShare) {
  test::TempDir dir;
  const auto scene = test::quoted(goldenScene(dir));
  const auto result = test::run("xvfb-run -a -s '-screen 0 1600x1200x24' " + test::quoted(kViewer) + " " + scene +
                                " --size 320x180 --bench-frames 4 --crowd 5");
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_NE(result.output.find("4 frames, 320x180 mono, 5 characters"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("frame   median"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("% of the frame"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace standee
