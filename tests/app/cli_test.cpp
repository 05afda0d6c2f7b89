// standee-cli run as a user would: exit codes, messages, files written and not written.
#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project_json.h"
#include "standee/runtime/views.h"
#include "test_support.h"

namespace standee {
namespace {

const std::string kCli = test::quoted(test::binaryDir() / "app" / "standee-cli");

test::RunResult cli(const std::string& args) { return test::run(kCli + " " + args); }

bool contains(const std::string& text, const std::string& fragment) { return text.find(fragment) != std::string::npos; }

TEST(Cli, EveryCommandHasHelp) {
  for (const char* command : {"validate", "import", "mannequin", "mesh", "build", "interpolate", "interpolate-table",
                              "propose-joints", "lambda", "export", "render", "bench", "real-art"}) {
    const auto result = cli(std::string(command) + " --help");
    EXPECT_EQ(result.exitCode, 0) << command;
    EXPECT_TRUE(contains(result.output, std::string("usage: standee-cli ") + command)) << result.output;
  }
  const auto top = cli("--help");
  EXPECT_EQ(top.exitCode, 0);
  EXPECT_TRUE(contains(top.output, "standee-cli validate PROJECT.json"));
}

TEST(Cli, BadUsageFailsWithUsage) {
  EXPECT_EQ(cli("").exitCode, 2);
  const auto unknown = cli("frobnicate");
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_TRUE(contains(unknown.output, "unknown command 'frobnicate'"));
  EXPECT_EQ(cli("validate").exitCode, 2);
  EXPECT_EQ(cli("import somewhere").exitCode, 2);
  EXPECT_EQ(cli("mannequin --bogus x").exitCode, 2);
}

TEST(Cli, ValidateAcceptsTheSample) {
  const auto result = cli("validate " + test::quoted(test::mannequinProject()));
  EXPECT_EQ(result.exitCode, 0) << result.output;
  EXPECT_TRUE(contains(result.output, ": ok"));
}

// A copy of the sample whose JSON is then damaged in one place.
struct DamagedCopy {
  test::TempDir dir;
  std::filesystem::path json = dir / "mannequin.json";
  DamagedCopy() {
    std::filesystem::copy(test::mannequinProject().parent_path(), dir.path(), std::filesystem::copy_options::recursive);
  }
  void edit(const std::function<void(nlohmann::ordered_json&)>& change) {
    auto document = nlohmann::ordered_json::parse(test::readText(json));
    change(document);
    test::writeText(json, document.dump(2));
  }
};

TEST(Cli, ValidateNamesFilePointerAndProblem) {
  DamagedCopy copy;
  copy.edit([](auto& j) { j["parts"][5]["views"]["left"]["lambda"] = "near"; });  // torso
  const std::string before = test::readText(copy.json);
  const auto result = cli("validate " + test::quoted(copy.json));
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_TRUE(contains(result.output,
                       copy.json.generic_string() + ": /parts/5/views/left/lambda: expected a number, found a string"))
      << result.output;
  EXPECT_EQ(test::readText(copy.json), before) << "validate must not touch the file";
}

// --json: one object on stdout (the human lines are not printed), every diagnostic in it with
// its file, where and what.
TEST(Cli, JsonOutputIsOneObjectWithTheDiagnostics) {
  DamagedCopy copy;
  copy.edit([](auto& j) { j["parts"][5]["views"]["left"]["lambda"] = "near"; });
  const auto stdoutOf = [](const std::string& args) {
    return test::run("{ " + kCli + " " + args + " 2>/dev/null; }");  // stdout alone
  };
  const auto bad = stdoutOf("validate " + test::quoted(copy.json) + " --json");
  EXPECT_EQ(bad.exitCode, 1);
  const auto report = nlohmann::json::parse(bad.output);
  EXPECT_EQ(report["command"], "validate");
  EXPECT_EQ(report["exitCode"], 1);
  EXPECT_EQ(report["ok"], false);
  ASSERT_EQ(report["errors"].size(), 1u) << bad.output;
  EXPECT_EQ(report["errors"][0]["where"], "/parts/5/views/left/lambda");
  EXPECT_EQ(report["errors"][0]["file"], copy.json.generic_string());
  // Import, then build, each one object.
  test::TempDir dir;
  Image layer(24, 32);
  for (int y = 4; y < 28; ++y)
    for (int x = 6; x < 18; ++x)
      std::copy_n(std::array<std::uint8_t, 4>{90, 200, 60, 255}.data(), 4, layer.pixel(x, y));
  std::filesystem::create_directories(dir / "art" / "blob");
  for (View view : {View::Front, View::Right})
    ASSERT_TRUE(
        authoring::writeFileAtomic(dir / "art" / "blob" / (std::string(viewName(view)) + ".png"), encodePng(layer))
            .ok());
  const auto imported =
      stdoutOf("import " + test::quoted(dir / "art") + " -o " + test::quoted(dir / "p" / "b.json") + " --json");
  ASSERT_EQ(imported.exitCode, 0) << imported.output;
  const auto importReport = nlohmann::json::parse(imported.output);
  EXPECT_EQ(importReport["parts"], 1);
  EXPECT_EQ(importReport["drawings"], 2);
  EXPECT_FALSE(importReport["warnings"].empty()) << "six views are missing";
  EXPECT_EQ(importReport["project"], (dir / "p" / "b.json").string());
  const auto built = stdoutOf("build " + test::quoted(dir / "p" / "b.json") + " --json");
  ASSERT_EQ(built.exitCode, 0) << built.output;
  const auto buildReport = nlohmann::json::parse(built.output);
  EXPECT_EQ(buildReport["command"], "build");
  EXPECT_EQ(buildReport["summary"]["transitions"], 8);
}

TEST(Cli, ValidateReportsTruncatedJsonWithLineAndColumn) {
  DamagedCopy copy;
  const std::string text = test::readText(copy.json);
  test::writeText(copy.json, text.substr(0, text.size() / 2));
  const auto result = cli("validate " + test::quoted(copy.json));
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_TRUE(contains(result.output, ": line ")) << result.output;
  EXPECT_TRUE(contains(result.output, "malformed JSON")) << result.output;
}

TEST(Cli, ValidateRefusesNewerVersions) {
  DamagedCopy copy;
  copy.edit([](auto& j) { j["format"]["version"] = 7; });
  const auto result = cli("validate " + test::quoted(copy.json));
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_TRUE(contains(result.output, "/format/version: written by a newer Standee (format version 7"))
      << result.output;
}

TEST(Cli, ValidateNamesAMissingDrawing) {
  DamagedCopy copy;
  std::filesystem::remove(copy.dir / "drawings" / "torso" / "rear.png");
  const auto result = cli("validate " + test::quoted(copy.json));
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_TRUE(contains(result.output, "drawings/torso/rear.png: part 'torso', view 'rear': file not found"))
      << result.output;
}

TEST(Cli, ValidateWarnsAboutUnknownFieldsButPasses) {
  DamagedCopy copy;
  copy.edit([](auto& j) { j["character"]["mood"] = "cheerful"; });
  const auto result = cli("validate " + test::quoted(copy.json));
  EXPECT_EQ(result.exitCode, 0) << result.output;
  EXPECT_TRUE(contains(result.output, "warning: " + copy.json.generic_string() + ": /character/mood: unknown field"))
      << result.output;
}

TEST(Cli, ImportWritesAProjectThatValidates) {
  test::TempDir dir;
  for (View view : kAllViews) {
    Image layer(40, 60);
    for (int y = 10; y < 50; ++y) {
      for (int x = 5 + viewIndex(view); x < 25; ++x) {
        layer.pixel(x, y)[1] = 200;
        layer.pixel(x, y)[3] = 255;
      }
    }
    std::filesystem::create_directories(dir / "art" / "blob");
    ASSERT_TRUE(
        authoring::writeFileAtomic(dir / "art" / "blob" / (std::string(viewName(view)) + ".png"), encodePng(layer))
            .ok());
  }
  const auto imported = cli("import " + test::quoted(dir / "art") + " -o " + test::quoted(dir / "out" / "blob.json"));
  ASSERT_EQ(imported.exitCode, 0) << imported.output;
  EXPECT_TRUE(contains(imported.output, "imported 1 parts"));
  const auto validated = cli("validate " + test::quoted(dir / "out" / "blob.json"));
  EXPECT_EQ(validated.exitCode, 0) << validated.output;
  // Refuses to write the project over one of its inputs, and leaves it as it was.
  const std::string input = test::readText(dir / "art" / "blob" / "front.png");
  const auto refused =
      cli("import " + test::quoted(dir / "art") + " -o " + test::quoted(dir / "art" / "blob" / "front.png"));
  EXPECT_EQ(refused.exitCode, 1);
  EXPECT_EQ(test::readText(dir / "art" / "blob" / "front.png"), input);
}

// Imported art has depth from the start: no `lambda` step between import and the render. A body
// and an arm in front of it (on the canvas' right in the right view, on its left in the left view)
// and on its left side (on the canvas' right from the front), rendered 13 degrees from the front
// view with parallax on and off: the arm has moved.
TEST(Cli, ImportedArtHasParallaxWithoutALambdaStep) {
  test::TempDir dir;
  constexpr int kWidth = 80, kHeight = 100;
  const std::array<int, kViewCount> armX = {52, 62, 66, 40, 22, 12, 8, 24};  // front .. front_left
  for (View view : kAllViews) {
    Image body(kWidth, kHeight), arm(kWidth, kHeight);
    for (int y = 20; y < 90; ++y)
      for (int x = 30; x < 50; ++x)
        std::copy_n(std::array<std::uint8_t, 4>{200, 60, 40, 255}.data(), 4, body.pixel(x, y));
    for (int y = 35; y < 60; ++y)
      for (int x = armX[static_cast<std::size_t>(viewIndex(view))];
           x < armX[static_cast<std::size_t>(viewIndex(view))] + 6; ++x)
        std::copy_n(std::array<std::uint8_t, 4>{40, 60, 220, 255}.data(), 4, arm.pixel(x, y));
    for (const auto& [part, image] : {std::pair{"body", &body}, std::pair{"arm", &arm}}) {
      std::filesystem::create_directories(dir / "art" / part);
      ASSERT_TRUE(
          authoring::writeFileAtomic(dir / "art" / part / (std::string(viewName(view)) + ".png"), encodePng(*image))
              .ok());
    }
  }
  const auto project = dir / "out" / "figure.json";
  const auto imported = cli("import " + test::quoted(dir / "art") + " -o " + test::quoted(project));
  ASSERT_EQ(imported.exitCode, 0) << imported.output;
  const auto json = nlohmann::json::parse(test::readText(project));
  double armFront = 0, armRight = 0;
  for (const auto& part : json["parts"]) {
    if (part["name"] != "arm") continue;
    armFront = part["views"]["front"].value("lambda", 0.0);
    armRight = part["views"]["right"].value("lambda", 0.0);
  }
  EXPECT_GT(armFront, 1.0) << "toward a viewer in front, the arm is in front of the body's axis";
  EXPECT_LT(armRight, -1.0) << "toward a viewer at the right, it is behind (on the left side)";
  const auto built = cli("build " + test::quoted(project));
  ASSERT_EQ(built.exitCode, 0) << built.output;
  const auto package = dir / "figure.stdpkg";
  ASSERT_EQ(cli("export " + test::quoted(project) + " -o " + test::quoted(package)).exitCode, 0);
  auto render = [&](const std::string& extra, const std::string& name) {
    const auto out = dir / name;
    const auto result =
        cli("render " + test::quoted(package) + " --azimuth 13 --ortho" + extra + " -o " + test::quoted(out));
    EXPECT_EQ(result.exitCode, 0) << result.output;
    auto image = loadPng(out);
    EXPECT_TRUE(image.ok());
    return image.ok() ? *image : Image{};
  };
  const Image withParallax = render("", "parallax.png"), without = render(" --no-parallax", "flat.png");
  ASSERT_EQ(withParallax.rgba.size(), without.rgba.size());
  int differing = 0;
  for (std::size_t i = 0; i < withParallax.rgba.size(); i += 4)
    differing += std::abs(int(withParallax.rgba[i + 2]) - int(without.rgba[i + 2])) > 64;
  EXPECT_GT(differing, 100) << "the arm's layer shifts by its depth";
  // From above: --elevation 0 is the level view byte for byte; at 30° the picture is the canvas
  // foreshortened (fewer covered rows), and vertical parallax moves the arm down its plane.
  auto differ = [](const Image& a, const Image& b) {
    int n = 0;
    for (std::size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); i += 4)
      n += std::abs(int(a.rgba[i + 3]) - int(b.rgba[i + 3])) > 64 || std::abs(int(a.rgba[i]) - int(b.rgba[i])) > 64;
    return n;
  };
  EXPECT_EQ(render(" --elevation 0", "level.png").rgba, withParallax.rgba);
  const Image above = render(" --elevation 30", "above.png");
  const Image aboveLevel = render(" --elevation 30 --no-vertical-parallax", "above_flat.png");
  ASSERT_EQ(above.rgba.size(), withParallax.rgba.size());
  auto coveredRows = [](const Image& image) {
    int rows = 0;
    for (int y = 0; y < image.height; ++y) {
      bool any = false;
      for (int x = 0; x < image.width && !any; ++x) any = image.pixel(x, y)[3] > 128;
      rows += any;
    }
    return rows;
  };
  EXPECT_LT(coveredRows(aboveLevel), coveredRows(withParallax)) << "seen from 30°, the upright plane is foreshortened";
  EXPECT_GT(differ(above, aboveLevel), 50) << "vertical parallax moves the arm's layer";
}

// export builds first and reports as build does: the built mannequin's one cross-fade (its mouth
// between front_right and right) is a warning of both, with its reason.
TEST(Cli, ExportPrintsTheWarningsBuildPrints) {
  test::TempDir dir;
  const std::string project = test::quoted(STANDEE_BUILT_MANNEQUIN);
  const auto built = cli("build " + project);
  ASSERT_EQ(built.exitCode, 0) << built.output;
  const auto exported = cli("export " + project + " -o " + test::quoted(dir / "m.stdpkg"));
  ASSERT_EQ(exported.exitCode, 0) << exported.output;
  auto warnings = [](const std::string& output) {
    std::vector<std::string> lines;
    std::istringstream in(output);
    for (std::string line; std::getline(in, line);)
      if (line.rfind("warning: ", 0) == 0) lines.push_back(line);
    return lines;
  };
  EXPECT_FALSE(warnings(built.output).empty());
  EXPECT_EQ(warnings(exported.output), warnings(built.output));
  EXPECT_TRUE(contains(exported.output, "a cross-fade")) << exported.output;
}

TEST(Cli, ImportIntoAnExistingProjectUpdatesItsArtAndDryRunWritesNothing) {
  test::TempDir dir;
  auto writeArt = [&](int shift) {
    for (View view : kAllViews) {
      Image layer(40, 60);
      for (int y = 10; y < 50; ++y)
        for (int x = 5 + shift; x < 25; ++x) {
          layer.pixel(x, y)[0] = static_cast<std::uint8_t>(100 + shift);
          layer.pixel(x, y)[3] = 255;
        }
      std::filesystem::create_directories(dir / "art" / "blob");
      ASSERT_TRUE(
          authoring::writeFileAtomic(dir / "art" / "blob" / (std::string(viewName(view)) + ".png"), encodePng(layer))
              .ok());
    }
  };
  writeArt(0);
  const auto project = dir / "out" / "blob.json";
  ASSERT_EQ(cli("import " + test::quoted(dir / "art") + " -o " + test::quoted(project)).exitCode, 0);
  // -o never replaces a project: it points to --into.
  const auto again = cli("import " + test::quoted(dir / "art") + " -o " + test::quoted(project));
  EXPECT_EQ(again.exitCode, 1);
  EXPECT_TRUE(contains(again.output, "--into")) << again.output;
  writeArt(3);
  const std::string before = test::readText(project);
  const auto dry = cli("import " + test::quoted(dir / "art") + " --into " + test::quoted(project) + " --dry-run");
  ASSERT_EQ(dry.exitCode, 0) << dry.output;
  EXPECT_TRUE(contains(dry.output, "8 drawings updated")) << dry.output;
  EXPECT_EQ(test::readText(project), before);
  const auto into = cli("import " + test::quoted(dir / "art") + " --into " + test::quoted(project));
  ASSERT_EQ(into.exitCode, 0) << into.output;
  EXPECT_NE(test::readText(project), before);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "blob.json.bak1"));  // the old version is a backup
  EXPECT_EQ(cli("validate " + test::quoted(project)).exitCode, 0);
  // Bad options are usage errors.
  EXPECT_EQ(cli("import " + test::quoted(dir / "art") + " -o x.json --names {part}").exitCode, 2);
  EXPECT_EQ(cli("import " + test::quoted(dir / "art") + " -o x.json --grid zero").exitCode, 2);
}

