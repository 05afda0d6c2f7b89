#include "standee/runtime/project_json.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <random>

#include "test_support.h"

namespace standee {
namespace {

// ---- generated projects (property tests) -----------------------------------------------------

class ProjectGenerator {
 public:
  explicit ProjectGenerator(unsigned seed) : random_(seed) {}

  Project make() {
    Project p;
    p.name = word() + " " + word();
    p.canvasWidth = integer(1, 4096);
    p.canvasHeight = integer(1, 4096);
    p.anchor = point();
    p.pixelsPerUnit = real(0.5, 1000);
    p.depthUnitPx = real(0, 100);
    p.settings = {real(0.01, 10), real(0, 1), real(0.5, 22.5)};
    const int parts = integer(0, 12);
    for (int i = 0; i < parts; ++i) p.parts.push_back(part("part_" + std::to_string(i) + "." + partWord()));
    if (p.hasRing()) {
      p.settings.ringElevationDeg = real(2, 80);
      p.settings.ringZoneHalfWidthDeg = real(0.6, std::min(40.0, p.settings.ringElevationDeg / 2));
    }
    if (!p.parts.empty() && coin()) p.lambdaZeroPart = p.parts[static_cast<std::size_t>(integer(0, parts - 1))].name;
    if (!p.parts.empty() && integer(0, 2) == 0) {
      const int clips = integer(1, 2);
      for (int i = 0; i < clips; ++i) p.clips.push_back(clip(p, "clip_" + std::to_string(i) + "." + partWord()));
    }
    return p;
  }

 private:
  Part part(std::string name) {
    Part part;
    part.name = std::move(name);
    if (coin()) part.overrides.zeta = real(0.01, 5);
    if (coin()) part.overrides.xi = real(0, 1);
    if (coin()) part.overrides.thresholdHalfWidthDeg = real(0.1, 22.5);
    for (View view : kAllViews) {
      PartView& pv = part.view(view);
      if (integer(0, 5) == 0) {
        pv.absent = true;  // absent views carry nothing else (canonical form, docs/format.md)
        continue;
      }
      pv.drawing = "drawings/" + part.name + "/" + std::string(viewName(view)) + " é.png";
      pv.placement = point();
      for (std::size_t slot = 0; slot < 2; ++slot) {
        if (!coin()) continue;
        pv.jointMasks[slot] = "masks/" + word() + ".png";
        pv.jointMaskProposed[slot] = integer(0, 3) == 0;
      }
      pv.lambda = real(-10, 10);
      pv.lambdaOverride = coin();
      pv.drawOrder = integer(-50, 50);
      pv.drawOrderOverride = coin();
      if (integer(0, 5) == 0) {
        const int frames = integer(1, 3);
        for (int k = 0; k < frames; ++k) {
          DrawingFrame frame;
          frame.drawing = "frames/" + part.name + "/" + std::to_string(k) + ".png";
          frame.placement = point();
          if (coin()) {
            frame.jointMasks[1] = "frames/" + word() + ".png";
            frame.jointMaskProposed[1] = coin();
          }
          pv.frames.push_back(frame);
        }
      }
    }
    if (integer(0, 3) == 0) {
      // Some views drawn from above (or hidden from above); no frames there.
      for (View view : kAllViews) {
        if (coin()) continue;
        PartView above;
        if (integer(0, 3) == 0) {
          above.absent = true;
        } else {
          above.drawing = "ring/" + part.name + "/" + std::string(viewName(view)) + ".png";
          above.placement = point();
          if (coin()) above.jointMasks[0] = "ring/" + word() + ".png";
          above.lambda = real(-10, 10);
          above.drawOrder = integer(-50, 50);
        }
        part.ring[static_cast<std::size_t>(viewIndex(view))] = above;
      }
    }
    const int pins = integer(0, 4);
    for (int i = 0; i < pins; ++i) {
      const View a = viewAt(integer(0, 7));
      part.pins.push_back({{a, coin() ? nextView(a) : previousView(a)}, {point(), point()}});
    }
    return part;
  }

