// The character rig on a built project (issue 5 build data, runtime evaluation): loading and
// staleness, zones and t, no jump at zone boundaries, the ten-circles test, no allocation.
#include "standee/runtime/character.h"

#include <gtest/gtest.h>

#include <map>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <thread>

#include "allocation_counter.h"
#include "standee/authoring/build/package_export.h"
#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/authoring/reports/quality_report.h"
#include "standee/authoring/reports/software_raster.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"
#include "test_support.h"

namespace standee {
namespace {

// A built copy of the mannequin's first `parts` parts (`seeded`: from the fixture's build cache,
// for tests of the runtime rather than of the build).
std::filesystem::path builtMannequin(const test::TempDir& dir, int parts, bool seeded = false) {
  const auto file = test::sampleCopy(dir.path(), parts, "small.json");
  if (seeded) test::seedBuildCache(file);
  auto loaded = loadProject(file);
  EXPECT_TRUE(loaded.ok());
  const auto build = authoring::buildProject(loaded->project, file, {});
  EXPECT_TRUE(build.errors.empty());
  return file;
}

Image render(CharacterInstance& instance, const Project& project, double azimuth) {
  authoring::RasterCanvas canvas(project.canvasWidth, project.canvasHeight);
  authoring::rasterizeCharacter(instance.evaluate({azimuth, 0}), canvas);
  return canvas.toImage();
}

int differingPixels(const Image& a, const Image& b) {
  int count = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) count += std::memcmp(&a.rgba[i], &b.rgba[i], 4) != 0;
  return count;
}

int coveredPixels(const Image& a) {
  int count = 0;
  for (std::size_t i = 3; i < a.rgba.size(); i += 4) count += a.rgba[i] > 0;
  return count;
}

// FNV-1a over every byte of a frame's draw data (field by field: no padding bytes).
struct FrameHash {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t size) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  template <class T>
  void value(const T& v) {
    add(&v, sizeof v);
  }
  void frame(const CharacterAsset& asset, const CharacterFrame& f) {
    for (const PartState& p : f.parts) {
      value(p.part), value(p.from), value(p.t), value(p.inZone), value(p.parallaxPx), value(p.drawOrder);
      for (const Image* image : {p.source, p.target}) {
        const std::ptrdiff_t drawing = image ? image - asset.drawings.slots().data() : -1;  // not the address
        value(drawing);
      }
      const TransitionFrame& tf = *p.frame;
      value(tf.t);
      for (const TransitionVertex& v : tf.vertices)
        value(v.x), value(v.y), value(v.u0), value(v.v0), value(v.u1), value(v.v1), value(v.m);
      add(tf.indices.data(), tf.indices.size() * sizeof(std::uint32_t));
      for (const TransitionLayer& l : tf.layers) {
        value(l.kind), value(l.firstIndex), value(l.indexCount), value(l.blend), value(l.opacity),
            value(l.cutThreshold);
      }
    }
  }
};

// Hash of the frames of an orbit (elevation 0 and 4 degrees), every zone and sector visited.
std::uint64_t orbitHash(const CharacterAsset& asset, CharacterInstance& instance, double start = 0.0) {
  FrameHash h;
  for (double a = start; a < start + 360.0; a += 0.7) h.frame(asset, instance.evaluate({a, 4.0 * (a > 180.0)}));
  return h.h;
}

TEST(Character, RefusesAProjectThatWasNeverBuiltOrIsStale) {
  test::TempDir dir;
  auto unbuilt = loadBuiltCharacter(test::sampleCopy(dir.path(), 0, "m.json"));
  ASSERT_FALSE(unbuilt.ok());
  EXPECT_NE(unbuilt.error().message().find("standee-cli build"), std::string::npos) << unbuilt.error().message();

  test::TempDir builtDir;
  const auto file = builtMannequin(builtDir, 2);
  auto built = loadBuiltCharacter(file);
  ASSERT_TRUE(built.ok()) << built.error().message();
  EXPECT_EQ(built->transitions.size(), 16u);
  // Repaint a mask: the build data no longer matches.
  auto project = loadProject(file);
  ASSERT_TRUE(project.ok());
  const std::string mask = project->project.parts[1].view(View::Left).jointMasks[0];
  auto image = loadPng(builtDir.path() / mask);
  ASSERT_TRUE(image.ok());
  image->pixel(image->width / 2, image->height / 2)[3] ^= 0xff;
  ASSERT_TRUE(authoring::writeFileAtomic(builtDir.path() / mask, encodePng(*image)).ok());
  auto stale = loadBuiltCharacter(file);
  ASSERT_FALSE(stale.ok());
  EXPECT_NE(stale.error().what.find("stale"), std::string::npos) << stale.error().message();
  EXPECT_NE(stale.error().where.find("left"), std::string::npos) << stale.error().message();
  // A hostile index (a key that walks out of the build folder) is refused.
  authoring::buildProject(project->project, file, {});
  const auto indexFile = authoring::buildFolderFor(file) / "index.json";
  std::string index = test::readText(indexFile);
  const auto at = index.find("\"key\": \"");
  ASSERT_NE(at, std::string::npos);
  index.replace(at + 8, 16, "../../../etc/pas");
  test::writeText(indexFile, index);
  auto hostile = loadBuiltCharacter(file);
  ASSERT_FALSE(hostile.ok());
  EXPECT_NE(hostile.error().what.find("malformed"), std::string::npos) << hostile.error().message();
}

class BuiltCharacter : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    const auto file = builtMannequin(*dir_, 6, true);
    auto loaded = loadBuiltCharacter(file);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message();
    asset_ = new CharacterAsset(std::move(*loaded));
  }
  static void TearDownTestSuite() {
    delete asset_;
    delete dir_;
  }
  static test::TempDir* dir_;
  static CharacterAsset* asset_;
};
test::TempDir* BuiltCharacter::dir_ = nullptr;
CharacterAsset* BuiltCharacter::asset_ = nullptr;

TEST_F(BuiltCharacter, ZonesAndTFollowTheAzimuth) {
  CharacterInstance instance(*asset_);
  const double delta = asset_->project.settings.thresholdHalfWidthDeg;
  for (View v : kAllViews) {
    const auto& centre = instance.evaluate({viewCentreDegrees(v), 0});
    for (const PartState& p : centre.parts) {
      EXPECT_FALSE(p.inZone);
      EXPECT_EQ(p.from, v);
      EXPECT_EQ(p.t, 0.0);
    }
    const double boundary = viewCentreDegrees(v) + 22.5;
    const auto& mid = instance.evaluate({boundary, 0});
    for (const PartState& p : mid.parts) {
      EXPECT_TRUE(p.inZone);
      EXPECT_EQ(p.from, v);
      EXPECT_NEAR(p.t, 0.5, 1e-12);
    }
    const auto& quarter = instance.evaluate({boundary - delta / 2, 0});
    for (const PartState& p : quarter.parts) EXPECT_NEAR(p.t, 0.25, 1e-12);
  }
  // Approaching a boundary from the other side runs the same transition backwards.
  const auto& back = instance.evaluate({360.0 - 22.5 + delta / 2, 0});
  for (const PartState& p : back.parts) {
    EXPECT_EQ(p.from, View::FrontLeft);
    EXPECT_NEAR(p.t, 0.75, 1e-12);
  }
}