TEST(Cli, MeshWritesAnObjAndAReport) {
  test::TempDir dir;
  const auto drawing = test::mannequinProject().parent_path() / "drawings" / "torso" / "front.png";
  const auto mask = test::mannequinProject().parent_path() / "drawings" / "torso" / "front.joint-front_right.png";
  const auto result = cli("mesh " + test::quoted(drawing) + " --joint " + test::quoted(mask) + " --max-edge 8 -o " +
                          test::quoted(dir / "torso.obj") + " --report " + test::quoted(dir / "torso.json"));
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const std::string obj = test::readText(dir / "torso.obj");
  EXPECT_NE(obj.find("\nv "), std::string::npos);
  EXPECT_NE(obj.find("\nf "), std::string::npos);
  const auto report = nlohmann::json::parse(test::readText(dir / "torso.json"));
  EXPECT_EQ(report["invertedTriangles"], 0);
  EXPECT_GE(report["minAngleDeg"].get<double>(), 20.0);
  // The outward outline: within the default spill (0.95 px) of the pixels, theirs within twice it.
  EXPECT_LE(report["outlineDistancePx"].get<double>(), 1.9 + 1e-6);
  EXPECT_EQ(report["uncoveredPixels"], 0);
  EXPECT_EQ(report["cover"].get<double>(), 1.0);
  EXPECT_LE(report["spill"].get<double>(), 0.10);
  EXPECT_GE(report["minAngleP5Deg"].get<double>(), 20.0);
  EXPECT_TRUE(contains(result.output, "cover 100.00 %")) << result.output;
  // The centred outline leaves part of the edge pixels out; an unknown outline is a usage error.
  const auto centred = cli("mesh " + test::quoted(drawing) + " --outline centred -o " + test::quoted(dir / "c.obj") +
                           " --report " + test::quoted(dir / "c.json"));
  ASSERT_EQ(centred.exitCode, 0) << centred.output;
  EXPECT_GT(nlohmann::json::parse(test::readText(dir / "c.json"))["uncoveredPixels"].get<int>(), 0);
  EXPECT_EQ(cli("mesh " + test::quoted(drawing) + " --outline inward -o " + test::quoted(dir / "c.obj")).exitCode, 2);
  EXPECT_EQ(report["towardNext"]["triangleRegion"].size(), report["triangles"].get<std::size_t>());
  bool anyMargin = false;
  for (const auto& region : report["towardNext"]["triangleRegion"]) anyMargin = anyMargin || region != "joint";
  EXPECT_TRUE(anyMargin);
  // Bad input: a corrupt PNG is named, nothing written; an input is never overwritten.
  test::writeText(dir / "bad.png", "not a png");
  const auto bad = cli("mesh " + test::quoted(dir / "bad.png") + " -o " + test::quoted(dir / "bad.obj"));
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_TRUE(contains(bad.output, "bad.png: not a PNG file")) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.obj"));
  const std::string before = test::readText(dir / "torso.obj");
  EXPECT_EQ(cli("mesh " + test::quoted(drawing) + " -o " + test::quoted(drawing)).exitCode, 1);
  EXPECT_NE(test::readText(drawing).size(), 0u);
}

