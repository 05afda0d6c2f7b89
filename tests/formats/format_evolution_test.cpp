// Format evolution (issue 10, item 5; tests/formats/README.md): every version of every format
// Standee reads has a committed sample here; each loads, migrates to the current form and matches
// its golden; a file claiming a newer version is refused with a message that says so, and the
// file is left byte for byte as it was.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "standee/authoring/document/edit_document.h"
#include "standee/runtime/character.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"
#include "test_support.h"

namespace standee {
namespace {

namespace fs = std::filesystem;

fs::path samples() { return test::sourceDir() / "tests" / "formats"; }

std::string sample(const std::string& name) {
  const fs::path file = samples() / name;
  EXPECT_TRUE(fs::exists(file)) << file << " is missing: every format version needs a sample (README.md there)";
  return test::readText(file);
}

// The file is refused by `load`, the message says a newer Standee wrote it, and the file keeps
// its bytes and its modification time.
template <class Load>
void expectNewerRefusedAndUntouched(const fs::path& file, const std::string& bytes, Load load) {
  test::writeText(file, bytes);
  const auto before = fs::last_write_time(file);
  const std::string error = load(file);
  EXPECT_FALSE(error.empty()) << file << " was accepted";
  EXPECT_NE(error.find("newer Standee"), std::string::npos) << error;
  EXPECT_NE(error.find(file.filename().string()), std::string::npos) << "the message names the file: " << error;
  EXPECT_EQ(test::readText(file), bytes) << file << " was changed";
  EXPECT_EQ(fs::last_write_time(file), before);
}

template <class T>
std::string errorOf(const Expected<T>& result) {
  return result ? std::string() : result.error().message();
}

std::string withU32At(std::string bytes, std::size_t at, std::uint32_t value) {
  std::memcpy(bytes.data() + at, &value, 4);
  return bytes;
}

// ---- project JSON ----------------------------------------------------------------------------

TEST(FormatEvolution, EveryProjectVersionLoadsToItsGolden) {
  ASSERT_EQ(kProjectFormatVersion, 4) << "a new project version: add project/vN.json and a vN-1.migrated.json golden";
  // Version 2 only adds clips and drawing frames, version 3 only `verticalParallax`, version 4
  // only the elevation ring; a project that uses none is still written as version 1, so each
  // sample is its own golden.
  for (const char* name : {"project/v1.json", "project/v2.json", "project/v3.json", "project/v4.json"}) {
    SCOPED_TRACE(name);
    const std::string text = sample(name);
    auto loaded = parseProject(text, name);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message();
    EXPECT_TRUE(loaded->warnings.empty());
    EXPECT_EQ(projectToJson(loaded->project), text);
  }
  auto v2 = parseProject(sample("project/v2.json"), "v2.json");
  ASSERT_TRUE(v2.ok());
  ASSERT_NE(v2->project.findClip("talk"), nullptr);
  EXPECT_EQ(v2->project.parts[0].view(View::Front).drawingCount(), 2);
  auto v1 = parseProject(sample("project/v1.json"), "v1.json");
  ASSERT_TRUE(v1.ok());
  EXPECT_FALSE(v1->project.animated());
  EXPECT_TRUE(v1->project.settings.verticalParallax) << "older projects get the vertical parallax";
  auto v3 = parseProject(sample("project/v3.json"), "v3.json");
  ASSERT_TRUE(v3.ok());
  EXPECT_FALSE(v3->project.settings.verticalParallax);
  Project v3AsV1 = v3->project;
  v3AsV1.settings.verticalParallax = true;
  EXPECT_EQ(v3AsV1, v1->project) << "v3 is the v1 sample with the setting switched off";
  auto v4 = parseProject(sample("project/v4.json"), "v4.json");
  ASSERT_TRUE(v4.ok());
  const Part& mouth = v4->project.parts[0];
  ASSERT_TRUE(mouth.hasRing());
  EXPECT_DOUBLE_EQ(v4->project.settings.ringElevationDeg, 30.0);
  EXPECT_DOUBLE_EQ(mouth.ringView(View::Front).placement.y, 140.0) << "drawn from above";
  EXPECT_TRUE(mouth.ringView(View::Rear).absent) << "hidden from above";
  EXPECT_EQ(&mouth.ringView(View::Right), &mouth.view(View::Right)) << "not drawn from above: the level drawing";
  Project v4WithoutRing = v4->project;
  v4WithoutRing.parts[0].ring = {};
  EXPECT_EQ(v4WithoutRing, v1->project) << "v4 is the v1 sample with a ring";
  EXPECT_NE(projectToJson(v4WithoutRing).find("\"version\": 1"), std::string::npos)
      << "without a ring, written as version 1";
}

TEST(FormatEvolution, ANewerProjectIsRefusedAndLeftUntouched) {
  test::TempDir dir;
  auto json = nlohmann::ordered_json::parse(sample("project/v1.json"));
  json["format"]["version"] = kProjectFormatVersion + 1;
  const std::string newer = json.dump(2) + "\n";
  expectNewerRefusedAndUntouched(dir / "newer.json", newer, [](const fs::path& f) { return errorOf(loadProject(f)); });
  // The editor's open path too (it loads the images beside it as well).
  expectNewerRefusedAndUntouched(dir / "newer.json", newer,
                                 [](const fs::path& f) { return errorOf(authoring::EditDocument::load(f)); });
}

// ---- build data (transition files) -----------------------------------------------------------

// Two transitions of one morph end on the same poses (t = 0 and t = 1: the keyframes).
void expectSameEndPoses(const TransitionData& first, const TransitionData& second) {
  TransitionEvaluator a(first), b(second);
  TransitionFrame fa = a.makeFrame(), fb = b.makeFrame();
  for (double t : {0.0, 1.0}) {
    a.evaluate(t, fa);
    b.evaluate(t, fb);
    ASSERT_EQ(fa.vertices.size(), fb.vertices.size());
    for (std::size_t i = 0; i < fa.vertices.size(); ++i) {
      EXPECT_NEAR(fa.vertices[i].x, fb.vertices[i].x, 1e-6) << "t " << t << " vertex " << i;
      EXPECT_NEAR(fa.vertices[i].y, fb.vertices[i].y, 1e-6) << "t " << t << " vertex " << i;
    }
  }
}

TEST(FormatEvolution, EveryTransitionVersionLoadsToItsGolden) {
  ASSERT_EQ(kTransitionFormatVersion, 6u) << "a new transition version: add transition/vN.sdt and its golden";
  // Version 6 adds ARAP triangle weights: both samples are the v4 sample with weights, each
  // re-encodes to its own bytes, and the weights change the frames in between, not the ends.
  const std::string v6 = sample("transition/v6.sdt");
  auto weighted = decodeTransition(v6, "v6.sdt");
  ASSERT_TRUE(weighted.ok()) << weighted.error().message();
  EXPECT_EQ(encodeTransition(*weighted), v6);
  ASSERT_FALSE(weighted->pieces.empty());
  EXPECT_EQ(weighted->pieces[0].interpolation, PieceInterpolation::kArap);
  ASSERT_GT(weighted->pieces[0].arapWeights.size(), 0);
  EXPECT_EQ(weighted->pieces[0].arapWeights[0], 4.0);
  const std::string v6runtime = sample("transition/v6.runtime.sdt");
  auto weightedRuntime = decodeTransition(v6runtime, "v6.runtime.sdt");
  ASSERT_TRUE(weightedRuntime.ok()) << weightedRuntime.error().message();
  EXPECT_EQ(encodeTransition(*weightedRuntime, 6, TransitionEncoding::kRuntime), v6runtime);
  EXPECT_EQ(weightedRuntime->pieces[0].arapWeights, weighted->pieces[0].arapWeights) << "weights are stored exact";
  {
    auto unweighted = decodeTransition(sample("transition/v4.sdt"), "v4.sdt");
    ASSERT_TRUE(unweighted.ok());
    expectSameEndPoses(*weighted, *unweighted);
    EXPECT_GT(maxTransitionPositionChange(*weighted, *unweighted, 32), 0.01) << "the weights do nothing";
  }
  // Version 5 adds the rho table and the runtime encoding (packages): both samples are the v3
  // sample with its tables, and each re-encodes to its own bytes.
  const std::string v5 = sample("transition/v5.sdt");
  auto tabulated = decodeTransition(v5, "v5.sdt");
  ASSERT_TRUE(tabulated.ok()) << tabulated.error().message();
  EXPECT_EQ(encodeTransition(*tabulated), v5);
  ASSERT_EQ(tabulated->pieces[0].bdh.rhoTable.size(), kRhoTableIntervals + 1);
  const std::string v5runtime = sample("transition/v5.runtime.sdt");
  auto quantised = decodeTransition(v5runtime, "v5.runtime.sdt");
  ASSERT_TRUE(quantised.ok()) << quantised.error().message();
  EXPECT_EQ(encodeTransition(*quantised, 5, TransitionEncoding::kRuntime), v5runtime);
  EXPECT_LT(v5runtime.size() * 4, v5.size()) << "the runtime encoding is at least 4 times smaller";
  EXPECT_EQ(quantised->pieces[0].bdh.sampleLogAbs0.size(), 0) << "the rho table stands in for the samples";
  EXPECT_LE(maxTransitionPositionChange(*tabulated, *quantised, 32), 0.01);
  // Version 4 adds ARAP pieces; a transition without one is still written as version 3, so the
  // v3 sample re-encodes to its own bytes.
  const std::string v4 = sample("transition/v4.sdt");
  auto arap = decodeTransition(v4, "v4.sdt");
  ASSERT_TRUE(arap.ok()) << arap.error().message();
  EXPECT_EQ(encodeTransition(*arap), v4) << "the current version re-encodes to its own bytes";
  ASSERT_FALSE(arap->pieces.empty());
  EXPECT_EQ(arap->pieces[0].interpolation, PieceInterpolation::kArap);
  const std::string v3 = sample("transition/v3.sdt");
  auto current = decodeTransition(v3, "v3.sdt");
  ASSERT_TRUE(current.ok()) << current.error().message();
  EXPECT_EQ(encodeTransition(*current), v3) << "version 3 data re-encodes to its own bytes";
  EXPECT_EQ(current->pieces[0].bdh.integration, BdhIntegration::kTree);
  EXPECT_EQ(current->pieces[0].interpolation, PieceInterpolation::kBdh);
  // The same morph either way: both end on the keyframes (the morph UVs).
  expectSameEndPoses(*arap, *current);
  // Without a table (before version 5) the model tabulates rho on load: the same picture.
  EXPECT_EQ(maxTransitionPositionChange(*current, *tabulated, 32), 0.0);
  // Version 2 held one morph piece and no fades: it loads as one piece covering the morph.
  auto v2 = decodeTransition(sample("transition/v2.sdt"), "v2.sdt");
  ASSERT_TRUE(v2.ok()) << v2.error().message();
  ASSERT_EQ(v2->pieces.size(), 1u);
  EXPECT_EQ(v2->pieces[0].vertexCount, v2->morphVertexCount());
  EXPECT_EQ(v2->pieces[0].outlineCount, v2->morphOutline.size());
  EXPECT_EQ(encodeTransition(*v2), sample("transition/v2.migrated.sdt"));
  // Version 1 had no field derivatives: it loads with least-squares integration and otherwise
  // the same data as the v2 sample (they are the same transition).
  auto v1 = decodeTransition(sample("transition/v1.sdt"), "v1.sdt");
  ASSERT_TRUE(v1.ok()) << v1.error().message();
  EXPECT_EQ(v1->pieces[0].bdh.integration, BdhIntegration::kLeastSquares);
  EXPECT_EQ(encodeTransition(*v1), sample("transition/v1.migrated.sdt"));
  EXPECT_EQ(v1->morphTriangles, current->morphTriangles);
  EXPECT_EQ(v1->pieces[0].bdh.log0, current->pieces[0].bdh.log0);
  EXPECT_EQ(v1->pieces[0].bdh.keyframe1, current->pieces[0].bdh.keyframe1);
  EXPECT_EQ(v1->pieces[0].bdh.dlog0.size(), 0);
  // Both evaluate to the same end poses (the keyframes); in between, the integrations differ.
  expectSameEndPoses(*v1, *current);
}

TEST(FormatEvolution, ANewerTransitionIsRefusedAndLeftUntouched) {
  test::TempDir dir;
  const std::string newer = withU32At(sample("transition/v5.sdt"), 8, kTransitionFormatVersion + 1);
  expectNewerRefusedAndUntouched(dir / "newer.sdt", newer, [](const fs::path& f) {
    auto bytes = readFileText(f, 1u << 30);
    return bytes ? errorOf(decodeTransition(*bytes, displayPath(f))) : bytes.error().message();
  });
}

// ---- character packages ----------------------------------------------------------------------

TEST(FormatEvolution, EveryPackageVersionLoadsToTheSameCharacter) {
  ASSERT_EQ(kPackageFormatVersion, 5u) << "a new package version: add package/vN.stdpkg";
  // Version 3 carries clips and frame parts and is written only for animated projects (see
  // EveryAnimatedPackageVersionLoads); versions 1 and 2 of a plain character load alike.
  test::TempDir dir;
  test::writeText(dir / "v1.stdpkg", sample("package/v1.stdpkg"));
  test::writeText(dir / "v2.stdpkg", sample("package/v2.stdpkg"));
  auto v1 = loadCharacter(dir / "v1.stdpkg");
  auto v2 = loadCharacter(dir / "v2.stdpkg");
  ASSERT_TRUE(v1.ok()) << v1.error().message();
  ASSERT_TRUE(v2.ok()) << v2.error().message();
  // Version 2 is the golden of the current form: version 1 (one PNG per drawing) migrates to it.
  EXPECT_EQ(v1->project, v2->project);
  EXPECT_EQ(v1->drawings, v2->drawings);
  EXPECT_EQ(v1->atlas, v2->atlas) << "version 1 packs the atlas on load, as version 2 stored it";
  ASSERT_EQ(v1->transitions.size(), v2->transitions.size());
  for (std::size_t i = 0; i < v1->transitions.size(); ++i) {
    EXPECT_EQ(encodeTransition(v1->transitions[i]), encodeTransition(v2->transitions[i])) << "transition " << i;
  }
  CharacterInstance a(*v1), b(*v2);
  for (double azimuth : {0.0, 30.0, 200.0}) {
    const CharacterFrame& fa = a.evaluate({azimuth, 5});
    const CharacterFrame& fb = b.evaluate({azimuth, 5});
    ASSERT_EQ(fa.parts.size(), fb.parts.size());
    for (std::size_t p = 0; p < fa.parts.size(); ++p) {
      EXPECT_EQ(fa.parts[p].t, fb.parts[p].t);
      EXPECT_EQ(fa.parts[p].frame->vertices.size(), fb.parts[p].frame->vertices.size());
    }
  }
}

TEST(FormatEvolution, APackageOfVersion5HoldsQuantisedTransitions) {
  // Version 5 (the export of the plain mouth) stores its transitions in the runtime encoding.
  const std::string v5 = sample("package/v5.stdpkg");
  auto entries = decodePackage(v5, "v5.stdpkg");
  ASSERT_TRUE(entries.ok()) << entries.error().message();
  int morphs = 0;
  for (const PackageEntry& e : *entries) {
    if (e.name.rfind("transitions/", 0) != 0) continue;
    ASSERT_GT(e.bytes.size(), 13u);
    EXPECT_EQ(static_cast<unsigned char>(e.bytes[12]), static_cast<unsigned>(TransitionEncoding::kRuntime)) << e.name;
    auto t = decodeTransition(e.bytes, e.name);
    ASSERT_TRUE(t.ok()) << t.error().message();
    if (t->kind == TransitionKind::Morph) ++morphs;
  }
  EXPECT_GT(morphs, 0);
  test::TempDir dir;
  test::writeText(dir / "v5.stdpkg", v5);
  auto loaded = loadCharacter(dir / "v5.stdpkg");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  CharacterInstance instance(*loaded);
  EXPECT_FALSE(instance.evaluate({30.0, 5}).parts.empty());
}

TEST(FormatEvolution, EveryAnimatedPackageVersionLoads) {
  test::TempDir dir;
  test::writeText(dir / "v3.stdpkg", sample("package/v3.stdpkg"));
  auto v3 = loadCharacter(dir / "v3.stdpkg");
  ASSERT_TRUE(v3.ok()) << v3.error().message();
  const Clip* talk = v3->project.findClip("talk");
  ASSERT_NE(talk, nullptr);
  EXPECT_EQ(v3->project.parts[0].view(View::Front).drawingCount(), 2);
  EXPECT_EQ(v3->expandedPartCount(), 2) << "the mouth and its frame part";
  // It plays: the clip swaps to the open mouth at 0.25 s.
  CharacterInstance instance(*v3);
  RigOptions rig;
  rig.clip = 0;
  rig.clipTime = 0.3;
  const CharacterFrame& frame = instance.evaluate({0.0, 0.0}, rig);
  ASSERT_EQ(frame.parts.size(), 1u);
  EXPECT_EQ(frame.parts[0].pose.drawing, 1);
  EXPECT_EQ(frame.parts[0].drawingPart, v3->drawingLayout.partFor(0, 1));
}

TEST(FormatEvolution, APackageOfVersion4HoldsAProjectOfVersion3) {
  test::TempDir dir;
  test::writeText(dir / "v4.stdpkg", sample("package/v4.stdpkg"));
  test::writeText(dir / "v2.stdpkg", sample("package/v2.stdpkg"));
  auto v4 = loadCharacter(dir / "v4.stdpkg");
  auto v2 = loadCharacter(dir / "v2.stdpkg");
  ASSERT_TRUE(v4.ok()) << v4.error().message();
  ASSERT_TRUE(v2.ok()) << v2.error().message();
  EXPECT_FALSE(v4->project.settings.verticalParallax);
  EXPECT_TRUE(v2->project.settings.verticalParallax);
  // From above, only the package with the setting on shifts its layers down the canvas.
  CharacterInstance level(*v4), shifted(*v2);
  const CharacterFrame& a = level.evaluate({20.0, 30.0});
  const CharacterFrame& b = shifted.evaluate({20.0, 30.0});
  ASSERT_EQ(a.parts.size(), b.parts.size());
  double largest = 0;
  for (std::size_t p = 0; p < a.parts.size(); ++p) {
    EXPECT_EQ(a.parts[p].verticalParallaxPx, 0.0);
    EXPECT_EQ(a.parts[p].parallaxPx, b.parts[p].parallaxPx);
    largest = std::max(largest, std::abs(b.parts[p].verticalParallaxPx));
  }
  EXPECT_GT(largest, 1.0) << "the mouth stands in front of the torso plane";
  // The same bytes claiming version 3 are refused: a version-3 reader could not read the project.
  const std::string claimsV3 = withU32At(sample("package/v4.stdpkg"), 8, 3);
  test::writeText(dir / "claims3.stdpkg", claimsV3);
  auto refused = loadCharacter(dir / "claims3.stdpkg");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message().find("needs a package of format 4"), std::string::npos)
      << refused.error().message();
}

TEST(FormatEvolution, ANewerPackageIsRefusedAndLeftUntouched) {
  test::TempDir dir;
  const std::string newer = withU32At(sample("package/v2.stdpkg"), 8, kPackageFormatVersion + 1);
  expectNewerRefusedAndUntouched(dir / "newer.stdpkg", newer,
                                 [](const fs::path& f) { return errorOf(loadCharacter(f)); });
}

// ---- editor recovery file --------------------------------------------------------------------

// A copy of the recovery sample pointing at a copy of the sample project (project/v1.json, with
// the mannequin's drawings).
fs::path recoverySetup(const test::TempDir& dir, const std::string& text,
                       const std::string& project = "project/v1.json") {
  fs::copy(test::mannequinProject().parent_path() / "drawings", dir / "drawings", fs::copy_options::recursive);
  test::writeText(dir / "sample.json", sample(project));
  auto json = nlohmann::ordered_json::parse(text);
  json["projectFile"] = (dir / "sample.json").string();
  const fs::path file = dir / "sample.json.recovery.json";
  test::writeText(file, json.dump() + "\n");
  return file;
}

TEST(FormatEvolution, EveryRecoveryVersionRestoresItsGolden) {
  ASSERT_EQ(authoring::kRecoveryFormatVersion, 2) << "a new recovery version: add recovery/vN.recovery.json";
  test::TempDir dir;
  const fs::path file = recoverySetup(dir, sample("recovery/v1.recovery.json"));
  auto restored = authoring::EditDocument::loadRecovery(file);
  ASSERT_TRUE(restored.ok()) << restored.error().message();
  EXPECT_TRUE(restored->dirty());
  EXPECT_EQ(projectToJson(restored->project()), sample("recovery/v1.migrated.json"));
  const std::string maskPng = sample("recovery/v1.mask.png");
  auto mask = decodePng({reinterpret_cast<const std::uint8_t*>(maskPng.data()), maskPng.size()}, "v1.mask.png");
  ASSERT_TRUE(mask.ok());
  const auto& restoredMask = restored->images(0, View::Front).jointMasks[0];
  ASSERT_TRUE(restoredMask.has_value());
  EXPECT_EQ(*restoredMask, *mask);
  EXPECT_TRUE(restored->images(0, View::Front).drawing.has_value()) << "the drawings come from the project file";
}

TEST(FormatEvolution, RecoveryV2RestoresAMaskPaintedOnAFrame) {
  test::TempDir dir;
  const fs::path file = recoverySetup(dir, sample("recovery/v2.recovery.json"), "project/v2.json");
  auto project = parseProject(sample("project/v2.json"), "v2.json");
  ASSERT_TRUE(project.ok());
  const PartView& mouth = project->project.parts[0].view(View::Front);
  ASSERT_EQ(mouth.drawingCount(), 2);
  fs::create_directories((dir / mouth.drawingFile(1)).parent_path());
  test::writeText(dir / mouth.drawingFile(1), sample("recovery/v2.frame.png"));
  auto restored = authoring::EditDocument::loadRecovery(file);
  ASSERT_TRUE(restored.ok()) << restored.error().message();
  EXPECT_TRUE(restored->dirty());
  EXPECT_EQ(projectToJson(restored->project()), sample("recovery/v2.migrated.json"));
  EXPECT_FALSE(restored->project().parts[0].view(View::Front).jointMasksOf(1)[0].empty());
  const std::string maskPng = sample("recovery/v2.mask.png");
  auto mask = decodePng({reinterpret_cast<const std::uint8_t*>(maskPng.data()), maskPng.size()}, "v2.mask.png");
  ASSERT_TRUE(mask.ok());
  const auto& onFrame = restored->images(0, View::Front, 1).jointMasks[0];
  ASSERT_TRUE(onFrame.has_value()) << "the mask belongs to drawing 1";
  EXPECT_EQ(*onFrame, *mask);
  EXPECT_FALSE(restored->images(0, View::Front, 0).jointMasks[0].has_value() &&
               *restored->images(0, View::Front, 0).jointMasks[0] == *mask)
      << "drawing 0 keeps its own mask";
  EXPECT_TRUE(restored->maskUnsaved(0, View::Front, 0, 1));
}

TEST(FormatEvolution, ANewerRecoveryFileIsRefusedAndLeftUntouched) {
  test::TempDir dir;
  const fs::path file = recoverySetup(dir, sample("recovery/v1.recovery.json"));
  auto json = nlohmann::ordered_json::parse(test::readText(file));
  json["format"]["version"] = authoring::kRecoveryFormatVersion + 1;
  expectNewerRefusedAndUntouched(file, json.dump() + "\n",
                                 [](const fs::path& f) { return errorOf(authoring::EditDocument::loadRecovery(f)); });
}

}  // namespace
}  // namespace standee
