// Golden images of `standee-cli render --ortho` on the built mannequin (the mannequin_package
// fixture builds a copy of the sample in this test run): a tolerant comparison with the renders in
// tests/data/golden/ (a per-pixel threshold and a largest fraction of differing pixels, plus a
// PSNR floor), a diff image written next to the output on failure, and determinism (the same pose
// twice gives the same bytes). Re-baseline: see tests/README.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "standee/runtime/image.h"
#include "test_support.h"

namespace standee {
namespace {

const std::string kCli = test::quoted(test::binaryDir() / "app" / "standee-cli");
const std::filesystem::path kProject = STANDEE_GOLDEN_PROJECT;
const std::filesystem::path kAnimated = STANDEE_GOLDEN_ANIMATED;  // the animated mannequin's package
const std::filesystem::path kGolden = std::filesystem::path(STANDEE_TEST_DATA_DIR) / "golden";
const std::filesystem::path kOut = test::binaryDir() / "tests" / "golden_out";

// Tolerances: a pixel differs when a channel (RGBA, 0..255) is off by more than kChannelThreshold;
// at most kMaxDifferingFraction of the pixels may differ, and the PSNR over all channels must stay
// above kMinPsnrDb. Loose enough for rounding differences between compilers and processors at the
// edges of parts, tight enough that a part moved by a pixel or a wrong texture fails.
constexpr int kChannelThreshold = 32;
constexpr double kMaxDifferingFraction = 0.005;
constexpr double kMinPsnrDb = 30.0;

std::vector<std::string> azimuths() {
  std::vector<std::string> out;
  std::istringstream in(test::readText(kGolden / "azimuths.txt"));
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') out.push_back(line);
  }
  return out;
}

std::filesystem::path render(const std::string& azimuth, const std::string& name,
                             const std::filesystem::path& character = kProject, const std::string& extra = "") {
  std::filesystem::create_directories(kOut);
  const auto out = kOut / name;
  const auto result = test::run(kCli + " render " + test::quoted(character) + " --azimuth " + azimuth +
                                " --ortho --size 256x256" + extra + " -o " + test::quoted(out));
  EXPECT_EQ(result.exitCode, 0) << result.output;
  return out;
}

// The animated renders: "clip azimuth time" per line of tests/data/golden/animated.txt.
struct AnimatedPose {
  std::string clip, azimuth, time;
  [[nodiscard]] std::string name() const { return "animated_" + clip + "_" + azimuth + "_" + time + ".png"; }
};

std::vector<AnimatedPose> animatedPoses() {
  std::vector<AnimatedPose> out;
  std::istringstream in(test::readText(kGolden / "animated.txt"));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    AnimatedPose pose;
    fields >> pose.clip >> pose.azimuth >> pose.time;
    if (!pose.time.empty()) out.push_back(pose);
  }
  return out;
}

struct Comparison {
  double differingFraction = 1;
  double psnrDb = 0;
  int maxChannelDifference = 255;
};

// Compares two images of the same size and writes the diff image: differing pixels red, the rest
// the expected image faded to grey, so a failure shows where it differs.
Comparison compare(const Image& expected, const Image& actual, Image& diff) {
  Comparison c;
  diff = Image(expected.width, expected.height);
  long long differing = 0;
  double squared = 0;
  int worst = 0;
  for (std::size_t i = 0; i < expected.rgba.size(); i += 4) {
    int pixelWorst = 0;
    for (int k = 0; k < 4; ++k) {
      const int d = std::abs(int(expected.rgba[i + k]) - int(actual.rgba[i + k]));
      pixelWorst = std::max(pixelWorst, d);
      squared += double(d) * d;
    }
    worst = std::max(worst, pixelWorst);
    const bool differs = pixelWorst > kChannelThreshold;
    differing += differs;
    const auto grey = static_cast<std::uint8_t>((int(expected.rgba[i]) + expected.rgba[i + 1] + expected.rgba[i + 2]) /
                                                    3 * expected.rgba[i + 3] / 255 / 4 +
                                                191);
    diff.rgba[i] = differs ? 255 : grey;
    diff.rgba[i + 1] = differs ? 0 : grey;
    diff.rgba[i + 2] = differs ? 0 : grey;
    diff.rgba[i + 3] = 255;
  }
  c.differingFraction = double(differing) / (expected.width * expected.height);
  const double mse = squared / double(expected.rgba.size());
  c.psnrDb = mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 99.0;
  c.maxChannelDifference = worst;
  return c;
}

// Compares the render `out` with the golden image `name`; on failure writes the diff beside it.
void expectMatchesGolden(const std::string& name, const std::filesystem::path& out) {
  const auto goldenFile = kGolden / name;
  auto golden = loadPng(goldenFile);
  ASSERT_TRUE(golden.ok()) << golden.error().message() << " (re-baseline: see tests/README.md)";
  auto actual = loadPng(out);
  ASSERT_TRUE(actual.ok()) << actual.error().message();
  ASSERT_EQ(actual->width, golden->width);
  ASSERT_EQ(actual->height, golden->height);
  int covered = 0;
  for (std::size_t i = 3; i < actual->rgba.size(); i += 4) covered += actual->rgba[i] > 0;
  EXPECT_GT(covered, 2000) << "the render is (nearly) empty";
  Image diff;
  const Comparison c = compare(*golden, *actual, diff);
  const auto diffFile = kOut / (std::filesystem::path(name).stem().string() + ".diff.png");
  std::error_code ec;
  std::filesystem::remove(diffFile, ec);
  const bool ok = c.differingFraction <= kMaxDifferingFraction && c.psnrDb >= kMinPsnrDb;
  if (!ok) {
    const auto png = encodePng(diff);
    test::writeText(diffFile, std::string(png.begin(), png.end()));
  }
  EXPECT_TRUE(ok) << 100 * c.differingFraction << "% of the pixels differ by more than " << kChannelThreshold
                  << " (at most " << 100 * kMaxDifferingFraction << "% allowed), PSNR " << c.psnrDb << " dB (at least "
                  << kMinPsnrDb << "), largest channel difference " << c.maxChannelDifference
                  << "\n  render: " << out.string() << "\n  golden: " << goldenFile.string()
                  << "\n  diff:   " << diffFile.string() << "\n  re-baseline: see tests/README.md";
}