TEST(Cli, BuildWritesEveryTransitionAndReusesThemNextTime) {
  test::TempDir dir;
  // The first three parts of the sample (the whole character is measured in the issue notes).
  test::sampleCopy(dir.path(), 3, "small.json");
  auto loaded = standee::loadProject(dir / "small.json");
  ASSERT_TRUE(loaded.ok());
  const standee::Project& project = loaded->project;
  const auto result = cli("build " + test::quoted(dir / "small.json") + " --report " + test::quoted(dir / "r.json"));
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_TRUE(contains(result.output, "24 transitions")) << result.output;
  EXPECT_TRUE(contains(result.output, "24 rebuilt, 0 reused")) << result.output;
  const auto report = nlohmann::json::parse(test::readText(dir / "r.json"));
  ASSERT_EQ(report["transitions"].size(), 24u);
  for (const auto& t : report["transitions"]) {
    EXPECT_TRUE(t.contains("kind") && t.contains("certified") && t.contains("fitResidual") &&
                t.contains("keyframeEnvelope") && t.contains("flippedTriangles") && t.contains("seamGap1024Px") &&
                t.contains("milliseconds"))
        << t.dump();
    if (t["kind"] == "cross-fade") {
      EXPECT_TRUE(t.contains("reason")) << t.dump();
    }
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "small.build" / "transitions"));
  const auto again = cli("build " + test::quoted(dir / "small.json"));
  ASSERT_EQ(again.exitCode, 0) << again.output;
  EXPECT_TRUE(contains(again.output, "0 rebuilt, 24 reused")) << again.output;
  // Render: the ortho view of the built project, canvas-sized unless --size says otherwise.
  const auto render =
      cli("render " + test::quoted(dir / "small.json") + " --azimuth 30 --ortho -o " + test::quoted(dir / "r.png"));
  ASSERT_EQ(render.exitCode, 0) << render.output;
  auto image = standee::loadPng(dir / "r.png");
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image->width, project.canvasWidth);
  EXPECT_EQ(image->height, project.canvasHeight);
  int covered = 0;
  for (std::size_t i = 3; i < image->rgba.size(); i += 4) covered += image->rgba[i] > 0;
  EXPECT_GT(covered, 1000);
  ASSERT_EQ(cli("render " + test::quoted(dir / "small.json") + " --azimuth 30 --ortho --size 240x360 -o " +
                test::quoted(dir / "half.png"))
                .exitCode,
            0);
  EXPECT_EQ(standee::loadPng(dir / "half.png")->width, 240);
  // The perspective render needs a display (the GUI test renders it under xvfb-run).
  const auto perspective = test::run("env -u DISPLAY " + kCli + " render " + test::quoted(dir / "small.json") +
                                     " --azimuth 30 -o " + test::quoted(dir / "p.png"));
  EXPECT_NE(perspective.exitCode, 0);
  EXPECT_TRUE(contains(perspective.output, "xvfb-run")) << perspective.output;
  // The report never overwrites the project.
  EXPECT_NE(cli("build " + test::quoted(dir / "small.json") + " --report " + test::quoted(dir / "small.json")).exitCode,
            0);
  EXPECT_TRUE(standee::loadProject(dir / "small.json").ok());
}