TEST_F(BuiltCharacter, NothingJumpsAtTheZoneBoundaries) {
  CharacterInstance instance(*asset_);
  const Project& project = asset_->project;
  const double delta = project.settings.thresholdHalfWidthDeg;
  for (View v : kAllViews) {
    for (double edge : {viewCentreDegrees(v) + 22.5 - delta, viewCentreDegrees(v) + 22.5 + delta}) {
      const Image before = render(instance, project, edge - 1e-7), after = render(instance, project, edge + 1e-7);
      const int covered = coveredPixels(before);
      ASSERT_GT(covered, 100);
      // Different triangulations of the same outline: only pixel centres on an outline edge differ.
      EXPECT_LE(differingPixels(before, after), covered / 500 + 4) << viewName(v) << " at " << edge;
    }
  }
}

// Where a part's shown drawing sits on the canvas: every shown vertex is its drawing UV plus one
// offset (the drawing's placement), so the part's position is that offset plus the parallax
// shift. Returns false if the part shows no morph (fades and hidden parts are skipped); `spread`
// is the largest deviation from a single offset (0 at a keyframe, up to float noise).
bool shownOffset(const PartState& p, Vec2& offset, double& spread) {
  const TransitionFrame& f = *p.frame;
  if (f.layers.size() != 3 || f.layers[2].kind != LayerKind::Morph) return false;
  const bool target = p.t >= 0.5;  // the drawing that dominates (t is 0 or about 1 here)
  double sx = 0, sy = 0, n = 0;
  std::vector<std::pair<double, double>> offsets;
  for (int l : {target ? 1 : 0, 2}) {  // the shown margin layer and the morph
    const TransitionLayer& layer = f.layers[static_cast<std::size_t>(l)];
    for (int i = layer.firstIndex; i < layer.firstIndex + layer.indexCount; ++i) {
      const TransitionVertex& v = f.vertices[f.indices[static_cast<std::size_t>(i)]];
      const bool useTarget = target && l == 2;  // margins carry their own drawing's UV in both sets
      const double ox = v.x - (useTarget ? v.u1 : v.u0), oy = v.y - (useTarget ? v.v1 : v.v0);
      offsets.emplace_back(ox, oy);
      sx += ox, sy += oy, n += 1;
    }
  }
  offset = {sx / n + p.parallaxPx, sy / n};
  spread = 0;
  for (const auto& [ox, oy] : offsets) spread = std::max(spread, std::hypot(ox - sx / n, oy - sy / n));
  return true;
}

