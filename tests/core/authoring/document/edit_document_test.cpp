// The editor's document model without a window: every command applies, undoes, redoes and
// merges; saving, Save As and recovery keep everything the artist did.
#include "standee/authoring/document/edit_document.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fstream>

#include <nlohmann/json.hpp>

#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/build_staging.h"
#include "standee/authoring/document/document_commands.h"
#include "standee/authoring/document/project_files.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/image.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/project_json.h"
#include "test_support.h"

namespace standee::authoring {
namespace {

EditDocument sample(const test::TempDir& dir) {
  auto loaded = EditDocument::load(test::sampleCopy(dir.path(), 3));
  EXPECT_TRUE(loaded.ok()) << (loaded.ok() ? "" : loaded.error().message());
  return std::move(*loaded);
}

int maskPixels(const std::optional<Image>& mask) {
  if (!mask) return -1;
  int n = 0;
  for (int y = 0; y < mask->height; ++y)
    for (int x = 0; x < mask->width; ++x) n += mask->alpha(x, y) >= 128;
  return n;
}

TEST(History, ApplyUndoRedoAndTheDirtyFlag) {
  test::TempDir dir;
  EditDocument doc = sample(dir);
  EXPECT_FALSE(doc.dirty());
  const double zeta = doc.project().settings.zeta;
  ASSERT_TRUE(editProject(doc, "set zeta", [](Project& p) {
    p.settings.zeta = 2.5;
    return true;
  }));
  EXPECT_EQ(doc.project().settings.zeta, 2.5);
  EXPECT_TRUE(doc.dirty());
  EXPECT_EQ(doc.history().undoLabel(), "set zeta");
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.project().settings.zeta, zeta);
  EXPECT_FALSE(doc.dirty()) << "back at the loaded version";
  ASSERT_TRUE(doc.redo());
  EXPECT_EQ(doc.project().settings.zeta, 2.5);
  EXPECT_TRUE(doc.dirty());
  EXPECT_FALSE(doc.redo());
  // A change that changes nothing is no step.
  EXPECT_FALSE(editProject(doc, "nothing", [](Project&) { return true; }));
  EXPECT_EQ(doc.history().undoSteps(), 1U);
  // A new change drops the redo steps.
  doc.undo();
  editProject(doc, "set xi", [](Project& p) {
    p.settings.xi = 0.9;
    return true;
  });
  EXPECT_FALSE(doc.history().canRedo());
  EXPECT_EQ(doc.project().settings.zeta, zeta);
}

TEST(History, SameKeyMergesIntoOneStepUntilTheGestureCloses) {
  test::TempDir dir;
  EditDocument doc = sample(dir);
  const double before = doc.project().settings.thresholdHalfWidthDeg;
  for (double value : {9.0, 10.0, 11.0})
    editProject(
        doc, "set delta",
        [&](Project& p) {
          p.settings.thresholdHalfWidthDeg = value;
          return true;
        },
        "delta");
  EXPECT_EQ(doc.history().undoSteps(), 1U);
  const auto mergedVersion = doc.history().version();
  doc.history().closeGesture();
  editProject(
      doc, "set delta",
      [](Project& p) {
        p.settings.thresholdHalfWidthDeg = 12;
        return true;
      },
      "delta");
  EXPECT_EQ(doc.history().undoSteps(), 2U);
  EXPECT_NE(doc.history().version(), mergedVersion);
  doc.undo();
  EXPECT_EQ(doc.project().settings.thresholdHalfWidthDeg, 11.0);
  doc.undo();
  EXPECT_EQ(doc.project().settings.thresholdHalfWidthDeg, before);
  // Different keys never merge.
  editProject(
      doc, "a",
      [](Project& p) {
        p.settings.zeta = 3;
        return true;
      },
      "zeta");
  editProject(
      doc, "b",
      [](Project& p) {
        p.settings.xi = 0.1;
        return true;
      },
      "xi");
  EXPECT_EQ(doc.history().undoSteps(), 2U);
}

TEST(History, MergingIntoTheSavedStepMakesTheDocumentDirty) {
  test::TempDir dir;
  EditDocument doc = sample(dir);
  editProject(
      doc, "zeta",
      [](Project& p) {
        p.settings.zeta = 2;
        return true;
      },
      "zeta");
  ASSERT_TRUE(doc.save().ok());
  EXPECT_FALSE(doc.dirty());
  editProject(
      doc, "zeta",
      [](Project& p) {
        p.settings.zeta = 3;
        return true;
      },
      "zeta");
  EXPECT_TRUE(doc.dirty());
}

TEST(History, TheLimitDropsTheOldestStepsOnly) {
  test::TempDir dir;
  EditDocument doc = sample(dir);
  History& h = doc.history();
  h = History(3);
  for (int i = 1; i <= 5; ++i)
    editProject(doc, "step", [&](Project& p) {
      p.settings.zeta = i;
      return true;
    });
  EXPECT_EQ(h.undoSteps(), 3U);
  while (doc.undo()) {
  }
  EXPECT_EQ(doc.project().settings.zeta, 2.0);
  EXPECT_TRUE(doc.dirty()) << "the oldest kept state is not the saved one";
}

TEST(MaskStroke, OneStrokeIsOneStepAndUndoRestoresThePixels) {
  test::TempDir dir;
  EditDocument doc = sample(dir);
  const auto& images = doc.images(0, View::Front);
  const int before = maskPixels(images.jointMasks[1]);
  const Image original = *images.jointMasks[1];
  MaskStroke stroke(doc, 0, View::Front, 1);
  stroke.dab(10, 40, 6, 1.0, false);
  stroke.line(60, 40, 6, 1.0, false);
  ASSERT_TRUE(stroke.changed());
  ASSERT_TRUE(stroke.commit(doc, "paint joint"));
  EXPECT_EQ(doc.history().undoSteps(), 1U);
  const int after = maskPixels(doc.images(0, View::Front).jointMasks[1]);
  EXPECT_GT(after, before);
  doc.undo();
  EXPECT_EQ(*doc.images(0, View::Front).jointMasks[1], original);
  doc.redo();
  EXPECT_EQ(maskPixels(doc.images(0, View::Front).jointMasks[1]), after);
  // Erasing is a stroke too.
  MaskStroke eraser(doc, 0, View::Front, 1);
  eraser.dab(30, 40, 10, 0.5, true);
  ASSERT_TRUE(eraser.commit(doc, "erase joint"));
  EXPECT_LT(maskPixels(doc.images(0, View::Front).jointMasks[1]), after);
  // A stroke that changes nothing is no step.
  MaskStroke nothing(doc, 0, View::Front, 1);
  nothing.dab(-100, -100, 3, 1, false);
  EXPECT_FALSE(nothing.commit(doc, "paint joint"));
  EXPECT_EQ(doc.history().undoSteps(), 2U);
}

TEST(MaskStroke, FirstStrokeCreatesTheMaskAndUndoRemovesIt) {
  test::TempDir dir;
  EditDocument doc = sample(dir);
  editProject(doc, "forget mask", [](Project& p) {
    p.parts[0].view(View::Front).jointMasks[0].clear();
    return true;
  });
  EditDocument& d = doc;
  d.setMask(0, View::Front, 0, std::nullopt);
  MaskStroke stroke(d, 0, View::Front, 0);
  stroke.fill(50, 50, false);
  ASSERT_TRUE(stroke.commit(d, "fill joint"));
  EXPECT_EQ(d.project().parts[0].view(View::Front).jointMasks[0], "drawings/head/front.joint-front_left.png");
  const auto& drawing = *d.images(0, View::Front).drawing;
  int opaque = 0;
  for (int y = 0; y < drawing.height; ++y)
    for (int x = 0; x < drawing.width; ++x) opaque += drawing.alpha(x, y) > 0;
  EXPECT_GT(maskPixels(d.images(0, View::Front).jointMasks[0]), opaque / 2) << "the fill covers the drawing";
  d.undo();
  EXPECT_FALSE(d.images(0, View::Front).jointMasks[0].has_value());
  EXPECT_TRUE(d.project().parts[0].view(View::Front).jointMasks[0].empty());
}

TEST(MaskStroke, PaintingOverAProposalAcceptsIt) {
  test::TempDir dir;
  EditDocument doc = sample(dir);
  editProject(doc, "propose", [](Project& p) {
    p.parts[0].view(View::Front).jointMaskProposed[1] = true;
    return true;
  });
  MaskStroke stroke(doc, 0, View::Front, 1);
  stroke.dab(40, 60, 40, 1, false);
  ASSERT_TRUE(stroke.commit(doc, "paint joint"));
  EXPECT_FALSE(doc.project().parts[0].view(View::Front).jointMaskProposed[1]);
  doc.undo();
  EXPECT_TRUE(doc.project().parts[0].view(View::Front).jointMaskProposed[1]);
}

TEST(EditDocument, SaveWritesChangedMasksAndTheProject) {
  test::TempDir dir;
  EditDocument doc = sample(dir);
  MaskStroke stroke(doc, 0, View::Front, 1);
  stroke.dab(20, 20, 8, 1, false);
  stroke.commit(doc, "paint joint");
  editProject(doc, "zeta", [](Project& p) {
    p.settings.zeta = 1.75;
    return true;
  });
  ASSERT_TRUE(doc.save().ok());
  EXPECT_FALSE(doc.dirty());
  auto reloaded = EditDocument::load(doc.path());
  ASSERT_TRUE(reloaded.ok());
  EXPECT_EQ(reloaded->project(), doc.project());
  EXPECT_EQ(*reloaded->images(0, View::Front).jointMasks[1], *doc.images(0, View::Front).jointMasks[1]);
  EXPECT_TRUE(std::filesystem::exists(dir / "mannequin.json.bak1"));
}

// Unsaved edits are built from a staged copy: the edited mask's pixels under the staging folder,
// everything else read through "../" from the project's own files, the build cache seeded; a
// clean document is built where it is.
TEST(EditDocument, UnsavedEditsAreStagedForTheBuildAndTheProjectIsUntouched) {
  test::TempDir dir;
  EditDocument doc = sample(dir);
  auto clean = stageForBuild(doc);
  ASSERT_TRUE(clean.ok()) << clean.error().message();
  EXPECT_FALSE(clean->staged);
  EXPECT_EQ(clean->projectFile, doc.path());
  const std::string before = *readFileText(doc.path(), 1 << 24);
  const auto cache = doc.path().parent_path() / (doc.path().stem().string() + ".build") / "transitions";
  std::filesystem::create_directories(cache);
  { std::ofstream(cache / "entry.sdt") << "cached"; }
  MaskStroke stroke(doc, 0, View::Front, 1);
  stroke.dab(10, 40, 6, 1.0, false);
  stroke.line(60, 40, 6, 1.0, false);
  ASSERT_TRUE(stroke.commit(doc, "paint joint"));
  ASSERT_TRUE(doc.maskUnsaved(0, View::Front, 1));
  auto input = stageForBuild(doc);
  ASSERT_TRUE(input.ok()) << input.error().message();
  ASSERT_TRUE(input->staged);
  EXPECT_EQ(input->projectFile, stagedProjectFile(doc.path()));
  EXPECT_EQ(*readFileText(doc.path(), 1 << 24), before) << "the project file is not written";
  auto opened = openProject(input->projectFile);
  ASSERT_TRUE(opened.ok()) << opened.error().message();
  EXPECT_EQ(opened->project, input->project);
  const PartView& pv = input->project.parts[0].view(View::Front);
  EXPECT_EQ(pv.drawing.rfind("../", 0), 0u) << pv.drawing;
  ASSERT_EQ(pv.jointMasks[1].rfind("masks/", 0), 0u) << "the unsaved mask is staged: " << pv.jointMasks[1];
  auto staged = loadPng(input->projectFile.parent_path() / pv.jointMasks[1]);
  ASSERT_TRUE(staged.ok());
  EXPECT_EQ(*staged, *doc.images(0, View::Front).jointMasks[1]) << "the staged mask holds the edit";
  const std::string& other = input->project.parts[0].view(View::Front).jointMasks[0];
  if (!other.empty()) {
    EXPECT_EQ(other.rfind("../", 0), 0u) << "a saved mask is read where it is";
  }
  EXPECT_TRUE(std::filesystem::exists(input->projectFile.parent_path() / (doc.path().stem().string() + ".build") /
                                      "transitions" / "entry.sdt"))
      << "the build cache is seeded";
}

// Masks and project are one save: a save killed at any step (the child process exits there, as
// if killed) leaves, once the project is opened again, either the old project with the old masks
// or the new project with the new masks, never a mix, and nothing staged behind.
TEST(EditDocument, ASaveKilledAtAnyStepLeavesTheProjectWithTheMasksOfOneSave) {
  for (const char* step : {"journal", "staged", "last", "moved one"}) {
    SCOPED_TRACE(step);
    test::TempDir dir;
    EditDocument doc = sample(dir);
    const std::filesystem::path project = doc.path();
    const Image oldFront = *doc.images(0, View::Front).jointMasks[1];
    const Image oldRight = *doc.images(0, View::Right).jointMasks[0];
    const double oldZeta = doc.project().settings.zeta;
    for (auto [view, slot] : {std::pair{View::Front, 1}, std::pair{View::Right, 0}}) {
      MaskStroke stroke(doc, 0, view, slot);
      stroke.dab(20, 20, 10, 1, true);  // erase a disc
      ASSERT_TRUE(stroke.commit(doc, "erase joint"));
    }
    editProject(doc, "zeta", [](Project& p) {
      p.settings.zeta = 1.75;
      return true;
    });
    const Image newFront = *doc.images(0, View::Front).jointMasks[1];
    const Image newRight = *doc.images(0, View::Right).jointMasks[0];
    ASSERT_NE(newFront, oldFront);
    const pid_t child = ::fork();
    if (child == 0) {
      setSaveCrashPointForTesting(step);
      (void)doc.save();
      ::_exit(0);  // not reached: the save exits at the step
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(WEXITSTATUS(status), 86) << "the save did not stop at the step";
    auto reopened = EditDocument::load(project);
    ASSERT_TRUE(reopened.ok()) << reopened.error().message();
    const bool finished = std::string_view(step) == "last" || std::string_view(step) == "moved one";
    EXPECT_EQ(reopened->project().settings.zeta, finished ? 1.75 : oldZeta);
    EXPECT_EQ(*reopened->images(0, View::Front).jointMasks[1], finished ? newFront : oldFront);
    EXPECT_EQ(*reopened->images(0, View::Right).jointMasks[0], finished ? newRight : oldRight);
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir.path())) {
      const std::string name = entry.path().filename().string();
      EXPECT_FALSE(name.ends_with(".staged") || name.ends_with(".saving")) << name << " left behind";
    }
  }
}

