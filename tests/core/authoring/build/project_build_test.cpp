// What a project build reports (core/authoring/src/build/project_build.cpp): every issue names its
// drawing, a build that reuses every transition still reports the drawings' region problems, and
// the fallbacks are listed with their reasons. (The build and its cache: transition_build_test.)
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <thread>

#include <nlohmann/json.hpp>

#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/runtime/character.h"
#include "standee/runtime/detail/build_inputs.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project_json.h"
#include "test_support.h"

namespace standee::authoring {
namespace {

// The sample's head alone, its painted joint mask of front toward front_right erased: the mesh of
// head/front reports an empty joint region and front -> front_right falls back to a cross-fade.
struct HeadWithAnEmptyJoint {
  test::TempDir dir;
  std::filesystem::path file = test::sampleCopy(dir.path(), 1, "head.json");
  Project project;
  HeadWithAnEmptyJoint() {
    auto loaded = loadProject(file);
    EXPECT_TRUE(loaded.ok());
    if (loaded.ok()) project = loaded->project;
    const auto maskFile = dir / project.parts[0].view(View::Front).jointMasks[1];
    auto mask = loadPng(maskFile);
    EXPECT_TRUE(mask.ok());
    if (!mask.ok()) return;
    for (std::size_t i = 3; i < mask->rgba.size(); i += 4) mask->rgba[i] = 0;
    EXPECT_TRUE(writeFileAtomic(maskFile, encodePng(*mask)).ok());
  }
};

std::vector<const BuildIssue*> emptyJointIssues(const ProjectBuild& build) {
  std::vector<const BuildIssue*> found;
  for (const BuildIssue& issue : build.issues) {
    if (issue.what.find("the joint region is empty") != std::string::npos) found.push_back(&issue);
  }
  return found;
}

TEST(ProjectBuildReport, IssuesNameTheirDrawingAndAReusedBuildStillReportsThem) {
  HeadWithAnEmptyJoint head;
  const ProjectBuild first = buildProject(head.project, head.file, {});
  ASSERT_TRUE(first.errors.empty());
  ASSERT_EQ(first.rebuilt, 8);
  const auto issues = emptyJointIssues(first);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0]->part, 0);
  EXPECT_EQ(issues[0]->view, View::Front);
  EXPECT_EQ(issues[0]->file, "head/front");

  // Everything reused: the same issues, located the same, from the build folder.
  const ProjectBuild second = buildProject(head.project, head.file, {});
  EXPECT_EQ(second.reused, 8);
  ASSERT_EQ(second.issues.size(), first.issues.size());
  for (std::size_t i = 0; i < first.issues.size(); ++i) {
    EXPECT_EQ(second.issues[i].message(), first.issues[i].message());
    EXPECT_EQ(second.issues[i].part, first.issues[i].part);
    EXPECT_EQ(second.issues[i].view, first.issues[i].view);
  }
  // One cached entry per drawing (the head is drawn in all eight views).
  const auto drawings = buildFolderFor(head.file) / "drawings";
  int entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(drawings)) {
    ++entries;
    // A damaged entry is not trusted: that drawing is meshed again.
    if (entry.path().extension() == ".json") {
      ASSERT_TRUE(writeFileAtomic(entry.path(), std::string("{")).ok());
    }
  }
  EXPECT_EQ(entries, 8);
  const ProjectBuild damaged = buildProject(head.project, head.file, {});
  EXPECT_EQ(damaged.reused, 8);
  EXPECT_EQ(emptyJointIssues(damaged).size(), 1u);
  // Without the cache folder, the same.
  std::filesystem::remove_all(drawings);
  EXPECT_EQ(emptyJointIssues(buildProject(head.project, head.file, {})).size(), 1u);
  // A renamed part reuses its transitions, and its problems name it by its new name.
  Project renamed = head.project;
  renamed.parts[0].name = "skull";
  const ProjectBuild afterRename = buildProject(renamed, head.file, {});
  EXPECT_EQ(afterRename.reused, 8);
  const auto renamedIssues = emptyJointIssues(afterRename);
  ASSERT_EQ(renamedIssues.size(), 1u);
  EXPECT_EQ(renamedIssues[0]->file, "skull/front");
}