TEST_F(BuiltCharacter, PartPositionsDoNotJumpAtTheZoneBoundaries) {
  CharacterInstance before(*asset_), after(*asset_);
  const double delta = asset_->project.settings.thresholdHalfWidthDeg;
  int compared = 0;
  for (View v : kAllViews) {
    for (double edge : {viewCentreDegrees(v) + 22.5 - delta, viewCentreDegrees(v) + 22.5 + delta}) {
      const auto& in = before.evaluate({edge - 1e-7, 0});
      const auto& out = after.evaluate({edge + 1e-7, 0});
      ASSERT_EQ(in.parts.size(), out.parts.size());
      for (std::size_t i = 0; i < in.parts.size(); ++i) {
        // Frames are sorted by draw order; find the same part on the other side.
        const PartState& a = in.parts[i];
        const PartState* b = nullptr;
        for (const PartState& candidate : out.parts) {
          if (candidate.part == a.part) b = &candidate;
        }
        ASSERT_NE(b, nullptr);
        EXPECT_NEAR(a.parallaxPx, b->parallaxPx, 1e-5) << "part " << a.part << " at " << edge;
        EXPECT_TRUE(a.t < 1e-5 || a.t > 1 - 1e-5) << a.t;
        Vec2 oa, ob;
        double spreadA = 0, spreadB = 0;
        // (A part that is absent on one side is invisible there: its order does not matter.)
        if (!shownOffset(a, oa, spreadA) || !shownOffset(*b, ob, spreadB)) continue;
        EXPECT_EQ(a.drawOrder, b->drawOrder) << "part " << a.part << " at " << edge;
        EXPECT_LT(spreadA, 1e-3) << "part " << a.part << " at " << edge;
        EXPECT_LT(spreadB, 1e-3) << "part " << a.part << " at " << edge;
        EXPECT_LT(std::hypot(oa.x - ob.x, oa.y - ob.y), 1e-3) << "part " << a.part << " at " << edge;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 40);
}

TEST_F(BuiltCharacter, CirclingTenTimesGivesTheSameBytes) {
  CharacterInstance instance(*asset_);
  const Project& project = asset_->project;
  const Image first = render(instance, project, 31.0);
  for (int turn = 0; turn < 10; ++turn) {
    for (double a = 0; a < 360; a += 7.3) instance.evaluate({a, 0});
  }
  EXPECT_EQ(render(instance, project, 31.0).rgba, first.rgba);
  // And a fresh instance agrees: no state carried between frames.
  CharacterInstance other(*asset_);
  EXPECT_EQ(render(other, project, 31.0 + 3600.0).rgba, first.rgba);
}

TEST_F(BuiltCharacter, TwoInstancesOfOneAssetGiveIdenticalFrames) {
  CharacterInstance a(*asset_), b(*asset_);
  // b first visits other poses: its scratch holds other transitions' data when the orbit starts.
  for (double x = 3.0; x < 360; x += 11.0) b.evaluate({x, 1.0});
  const std::uint64_t ha = orbitHash(*asset_, a), hb = orbitHash(*asset_, b);
  EXPECT_EQ(ha, hb);
  // Interleaved evaluation of the two instances: each frame only depends on its own pose.
  FrameHash interleavedA;
  for (double x = 0; x < 360.0; x += 0.7) {
    interleavedA.frame(*asset_, a.evaluate({x, 4.0 * (x > 180.0)}));
    b.evaluate({359.0 - x, 0.0});
  }
  EXPECT_EQ(interleavedA.h, ha);
}

TEST_F(BuiltCharacter, AStillCameraInAZoneKeepsTheFrameAFreshInstanceComputes) {
  // An instance does not evaluate a transition again at the t it holds (a still camera); what it
  // keeps must be what a fresh instance computes, also after another view and back.
  const ViewAngles inZone{22.5 + 3.0, 2.0};
  CharacterInstance still(*asset_);
  FrameHash once, twice, afterDetour, fresh;
  once.frame(*asset_, still.evaluate(inZone));
  twice.frame(*asset_, still.evaluate(inZone));
  still.evaluate({200.0, 2.0});
  afterDetour.frame(*asset_, still.evaluate(inZone));
  CharacterInstance other(*asset_);
  fresh.frame(*asset_, other.evaluate(inZone));
  EXPECT_EQ(twice.h, once.h);
  EXPECT_EQ(afterDetour.h, once.h);
  EXPECT_EQ(fresh.h, once.h);
  bool morphing = false;
  for (const PartState& s : still.evaluate(inZone).parts) morphing = morphing || (s.inZone && s.t > 0 && s.t < 1);
  EXPECT_TRUE(morphing) << "the pose is inside a zone";
}

TEST_F(BuiltCharacter, InstancesOnTwoThreadsMatchOneThread) {
  CharacterInstance reference(*asset_);
  const std::uint64_t expected = orbitHash(*asset_, reference);
  const std::uint64_t expectedShifted = orbitHash(*asset_, reference, 123.4);
  std::uint64_t results[4] = {};
  {
    std::vector<std::thread> threads;
    for (int i = 0; i < 4; ++i) {
      threads.emplace_back([&, i] {
        CharacterInstance instance(*asset_);
        results[i] = i % 2 ? orbitHash(*asset_, instance, 123.4) : orbitHash(*asset_, instance);
      });
    }
    for (auto& t : threads) t.join();
  }
  for (int i = 0; i < 4; ++i) EXPECT_EQ(results[i], i % 2 ? expectedShifted : expected) << "thread " << i;
}

TEST_F(BuiltCharacter, EvaluationDoesNotAllocate) {
  CharacterInstance instance(*asset_);
  for (double a = 0; a < 360; a += 10) instance.evaluate({a, 0});  // warm up
  const long long before = cli::allocationCount();
  for (double a = 0; a < 360; a += 0.5) instance.evaluate({a, 3.0});
  EXPECT_EQ(cli::allocationCount() - before, 0);
}

TEST_F(BuiltCharacter, ParallaxIsAPureFunctionOfTheAzimuth) {
  // The formula, written out: each view's shift (lambda / zeta) D sin(a - a_view), blended by t
  // between the transition's two views (docs/transitions.md, the corrected sign).
  const Project& project = asset_->project;
  auto expected = [&](const PartState& p, double a) {
    const Part& part = project.parts[static_cast<std::size_t>(p.part)];
    const double zeta = effectiveSettings(project, part).zeta;
    auto shift = [&](View v) {
      return part.view(v).lambda / zeta * project.depthUnitPx *
             std::sin((a - viewCentreDegrees(v)) * std::numbers::pi / 180.0);
    };
    return (1 - p.t) * shift(p.from) + p.t * shift(nextView(p.from));
  };
  const std::vector<double> azimuths = {0.0, 10.0, 22.5, 30.0, 67.5, 200.0, 337.5};
  CharacterInstance instance(*asset_);
  std::vector<std::vector<double>> first;  // per azimuth, per part (in the frame's order)
  int nonZero = 0;
  for (double a : azimuths) {
    const auto& frame = instance.evaluate({a, 0});
    first.emplace_back();
    for (const PartState& p : frame.parts) {
      EXPECT_NEAR(p.parallaxPx, expected(p, a), 1e-9) << "azimuth " << a << " part " << p.part;
      first.back().push_back(p.parallaxPx);
      nonZero += std::abs(p.parallaxPx) > 0.5;
    }
  }
  EXPECT_GT(nonZero, 10) << "the sample's parts have depth: most shifts are not zero";
  // A second visit, in another order and after other azimuths, gives the same shifts (no state).
  RigOptions flat;
  flat.parallax = false;
  for (std::size_t i = azimuths.size(); i-- > 0;) {
    instance.evaluate({azimuths[i] + 123.0, 0});
    const auto& again = instance.evaluate({azimuths[i], 0});
    ASSERT_EQ(again.parts.size(), first[i].size());
    for (std::size_t k = 0; k < again.parts.size(); ++k) EXPECT_EQ(again.parts[k].parallaxPx, first[i][k]);
    for (const PartState& p : instance.evaluate({azimuths[i], 0}, flat).parts) EXPECT_EQ(p.parallaxPx, 0.0);
  }
}

// Seen from above, each layer also shifts down its plane: d cos(a - a_view) sin(e) / cos(e - tilt)
// per view, blended by t (docs/transitions.md, "Parallax"), the same at every visit, 0 at elevation
// 0 and with the setting off, and what a point that much nearer the viewer does on screen.
TEST_F(BuiltCharacter, VerticalParallaxFollowsTheFormulaAndIsStateless) {
  Project& project = asset_->project;
  auto expected = [&](const PartState& p, double a, double e) {
    const Part& part = project.parts[static_cast<std::size_t>(p.part)];
    const CharacterSettings settings = effectiveSettings(project, part);
    const double rad = std::numbers::pi / 180.0, tilt = settings.xi * e;
    auto shift = [&](View v) {
      const double d = part.view(v).lambda / settings.zeta * project.depthUnitPx;
      return d * std::cos((a - viewCentreDegrees(v)) * rad) * std::sin(e * rad) / std::cos((e - tilt) * rad);
    };
    return (1 - p.t) * shift(p.from) + p.t * shift(nextView(p.from));
  };
  const std::vector<std::array<double, 2>> poses = {{0, 15}, {10, 30}, {22.5, 45}, {67.5, -20}, {200, 30}, {337, 5}};
  CharacterInstance instance(*asset_);
  std::vector<std::vector<double>> first;
  int nonZero = 0;
  for (const auto& [a, e] : poses) {
    first.emplace_back();
    for (const PartState& p : instance.evaluate({a, e}).parts) {
      EXPECT_NEAR(p.verticalParallaxPx, expected(p, a, e), 1e-9) << "azimuth " << a << " elevation " << e;
      first.back().push_back(p.verticalParallaxPx);
      nonZero += std::abs(p.verticalParallaxPx) > 0.5;
    }
  }
  EXPECT_GT(nonZero, 10) << "the sample's parts have depth: most vertical shifts are not zero";
  // On screen (the plane's shift times cos(e - tilt)) a nearer layer moves down by d cos(a - a_c) sin e.
  const double before = project.settings.xi;
  project.settings.xi = 0.4;
  for (const PartState& p : instance.evaluate({0, 30}).parts) {
    const Part& part = project.parts[static_cast<std::size_t>(p.part)];
    const double d = part.view(View::Front).lambda / effectiveSettings(project, part).zeta * project.depthUnitPx;
    const double onScreen = p.verticalParallaxPx * std::cos((30 - p.tiltDeg) * std::numbers::pi / 180.0);
    EXPECT_NEAR(onScreen, d * 0.5, 1e-9) << "part " << p.part;
  }
  project.settings.xi = before;
  // Revisits in reverse order, after other poses: the same shifts.
  for (std::size_t i = poses.size(); i-- > 0;) {
    instance.evaluate({poses[i][0] + 77.0, -poses[i][1]});
    const auto& again = instance.evaluate({poses[i][0], poses[i][1]});
    ASSERT_EQ(again.parts.size(), first[i].size());
    for (std::size_t k = 0; k < again.parts.size(); ++k) EXPECT_EQ(again.parts[k].verticalParallaxPx, first[i][k]);
  }
  // Level, or switched off (the project's setting or the rig option): no vertical shift.
  for (const PartState& p : instance.evaluate({30, 0}).parts) EXPECT_EQ(p.verticalParallaxPx, 0.0);
  RigOptions horizontal;
  horizontal.verticalParallax = false;
  for (const PartState& p : instance.evaluate({30, 30}, horizontal).parts) EXPECT_EQ(p.verticalParallaxPx, 0.0);
  project.settings.verticalParallax = false;
  for (const PartState& p : instance.evaluate({30, 30}).parts) EXPECT_EQ(p.verticalParallaxPx, 0.0);
  project.settings.verticalParallax = true;
}

// The tilt toward a camera above is the part's ξ times the elevation: the character's ξ, or the
// part's override, which leans that part's plane alone.
TEST_F(BuiltCharacter, APartsXiOverrideTiltsItsPlaneAlone) {
  Project& project = asset_->project;
  const double before = project.settings.xi, xi = 0.3;
  project.settings.xi = xi;
  CharacterInstance instance(*asset_);
  for (const PartState& p : instance.evaluate({30, 20}).parts) EXPECT_DOUBLE_EQ(p.tiltDeg, xi * 20);
  project.parts[0].overrides.xi = 1.0;
  for (const PartState& p : instance.evaluate({30, 20}).parts)
    EXPECT_DOUBLE_EQ(p.tiltDeg, p.part == 0 ? 20.0 : xi * 20) << "part " << p.part;
  project.parts[0].overrides.xi.reset();
  project.settings.xi = before;
}

}  // namespace
}  // namespace standee