// A transition forced to fall back: the head's painted joint mask of front toward front_right
// erased, so nothing of the front drawing carries over (a region warning and a cross-fade).
TEST(Cli, BuildStrictRefusesACrossFadeAndTheReportGivesEveryReasonAndWarning) {
  test::TempDir dir;
  const auto project = test::sampleCopy(dir.path(), 1, "head.json");
  const std::string projectArg = test::quoted(project);
  // The untouched head morphs everywhere: --strict passes.
  const auto clean = cli("build " + projectArg + " --strict --no-cache");
  ASSERT_EQ(clean.exitCode, 0) << clean.output;
  EXPECT_TRUE(contains(clean.output, "8 morphs, 0 cross-fades")) << clean.output;
  EXPECT_TRUE(contains(clean.output, "certified morphs: 8 of 8 (8 by BDH's bounds, 0 frame by frame)")) << clean.output;

  const auto maskFile = dir / "drawings" / "head" / "front.joint-front_right.png";
  auto mask = standee::loadPng(maskFile);
  ASSERT_TRUE(mask.ok());
  for (std::size_t i = 3; i < mask->rgba.size(); i += 4) mask->rgba[i] = 0;
  ASSERT_TRUE(standee::authoring::writeFileAtomic(maskFile, standee::encodePng(*mask)).ok());

  const std::string fallbackLine = "warning: head/front: transition to front_right: no certified morph, a cross-fade: ";
  const std::string regionLine = "warning: head/front: joint toward the next view: the joint region is empty";
  const auto lenient = cli("build " + projectArg + " --report " + test::quoted(dir / "r.json"));
  EXPECT_EQ(lenient.exitCode, 0) << lenient.output;
  EXPECT_TRUE(contains(lenient.output, "7 morphs, 1 cross-fades")) << lenient.output;
  EXPECT_TRUE(contains(lenient.output, fallbackLine)) << lenient.output;
  EXPECT_TRUE(contains(lenient.output, regionLine)) << lenient.output;

  const auto report = nlohmann::json::parse(test::readText(dir / "r.json"));
  ASSERT_EQ(report["fallbacks"].size(), 1u) << report.dump(2);
  const auto& fallback = report["fallbacks"][0];
  EXPECT_EQ(fallback["part"], "head");
  EXPECT_EQ(fallback["from"], "front");
  EXPECT_EQ(fallback["to"], "front_right");
  EXPECT_FALSE(fallback["reason"].get<std::string>().empty());
  bool regionIssue = false;
  for (const auto& issue : report["issues"]) {
    regionIssue = regionIssue || (issue["drawing"] == "head/front" && issue["view"] == "front" &&
                                  contains(issue["message"].get<std::string>(), "the joint region is empty"));
  }
  EXPECT_TRUE(regionIssue) << report["issues"].dump(2);
  EXPECT_TRUE(report["errors"].empty());
  int entriesWithReason = 0;
  for (const auto& t : report["transitions"]) entriesWithReason += t["kind"] == "cross-fade" && t.contains("reason");
  EXPECT_EQ(entriesWithReason, 1);

  // --strict: the same lines and summary, then exit 3. The build is reused from the cache, and
  // the drawing's region warning still comes with it.
  const auto strict = cli("build " + projectArg + " --strict");
  EXPECT_EQ(strict.exitCode, 3) << strict.output;
  EXPECT_TRUE(contains(strict.output, "0 rebuilt, 8 reused")) << strict.output;
  EXPECT_TRUE(contains(strict.output, "7 morphs, 1 cross-fades")) << strict.output;
  EXPECT_TRUE(contains(strict.output, fallbackLine)) << strict.output;
  EXPECT_TRUE(contains(strict.output, regionLine)) << strict.output;
  EXPECT_TRUE(contains(strict.output, "--strict: 1 transition between two drawn views fell back")) << strict.output;
  const auto help = cli("build --help");
  EXPECT_TRUE(contains(help.output, "[--strict]") && contains(help.output, "3: --strict")) << help.output;
}