TEST(EditDocument, SaveAsToANewFolderCopiesEverythingItNeeds) {
  test::TempDir dir, other;
  EditDocument doc = sample(dir);
  MaskStroke stroke(doc, 1, View::Front, 0);
  stroke.dab(15, 15, 5, 1, false);
  stroke.commit(doc, "paint joint");
  const auto target = other / "copy" / "hero.json";
  ASSERT_TRUE(doc.saveAs(target).ok());
  EXPECT_EQ(doc.path(), target);
  const auto validated = validateProjectFile(target);
  EXPECT_TRUE(validated.errors.empty()) << (validated.errors.empty() ? "" : validated.errors[0].message());
  auto reloaded = EditDocument::load(target);
  ASSERT_TRUE(reloaded.ok());
  EXPECT_EQ(*reloaded->images(1, View::Front).jointMasks[0], *doc.images(1, View::Front).jointMasks[0]);
  // A different file in the way is refused, and nothing is overwritten.
  test::TempDir third;
  test::writeText(third / "drawings" / "head" / "front.png", "not the drawing");
  const auto refused = doc.saveAs(third / "x.json");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message().find("already there"), std::string::npos) << refused.error().message();
  EXPECT_EQ(test::readText(third / "drawings" / "head" / "front.png"), "not the drawing");
  EXPECT_FALSE(std::filesystem::exists(third / "x.json"));
}