namespace standee::authoring {
namespace {

// The whole pipeline against the 3D truth: at the view centres every method shows the drawings,
// which are the truth's own pixels; and parallax brings the in-between azimuths closer.
// ---- the elevation ring --------------------------------------------------------------------

// The mannequin's first parts with the first part drawn from above in front (its level drawing,
// 8 px lower: a drawing the level one must morph into) and hidden from above behind.
class RingCharacter : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    const auto file = test::sampleCopy(dir_->path(), 4, "ring.json");
    auto loaded = loadProject(file);
    ASSERT_TRUE(loaded.ok());
    Project project = loaded->project;
    Part& first = project.parts.front();
    PartView above = first.view(View::Front);
    above.jointMasks = {};
    above.jointMaskProposed = {};
    above.placement.y += 8;
    first.ring[static_cast<std::size_t>(viewIndex(View::Front))] = above;
    PartView hidden;
    hidden.absent = true;
    first.ring[static_cast<std::size_t>(viewIndex(View::Rear))] = hidden;
    ASSERT_TRUE(authoring::writeFileAtomic(file, projectToJson(project)).ok());
    const auto build = authoring::buildProject(project, file, {});
    ASSERT_TRUE(build.errors.empty());
    ASSERT_EQ(build.verticalTransitions.size(), 8u);
    EXPECT_EQ(build.verticalTransitions[0].report.kind, TransitionKind::Morph) << "front to front from above";
    auto asset = loadBuiltCharacter(file);
    ASSERT_TRUE(asset.ok()) << asset.error().message();
    asset_ = new CharacterAsset(std::move(*asset));
    level_ = new CharacterAsset(*asset_);
    // The same drawings without the ring: what the level views show.
    level_->project.parts.front().ring = {};
    level_->drawingLayout.ringPart.assign(level_->drawingLayout.ringPart.size(), -1);
  }
  static void TearDownTestSuite() {
    delete asset_;
    delete level_;
    delete dir_;
  }
  static Image renderAt(CharacterInstance& instance, double azimuth, double elevation) {
    authoring::RasterCanvas canvas(asset_->project.canvasWidth, asset_->project.canvasHeight);
    authoring::rasterizeCharacter(instance.evaluate({azimuth, elevation}), canvas);
    return canvas.toImage();
  }
  static test::TempDir* dir_;
  static CharacterAsset* asset_;
  static CharacterAsset* level_;
};
test::TempDir* RingCharacter::dir_ = nullptr;
CharacterAsset* RingCharacter::asset_ = nullptr;
CharacterAsset* RingCharacter::level_ = nullptr;

TEST_F(RingCharacter, BelowTheZoneItIsTheLevelCharacterAndAboveItTheRing) {
  CharacterInstance ring(*asset_);
  const CharacterSettings& s = asset_->project.settings;
  const double below = 0.5 * s.ringElevationDeg - s.ringZoneHalfWidthDeg - 0.5;
  const double above = 0.5 * s.ringElevationDeg + s.ringZoneHalfWidthDeg + 0.5;
  level_->prepare();
  CharacterInstance level(*level_);
  for (double azimuth : {0.0, 20.0, 180.0}) {
    EXPECT_EQ(differingPixels(renderAt(ring, azimuth, below), renderAt(level, azimuth, below)), 0) << azimuth;
  }
  const CharacterFrame& top = ring.evaluate({0.0, above});
  const int ringPart = asset_->drawingLayout.ringPart.front();
  int shown = 0;
  for (const PartState& p : top.parts) {
    if (p.part != 0) continue;
    ++shown;
    EXPECT_EQ(p.drawingPart, ringPart);
    EXPECT_FLOAT_EQ(p.opacity, 1.0f);
  }
  EXPECT_EQ(shown, 1);
  EXPECT_GT(differingPixels(renderAt(ring, 0.0, above), renderAt(level, 0.0, above)), 20) << "the ring is drawn";
  // Seen from the ring's own elevation, its drawing is shown as drawn: stretched by 1 / cos E on
  // the plane, which the camera foreshortens by cos E again, and no vertical shift.
  for (const PartState& p : ring.evaluate({0.0, s.ringElevationDeg}).parts) {
    if (p.part != 0) continue;
    EXPECT_NEAR(p.verticalScale * std::cos(s.ringElevationDeg * std::numbers::pi / 180), 1.0, 1e-12);
    EXPECT_NEAR(p.verticalParallaxPx, 0.0, 1e-9);
  }
  for (const PartState& p : level.evaluate({0.0, s.ringElevationDeg}).parts) EXPECT_EQ(p.verticalScale, 1.0);
}

TEST_F(RingCharacter, NothingJumpsAtTheEdgesOfEitherZone) {
  CharacterInstance instance(*asset_);
  const CharacterSettings& s = asset_->project.settings;
  const double centre = 0.5 * s.ringElevationDeg, half = s.ringZoneHalfWidthDeg;
  const double delta = asset_->project.settings.thresholdHalfWidthDeg;
  // Across an edge a part may change how it is drawn (a draw that vanishes there still rounds a
  // few texels differently): count the pixels that visibly change.
  auto expectContinuous = [&](double a0, double e0, double a1, double e1) {
    const Image before = renderAt(instance, a0, e0), after = renderAt(instance, a1, e1);
    const int covered = coveredPixels(before);
    ASSERT_GT(covered, 100);
    int changed = 0, largest = 0;
    for (std::size_t i = 0; i < before.rgba.size(); i += 4) {
      int most = 0;
      for (std::size_t c = 0; c < 4; ++c) most = std::max(most, std::abs(before.rgba[i + c] - after.rgba[i + c]));
      changed += most > 8;
      largest = std::max(largest, most);
    }
    EXPECT_LE(changed, covered / 500 + 4)
        << a0 << "/" << e0 << " to " << a1 << "/" << e1 << ", largest change " << largest;
  };
  // The elevation zone's edges, outside and inside an azimuth zone (front to front_right: the
  // ring's front drawing turns to its level front_right one).
  for (double azimuth : {0.0, 10.0, 22.5, 170.0, 180.0}) {
    for (double edge : {centre - half, centre + half}) expectContinuous(azimuth, edge - 1e-7, azimuth, edge + 1e-7);
  }
  // The azimuth zone's edges inside the elevation zone, where the tilt alone meets the corner.
  for (double elevation : {centre - 0.5 * half, centre, centre + 0.5 * half}) {
    for (double edge : {22.5 - delta, 22.5 + delta, 180 - 22.5 - delta, 180 - 22.5 + delta})
      expectContinuous(edge - 1e-7, elevation, edge + 1e-7, elevation);
  }
}

TEST_F(RingCharacter, EvaluationDoesNotAllocateAndPackagesSayTheyCannotCarryTheRingYet) {
  CharacterInstance instance(*asset_);
  for (double a = 0; a < 360; a += 10) instance.evaluate({a, 15.0});  // warm up
  const long long before = cli::allocationCount();
  for (double e = 0; e <= 40; e += 2.5) {
    for (double a = 0; a < 360; a += 3.3) instance.evaluate({a, e});
  }
  EXPECT_EQ(cli::allocationCount() - before, 0);
  const auto package = authoring::exportPackage(dir_->path() / "ring.json");
  ASSERT_FALSE(package.ok());
  EXPECT_NE(package.error().what.find("elevation ring"), std::string::npos) << package.error().message();
}