  Clip clip(const Project& p, std::string name) {
    Clip c;
    c.name = std::move(name);
    c.duration = real(0.1, 10);
    c.frameRate = coin() ? 0 : real(1, 60);
    c.mode = static_cast<ClipMode>(integer(0, 2));
    for (const Part& part : p.parts) {
      if (coin()) continue;
      PartTracks tracks;
      tracks.part = part.name;
      for (View view : kAllViews) {
        ViewTrack& track = tracks.view(view);
        if (integer(0, 3) == 0) continue;  // at rest in this view
        track.pivotX = real(-500, 500);
        track.pivotY = real(-500, 500);
        for (Channel channel : kAllChannels) {
          if (coin()) continue;
          const int drawings = part.view(view).drawingCount();
          if (channel == Channel::Drawing && drawings < 2) continue;
          double t = real(0, c.duration / 4);
          const int keys = integer(1, 4);
          for (int k = 0; k < keys && t <= c.duration; ++k) {
            Key key;
            key.time = t;
            key.interpolation =
                channel == Channel::Drawing ? KeyInterpolation::Step : static_cast<KeyInterpolation>(integer(0, 2));
            key.value = channel == Channel::Drawing   ? integer(0, drawings - 1)
                        : channel == Channel::Opacity ? real(0, 1)
                                                      : real(-90, 90);
            track.keys(channel).push_back(key);
            t += 0.01 + real(0, c.duration / 4);
          }
        }
      }
      // Views 5..7 sometimes share 1..3's tracks (mirrored or not) when those have their own.
      for (int v = 5; v < 8; ++v) {
        const View source = viewAt(8 - v);
        if (integer(0, 2) != 0) continue;
        ViewTrack& track = tracks.view(viewAt(v));
        track = ViewTrack{};
        track.sharedFrom = source;
        track.mirrored = coin();
        track.pivotX = real(-500, 500);
      }
      c.parts.push_back(std::move(tracks));
    }
    return c;
  }