// bench on a small built project, few repetitions: the output format and 0 allocations (the
// timings themselves are not tested).
TEST(Cli, BenchPrintsMediansAndNoAllocations) {
  test::TempDir dir;
  test::sampleCopy(dir.path(), 2, "small.json");
  const std::string project = test::quoted(dir / "small.json");
  const auto unbuilt = cli("bench " + project + " --densities none");
  EXPECT_EQ(unbuilt.exitCode, 1);
  EXPECT_TRUE(contains(unbuilt.output, "standee-cli build")) << unbuilt.output;
  ASSERT_EQ(cli("build " + project).exitCode, 0);
  EXPECT_EQ(cli("bench " + project + " --repetitions 0").exitCode, 2);
  EXPECT_EQ(cli("bench " + project + " --densities 12,x").exitCode, 2);
  const auto result = cli("bench " + project + " --repetitions 2 --frames 48 --crowd 3 --densities 12,8 --json " +
                          test::quoted(dir / "bench.json"));
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const std::string& out = result.output;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(2 parts, 16 transitions \(\d+ morphs\), \d+ vertices per frame)")))
      << out;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(orbit of 48 poses, 1 thread: +median \d+\.\d+ ms)"))) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(inside the zones, 1 thread: +median \d+\.\d+ ms)"))) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(3 characters, one asset, 1 thread: +median \d+\.\d+ ms)"))) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(3 characters, one asset, 2 threads: +median \d+\.\d+ ms)"))) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(heap allocations per frame: +0 \(0 in \d+ frames)"))) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(per instance \d+\.\d kB)"))) << out;
  EXPECT_TRUE(std::regex_search(
      out, std::regex(R"(max-edge +12\.0 px: +\d+ vertices, orbit median \d+\.\d+ ms .*inside the zones \d+\.\d+ ms)")))
      << out;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(max-edge +8\.0 px: +\d+ vertices)"))) << out;
  EXPECT_TRUE(contains(out, "linear fit: ")) << out;
  const auto report = nlohmann::json::parse(test::readText(dir / "bench.json"));
  EXPECT_EQ(report["allocationsPerFrame"], 0.0);
  EXPECT_EQ(report["allocations"], 0);
  EXPECT_GT(report["measuredFrames"].get<long long>(), 0);
  EXPECT_EQ(report["frameOrbit"]["repetitionsMs"].size(), 2u);
  EXPECT_GT(report["frameOrbit"]["medianMs"].get<double>(), 0.0);
  EXPECT_GT(report["density"][0]["frameInZones"]["medianMs"].get<double>(), 0.0);
  EXPECT_EQ(report["crowd"]["characters"], 3);
  EXPECT_EQ(report["crowd"]["threaded"]["threads"], 2);
  EXPECT_EQ(report["crowd"]["threaded"]["frame"]["repetitionsMs"].size(), 2u);
  EXPECT_EQ(cli("bench " + project + " --threads 0").exitCode, 2);
  ASSERT_EQ(report["density"].size(), 2u);
  EXPECT_LT(report["density"][0]["verticesPerFrame"].get<double>(),
            report["density"][1]["verticesPerFrame"].get<double>());
  EXPECT_TRUE(report.contains("linearFit"));
  EXPECT_GT(report["memory"]["instanceBytes"].get<double>(), 0.0);
  // The JSON never overwrites the input.
  EXPECT_NE(cli("bench " + project + " --densities none --json " + project).exitCode, 0);
  EXPECT_TRUE(standee::loadProject(dir / "small.json").ok());
}