TEST(EditDocument, RecoveryRestoresUnsavedProjectAndMasks) {
  test::TempDir dir;
  EditDocument doc = sample(dir);
  MaskStroke stroke(doc, 2, View::Front, 1);
  stroke.dab(12, 12, 6, 1, false);
  stroke.commit(doc, "paint joint");
  editProject(doc, "xi", [](Project& p) {
    p.settings.xi = 0.8;
    return true;
  });
  const auto file = doc.recoveryPath(dir.path());
  EXPECT_EQ(file, dir / "mannequin.json.recovery.json");
  ASSERT_TRUE(doc.writeRecovery(file).ok());
  const std::string onDisk = test::readText(doc.path());
  auto restored = EditDocument::loadRecovery(file);
  ASSERT_TRUE(restored.ok()) << restored.error().message();
  EXPECT_TRUE(restored->dirty());
  EXPECT_EQ(restored->path(), std::filesystem::absolute(doc.path()));
  EXPECT_EQ(restored->project(), doc.project());
  EXPECT_EQ(*restored->images(2, View::Front).jointMasks[1], *doc.images(2, View::Front).jointMasks[1]);
  EXPECT_EQ(*restored->images(0, View::Front).drawing, *doc.images(0, View::Front).drawing);
  EXPECT_EQ(test::readText(doc.path()), onDisk) << "restoring writes nothing";
  ASSERT_TRUE(restored->save().ok());
  auto reloaded = EditDocument::load(doc.path());
  ASSERT_TRUE(reloaded.ok());
  EXPECT_EQ(reloaded->project().settings.xi, 0.8);
  EXPECT_EQ(*reloaded->images(2, View::Front).jointMasks[1], *doc.images(2, View::Front).jointMasks[1]);
}