TEST(ProjectBuildReport, EveryCrossFadeIsAFallbackWithItsReason) {
  HeadWithAnEmptyJoint head;
  const ProjectBuild build = buildProject(head.project, head.file, {});
  const std::vector<BuildIssue> fallbacks = buildFallbacks(build);
  ASSERT_EQ(fallbacks.size(), 1u);
  EXPECT_EQ(fallbacks[0].part, 0);
  EXPECT_EQ(fallbacks[0].view, View::Front);
  EXPECT_EQ(fallbacks[0].file, "head/front");
  EXPECT_EQ(fallbacks[0].where, "transition to front_right");
  const BuiltTransition* crossFade = nullptr;
  for (const BuiltTransition& t : build.transitions) {
    if (t.report.kind == TransitionKind::CrossFade) crossFade = &t;
  }
  ASSERT_NE(crossFade, nullptr);
  EXPECT_EQ(crossFade->from, View::Front);
  ASSERT_FALSE(crossFade->report.reason.empty());
  EXPECT_NE(fallbacks[0].what.find(crossFade->report.reason), std::string::npos) << fallbacks[0].message();
}

// The index records each input file's size, modification time and hash; a load trusts the hash
// of a file whose stamp is unchanged and older than the index, and hashes every other file again.
// The report is written once (a field visitor): every field read back is the field written, and a
// damaged cache entry reads as zeros instead of throwing.
TEST(ProjectBuildReport, AReportReadsBackAsWrittenAndADamagedOneDoesNotThrow) {
  TransitionReport r;
  r.part = "torso";
  r.from = View::Right;
  r.to = View::RearRight;
  r.kind = TransitionKind::CrossFade;
  r.certified = true;
  r.reason = "no piece pairs";
  r.warnings = {{"a.png", "pixel 3,4", "thin"}};
  r.morphVertices = 11;
  r.morphTriangles = 12;
  r.marginVertices = 13;
  r.pieces = {{5, 6, "untangled", "arap", true, "frames", 0.125, 0.75, 1.5}};
  r.fadingPieces = 2;
  r.residual = {0.25, 0.125};
  r.envelope = {7, 1, 0.5, 1.25, 0.75};
  r.meshEnvelope = {8, 0, 0.25, 1.5, std::numeric_limits<double>::infinity()};
  r.sampled = {9, 2, std::numeric_limits<double>::infinity(), 2.5, 0.5};  // a collapsed triangle's k
  r.flippedTriangles = 3;
  r.flippedFrames = 4;
  r.envelopeExcess = 0.0625;
  r.seamGapPx = 1.75;
  r.seamGap1024Px = 2.25;
  r.milliseconds = 42.5;
  const nlohmann::ordered_json json = transitionReportJson(r);
  const TransitionReport back = transitionReportFromJson(json);
  EXPECT_EQ(back.part, r.part);
  EXPECT_EQ(back.from, r.from);
  EXPECT_EQ(back.to, r.to);
  EXPECT_EQ(back.kind, r.kind);
  EXPECT_EQ(back.certified, r.certified);
  EXPECT_EQ(back.reason, r.reason);
  ASSERT_EQ(back.warnings.size(), 1U);
  EXPECT_EQ(back.warnings[0].what, r.warnings[0].message());
  EXPECT_EQ(back.morphVertices, 11);
  EXPECT_EQ(back.morphTriangles, 12);
  EXPECT_EQ(back.marginVertices, 13);
  ASSERT_EQ(back.pieces.size(), 1U);
  EXPECT_EQ(back.pieces[0].vertices, 5);
  EXPECT_EQ(back.pieces[0].triangles, 6);
  EXPECT_EQ(back.pieces[0].keyframe, "untangled");
  EXPECT_EQ(back.pieces[0].interpolation, "arap");
  EXPECT_TRUE(back.pieces[0].certified);
  EXPECT_EQ(back.pieces[0].certificate, "frames");
  EXPECT_EQ(back.pieces[0].certifiedMinSigma2, 0.125);
  EXPECT_EQ(back.pieces[0].certifiedMaxK, 0.75);
  EXPECT_EQ(back.pieces[0].milliseconds, 1.5);
  EXPECT_EQ(back.morphPieces, 1);
  EXPECT_EQ(back.fadingPieces, 2);
  EXPECT_EQ(back.residual.max, 0.25);
  EXPECT_EQ(back.residual.rms, 0.125);
  EXPECT_EQ(back.envelope.count, 7);
  EXPECT_EQ(back.envelope.minSigma2, 0.75);
  EXPECT_TRUE(std::isinf(back.meshEnvelope.minSigma2)) << "not finite is written as null and read as infinite";
  EXPECT_EQ(back.sampled.flipped, 2);
  EXPECT_EQ(back.sampled.maxSigma1, 2.5);
  EXPECT_TRUE(std::isinf(back.sampled.maxK)) << "an infinite k stays infinite, not zero";
  EXPECT_EQ(back.flippedTriangles, 3);
  EXPECT_EQ(back.flippedFrames, 4);
  EXPECT_EQ(back.envelopeExcess, 0.0625);
  EXPECT_EQ(back.seamGapPx, 1.75);
  EXPECT_EQ(back.seamGap1024Px, 2.25);
  EXPECT_EQ(back.milliseconds, 42.5);
  EXPECT_EQ(transitionReportJson(back), json) << "and writes the same JSON again";

  // Fields of another type, numbers out of range: zeros, no exception.
  nlohmann::ordered_json damaged = json;
  damaged["morphVertices"] = 1e300;
  damaged["part"] = 7;
  damaged["pieces"] = "none";
  damaged["sampled"] = nlohmann::ordered_json::array();
  damaged["certified"] = "yes";
  TransitionReport read;
  EXPECT_NO_THROW(read = transitionReportFromJson(damaged));
  EXPECT_EQ(read.morphVertices, 0);
  EXPECT_EQ(read.part, "");
  EXPECT_TRUE(read.pieces.empty());
  EXPECT_EQ(read.sampled.count, 0);
  EXPECT_FALSE(read.certified);
}