TEST_F(RingCharacter, AClipMovesThePartDuringTheTiltToo) {
  CharacterAsset animated = *asset_;
  Clip clip;
  clip.name = "shift";
  clip.duration = 1;
  PartTracks tracks;
  tracks.part = animated.project.parts.front().name;
  tracks.view(View::Front).keys(Channel::X) = {{0, 10}};
  clip.parts.push_back(tracks);
  animated.project.clips.push_back(clip);
  animated.prepare();
  CharacterInstance still(animated), playing(animated);
  RigOptions play;
  play.clip = 0;
  play.clipTime = 0.5;
  const double midZone = 0.5 * animated.project.settings.ringElevationDeg;
  auto centreX = [](const CharacterFrame& frame) {
    for (const PartState& p : frame.parts) {
      if (p.part != 0) continue;
      EXPECT_TRUE(p.vertical) << "the tilt alone, at a view centre in the elevation zone";
      double x = 0;
      for (const TransitionVertex& v : p.frame->vertices) x += v.x;
      return x / static_cast<double>(p.frame->vertices.size());
    }
    return 0.0;
  };
  EXPECT_NEAR(centreX(playing.evaluate({0.0, midZone}, play)) - centreX(still.evaluate({0.0, midZone})), 10.0, 1e-6);
}

TEST_F(RingCharacter, InTheCornerTheSharesAddUpAndTheFrameIsAPureFunctionOfThePose) {
  CharacterInstance instance(*asset_), fresh(*asset_);
  const CharacterSettings& s = asset_->project.settings;
  const double centre = 0.5 * s.ringElevationDeg;
  std::vector<std::pair<double, double>> poses;
  for (double a = 5; a < 40; a += 3.1) {
    for (double e = centre - 6; e <= centre + 6; e += 2.3) poses.emplace_back(a, e);
  }
  std::vector<std::uint64_t> hashes;
  for (const auto& [a, e] : poses) {
    const CharacterFrame& f = instance.evaluate({a, e});
    double share = 0;
    int draws = 0;
    for (const PartState& p : f.parts) {
      if (p.part != 0) continue;
      share += p.opacity;
      ++draws;
    }
    EXPECT_NEAR(share, 1.0, 1e-6) << a << "/" << e;
    EXPECT_LE(draws, 4);
    FrameHash h;
    h.frame(*asset_, f);
    hashes.push_back(h.h);
  }
  for (std::size_t i = poses.size(); i-- > 0;) {
    FrameHash h;
    h.frame(*asset_, instance.evaluate({poses[i].first, poses[i].second}));
    EXPECT_EQ(h.h, hashes[i]) << "revisited in reverse";
  }
  FrameHash h;
  h.frame(*asset_, fresh.evaluate({poses[3].first, poses[3].second}));
  EXPECT_EQ(h.h, hashes[3]) << "a fresh instance";
  // Some pose is in both zones: four draws of the part.
  int most = 0;
  for (const auto& [a, e] : poses) {
    int draws = 0;
    for (const PartState& p : instance.evaluate({a, e}).parts) draws += p.part == 0;
    most = std::max(most, draws);
  }
  EXPECT_EQ(most, 4);
}

TEST(Quality, ViewCentresMatchTheTruthAndParallaxHelps) {
  test::TempDir dir;
  test::sampleCopy(dir.path());  // measureQuality builds it (in a scratch folder)
  QualityParams params;
  params.stepDeg = 22.5;        // view centres and zone centres
  params.truthSupersample = 1;  // 9 times faster; edges differ a little from the drawings
  params.elevations = {0.0};    // elevations: the test below
  params.sweepToDeg = 0;
  params.variants.resize(2);  // without the ξ variant (the same at elevation 0)
  auto report = measureQuality(dir.path() / "mannequin.json", params);
  ASSERT_TRUE(report.ok()) << report.error().message();
  const QualityCurve* bdh = nullptr;
  const QualityCurve* bdhParallax = nullptr;
  for (const QualityCurve& c : report->curves) {
    if (c.method == "bdh") bdh = &c;
    if (c.method == "bdh+parallax") bdhParallax = &c;
    if (c.method == "truth") continue;
    for (std::size_t i = 0; i < c.azimuth.size(); i += 2) {  // the view centres
      EXPECT_GT(c.iou[i], 0.98) << c.method << " at " << c.azimuth[i];
    }
  }
  ASSERT_TRUE(bdh && bdhParallax);
  double plain = 0, shifted = 0;
  for (std::size_t i = 1; i < bdh->azimuth.size(); i += 2) {  // the zone centres
    plain += bdh->iou[i];
    shifted += bdhParallax->iou[i];
  }
  EXPECT_GT(shifted, plain);
  // Writes the report and its plots.
  auto md = writeQualityReport(*report, dir.path() / "docs" / "quality.md", params);
  ASSERT_TRUE(md.ok()) << md.error().message();
  EXPECT_NE(md->find("| bdh+parallax |"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "docs" / "quality_iou.png"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "docs" / "quality_change.png"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "docs" / "quality_part_iou.png"));
  EXPECT_NE(md->find("## Per part"), std::string::npos);
  EXPECT_NE(md->find("## Elevations"), std::string::npos);
}