TEST(EditDocument, AMaskPaintedInAViewMadeAbsentIsRecoveredAndSaved) {
  // Paint, mark the view absent, autosave: the recovery file must restore (the mask too), and a
  // save must write the mask, so that undoing the absence after reopening shows it.
  test::TempDir dir;
  EditDocument doc = sample(dir);
  MaskStroke stroke(doc, 2, View::Front, 1);
  ASSERT_TRUE(stroke.dab(12, 12, 6, 1, false));
  ASSERT_TRUE(stroke.commit(doc, "paint joint"));
  const Image painted = *doc.images(2, View::Front).jointMasks[1];
  ASSERT_TRUE(editProject(doc, "absent", [](Project& p) {
    p.parts[2].view(View::Front).absent = true;
    return true;
  }));
  const auto file = doc.recoveryPath(dir.path());
  ASSERT_TRUE(doc.writeRecovery(file).ok());
  auto restored = EditDocument::loadRecovery(file);
  ASSERT_TRUE(restored.ok()) << restored.error().message();
  ASSERT_TRUE(restored->images(2, View::Front).jointMasks[1].has_value());
  EXPECT_EQ(*restored->images(2, View::Front).jointMasks[1], painted);
  ASSERT_TRUE(doc.save().ok());
  const std::string maskFile = doc.project().parts[2].view(View::Front).jointMasks[1];
  auto written = loadPng(doc.path().parent_path() / maskFile);
  ASSERT_TRUE(written.ok());
  EXPECT_EQ(*written, painted) << "saved although the view is absent";
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(*doc.images(2, View::Front).jointMasks[1], painted);
}