TEST(GoldenRender, MatchesTheGoldenImages) {
  const auto list = azimuths();
  ASSERT_GE(list.size(), 6u);
  for (const std::string& azimuth : list) {
    SCOPED_TRACE("azimuth " + azimuth);
    const std::string name = "mannequin_" + azimuth + ".png";
    expectMatchesGolden(name, render(azimuth, name));
  }
}

// Both clips of the animated mannequin played through full orbits: every sector and zones between
// them, at clip times that swing the limbs both ways and shut the eyes (docs/animation.md).
TEST(GoldenRender, ClipsMatchTheGoldenImagesThroughAnOrbit) {
  const auto poses = animatedPoses();
  ASSERT_GE(poses.size(), 24u);
  std::set<std::string> clips, views;
  for (const AnimatedPose& pose : poses) {
    SCOPED_TRACE(pose.name());
    clips.insert(pose.clip);
    views.insert(std::to_string(static_cast<int>(std::floor((std::stod(pose.azimuth) + 22.5) / 45.0)) % 8));
    expectMatchesGolden(pose.name(),
                        render(pose.azimuth, pose.name(), kAnimated, " --clip " + pose.clip + " --time " + pose.time));
  }
  EXPECT_EQ(clips, (std::set<std::string>{"idle", "walk"}));
  EXPECT_EQ(views.size(), 8u) << "the poses must cover every view";
}

// Without a clip the animated mannequin is the mannequin: frames and clips leave the rest pose alone.
TEST(GoldenRender, AnimatedCharacterAtRestIsThePlainMannequin) {
  for (const std::string azimuth : {"30", "100"}) {
    const auto plain = render(azimuth, "rest_plain_" + azimuth + ".png");
    const auto animated = render(azimuth, "rest_animated_" + azimuth + ".png", kAnimated);
    EXPECT_EQ(test::readText(plain), test::readText(animated)) << azimuth;
  }
}

// A clip changes the picture (the golden images would not notice a clip that does nothing if they
// had been made that way).
TEST(GoldenRender, AClipMovesTheCharacter) {
  const auto rest = render("90", "walk_rest_90.png", kAnimated);
  const auto posed = render("90", "walk_posed_90.png", kAnimated, " --clip walk --time 0.5");
  auto a = loadPng(rest), b = loadPng(posed);
  ASSERT_TRUE(a.ok() && b.ok());
  Image diff;
  const Comparison c = compare(*a, *b, diff);
  EXPECT_GT(c.differingFraction, 0.02);
}

// The comparison itself: identical images pass, a part shifted by a few pixels fails.
TEST(GoldenRender, ComparisonCatchesAShiftedPart) {
  auto golden = loadPng(kGolden / "mannequin_45.png");
  ASSERT_TRUE(golden.ok()) << golden.error().message();
  Image diff;
  const Comparison same = compare(*golden, *golden, diff);
  EXPECT_EQ(same.differingFraction, 0.0);
  EXPECT_EQ(same.maxChannelDifference, 0);
  Image shifted = *golden;
  for (int y = 0; y < shifted.height; ++y) {
    for (int x = shifted.width - 1; x >= 3; --x) {
      for (int k = 0; k < 4; ++k) shifted.pixel(x, y)[k] = golden->pixel(x - 3, y)[k];
    }
  }
  const Comparison moved = compare(*golden, shifted, diff);
  EXPECT_TRUE(moved.differingFraction > kMaxDifferingFraction || moved.psnrDb < kMinPsnrDb)
      << moved.differingFraction << " " << moved.psnrDb;
}

TEST(GoldenRender, TheSamePoseGivesTheSameBytes) {
  for (const char* azimuth : {"30", "67.25"}) {
    const auto a = render(azimuth, std::string("determinism_a_") + azimuth + ".png");
    const auto b = render(azimuth, std::string("determinism_b_") + azimuth + ".png");
    const std::string first = test::readText(a);
    EXPECT_GT(first.size(), 1000u);
    EXPECT_EQ(first, test::readText(b)) << azimuth;
  }
  // A clip pose too, and a whole walk cycle later the same picture.
  const auto c = render("200", "determinism_clip_a.png", kAnimated, " --clip walk --time 0.3");
  const auto d = render("200", "determinism_clip_b.png", kAnimated, " --clip walk --time 1.3");
  EXPECT_EQ(test::readText(c), test::readText(d));
  // And a full turn later the same picture (the rig carries no state, the azimuth wraps).
  EXPECT_EQ(test::readText(render("30", "determinism_a_30.png")), test::readText(render("390", "determinism_390.png")));
}

}  // namespace
}  // namespace standee