// Per part, centroids and elevations, cheaply: a 45° step (the view centres), three parts.
TEST(Quality, PartsCentroidsAndElevations) {
  test::TempDir dir;
  test::sampleCopy(dir.path());  // measureQuality builds it (in a scratch folder)
  QualityParams params;
  params.stepDeg = 45.0;
  params.truthSupersample = 1;
  params.elevations = {0.0, 30.0};
  params.elevationStepDeg = 90.0;
  params.sweepToDeg = 2.0;  // 3 truth renders: 0, 1 and 2 degrees
  params.parts = {"torso", "head", "upper_leg_r"};
  // Without the ring variant, whose mannequin is drawn again (20 s; RingCharacter tests the ring).
  ASSERT_EQ(params.variants.back().ringElevationDeg, 30.0);
  params.variants.pop_back();
  std::map<std::string, std::pair<int, int>> progress;  // stage: last (done, total)
  params.progress = [&](std::string_view stage, int done, int total) { progress[std::string(stage)] = {done, total}; };
  auto report = measureQuality(dir.path() / "mannequin.json", params);
  ASSERT_TRUE(report.ok()) << report.error().message();
  // Progress reached the end of every stage: 8 azimuths, 4 at 30 degrees and the 3 of the sweep
  // rendered, every method.
  EXPECT_EQ(progress["builds"], std::make_pair(3, 3));
  EXPECT_EQ(progress["truth renders"], std::make_pair(15, 15));
  ASSERT_EQ(report->sweepElevations.size(), 3u);
  EXPECT_EQ(progress["methods"].first, progress["methods"].second);
  EXPECT_GE(progress["methods"].second, 4);
  ASSERT_EQ(report->partNames.size(), 3u);
  EXPECT_EQ(report->elevationAzimuths, 4u);
  EXPECT_DOUBLE_EQ(report->elevationStepDeg, 90.0);
  for (const QualityCurve& c : report->curves) {
    ASSERT_EQ(c.partIoU.size(), 3u) << c.method;
    ASSERT_EQ(c.partIoUByAzimuth.size(), 8u) << c.method;
    ASSERT_EQ(c.elevation.meanIoU.size(), 2u) << c.method;
    EXPECT_GT(c.partPairs, 0) << c.method;
    EXPECT_GE(c.meanPartIoU, 0.0);
    EXPECT_LE(c.meanPartIoU, 1.0);
    EXPECT_GE(c.meanCentroidError, 0.0);
    EXPECT_LE(c.meanCentroidError, c.maxCentroidError + 1e-12);
    EXPECT_LT(c.maxCentroidError, 50.0) << c.method;
    for (std::size_t e = 0; e < c.elevation.meanIoU.size(); ++e) {
      EXPECT_GT(c.elevation.minIoU[e], 0.5) << c.method;
      EXPECT_LE(c.elevation.minIoU[e], c.elevation.meanIoU[e] + 1e-12);
      EXPECT_LE(c.elevation.meanIoU[e], 1.0);
      EXPECT_GT(c.elevation.meanPartIoU[e], 0.3) << c.method;
    }
    EXPECT_GE(c.elevation.sweepSmoothness, 0.0) << c.method;
    // Vertical parallax: scored for the methods with parallax, the same picture at elevation 0.
    const bool parallax = c.method.find("+parallax") != std::string::npos;
    ASSERT_EQ(c.elevationVertical.meanIoU.size(), parallax ? 2u : 0u) << c.method;
    if (parallax) {
      EXPECT_DOUBLE_EQ(c.elevationVertical.meanIoU[0], c.elevation.meanIoU[0]) << c.method;
      EXPECT_GT(c.elevationVertical.sweepSmoothness, 0.0) << c.method << ": the layers move as the camera rises";
    }
    if (c.method == "truth") {
      // The truth against itself: the scoring path gives exactly 1 and 0.
      for (double v : c.partIoU) EXPECT_DOUBLE_EQ(v, 1.0);
      EXPECT_DOUBLE_EQ(c.maxCentroidError, 0.0);
      continue;
    }
    // Elevation 0 on the coarse grid is the curve at those azimuths (the vertical scale is 1).
    double sum = 0;
    for (std::size_t i = 0; i < c.iou.size(); i += 2) sum += c.iou[i];
    EXPECT_NEAR(c.elevation.meanIoU[0], sum / 4.0, 1e-12) << c.method;
    if (c.method == "bdh+parallax") {
      // At the view centres every part is its drawing, which is the truth's own pixels.
      for (std::size_t k = 0; k < c.partIoU.size(); ++k) EXPECT_GT(c.partIoU[k], 0.95) << report->partNames[k];
      EXPECT_LT(c.meanCentroidError, 1.0);
    }
  }
  // The ξ variant: the same picture at elevation 0, another from above.
  const QualityCurve* upright = nullptr;
  const QualityCurve* leaning = nullptr;
  for (const QualityCurve& c : report->curves) {
    if (c.method == "bdh+parallax" && c.variant.empty()) upright = &c;
    if (c.method == "bdh+parallax" && c.variant == "ξ = 0.3") leaning = &c;
  }
  ASSERT_TRUE(upright && leaning);
  EXPECT_EQ(leaning->elevationVertical.meanIoU[0], upright->elevationVertical.meanIoU[0]);
  EXPECT_NE(leaning->elevationVertical.meanIoU[1], upright->elevationVertical.meanIoU[1]);
  auto md = writeQualityReport(*report, dir.path() / "quality.md", params);
  ASSERT_TRUE(md.ok()) << md.error().message();
  EXPECT_NE(md->find("| upper_leg_r |"), std::string::npos);
  EXPECT_NE(md->find("| bdh+parallax+vertical, ξ = 0.3 |"), std::string::npos);
  params.parts = {"no_such_part"};
  EXPECT_FALSE(measureQuality(dir.path() / "mannequin.json", params).ok());
}

// The automatic path as a row: the mannequin with every joint mask deleted, built afresh (the
// project's own files untouched) and scored like the painted build.
TEST(Quality, AutomaticJointsRowScoresABuildWithoutMasks) {
  test::TempDir dir;
  const auto file = test::sampleCopy(dir.path());
  const auto projectBefore = readFileText(file, 1 << 24);
  ASSERT_TRUE(projectBefore.ok());
  QualityParams params;
  params.stepDeg = 45.0;  // the view centres
  params.truthSupersample = 1;
  params.elevations = {0.0};
  params.sweepToDeg = 0;
  params.parts = {"torso", "upper_leg_r"};
  params.variants = defaultQualityVariants();
  ASSERT_EQ(params.variants.size(), 4u);
  params.variants.resize(2);  // as painted, automatic joints
  params.variants[0].methods = {"bdh+parallax"};
  auto report = measureQuality(file, params);
  ASSERT_TRUE(report.ok()) << report.error().message();
  ASSERT_EQ(report->builds.size(), 2u);
  const QualityBuildSummary& painted = report->builds[0];
  const QualityBuildSummary& automatic = report->builds[1];
  EXPECT_GT(painted.jointMasks, 0);
  EXPECT_EQ(automatic.jointMasks, 0);  // its build has no mask: the joints are the build's own
  EXPECT_EQ(automatic.transitions, painted.transitions);
  EXPECT_GT(automatic.morphs, 0);
  EXPECT_LE(automatic.certifiedMorphs, automatic.morphs);
  EXPECT_LE(automatic.morphs + automatic.crossFades + automatic.fades, automatic.transitions);  // and hidden
  const QualityCurve* bdh = nullptr;
  const QualityCurve* bdhAutomatic = nullptr;
  for (const QualityCurve& c : report->curves) {
    if (c.method == "bdh+parallax" && c.variant.empty()) bdh = &c;
    if (c.method == "bdh+parallax" && c.variant == automatic.variant) bdhAutomatic = &c;
  }
  ASSERT_TRUE(bdh && bdhAutomatic);
  EXPECT_EQ(bdhAutomatic->label(), "bdh+parallax, automatic joints");
  ASSERT_EQ(bdhAutomatic->iou.size(), bdh->iou.size());
  ASSERT_EQ(bdhAutomatic->partIoU.size(), 2u);
  for (std::size_t i = 0; i < bdhAutomatic->iou.size(); ++i) {
    EXPECT_GT(bdhAutomatic->iou[i], 0.98) << bdhAutomatic->azimuth[i];  // at the view centres: the drawings
  }
  EXPECT_GT(bdhAutomatic->partPairs, 0);
  // The project is left alone: no build folder beside it, the same JSON.
  EXPECT_FALSE(std::filesystem::exists(buildFolderFor(file)));
  EXPECT_EQ(*readFileText(file, 1 << 24), *projectBefore);
  auto md = writeQualityReport(*report, dir.path() / "quality.md", params);
  ASSERT_TRUE(md.ok()) << md.error().message();
  EXPECT_NE(md->find("| bdh+parallax, automatic joints |"), std::string::npos);
  EXPECT_NE(md->find("| automatic joints | 0 |"), std::string::npos);
}

}  // namespace
}  // namespace standee::authoring