TEST(EditDocument, BadRecoveryFilesAreNamed) {
  test::TempDir dir;
  test::writeText(dir / "a.recovery.json", "{not json");
  auto a = EditDocument::loadRecovery(dir / "a.recovery.json");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message().find("a.recovery.json"), std::string::npos);
  test::writeText(dir / "b.recovery.json", R"({"format":{"name":"standee-recovery","version":99}})");
  auto b = EditDocument::loadRecovery(dir / "b.recovery.json");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message().find("newer"), std::string::npos);
  test::writeText(dir / "c.recovery.json",
                  R"({"format":{"name":"standee-recovery","version":1},"project":"{}","masks":[]})");
  EXPECT_FALSE(EditDocument::loadRecovery(dir / "c.recovery.json").ok());
}

// Found by fuzzing: a project file name the file system refuses (a component over 255 bytes)
// made std::filesystem::exists throw out of the loader.
TEST(EditDocument, RecoveryNamingAnImpossibleProjectFileDoesNotThrow) {
  const std::string longName(300, 'a');
  const std::string text = R"({"format":{"name":"standee-recovery","version":1},"projectFile":")" + longName +
                           R"(.json","project":)" + nlohmann::json(test::readText(test::mannequinProject())).dump() +
                           R"(,"masks":[]})";
  Expected<EditDocument> loaded = Error{"", "", "not run"};
  EXPECT_NO_THROW(loaded = EditDocument::parseRecovery(text, "r.recovery.json"));
  // The project itself is fine: it is restored, its drawings reported missing.
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  EXPECT_FALSE(loaded->problems().empty());
}