TEST(Cli, RenderRefusesAProjectThatWasNotBuilt) {
  test::TempDir dir;
  std::filesystem::copy(test::mannequinProject().parent_path() / "drawings", dir / "drawings",
                        std::filesystem::copy_options::recursive);
  std::filesystem::copy_file(test::mannequinProject(), dir / "m.json");
  const auto result =
      cli("render " + test::quoted(dir / "m.json") + " --azimuth 0 --ortho -o " + test::quoted(dir / "out.png"));
  EXPECT_EQ(result.exitCode, 1);
  EXPECT_TRUE(contains(result.output, "has not been built")) << result.output;
  EXPECT_TRUE(contains(result.output, "standee-cli build")) << result.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
}

TEST(Cli, RealArtNamesBadTruthArgumentsAndUnbuiltProjects) {
  test::TempDir dir;
  std::filesystem::copy(test::mannequinProject().parent_path() / "drawings", dir / "drawings",
                        std::filesystem::copy_options::recursive);
  std::filesystem::copy_file(test::mannequinProject(), dir / "m.json");
  const std::string page = test::quoted(dir / "page.md");
  const auto noStem =
      cli("real-art " + test::quoted(dir / "m.json") + " --truth other=" + test::quoted(dir / "truth") + " -o " + page);
  EXPECT_EQ(noStem.exitCode, 2);
  EXPECT_TRUE(contains(noStem.output, "needs STEM=DIR")) << noStem.output;
  const auto unbuilt = cli("real-art " + test::quoted(dir / "m.json") + " -o " + page);
  EXPECT_EQ(unbuilt.exitCode, 1);
  EXPECT_TRUE(contains(unbuilt.output, "standee-cli build")) << unbuilt.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "page.md"));
  EXPECT_EQ(cli("real-art -o " + page).exitCode, 2);
}