namespace standee::authoring {
namespace {

std::uint32_t u32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

std::string& entryNamed(std::vector<PackageEntry>& entries, const std::string& name) {
  for (auto& e : entries) {
    if (e.name == name) return e.bytes;
  }
  ADD_FAILURE() << "no entry " << name;
  static std::string none;
  return none;
}

// The first 33 bytes of a PNG: enough for probePng(), which is all the loader reads before its limits.
std::string pngHeader(std::uint32_t width, std::uint32_t height) {
  std::string out = "\x89PNG\r\n\x1a\n";
  out += std::string("\0\0\0\x0dIHDR", 8);
  for (std::uint32_t v : {width, height}) {
    for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((v >> shift) & 0xff);
  }
  out += std::string("\x08\x06\0\0\0\0\0\0\0", 9);
  return out;
}

bool overlapsWithPadding(const AtlasRect& a, const AtlasRect& b) {
  return a.page == b.page && a.x < b.x + b.width + kAtlasPadding && b.x < a.x + a.width + kAtlasPadding &&
         a.y < b.y + b.height + kAtlasPadding && b.y < a.y + a.height + kAtlasPadding;
}

TEST(Package, AtlasPackerIsDeterministicPaddedAndBounded) {
  // Many drawings, more than one 4096 page; some absent; one larger than a page.
  std::vector<ImageSize> sizes;
  for (int i = 0; i < 300; ++i)
    sizes.push_back(i % 7 == 3 ? ImageSize{} : ImageSize{40 + (i * 37) % 400, 30 + (i * 53) % 500});
  sizes.push_back({5000, 100});
  const AtlasLayout layout = packAtlas(sizes);
  EXPECT_EQ(layout, packAtlas(sizes));
  ASSERT_EQ(layout.rects.size(), sizes.size());
  EXPECT_GE(layout.pages.size(), 3u);
  std::int64_t drawn = 0, pages = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const AtlasRect& r = layout.rects[i];
    if (sizes[i].width == 0) {
      EXPECT_TRUE(r.empty());
      continue;
    }
    ASSERT_FALSE(r.empty());
    EXPECT_EQ(r.width, sizes[i].width);
    EXPECT_EQ(r.height, sizes[i].height);
    const ImageSize page = layout.pages[static_cast<std::size_t>(r.page)];
    EXPECT_TRUE(r.x >= 0 && r.y >= 0 && r.x + r.width <= page.width && r.y + r.height <= page.height) << i;
    if (sizes[i].width <= kAtlasMaxSide) {
      EXPECT_LE(page.width, kAtlasMaxSide);
      EXPECT_LE(page.height, kAtlasMaxSide);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (!layout.rects[j].empty()) {
        EXPECT_FALSE(overlapsWithPadding(r, layout.rects[j])) << i << " " << j;
      }
    }
    drawn += std::int64_t{r.width} * r.height;
  }
  for (const ImageSize& p : layout.pages) pages += std::int64_t{p.width} * p.height;
  EXPECT_GT(static_cast<double>(drawn) / static_cast<double>(pages), 0.6);  // not wasteful
  // The oversize drawing has a page of its own, of its size; nothing at all gives no pages.
  EXPECT_EQ(layout.pages[static_cast<std::size_t>(layout.rects.back().page)], (ImageSize{5000, 100}));
  EXPECT_TRUE(packAtlas({}).pages.empty());
  EXPECT_TRUE(packAtlas(std::vector<ImageSize>(2)).pages.empty());
  // A few small drawings: one small page.
  const AtlasLayout small = packAtlas({{10, 20}, {30, 5}, {7, 7}});
  ASSERT_EQ(small.pages.size(), 1u);
  EXPECT_LE(small.pages[0].width * small.pages[0].height, 64 * 32);
}

TEST(Package, EntryNamesCannotLeaveThePackage) {
  for (const char* ok : {"project.json", "drawings/0/front.png", "transitions/12/rear_left.sdt", "a-b_c.d"}) {
    EXPECT_TRUE(isSafePackageName(ok)) << ok;
  }
  for (const char* bad : {"", "/etc/passwd", "../x", "a/../b", "a/./b", "a//b", "a/", "c:\\x", "a\\b", "é.png",
                          "drawings/0/front.png\n", ".."}) {
    EXPECT_FALSE(isSafePackageName(bad)) << bad;
  }
  EXPECT_FALSE(isSafePackageName(std::string(257, 'a')));
}

TEST(Package, ExportedPackageShowsTheSamePictureAsTheProject) {
  test::TempDir dir;
  const auto file = builtMannequin(dir, 4);
  PackageExportReport report;
  auto bytes = exportPackage(file, &report);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message();
  auto fromPackage = loadCharacterPackage(*bytes, "p.stdpkg");
  ASSERT_TRUE(fromPackage.ok()) << fromPackage.error().message();
  auto fromProject = loadBuiltCharacter(file);
  ASSERT_TRUE(fromProject.ok());
  // The transitions are quantised (TransitionEncoding::kRuntime): every vertex within the bound
  // of the build's at every sampled t, and the package far smaller than the exact transitions.
  EXPECT_EQ(report.exactTransitions, 0);
  EXPECT_GT(report.maxPositionChange, 0.0) << "quantised, so not exactly the build's";
  double worst = 0.0;
  std::size_t exactBytes = 0;
  ASSERT_EQ(fromPackage->transitions.size(), fromProject->transitions.size());
  for (std::size_t i = 0; i < fromProject->transitions.size(); ++i) {
    worst = std::max(worst, maxTransitionPositionChange(fromProject->transitions[i], fromPackage->transitions[i], 64));
    exactBytes += encodeTransition(fromProject->transitions[i]).size();
  }
  EXPECT_LE(worst, kMaxPackagePositionChange);
  EXPECT_LE(worst, 0.02) << "the steps leave a wide margin";
  EXPECT_LT(bytes->size() * 4, exactBytes);
  CharacterInstance a(*fromPackage), b(*fromProject);
  for (double azimuth : {0.0, 22.5, 100.0, 205.0}) {
    const Image pa = render(a, fromPackage->project, azimuth), pb = render(b, fromProject->project, azimuth);
    ASSERT_EQ(pa.rgba.size(), pb.rgba.size());
    // Sub-pixel moves flip a few edge pixels of the (unantialiased) software raster, no more.
    std::size_t covered = 0, differing = 0;
    for (std::size_t k = 3; k < pa.rgba.size(); k += 4) {
      covered += pa.rgba[k] > 0 || pb.rgba[k] > 0;
      differing += std::abs(pa.rgba[k] - pb.rgba[k]) > 8;
    }
    EXPECT_LE(differing * 200, covered) << differing << " of " << covered << " pixels at azimuth " << azimuth;
  }
  // Every entry name is safe, and the masks stayed behind.
  auto entries = decodePackage(*bytes, "p.stdpkg");
  ASSERT_TRUE(entries.ok());
  for (const auto& e : *entries) {
    EXPECT_TRUE(isSafePackageName(e.name));
    EXPECT_EQ(e.name.find("joint"), std::string::npos) << e.name;
  }
  // A package missing one transition, or whose atlas rectangle gives a drawing of another size, is refused.
  std::vector<PackageEntry> damaged = *entries;
  damaged.pop_back();
  EXPECT_FALSE(loadCharacterPackage(encodePackage(damaged), "p.stdpkg").ok());
  damaged = *entries;
  AtlasLayout smaller = fromPackage->atlas;
  --smaller.rects[0].width;
  entryNamed(damaged, kPackageAtlasTable) = encodeAtlasTable(smaller);
  auto swapped = loadCharacterPackage(encodePackage(damaged), "p.stdpkg");
  ASSERT_FALSE(swapped.ok());
  EXPECT_NE(swapped.error().what.find("another size"), std::string::npos) << swapped.error().message();
  // The drawings are in atlas pages, the same every export, and the loaded drawings are the project's.
  EXPECT_EQ(*bytes, *exportPackage(file));
  EXPECT_EQ(fromPackage->drawings, fromProject->drawings);
  EXPECT_EQ(fromPackage->atlas, fromProject->atlas);
  ASSERT_EQ(fromPackage->atlas.pages.size(), 1u);
  for (const auto& e : *entries) EXPECT_NE(e.name.rfind("drawings/", 0), 0u) << e.name;
  // Export refuses a project that was not built.
  test::TempDir other;
  EXPECT_FALSE(exportPackage(test::sampleCopy(other.path(), 0, "m.json")).ok());
}

TEST(Package, PreviousVersionWithOneImagePerDrawingStillLoads) {
  test::TempDir dir;
  const auto file = builtMannequin(dir, 4);
  auto current = loadBuiltCharacter(file);
  ASSERT_TRUE(current.ok());
  auto entries = decodePackage(*exportPackage(file), "p.stdpkg");
  ASSERT_TRUE(entries.ok());
  // Version 1: the same project and transitions, one PNG per drawing under the name the project gives it.
  auto project = parseProject(entryNamed(*entries, "project.json"), "project.json");
  ASSERT_TRUE(project.ok());
  std::vector<PackageEntry> v1;
  for (const auto& e : *entries) {
    if (e.name.rfind("atlas/", 0) != 0) v1.push_back(e);
  }
  for (std::size_t p = 0; p < project->project.parts.size(); ++p) {
    for (View view : kAllViews) {
      const PartView& pv = project->project.parts[p].view(view);
      if (pv.absent) continue;
      const auto png = encodePng(current->drawing(static_cast<int>(p), view));
      v1.push_back({pv.drawing, std::string(png.begin(), png.end())});
    }
  }
  const std::string bytes = encodePackage(v1, 1);
  ASSERT_EQ(bytes[8], 1);
  auto old = loadCharacterPackage(bytes, "old.stdpkg");
  ASSERT_TRUE(old.ok()) << old.error().message();
  EXPECT_EQ(old->drawings, current->drawings);
  EXPECT_EQ(old->atlas, current->atlas);  // packed on load, as for a project
  // The same transitions as the current package's (quantised alike): the same picture.
  auto currentPackage = loadCharacterPackage(encodePackage(*entries), "p.stdpkg");
  ASSERT_TRUE(currentPackage.ok()) << currentPackage.error().message();
  CharacterInstance a(*old), b(*currentPackage);
  for (double azimuth : {0.0, 22.5, 205.0}) {
    EXPECT_EQ(render(a, old->project, azimuth).rgba, render(b, currentPackage->project, azimuth).rgba) << azimuth;
  }
  // A version-1 package missing a drawing is refused, naming it.
  v1.pop_back();
  auto missing = loadCharacterPackage(encodePackage(v1, 1), "old.stdpkg");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().what.find("not in the package"), std::string::npos) << missing.error().message();
}

