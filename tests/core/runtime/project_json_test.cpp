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
    if (!p.parts.empty() && coin()) p.lambdaZeroPart = p.parts[static_cast<std::size_t>(integer(0, parts - 1))].name;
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
    }
    const int pins = integer(0, 4);
    for (int i = 0; i < pins; ++i) {
      const View a = viewAt(integer(0, 7));
      part.pins.push_back({{a, coin() ? nextView(a) : previousView(a)}, {point(), point()}});
    }
    return part;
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
       zeroPart = false, pinnedOrder = false;
  for (unsigned seed = 1; seed <= 300; ++seed) {
    const Project p = ProjectGenerator(seed).make();
    noParts = noParts || p.parts.empty();
    zeroPart = zeroPart || !p.lambdaZeroPart.empty();
    for (const Part& part : p.parts) {
      pins = pins || !part.pins.empty();
      overrides = overrides || part.overrides.zeta.has_value();
      for (const PartView& pv : part.views) {
        absent = absent || pv.absent;
        mask = mask || !pv.jointMasks[1].empty();
        proposed = proposed || pv.jointMaskProposed[0];
        pinnedOrder = pinnedOrder || pv.drawOrderOverride;
      }
    }
  }
  EXPECT_TRUE(absent && mask && pins && overrides && noParts && proposed && zeroPart && pinnedOrder);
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
  EXPECT_TRUE(projectMigrations().empty()) << "v1 is the first version; add a test per step when v2 arrives";
}

}  // namespace
}  // namespace standee