TEST(Cli, InterpolateWritesEveryStepAndRefusesNonInjectiveInput) {
  test::TempDir dir;
  // Two triangles sharing an edge; the target rotates and stretches the square.
  test::writeText(dir / "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  test::writeText(dir / "b.obj", "v 0 0 0\nv 0 1.5 0\nv -1.5 1.5 0\nv -1.5 0 0\nf 1 2 3\nf 1 3 4\n");
  const auto result =
      cli("interpolate " + test::quoted(dir / "a.obj") + " " + test::quoted(dir / "b.obj") +
          " --method arap --steps 4 -o " + test::quoted(dir / "out") + " --report " + test::quoted(dir / "r.json"));
  ASSERT_EQ(result.exitCode, 0) << result.output;
  for (int i = 0; i <= 4; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "step_%04d.obj", i);
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / name)) << name;
  }
  const auto report = nlohmann::json::parse(test::readText(dir / "r.json"));
  EXPECT_FALSE(report.empty());
  // A mirrored target is not locally injective from the source: refused, not interpolated.
  test::writeText(dir / "m.obj", "v 0 0 0\nv -1 0 0\nv -1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  const auto refused = cli("interpolate " + test::quoted(dir / "a.obj") + " " + test::quoted(dir / "m.obj") +
                           " --method bdh --steps 4 -o " + test::quoted(dir / "mirror"));
  EXPECT_NE(refused.exitCode, 0) << refused.output;
  EXPECT_NE(cli("interpolate " + test::quoted(dir / "a.obj") + " " + test::quoted(dir / "b.obj") +
                " --method nope --steps 4 -o " + test::quoted(dir / "x"))
                .exitCode,
            0);
}