TEST(BuildIndex, ALoadTrustsOnlyFilesWhoseStampIsUnchangedAndOlderThanTheIndex) {
  test::TempDir dir;
  const std::filesystem::path file = test::sampleCopy(dir.path(), 1, "head.json");
  auto loaded = loadProject(file);
  ASSERT_TRUE(loaded.ok());
  const Project& project = loaded->project;
  // The index must be written after the inputs' clock tick (else every file is racy).
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const ProjectBuild build = buildProject(project, file, {});
  ASSERT_TRUE(build.errors.empty()) << build.errors.front().message();
  const auto indexFile = buildFolderOf(file) / "index.json";
  auto text = readFileText(indexFile, 1 << 24);
  ASSERT_TRUE(text.ok());
  const auto index = nlohmann::json::parse(*text);
  ASSERT_TRUE(index.contains("files"));
  const std::string mask = project.parts[0].view(View::Front).jointMasks[1];
  const std::string drawing = project.parts[0].view(View::Front).drawing;
  ASSERT_TRUE(index["files"].contains(mask)) << index["files"].dump();
  ASSERT_TRUE(index["files"].contains(drawing));
  const auto written = std::filesystem::last_write_time(indexFile);
  FileHashes trusted = trustedFileHashes(index["files"], file, written);
  EXPECT_EQ(trusted.size(), index["files"].size()) << "nothing changed: every recorded hash is trusted";
  EXPECT_EQ(trusted[mask].hash, index["files"][mask]["hash"].get<std::string>());

  // The same bytes written again: a new modification time, so the mask is hashed again (and,
  // its content being the same, the build data is not stale).
  const auto maskFile = dir / mask;
  auto bytes = readFileText(maskFile, 1 << 24);
  ASSERT_TRUE(bytes.ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(writeFileAtomic(maskFile, *bytes).ok());
  trusted = trustedFileHashes(index["files"], file, written);
  EXPECT_FALSE(trusted.count(mask)) << "a new modification time is not trusted";
  EXPECT_TRUE(trusted.count(drawing));
  EXPECT_TRUE(loadBuiltCharacter(file).ok());

  // A file as new as the index (changed within its clock tick) is hashed again whatever its stamp.
  const auto drawingTime = std::filesystem::last_write_time(dir / drawing);
  trusted = trustedFileHashes(index["files"], file, drawingTime);
  EXPECT_FALSE(trusted.count(drawing)) << "racy: modified no earlier than the index";

  // A damaged record is left out, not trusted.
  nlohmann::json damaged = index["files"];
  damaged[drawing]["bytes"] = "many";
  damaged[mask] = 3;
  trusted = trustedFileHashes(damaged, file, written);
  EXPECT_FALSE(trusted.count(drawing));
  EXPECT_FALSE(trusted.count(mask));
}

}  // namespace
}  // namespace standee::authoring