  std::string word() {
    static const char* words[] = {"head", "Arm", "leg-2", "tail", "x", "ŝpirito", "a\"quote", "back\\slash"};
    return words[integer(0, 7)];
  }
  std::string partWord() {
    static const char* words[] = {"head", "Arm", "leg-2", "tail", "x", "eye.l"};
    return words[integer(0, 5)];
  }
  Vec2 point() { return {real(-5000, 5000), real(-5000, 5000)}; }
  bool coin() { return integer(0, 1) == 1; }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(random_); }
  double real(double lo, double hi) {
    // Mix "round" values with full-precision ones: both must survive the text round trip.
    const double x = std::uniform_real_distribution<double>(lo, hi)(random_);
    return coin() ? x : std::clamp(std::round(x * 10) / 10, lo, hi);
  }
  std::mt19937 random_;
};

TEST(ProjectJsonProperty, LoadOfSaveIsIdentityAndResaveIsByteStable) {
  for (unsigned seed = 1; seed <= 300; ++seed) {
    const Project project = ProjectGenerator(seed).make();
    const std::string text = projectToJson(project);
    auto loaded = parseProject(text, "generated.json");
    ASSERT_TRUE(loaded.ok()) << "seed " << seed << ": " << loaded.error().message() << "\n" << text;
    EXPECT_TRUE(loaded->warnings.empty()) << "seed " << seed;
    EXPECT_EQ(loaded->project, project) << "seed " << seed;
    EXPECT_EQ(projectToJson(loaded->project), text) << "seed " << seed;
  }
}

TEST(ProjectJsonProperty, GeneratorCoversTheFormat) {
  // The property above is only as good as its inputs: check they exercise every feature.
  bool absent = false, mask = false, pins = false, overrides = false, noParts = false, proposed = false,
       zeroPart = false, pinnedOrder = false, frames = false, clips = false, shared = false, mirrored = false,
       drawingKeys = false, smooth = false, ring = false, ringAbsent = false;
  for (unsigned seed = 1; seed <= 300; ++seed) {
    const Project p = ProjectGenerator(seed).make();
    noParts = noParts || p.parts.empty();
    zeroPart = zeroPart || !p.lambdaZeroPart.empty();
    clips = clips || !p.clips.empty();
    for (const Clip& clip : p.clips) {
      for (const PartTracks& tracks : clip.parts) {
        for (const ViewTrack& track : tracks.views) {
          shared = shared || (track.sharedFrom && !track.mirrored);
          mirrored = mirrored || track.mirrored;
          drawingKeys = drawingKeys || !track.keys(Channel::Drawing).empty();
          for (const Key& key : track.keys(Channel::Rotation))
            smooth = smooth || key.interpolation == KeyInterpolation::Smooth;
        }
      }
    }
    for (const Part& part : p.parts) {
      pins = pins || !part.pins.empty();
      for (const auto& above : part.ring) {
        ring = ring || (above && !above->absent);
        ringAbsent = ringAbsent || (above && above->absent);
      }
      overrides = overrides || part.overrides.zeta.has_value();
      for (const PartView& pv : part.views) {
        absent = absent || pv.absent;
        mask = mask || !pv.jointMasks[1].empty();
        proposed = proposed || pv.jointMaskProposed[0];
        pinnedOrder = pinnedOrder || pv.drawOrderOverride;
        frames = frames || !pv.frames.empty();
      }
    }
  }
  EXPECT_TRUE(absent && mask && pins && overrides && noParts && proposed && zeroPart && pinnedOrder);
  EXPECT_TRUE(frames && clips && shared && mirrored && drawingKeys && smooth);
  EXPECT_TRUE(ring && ringAbsent);
}

TEST(ProjectJson, TheBundledSampleRoundTripsByteForByte) {
  const std::string text = test::readText(test::mannequinProject());
  ASSERT_FALSE(text.empty());
  auto loaded = parseProject(text, "mannequin.json");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  EXPECT_EQ(loaded->project.parts.size(), 19u);
  EXPECT_EQ(projectToJson(loaded->project), text);
}

// ---- diagnostics -----------------------------------------------------------------------------

nlohmann::ordered_json sampleJson() {
  Project project = ProjectGenerator(7).make();
  if (project.parts.empty()) project = ProjectGenerator(8).make();
  return nlohmann::ordered_json::parse(projectToJson(project));
}

ProjectDiagnostics parse(const nlohmann::ordered_json& json) {
  return parseProjectDiagnostics(json.dump(), "p.json", nullptr);
}

bool hasError(const ProjectDiagnostics& d, const std::string& where, const std::string& fragment) {
  for (const Error& e : d.errors) {
    if (e.file == "p.json" && e.where == where && e.what.find(fragment) != std::string::npos) return true;
  }
  return false;
}

std::string listed(const ProjectDiagnostics& d) {
  std::string text;
  for (const Error& e : d.errors) text += "error: " + e.message() + "\n";
  for (const Error& w : d.warnings) text += "warning: " + w.message() + "\n";
  return text;
}

TEST(ProjectJsonErrors, MissingFieldNamesItsJsonPointer) {
  auto json = sampleJson();
  json["parts"][0]["views"]["front"].erase("placement");
  json["parts"][0]["views"]["front"]["absent"] = false;
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/parts/0/views/front/placement", "missing required field")) << listed(d);
}

TEST(ProjectJsonErrors, WrongTypesAreNamed) {
  auto json = sampleJson();
  json["character"]["canvas"]["width"] = "wide";
  json["character"]["zeta"] = -1;
  json["parts"][0]["name"] = 12;
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/character/canvas/width", "expected an integer, found a string")) << listed(d);
  EXPECT_TRUE(hasError(d, "/character/zeta", "outside (0")) << listed(d);
  EXPECT_TRUE(hasError(d, "/parts/0/name", "expected a string, found a number")) << listed(d);
}

TEST(ProjectJsonErrors, UnknownFieldsWarnAndStillLoad) {
  auto json = sampleJson();
  json["character"]["colour"] = "blue";
  json["extra"] = {1, 2};
  Project out;
  const auto d = parseProjectDiagnostics(json.dump(), "p.json", &out);
  EXPECT_TRUE(d.ok()) << listed(d);
  ASSERT_EQ(d.warnings.size(), 2u) << listed(d);
  EXPECT_EQ(d.warnings[0].where, "/extra");
  EXPECT_EQ(d.warnings[1].where, "/character/colour");
  EXPECT_FALSE(out.parts.empty());
}

TEST(ProjectJsonErrors, MissingViewIsAnErrorThatSaysHowToMarkAbsence) {
  auto json = sampleJson();
  json["parts"][0]["views"].erase("rear_left");
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/parts/0/views/rear_left", "missing view 'rear_left'")) << listed(d);
  EXPECT_TRUE(hasError(d, "/parts/0/views/rear_left", "absent")) << listed(d);
}

TEST(ProjectJsonErrors, JointMaskMustFaceANeighbour) {
  auto json = sampleJson();
  json["parts"][0]["views"]["front"] = {
      {"drawing", "a.png"}, {"placement", {0, 0}}, {"jointMasks", {{"rear", "m.png"}}}};
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/parts/0/views/front/jointMasks/rear", "not a neighbour of 'front'")) << listed(d);
}

TEST(ProjectJsonErrors, DuplicatePartNamesAndBadNames) {
  auto json = sampleJson();
  json["parts"].push_back(json["parts"][0]);
  json["parts"][0]["name"] = "../evil";
  json["parts"][1]["name"] = json["parts"][json["parts"].size() - 1]["name"];
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/parts/0/name", "must be non-empty")) << listed(d);
  EXPECT_TRUE(hasError(d, "/parts/" + std::to_string(json["parts"].size() - 1) + "/name", "duplicate part name"))
      << listed(d);
}

TEST(ProjectJsonErrors, LambdaZeroPartMustNameAPart) {
  auto json = sampleJson();
  json["character"]["lambdaZeroPart"] = "nobody";
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/character/lambdaZeroPart", "no part is named 'nobody'")) << listed(d);
}

TEST(ProjectJsonErrors, ProposedMasksMustExistAndFaceANeighbour) {
  auto json = sampleJson();
  json["parts"][0]["views"]["front"] = {{"drawing", "a.png"},
                                        {"placement", {0, 0}},
                                        {"jointMasks", {{"front_left", "m.png"}}},
                                        {"proposedJointMasks", {"front_right", "rear"}}};
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/parts/0/views/front/proposedJointMasks/0", "no such mask")) << listed(d);
  EXPECT_TRUE(hasError(d, "/parts/0/views/front/proposedJointMasks/1", "neighbouring view")) << listed(d);
}

TEST(ProjectJsonErrors, AbsolutePathsAreRefused) {
  auto json = sampleJson();
  json["parts"][0]["views"]["front"] = {{"drawing", "/etc/passwd"}, {"placement", {0, 0}}};
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/parts/0/views/front/drawing", "must be relative")) << listed(d);
}

TEST(ProjectJsonErrors, PinsJoinNeighbouringViews) {
  auto json = sampleJson();
  json["parts"][0]["pins"] = {{{"views", {"front", "rear"}}, {"points", {{0, 0}, {1, 1}}}}};
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/parts/0/pins/0/views", "not neighbours")) << listed(d);
}

TEST(ProjectJsonErrors, MalformedJsonGivesLineAndColumn) {
  const std::string text = "{\n  \"format\": {\"name\": \"standee-project\", \"version\": 1},\n  \"parts\": [,]\n}\n";
  const auto d = parseProjectDiagnostics(text, "p.json", nullptr);
  ASSERT_EQ(d.errors.size(), 1u);
  EXPECT_EQ(d.errors[0].where, "line 3, column 13");
  EXPECT_NE(d.errors[0].what.find("malformed JSON"), std::string::npos) << d.errors[0].message();
}

// Found by fuzzing: the parser refuses a number beyond a double's range with out_of_range, which
// escaped the loader (only syntax errors were caught).
TEST(ProjectJsonErrors, NumberBeyondADoubleIsAnErrorNotAnException) {
  std::string text = sampleJson().dump(2);
  const auto at = text.find("\"zeta\": ");
  ASSERT_NE(at, std::string::npos);
  text.insert(at + 8, "1e999, \"was\": ");
  for (const std::string& input : {std::string("1e999"), text}) {
    ProjectDiagnostics d;
    EXPECT_NO_THROW(d = parseProjectDiagnostics(input, "p.json", nullptr));
    ASSERT_EQ(d.errors.size(), 1u);
    EXPECT_NE(d.errors[0].what.find("malformed JSON"), std::string::npos) << d.errors[0].message();
    EXPECT_EQ(d.errors[0].file, "p.json");
  }
}

TEST(ProjectJsonErrors, DeepNestingIsRefusedBeforeParsing) {
  const std::string text = std::string(100000, '[') + std::string(100000, ']');
  const auto d = parseProjectDiagnostics(text, "p.json", nullptr);
  ASSERT_EQ(d.errors.size(), 1u);
  EXPECT_NE(d.errors[0].what.find("nesting"), std::string::npos);
}

TEST(ProjectJsonErrors, NewerVersionIsRefusedWithAReason) {
  auto json = sampleJson();
  json["format"]["version"] = kProjectFormatVersion + 1;
  const auto d = parse(json);
  ASSERT_EQ(d.errors.size(), 1u) << listed(d);
  EXPECT_EQ(d.errors[0].where, "/format/version");
  EXPECT_NE(d.errors[0].what.find("newer Standee"), std::string::npos);
}

TEST(ProjectJsonErrors, OtherFormatsAreNamed) {
  auto json = sampleJson();
  json["format"]["name"] = "inochi2d-puppet";
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/format/name", "'inochi2d-puppet' file")) << listed(d);
  EXPECT_FALSE(parseProjectDiagnostics("[1, 2]", "p.json", nullptr).ok());
}

TEST(ProjectJsonErrors, LoadingANewerFileLeavesItUntouched) {
  test::TempDir dir;
  auto json = sampleJson();
  json["format"]["version"] = 99;
  const std::string text = json.dump(2);
  test::writeText(dir / "new.json", text);
  const auto before = std::filesystem::last_write_time(dir / "new.json");
  auto loaded = loadProject(dir / "new.json");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(test::readText(dir / "new.json"), text);
  EXPECT_EQ(std::filesystem::last_write_time(dir / "new.json"), before);
  EXPECT_EQ(loaded.error().file, (dir / "new.json").generic_string());
}

// ---- migration hook --------------------------------------------------------------------------

Status renameField(nlohmann::ordered_json& document) {
  if (!document.contains("old")) return Error{"", "/old", "expected the v1 field"};
  document["new"] = document["old"];
  document.erase("old");
  return Done{};
}

Status addDefault(nlohmann::ordered_json& document) {
  document["added"] = 3;
  return Done{};
}

TEST(Migration, RunsEveryStepInOrderAndBumpsTheVersion) {
  const MigrationStep steps[] = {{2, &addDefault}, {1, &renameField}};
  nlohmann::ordered_json document = {{"format", {{"name", "x"}, {"version", 1}}}, {"old", "v"}};
  ASSERT_TRUE(migrateDocument(document, 1, 3, steps, "f.json").ok());
  EXPECT_EQ(document["format"]["version"], 3);
  EXPECT_EQ(document["new"], "v");
  EXPECT_EQ(document["added"], 3);
  EXPECT_FALSE(document.contains("old"));
}

TEST(Migration, AMissingStepOrAFailingStepIsAnError) {
  const MigrationStep steps[] = {{1, &renameField}};
  nlohmann::ordered_json document = {{"format", {{"version", 1}}}};
  auto failed = migrateDocument(document, 1, 2, steps, "f.json");
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.error().what, "expected the v1 field");
  auto missing = migrateDocument(document, 1, 3, {}, "f.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().what.find("no migration from format version 1"), std::string::npos);
  ASSERT_EQ(projectMigrations().size(), 3u);
  EXPECT_EQ(projectMigrations()[0].fromVersion, 1);
  EXPECT_EQ(projectMigrations()[1].fromVersion, 2);
  EXPECT_EQ(projectMigrations()[2].fromVersion, 3);
}

// ---- version 2: clips and drawing frames (docs/animation.md) ---------------------------------

// A project with one part that has two drawings in the front view, and a clip.
nlohmann::ordered_json animatedJson() {
  Project project = ProjectGenerator(7).make();
  if (project.parts.empty()) project = ProjectGenerator(8).make();
  for (Part& p : project.parts) p.ring = {};  // version 4
  Part& part = project.parts[0];
  part.view(View::Front) = PartView{};
  part.view(View::Front).drawing = "a.png";
  part.view(View::Front).frames.push_back({"b.png", {3, 4}, {}, {}});
  project.clips.clear();
  Clip clip;
  clip.name = "walk";
  clip.duration = 2;
  PartTracks tracks;
  tracks.part = part.name;
  tracks.view(View::Front).keys(Channel::Drawing) = {{0, 0, KeyInterpolation::Step}, {1, 1, KeyInterpolation::Step}};
  tracks.view(View::Front).keys(Channel::Rotation) = {{0, 0, KeyInterpolation::Smooth}, {2, 30}};
  clip.parts.push_back(tracks);
  project.clips.push_back(clip);
  return nlohmann::ordered_json::parse(projectToJson(project));
}

TEST(ProjectJsonVersion2, OnlyAnimatedProjectsAreWrittenAsVersion2) {
  Project generated = ProjectGenerator(7).make();
  generated.clips.clear();
  for (Part& part : generated.parts) {
    for (PartView& view : part.views) view.frames.clear();
    part.ring = {};
  }
  const auto plain = nlohmann::ordered_json::parse(projectToJson(generated));
  EXPECT_EQ(plain["format"]["version"], 1) << "a project without clips or frames stays readable by v1 readers";
  EXPECT_EQ(animatedJson()["format"]["version"], 2);
  // A version 1 file loads (migrated) and saves as version 1 again.
  Project loaded;
  ASSERT_TRUE(parseProjectDiagnostics(plain.dump(), "p.json", &loaded).ok());
  EXPECT_FALSE(loaded.animated());
  EXPECT_EQ(nlohmann::ordered_json::parse(projectToJson(loaded))["format"]["version"], 1);
  Project animated;
  const auto d = parseProjectDiagnostics(animatedJson().dump(), "p.json", &animated);
  ASSERT_TRUE(d.ok()) << listed(d);
  ASSERT_EQ(animated.clips.size(), 1u);
  EXPECT_EQ(animated.parts[0].view(View::Front).drawingCount(), 2);
}

TEST(ProjectJsonVersion2, KeysMustIncreaseAndStayInTheClip) {
  auto json = animatedJson();
  auto& rotation = json["clips"][0]["tracks"][0]["views"]["front"]["channels"]["rotation"];
  rotation.push_back({1.5, 10});  // before the last key (2 s)
  rotation.push_back({3, 10});    // after the clip's end
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/clips/0/tracks/0/views/front/channels/rotation/2/0", "must increase")) << listed(d);
  EXPECT_TRUE(hasError(d, "/clips/0/tracks/0/views/front/channels/rotation/3/0", "is outside [0.0, 2.0]")) << listed(d);
  EXPECT_FALSE(hasError(d, "/clips/0/tracks/0/views/front/channels/rotation/3/0", "must increase")) << listed(d);
}

TEST(ProjectJsonVersion2, DrawingKeysNameDrawingsTheViewHas) {
  auto json = animatedJson();
  auto& drawing = json["clips"][0]["tracks"][0]["views"]["front"]["channels"]["drawing"];
  drawing[1][1] = 2;
  auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/clips/0/tracks/0/views/front/channels/drawing", "has 2 drawings in view 'front'"))
      << listed(d);
  drawing[1][1] = 0.5;
  d = parse(json);
  EXPECT_TRUE(hasError(d, "/clips/0/tracks/0/views/front/channels/drawing/1/1", "whole number")) << listed(d);
  drawing[1] = {1, 1, "linear"};
  d = parse(json);
  EXPECT_TRUE(hasError(d, "/clips/0/tracks/0/views/front/channels/drawing/1/2", "step")) << listed(d);
}

TEST(ProjectJsonVersion2, SharedTracksAreOneLevelDeep) {
  auto json = animatedJson();
  auto& views = json["clips"][0]["tracks"][0]["views"];
  views["front_left"] = {{"sameAs", "front_right"}, {"mirrored", true}};
  views["front_right"] = {{"sameAs", "front"}, {"mirrored", true}};
  views["left"] = {{"sameAs", "left"}};
  views["right"] = {{"mirrored", true}};
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/clips/0/tracks/0/views/front_left/sameAs", "shares another view's track")) << listed(d);
  EXPECT_TRUE(hasError(d, "/clips/0/tracks/0/views/left/sameAs", "same as itself")) << listed(d);
  EXPECT_TRUE(hasError(d, "/clips/0/tracks/0/views/right/mirrored", "sameAs")) << listed(d);
  EXPECT_FALSE(hasError(d, "/clips/0/tracks/0/views/front_right/sameAs", "")) << listed(d);
}

TEST(ProjectJsonVersion2, ClipsNamePartsAndModesThatExist) {
  auto json = animatedJson();
  json["clips"][0]["tracks"][0]["part"] = "tentacle";
  json["clips"][0]["mode"] = "bounce";
  json["clips"][0]["duration"] = 0;
  json["clips"].push_back(json["clips"][0]);
  json["clips"][0]["tracks"][0]["views"]["front"]["channels"]["wobble"] = nlohmann::ordered_json::array();
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/clips/0/tracks/0/part", "no part is named 'tentacle'")) << listed(d);
  EXPECT_TRUE(hasError(d, "/clips/0/mode", "'bounce' is not a clip mode")) << listed(d);
  EXPECT_TRUE(hasError(d, "/clips/0/duration", "outside (0")) << listed(d);
  EXPECT_TRUE(hasError(d, "/clips/1/name", "duplicate clip name 'walk'")) << listed(d);
  EXPECT_TRUE(hasError(d, "/clips/0/tracks/0/views/front/channels/wobble", "not a channel")) << listed(d);
}

TEST(ProjectJsonVersion2, FramesNeedADrawingAndAPlacement) {
  auto json = animatedJson();
  json["parts"][0]["views"]["front"]["frames"][0].erase("placement");
  json["parts"][0]["views"]["front"]["frames"].push_back({{"drawing", "/abs.png"}, {"placement", {0, 0}}});
  const auto d = parse(json);
  EXPECT_TRUE(hasError(d, "/parts/0/views/front/frames/0/placement", "missing required field")) << listed(d);
  EXPECT_TRUE(hasError(d, "/parts/0/views/front/frames/1/drawing", "relative")) << listed(d);
}

TEST(ProjectJsonErrors, ARingOutsideItsRulesIsNamed) {
  auto json = sampleJson();
  json["format"]["version"] = 4;
  json["character"]["ring"] = {{"elevationDeg", 20.0}, {"zoneHalfWidthDeg", 12.0}};
  json["parts"][0]["ring"] = {
      {"sideways", {{"absent", true}}},
      {"front",
       {{"drawing", "a.png"}, {"placement", {0, 0}}, {"frames", {{{"drawing", "b.png"}, {"placement", {0, 0}}}}}}}};
  const ProjectDiagnostics d = parse(json);
  EXPECT_TRUE(hasError(d, "/character/ring/zoneHalfWidthDeg", "at most half")) << listed(d);
  EXPECT_TRUE(hasError(d, "/parts/0/ring/sideways", "not a view name")) << listed(d);
  EXPECT_TRUE(hasError(d, "/parts/0/ring/front/frames", "no drawing frames")) << listed(d);
}

TEST(ProjectExpansion, ARingIsAPartOfItsOwnThatHoldsTheLevelDrawingsWhereNothingIsDrawnFromAbove) {
  Project project = ProjectGenerator(11).make();
  ASSERT_FALSE(project.parts.empty());
  for (Part& part : project.parts) part.ring = {};
  Part& first = project.parts.front();
  first.view(View::Front).absent = false;
  first.view(View::Front).drawing = "front.png";
  first.view(View::Front).frames.clear();
  PartView above;
  above.drawing = "front_above.png";
  above.lambda = 3;
  first.ring[static_cast<std::size_t>(viewIndex(View::Front))] = above;
  PartView hidden;
  hidden.absent = true;
  first.ring[static_cast<std::size_t>(viewIndex(View::Rear))] = hidden;
  const FrameExpansion expansion = expandDrawingFrames(project);
  const int ring = expansion.layout.ringPart.front();
  ASSERT_GE(ring, static_cast<int>(project.parts.size()));
  const Part& ringPart = expansion.project.parts[static_cast<std::size_t>(ring)];
  EXPECT_EQ(ringPart.name, first.name + "@ring");
  EXPECT_EQ(ringPart.view(View::Front).drawing, "front_above.png");
  EXPECT_DOUBLE_EQ(ringPart.view(View::Front).lambda, 3);
  EXPECT_TRUE(ringPart.view(View::Rear).absent);
  PartView level = first.view(View::Left);
  level.frames.clear();
  EXPECT_EQ(ringPart.view(View::Left), level) << "not drawn from above: the level drawing";
  for (std::size_t p = 1; p < project.parts.size(); ++p) EXPECT_EQ(expansion.layout.ringPart[p], -1);
  for (const Part& part : expansion.project.parts) EXPECT_FALSE(part.hasRing()) << "expanded parts carry no ring";
}

}  // namespace
}  // namespace standee