TEST(Cli, ProposeJointsFillsOnlyUnpaintedMasksAndMarksThem) {
  DamagedCopy copy;
  const std::string painted = test::readText(copy.dir / "drawings" / "head" / "front.joint-front_right.png");
  copy.edit([](auto& j) {
    j["parts"][0]["views"]["front"]["jointMasks"].erase("front_left");  // head: unpainted now
  });
  std::filesystem::remove(copy.dir / "drawings" / "head" / "front.joint-front_left.png");
  const auto result = cli("propose-joints " + test::quoted(copy.json));
  ASSERT_EQ(result.exitCode, 0) << result.output;
  EXPECT_TRUE(contains(result.output, "1 joint masks proposed")) << result.output;
  const auto project = nlohmann::json::parse(test::readText(copy.json));
  const auto& front = project["parts"][0]["views"]["front"];
  EXPECT_EQ(front["proposedJointMasks"], nlohmann::json::array({"front_left"}));
  EXPECT_EQ(front["jointMasks"]["front_left"], "drawings/head/front.joint-front_left.png");
  EXPECT_TRUE(std::filesystem::exists(copy.dir / "drawings" / "head" / "front.joint-front_left.png"));
  EXPECT_EQ(test::readText(copy.dir / "drawings" / "head" / "front.joint-front_right.png"), painted);
  EXPECT_TRUE(std::filesystem::exists(copy.dir / "mannequin.json.bak1")) << "the previous project is kept";
  EXPECT_EQ(cli("validate " + test::quoted(copy.json)).exitCode, 0);
}

TEST(Cli, LambdaWritesAutomaticValuesAndKeepsOverrides) {
  DamagedCopy copy;
  copy.edit([](auto& j) {
    j["parts"][0]["views"]["front"]["lambda"] = 9.5;  // head, pinned by the artist
    j["parts"][0]["views"]["front"]["lambdaOverride"] = true;
    j["parts"][1]["views"]["front"]["lambda"] = 9.5;  // hair, automatic: gets recomputed
  });
  const std::string before = test::readText(copy.json);
  const auto dry = cli("lambda " + test::quoted(copy.json) + " --dry-run");
  ASSERT_EQ(dry.exitCode, 0) << dry.output;
  EXPECT_TRUE(contains(dry.output, "9.50(0.07)")) << dry.output;
  EXPECT_EQ(test::readText(copy.json), before) << "--dry-run writes nothing";
  const auto result = cli("lambda " + test::quoted(copy.json) + " --zero-part torso");
  ASSERT_EQ(result.exitCode, 0) << result.output;
  const auto project = nlohmann::json::parse(test::readText(copy.json));
  EXPECT_EQ(project["character"]["lambdaZeroPart"], "torso");
  EXPECT_EQ(project["parts"][0]["views"]["front"]["lambda"], 9.5);
  EXPECT_EQ(project["parts"][1]["views"]["front"]["lambda"], -0.8);
  EXPECT_EQ(cli("validate " + test::quoted(copy.json)).exitCode, 0);
  const auto unknown = cli("lambda " + test::quoted(copy.json) + " --zero-part nobody --dry-run");
  EXPECT_EQ(unknown.exitCode, 0);
  EXPECT_TRUE(contains(unknown.output, "nobody: the zero part of λ is not a part")) << unknown.output;
}

}  // namespace
}  // namespace standee