TEST(Package, HostileAtlasTablesAndPagesAreRefusedNamingTheEntry) {
  test::TempDir dir;
  const auto file = builtMannequin(dir, 4);
  auto bytes = exportPackage(file);
  ASSERT_TRUE(bytes.ok());
  auto good = decodePackage(*bytes, "p.stdpkg");
  ASSERT_TRUE(good.ok());
  auto asset = loadCharacterPackage(*bytes, "p.stdpkg");
  ASSERT_TRUE(asset.ok());
  const AtlasLayout& atlas = asset->atlas;
  const std::string table = entryNamed(*good, kPackageAtlasTable);
  auto refused = [&](const std::vector<PackageEntry>& entries, const std::string& entry, const std::string& words) {
    auto loaded = loadCharacterPackage(encodePackage(entries), "p.stdpkg");
    ASSERT_FALSE(loaded.ok()) << words;
    EXPECT_EQ(loaded.error().file, "p.stdpkg");
    EXPECT_EQ(loaded.error().where, entry) << loaded.error().message();
    EXPECT_NE(loaded.error().what.find(words), std::string::npos) << loaded.error().message();
  };
  auto with = [&](const std::string& name, const std::string& value) {
    std::vector<PackageEntry> entries = *good;
    entryNamed(entries, name) = value;
    return entries;
  };
  auto put32 = [](std::string s, std::size_t at, std::uint32_t v) {
    std::memcpy(s.data() + at, &v, 4);
    return s;
  };
  // The table: damaged header, newer version, absurd and mismatched counts, truncation.
  refused(with(kPackageAtlasTable, "STDATLAS"), kPackageAtlasTable, "bad header");
  refused(with(kPackageAtlasTable, put32(table, 8, 7)), kPackageAtlasTable, "version 7");
  refused(with(kPackageAtlasTable, put32(table, 12, 0xffffffffu)), kPackageAtlasTable, "absurd atlas page count");
  refused(with(kPackageAtlasTable, put32(table, 16, 0xffffffffu)), kPackageAtlasTable, "absurd rectangle count");
  refused(with(kPackageAtlasTable, table.substr(0, table.size() - 3)), kPackageAtlasTable, "truncated");
  refused(with(kPackageAtlasTable, table + "x"), kPackageAtlasTable, "unexpected bytes");
  // Rectangles: outside the page, overflowing, naming a view that is absent or a part that does not
  // exist, twice the same drawing, a drawing without one, a page that does not exist.
  AtlasLayout bad = atlas;
  bad.rects[0].x = atlas.pages[0].width - bad.rects[0].width + 1;
  refused(with(kPackageAtlasTable, encodeAtlasTable(bad)), kPackageAtlasTable, "not inside page 0");
  const std::size_t rect0 = 20;  // the first rectangle's record; fields part, view, page, x, y, w, h
  refused(with(kPackageAtlasTable, put32(table, rect0 + 12, 0xfffffff0u)), kPackageAtlasTable, "not inside");
  refused(with(kPackageAtlasTable, put32(table, rect0 + 20, 0)), kPackageAtlasTable, "not inside");
  refused(with(kPackageAtlasTable, put32(table, rect0, 4)), kPackageAtlasTable, "does not have");
  refused(with(kPackageAtlasTable, put32(table, rect0 + 4, 8)), kPackageAtlasTable, "does not have");
  refused(with(kPackageAtlasTable, put32(table, rect0 + 8, 1)), kPackageAtlasTable, "no page 1");
  std::size_t absentSlot = 0;
  while (!atlas.rects[absentSlot].empty()) ++absentSlot;
  bad = atlas;
  std::swap(bad.rects[absentSlot], bad.rects[absentSlot - 1]);
  refused(with(kPackageAtlasTable, encodeAtlasTable(bad)), kPackageAtlasTable, "absent in that view");
  std::string twice = put32(table, 16, u32(table, 16) + 1) + table.substr(table.size() - 28);
  refused(with(kPackageAtlasTable, twice), kPackageAtlasTable, "a second rectangle");
  std::string fewer = put32(table, 16, u32(table, 16) - 1).substr(0, table.size() - 28);
  refused(with(kPackageAtlasTable, fewer), kPackageAtlasTable, "no rectangle for part");
  // Pages: missing, not a PNG, a page no drawing is on, over the size limits before any decoding.
  std::vector<PackageEntry> entries = *good;
  std::erase_if(entries, [](const PackageEntry& e) { return e.name == "atlas/0.png"; });
  refused(entries, "atlas/0.png", "not in the package");
  {
    auto loaded = loadCharacterPackage(encodePackage(with("atlas/0.png", "not a png")), "p.stdpkg");
    ASSERT_FALSE(loaded.ok());
    EXPECT_NE(loaded.error().message().find("p.stdpkg:atlas/0.png"), std::string::npos) << loaded.error().message();
  }
  entries = with(kPackageAtlasTable, put32(table, 12, 2));
  entries.push_back(PackageEntry{"atlas/1.png", entryNamed(entries, "atlas/0.png")});
  refused(entries, "atlas/1.png", "a page no drawing is on");
  // Nine pages each claiming 8192 x 4096 (128 MiB): over 1 GiB together, refused from their headers.
  entries = with(kPackageAtlasTable, put32(table, 12, 9));
  entryNamed(entries, "atlas/0.png") = pngHeader(8192, 4096);
  for (int page = 1; page < 9; ++page)
    entries.push_back(PackageEntry{packageAtlasPageName(page), pngHeader(8192, 4096)});
  refused(entries, "atlas/8.png", "MiB decoded");
  // And the package has to have a table.
  entries = *good;
  std::erase_if(entries, [](const PackageEntry& e) { return e.name == kPackageAtlasTable; });
  refused(entries, kPackageAtlasTable, "no atlas table");
}

}  // namespace
}  // namespace standee::authoring