// A recovery file holds every unsaved mask: it may be larger than a JSON file the other loaders
// accept (limits::kMaxRecoveryFileBytes, not kMaxJsonFileBytes).
TEST(EditDocument, ARecoveryFileLargerThanOtherJsonFilesIsRestored) {
  const std::string padding(static_cast<std::size_t>(limits::kMaxJsonFileBytes) + 1024, 'x');
  const std::string text = R"({"format":{"name":"standee-recovery","version":1},"projectFile":"m.json","project":)" +
                           nlohmann::json(test::readText(test::mannequinProject())).dump() +
                           R"(,"masks":[],"padding":")" + padding + R"("})";
  ASSERT_GT(text.size(), limits::kMaxJsonFileBytes);
  const auto loaded = EditDocument::parseRecovery(text, "big.recovery.json");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  EXPECT_EQ(loaded->project().parts.size(), 19U);
}

// Found by fuzzing: fields of another type threw out of the loader (nlohmann's value()), and a
// version too large for an int was converted with undefined behaviour.
TEST(EditDocument, RecoveryFieldsOfAnotherTypeAreRefusedNotThrown) {
  const std::string project = R"("project":"{}","masks":[])";
  for (const std::string& text : std::vector<std::string>{
           R"({"format":2})", R"({"format":{"name":7}})", R"({"format":{"name":"standee-recovery","version":"1"}})",
           R"({"format":{"name":"standee-recovery","version":1.5e32},)" + project + "}",
           R"({"format":{"name":"standee-recovery","version":122222222222222222222222222222222},)" + project + "}",
           R"({"format":{"name":"standee-recovery","version":1},"projectFile":3,)" + project + "}",
           R"({"format":{"name":"standee-recovery","version":1},"project":"{}","masks":[{"part":1,"slot":"x"}]})"}) {
    SCOPED_TRACE(text);
    Expected<EditDocument> loaded = Error{"", "", "not run"};
    EXPECT_NO_THROW(loaded = EditDocument::parseRecovery(text, "r.recovery.json"));
    ASSERT_FALSE(loaded.ok());
    EXPECT_EQ(loaded.error().file, "r.recovery.json");
  }
}

TEST(EditDocument, UntitledDocumentsNeedSaveAs) {
  EditDocument doc;
  EXPECT_TRUE(doc.path().empty());
  EXPECT_FALSE(doc.save().ok());
  EXPECT_EQ(doc.recoveryPath("/tmp/state"), std::filesystem::path("/tmp/state/untitled.recovery.json"));
}

}  // namespace
}  // namespace standee::authoring
