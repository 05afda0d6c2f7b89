// Animation end to end on a small animated mannequin (head, hair and both eyes, with the blink
// frames and the clips of addMannequinClips): the authoring API, mask propagation, the build of
// the frames' transitions, save/load and export/load round trips, and the runtime playing a clip
// (drawing swaps in sync across two views, the rest pose untouched, no allocation).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "allocation_counter.h"
#include "standee/authoring/build/package_export.h"
#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/animation_authoring.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/document_commands.h"
#include "standee/authoring/document/edit_document.h"
#include "standee/authoring/document/project_files.h"
#include "standee/authoring/sample/mannequin.h"
#include "standee/runtime/character.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"
#include "test_support.h"

namespace standee {
namespace {

// The mannequin's eyes and mouth (small parts: a quick build), animated and built once for the
// suite (one CTest test, tests/CMakeLists.txt: WHOLE_SUITES); a test that changes files works on a copy.
class AnimatedCharacter : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    file_ = new std::filesystem::path(test::sampleCopy(dir_->path(), 5, "small.json"));
    auto sample = loadProject(*file_);
    ASSERT_TRUE(sample.ok());
    Project face = sample->project;
    face.parts.erase(face.parts.begin(), face.parts.begin() + 2);  // head and hair
    ASSERT_EQ(face.parts.front().name, "eye_r");
    ASSERT_TRUE(authoring::writeFileAtomic(*file_, projectToJson(face)).ok());
    ASSERT_TRUE(authoring::addMannequinClips(*file_).ok());
    auto loaded = loadProject(*file_);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message();
    const auto build = authoring::buildProject(loaded->project, *file_, {});
    ASSERT_TRUE(build.errors.empty()) << build.errors.front().message();
    rebuilt_ = build.rebuilt;
    reused_ = build.reused;
    auto asset = loadBuiltCharacter(*file_);
    ASSERT_TRUE(asset.ok()) << asset.error().message();
    asset_ = new CharacterAsset(std::move(*asset));
  }
  static void TearDownTestSuite() {
    delete asset_;
    delete file_;
    delete dir_;
  }
  static int partIndex(std::string_view name) {
    for (std::size_t p = 0; p < asset_->project.parts.size(); ++p) {
      if (asset_->project.parts[p].name == name) return static_cast<int>(p);
    }
    return -1;
  }
  static const PartState* stateOf(const CharacterFrame& frame, int part) {
    for (const PartState& s : frame.parts) {
      if (s.part == part) return &s;
    }
    return nullptr;
  }
  static int clipIndex(std::string_view name) {
    for (std::size_t c = 0; c < asset_->project.clips.size(); ++c) {
      if (asset_->project.clips[c].name == name) return static_cast<int>(c);
    }
    return -1;
  }
  static test::TempDir* dir_;
  static std::filesystem::path* file_;
  static CharacterAsset* asset_;
  static int rebuilt_, reused_;
};
int AnimatedCharacter::rebuilt_ = 0;
int AnimatedCharacter::reused_ = 0;
test::TempDir* AnimatedCharacter::dir_ = nullptr;
std::filesystem::path* AnimatedCharacter::file_ = nullptr;
CharacterAsset* AnimatedCharacter::asset_ = nullptr;

TEST_F(AnimatedCharacter, FramesAreBuiltAsPartsOfTheirOwn) {
  // 3 parts and 2 eye frame parts, 8 transitions each.
  EXPECT_EQ(asset_->expandedPartCount(), 5);
  EXPECT_EQ(asset_->transitions.size(), 40u);
  // A fresh build: the frame parts' transitions between two views where the eye is absent have
  // the inputs of the eye's own (hidden both sides), so they are not built again (2 per eye; any
  // other frame transition whose inputs equal an earlier one's is copied too).
  EXPECT_EQ(rebuilt_ + reused_, 40);
  EXPECT_GE(reused_, 4);
  const int eye = partIndex("eye_r");
  ASSERT_GE(eye, 0);
  const int shut = asset_->drawingLayout.partFor(eye, 1);
  EXPECT_GE(shut, 3);
  const PartView& front = asset_->project.parts[static_cast<std::size_t>(eye)].view(View::Front);
  ASSERT_EQ(front.drawingCount(), 2);
  // The shut drawing differs from the open one but has its silhouette.
  const Image& open = asset_->drawing(eye, View::Front);
  const Image& closed = asset_->drawing(shut, View::Front);
  ASSERT_EQ(open.width, closed.width);
  ASSERT_EQ(open.height, closed.height);
  EXPECT_NE(open.rgba, closed.rgba);
  for (std::size_t i = 3; i < open.rgba.size(); i += 4) ASSERT_EQ(open.rgba[i] > 0, closed.rgba[i] > 0);
  // The frame's masks were propagated from the open eye's and await review.
  for (int slot = 0; slot < 2; ++slot) {
    EXPECT_FALSE(front.frames[0].jointMasks[static_cast<std::size_t>(slot)].empty());
    EXPECT_TRUE(front.frames[0].jointMaskProposed[static_cast<std::size_t>(slot)]);
  }
  // The transitions of the frame part are built for the shut drawings.
  EXPECT_EQ(asset_->transition(shut, View::Front).sourceWidth, closed.width);
}

TEST_F(AnimatedCharacter, PropagatedMasksFollowTheFrameAlpha) {
  const PartView& front = asset_->project.parts[static_cast<std::size_t>(partIndex("eye_r"))].view(View::Front);
  const std::filesystem::path folder = file_->parent_path();
  auto mask0 = loadPng(folder / front.jointMasks[1]);
  auto maskK = loadPng(folder / front.frames[0].jointMasks[1]);
  auto frame = loadPng(folder / front.frames[0].drawing);
  ASSERT_TRUE(mask0.ok() && maskK.ok() && frame.ok());
  int set = 0, outside = 0, agree = 0, both = 0;
  for (int y = 0; y < frame->height; ++y) {
    for (int x = 0; x < frame->width; ++x) {
      const bool k = maskK->alpha(x, y) >= authoring::kMaskAlphaThreshold;
      set += k;
      outside += k && frame->alpha(x, y) == 0;
      if (frame->alpha(x, y) > 0) {
        ++both;
        agree += k == (mask0->alpha(x, y) >= authoring::kMaskAlphaThreshold);
      }
    }
  }
  EXPECT_GT(set, 0);
  EXPECT_EQ(outside, 0) << "a mask pixel where the frame is transparent";
  EXPECT_EQ(agree, both) << "same silhouette and placement: the same mask";
}

TEST_F(AnimatedCharacter, SaveLoadAndExportLoadKeepClipsAndFrames) {
  const std::string text = test::readText(*file_);
  auto loaded = parseProject(text, "small.json");
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(projectToJson(loaded->project), text);
  EXPECT_EQ(loaded->project.clips, asset_->project.clips);
  ASSERT_EQ(asset_->project.clips.size(), 2u);

  auto bytes = authoring::exportPackage(*file_);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message();
  auto package = loadCharacterPackage(*bytes, "a.stdpkg");
  ASSERT_TRUE(package.ok()) << package.error().message();
  EXPECT_EQ(package->project.clips, asset_->project.clips);
  EXPECT_EQ(package->drawingLayout.drawingCount, asset_->drawingLayout.drawingCount);
  EXPECT_EQ(package->drawings, asset_->drawings);
  EXPECT_EQ(package->atlas, asset_->atlas);
  // Both play the clips alike: the same draw data up to the package's quantisation.
  CharacterInstance a(*asset_), b(*package);
  for (int clip : {0, 1}) {
    for (double azimuth : {0.0, 20.0, 67.5, 190.0, 300.0}) {
      for (double time : {0.0, 0.4, 2.3}) {
        RigOptions options;
        options.clip = clip;
        options.clipTime = time;
        const CharacterFrame& fa = a.evaluate({azimuth, 0}, options);
        const CharacterFrame& fb = b.evaluate({azimuth, 0}, options);
        ASSERT_EQ(fa.parts.size(), fb.parts.size());
        for (std::size_t i = 0; i < fa.parts.size(); ++i) {
          EXPECT_EQ(fa.parts[i].drawingPart, fb.parts[i].drawingPart);
          ASSERT_EQ(fa.parts[i].frame->vertices.size(), fb.parts[i].frame->vertices.size());
          float largest = 0.0f;
          for (std::size_t k = 0; k < fa.parts[i].frame->vertices.size(); ++k) {
            const TransitionVertex& va = fa.parts[i].frame->vertices[k];
            const TransitionVertex& vb = fb.parts[i].frame->vertices[k];
            for (float d :
                 {va.x - vb.x, va.y - vb.y, va.u0 - vb.u0, va.v0 - vb.v0, va.u1 - vb.u1, va.v1 - vb.v1, va.m - vb.m})
              largest = std::max(largest, std::abs(d));
          }
          EXPECT_LE(largest, authoring::kMaxPackagePositionChange);
        }
      }
    }
  }
  // An animated package claims format 3; one that says 2 is refused with the reason.
  auto entries = decodePackage(*bytes, "a.stdpkg");
  ASSERT_TRUE(entries.ok());
  auto old = loadCharacterPackage(encodePackage(*entries, 2), "old.stdpkg");
  ASSERT_FALSE(old.ok());
  EXPECT_NE(old.error().what.find("format 3"), std::string::npos) << old.error().message();
}

TEST_F(AnimatedCharacter, DrawingSwapsInSyncAcrossTheTwoViewsOfAZone) {
  CharacterInstance instance(*asset_);
  const int eye = partIndex("eye_r"), idle = clipIndex("idle");
  ASSERT_GE(idle, 0);
  RigOptions options;
  options.clip = idle;
  for (double azimuth : {0.0, 22.5, 30.0, 337.5}) {
    for (double time : {1.0, 2.3}) {
      options.clipTime = time;
      const PartState* s = stateOf(instance.evaluate({azimuth, 0}, options), eye);
      ASSERT_NE(s, nullptr);
      const bool shut = time > 2.2 && time < 2.4;
      EXPECT_EQ(s->pose.drawing, shut ? 1 : 0) << azimuth << " " << time;
      const int shown = asset_->drawingLayout.partFor(eye, shut ? 1 : 0);
      EXPECT_EQ(s->drawingPart, shown);
      // Both sides of the transition show that drawing index.
      EXPECT_EQ(s->source, &asset_->drawing(shown, s->from));
      EXPECT_EQ(s->target, &asset_->drawing(shown, nextView(s->from)));
    }
  }
}

TEST_F(AnimatedCharacter, NoClipIsTheRestPoseAndAClipRestoresIt) {
  CharacterInstance fresh(*asset_), played(*asset_);
  RigOptions walk;
  walk.clip = clipIndex("walk");
  for (double azimuth = 0; azimuth < 360; azimuth += 7.5) {
    walk.clipTime = azimuth / 100.0;
    played.evaluate({azimuth, 0}, walk);
    const CharacterFrame& a = fresh.evaluate({azimuth, 0});
    const CharacterFrame& b = played.evaluate({azimuth, 0});
    ASSERT_EQ(a.parts.size(), b.parts.size());
    for (std::size_t i = 0; i < a.parts.size(); ++i) {
      const TransitionFrame &fa = *a.parts[i].frame, &fb = *b.parts[i].frame;
      ASSERT_EQ(fa.vertices.size(), fb.vertices.size());
      EXPECT_EQ(std::memcmp(fa.vertices.data(), fb.vertices.data(), fa.vertices.size() * sizeof(TransitionVertex)), 0)
          << azimuth;
      for (std::size_t l = 0; l < fa.layers.size(); ++l) EXPECT_EQ(fa.layers[l].opacity, fb.layers[l].opacity);
    }
  }
}

TEST_F(AnimatedCharacter, AClipMovesPartsAboutTheirPivot) {
  CharacterInstance instance(*asset_);
  RigOptions idle;
  idle.clip = clipIndex("idle");
  idle.clipTime = 1.5;  // the top of the breath: the face risen by 2 px
  const int head = partIndex("mouth");
  const CharacterFrame& rest = instance.evaluate({0, 0});
  const float restY = stateOf(rest, head)->frame->vertices[0].y;
  const float restX = stateOf(rest, head)->frame->vertices[0].x;
  const PartState* posed = stateOf(instance.evaluate({0, 0}, idle), head);
  EXPECT_NEAR(posed->frame->vertices[0].y, restY - 2.0f, 1e-3);
  EXPECT_NEAR(posed->frame->vertices[0].x, restX, 1e-3);
  EXPECT_DOUBLE_EQ(posed->pose.y, -2.0);
}

TEST_F(AnimatedCharacter, PlayingAClipDoesNotAllocate) {
  CharacterInstance instance(*asset_);
  RigOptions options;
  for (int clip = 0; clip < 2; ++clip) {  // warm up every transition and drawing
    options.clip = clip;
    for (double a = 0; a < 360; a += 5) {
      for (double time : {0.0, 0.5, 2.3}) {
        options.clipTime = time;
        instance.evaluate({a, 0}, options);
      }
    }
  }
  const long long before = cli::allocationCount();
  for (int clip = -1; clip < 2; ++clip) {
    options.clip = clip;
    for (double a = 0; a < 360; a += 0.5) {
      options.clipTime = a / 97.0;
      instance.evaluate({a, 2.0}, options);
    }
  }
  EXPECT_EQ(cli::allocationCount() - before, 0);
}

TEST_F(AnimatedCharacter, ChangingAFrameDrawingMakesTheBuildStale) {
  test::TempDir copy;
  std::filesystem::copy(file_->parent_path(), copy.path(), std::filesystem::copy_options::recursive);
  const auto file = copy.path() / file_->filename();
  auto project = loadProject(file);
  ASSERT_TRUE(project.ok());
  const std::string frame =
      project->project.parts[static_cast<std::size_t>(partIndex("eye_l"))].view(View::Front).frames[0].drawing;
  auto image = loadPng(copy.path() / frame);
  ASSERT_TRUE(image.ok());
  image->pixel(image->width / 2, image->height / 2)[0] ^= 0x55;
  ASSERT_TRUE(authoring::writeFileAtomic(copy.path() / frame, encodePng(*image)).ok());
  auto stale = loadBuiltCharacter(file);
  ASSERT_FALSE(stale.ok());
  EXPECT_NE(stale.error().what.find("stale"), std::string::npos) << stale.error().message();
  EXPECT_NE(stale.error().where.find("eye_l#1"), std::string::npos) << stale.error().message();
}

TEST_F(AnimatedCharacter, ValidateChecksTheFramesFiles) {
  auto loaded = loadProject(*file_);
  ASSERT_TRUE(loaded.ok());
  ProjectDiagnostics clean;
  authoring::checkProjectFiles(loaded->project, *file_, clean);
  EXPECT_TRUE(clean.errors.empty()) << clean.errors.front().message();
  Project broken = loaded->project;
  DrawingFrame& frame = broken.parts[static_cast<std::size_t>(partIndex("eye_r"))].view(View::Right).frames[0];
  frame.drawing = "frames/missing.png";
  frame.placement.x = -3;
  ProjectDiagnostics d;
  authoring::checkProjectFiles(broken, *file_, d);
  ASSERT_EQ(d.errors.size(), 1u);
  EXPECT_NE(d.errors[0].file.find("missing.png"), std::string::npos) << d.errors[0].message();
  EXPECT_EQ(d.errors[0].where, "part 'eye_r', view 'right', drawing 1") << d.errors[0].message();
}

// ---- the authoring API on its own --------------------------------------------------------------

TEST(AnimationAuthoring, KeysStayOrderedAndReplaceAtTheSameTime) {
  Project project;
  project.parts.push_back(Part{});
  project.parts[0].name = "arm";
  auto clip = authoring::addClip(project, "wave", 2.0);
  ASSERT_TRUE(clip.ok());
  EXPECT_EQ(*authoring::addClip(project, "wave", 5.0), *clip) << "the existing clip";
  EXPECT_FALSE(authoring::addClip(project, "bad name!", 1.0).ok());
  EXPECT_FALSE(authoring::addClip(project, "zero", 0.0).ok());
  auto track = authoring::trackFor(project, **clip, "arm", View::Right, {10, 20});
  ASSERT_TRUE(track.ok());
  EXPECT_EQ((*track)->pivotX, 10);
  EXPECT_FALSE(authoring::trackFor(project, **clip, "leg", View::Right).ok());
  ASSERT_TRUE(authoring::setKey(**clip, **track, Channel::Rotation, {1.0, 30}).ok());
  ASSERT_TRUE(authoring::setKey(**clip, **track, Channel::Rotation, {0.0, 0}).ok());
  ASSERT_TRUE(authoring::setKey(**clip, **track, Channel::Rotation, {2.0, -30}).ok());
  ASSERT_TRUE(authoring::setKey(**clip, **track, Channel::Rotation, {1.0, 45}).ok());
  const auto& keys = (*track)->keys(Channel::Rotation);
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_EQ(keys[0].time, 0.0);
  EXPECT_EQ(keys[1].value, 45.0);
  EXPECT_EQ(keys[2].time, 2.0);
  EXPECT_FALSE(authoring::setKey(**clip, **track, Channel::Rotation, {2.5, 0}).ok());
  EXPECT_FALSE(authoring::setKey(**clip, **track, Channel::Opacity, {1.0, 1.5}).ok());
  ASSERT_TRUE(authoring::setKey(**clip, **track, Channel::Drawing, {0.5, 1.4, KeyInterpolation::Smooth}).ok());
  EXPECT_EQ((*track)->keys(Channel::Drawing)[0].value, 1.0);
  EXPECT_EQ((*track)->keys(Channel::Drawing)[0].interpolation, KeyInterpolation::Step);
  EXPECT_TRUE(authoring::removeKey(**track, Channel::Rotation, 1.0));
  EXPECT_FALSE(authoring::removeKey(**track, Channel::Rotation, 1.0));
  // The arm has one drawing in the right view: the drawing key is a problem the file would report.
  project.parts[0].view(View::Right).drawing = "a.png";
  const auto problems = authoring::animationProblems(project);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].what.find("has 1 drawing in view 'right'"), std::string::npos) << problems[0].message();
  EXPECT_TRUE(authoring::removeKey(**track, Channel::Drawing, 0.5));
  EXPECT_TRUE(authoring::animationProblems(project).empty());
  // A mirrored share takes the mirror of the source's pivot about the anchor.
  project.anchor = {100, 0};
  ASSERT_TRUE(authoring::shareTrack(project, **clip, "arm", View::Left, View::Right, true).ok());
  const ViewTrack& left = project.clips[0].parts[0].view(View::Left);
  EXPECT_EQ(left.sharedFrom, View::Right);
  EXPECT_TRUE(left.mirrored);
  EXPECT_EQ(left.pivotX, 190);
  EXPECT_FALSE(authoring::shareTrack(project, **clip, "arm", View::Rear, View::Left, false).ok())
      << "Left shares already";
  EXPECT_TRUE(authoring::removeClip(project, "wave"));
  EXPECT_FALSE(authoring::removeClip(project, "wave"));
}

TEST(AnimationAuthoring, MovingAKeyKeepsItsValueAndRefusesATakenTime) {
  Project project;
  project.parts.push_back(Part{});
  project.parts[0].name = "arm";
  auto clip = authoring::addClip(project, "wave", 2.0);
  ASSERT_TRUE(clip.ok());
  auto track = authoring::trackFor(project, **clip, "arm", View::Front);
  ASSERT_TRUE(track.ok());
  ViewTrack& t = **track;
  ASSERT_TRUE(authoring::setKey(**clip, t, Channel::Rotation, {0.5, 30, KeyInterpolation::Smooth}).ok());
  ASSERT_TRUE(authoring::setKey(**clip, t, Channel::Rotation, {1.0, -10}).ok());
  ASSERT_TRUE(authoring::moveKey(**clip, t, Channel::Rotation, 0.5, 1.5).ok());
  const auto& keys = t.keys(Channel::Rotation);
  ASSERT_EQ(keys.size(), 2u) << "moved, not copied";
  EXPECT_EQ(keys[0].time, 1.0);
  EXPECT_EQ(keys[1].time, 1.5) << "the keys stay in time order";
  EXPECT_EQ(keys[1].value, 30);
  EXPECT_EQ(keys[1].interpolation, KeyInterpolation::Smooth);
  const ViewTrack before = t;
  EXPECT_FALSE(authoring::moveKey(**clip, t, Channel::Rotation, 1.5, 1.0).ok()) << "another key is there";
  EXPECT_FALSE(authoring::moveKey(**clip, t, Channel::Rotation, 1.5, 2.5).ok()) << "outside the clip";
  EXPECT_FALSE(authoring::moveKey(**clip, t, Channel::Rotation, 0.25, 0.75).ok()) << "no key at 0.25";
  EXPECT_EQ(t, before) << "a refused move leaves the track as it was";
  ASSERT_NE(authoring::findKey(t, Channel::Rotation, 1.5), nullptr);
  EXPECT_EQ(authoring::findKey(t, Channel::Rotation, 0.5), nullptr);
}

TEST_F(AnimatedCharacter, AClipAddedThroughSetRigParametersPlaysOnTheInstancesNextFrame) {
  CharacterAsset asset = *asset_;
  asset.prepare();
  CharacterInstance instance(asset);
  const int eye = partIndex("eye_r");
  ASSERT_GE(eye, 0);
  // A nod of the right eye in the front view, in a clip of its own (the clips vector grows, so the
  // instance's resolved tracks would point at the old one), edited in the editor's copy.
  Project edited = asset.project;
  auto clip = authoring::addClip(edited, "nod", 1.0);
  ASSERT_TRUE(clip.ok());
  auto track = authoring::trackFor(edited, **clip, "eye_r", View::Front, {100, 100});
  ASSERT_TRUE(track.ok());
  ASSERT_TRUE(authoring::setKey(**clip, **track, Channel::Y, {0.0, 12.0}).ok());
  const int nod = static_cast<int>(edited.clips.size()) - 1;
  RigOptions options;
  options.clip = nod;
  options.clipTime = 0.5;
  const ViewAngles front{0, 0};
  const PartState* before = stateOf(instance.evaluate(front, options), eye);
  ASSERT_NE(before, nullptr);
  EXPECT_EQ(before->pose.y, 0) << "the asset has no such clip yet: the rest pose";
  const auto revision = asset.rigRevision();
  ASSERT_TRUE(asset.setRigParameters(edited)) << "clips are rig parameters";
  EXPECT_GT(asset.rigRevision(), revision);
  const PartState* after = stateOf(instance.evaluate(front, options), eye);
  ASSERT_NE(after, nullptr);
  EXPECT_EQ(after->pose.y, 12.0) << "the instance noticed the new clips by the revision";
}

TEST_F(AnimatedCharacter, SetRigParametersRefusesAnotherStructureAndKeepsTheAsset) {
  CharacterAsset asset = *asset_;
  asset.prepare();
  Project edited = asset.project;
  edited.settings.zeta += 0.5;
  edited.parts.front().pins.push_back({});  // pins are structure: the build reads them
  const Project kept = asset.project;
  const auto revision = asset.rigRevision();
  EXPECT_FALSE(sameStructure(asset.project, edited));
  EXPECT_FALSE(asset.setRigParameters(edited));
  EXPECT_EQ(asset.project, kept) << "nothing taken, not even the rig parameters";
  EXPECT_EQ(asset.rigRevision(), revision);
  edited.parts.front().pins.pop_back();
  EXPECT_TRUE(sameStructure(asset.project, edited));
  ASSERT_TRUE(asset.setRigParameters(edited));
  EXPECT_EQ(asset.project.settings.zeta, kept.settings.zeta + 0.5);
}

// The editor's document on a copy of the animated character (Save As to a new folder copies the
// frame drawings too).
authoring::EditDocument animatedDocumentCopy(const std::filesystem::path& from, const test::TempDir& dir) {
  auto document = authoring::EditDocument::load(from);
  EXPECT_TRUE(document.ok()) << document.error().message();
  EXPECT_TRUE(document->problems().empty()) << document->problems().front().message();
  EXPECT_TRUE(document->saveAs(dir / "copy" / "animated.json").ok());
  return std::move(*document);
}

TEST_F(AnimatedCharacter, TheDocumentPaintsSavesAndReloadsAFrameMask) {
  test::TempDir dir;
  authoring::EditDocument document = animatedDocumentCopy(*file_, dir);
  const auto eye = static_cast<std::size_t>(partIndex("eye_r"));
  const PartView& front = document.project().parts[eye].view(View::Front);
  ASSERT_EQ(front.drawingCount(), 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "copy" / front.drawingFile(1))) << "Save As copied the frame";
  const auto& frame = document.images(eye, View::Front, 1);
  ASSERT_TRUE(frame.drawing.has_value()) << "the document holds the frame's drawing";
  EXPECT_FALSE(document.images(eye, View::Front, 2).drawing.has_value()) << "past the drawings: nothing";
  const Image mask0 = *document.images(eye, View::Front, 0).jointMasks[1];

  // A stroke on frame 1 toward front_right. The mannequin's frame masks are proposals: painting
  // over one accepts it (the proposed mask is the stroke's starting point).
  authoring::MaskStroke stroke(document, eye, View::Front, 1, 1);
  ASSERT_TRUE(stroke.dab(frame.drawing->width / 2.0, frame.drawing->height / 2.0, 3, 1, true));
  const Image painted = stroke.mask();
  ASSERT_TRUE(stroke.commit(document, "erase joint"));
  EXPECT_EQ(*document.images(eye, View::Front, 1).jointMasks[1], painted);
  EXPECT_EQ(*document.images(eye, View::Front, 0).jointMasks[1], mask0) << "drawing 0's mask is its own";
  EXPECT_FALSE(document.project().parts[eye].view(View::Front).jointMaskProposedOf(1)[1]) << "accepted";
  EXPECT_TRUE(document.maskUnsaved(eye, View::Front, 1, 1));
  EXPECT_FALSE(document.maskUnsaved(eye, View::Front, 1, 0));
  ASSERT_TRUE(document.undo());
  EXPECT_NE(*document.images(eye, View::Front, 1).jointMasks[1], painted);
  EXPECT_TRUE(document.project().parts[eye].view(View::Front).jointMaskProposedOf(1)[1]) << "a proposal again";
  ASSERT_TRUE(document.redo());
  ASSERT_TRUE(document.save().ok());
  EXPECT_FALSE(document.maskUnsaved(eye, View::Front, 1, 1));
  const std::string maskFile = document.project().parts[eye].view(View::Front).jointMasksOf(1)[1];
  auto written = loadPng(dir / "copy" / maskFile);
  ASSERT_TRUE(written.ok()) << written.error().message();
  EXPECT_EQ(*written, painted);
  auto reloaded = authoring::EditDocument::load(dir / "copy" / "animated.json");
  ASSERT_TRUE(reloaded.ok());
  EXPECT_EQ(*reloaded->images(eye, View::Front, 1).jointMasks[1], painted);
  EXPECT_FALSE(reloaded->maskUnsaved(eye, View::Front, 1, 1));
}

TEST_F(AnimatedCharacter, TheFirstStrokeOnAnUnpaintedFrameNamesItsMaskBesideTheFrame) {
  test::TempDir dir;
  authoring::EditDocument document = animatedDocumentCopy(*file_, dir);
  const auto eye = static_cast<std::size_t>(partIndex("eye_r"));
  // The frame's masks dropped (one step), then a first stroke creates the file entry.
  ASSERT_TRUE(authoring::editProject(document, "drop frame masks", [&](Project& p) {
    p.parts[eye].view(View::Front).frames[0].jointMasks = {};
    p.parts[eye].view(View::Front).frames[0].jointMaskProposed = {};
    return true;
  }));
  EXPECT_FALSE(document.images(eye, View::Front, 1).jointMasks[0].has_value()) << "the images follow the names";
  const auto& frame = *document.images(eye, View::Front, 1).drawing;
  authoring::MaskStroke stroke(document, eye, View::Front, 0, 1);
  ASSERT_TRUE(stroke.dab(frame.width / 2.0, frame.height / 2.0, 4, 1, false));
  ASSERT_TRUE(stroke.commit(document, "paint joint"));
  const PartView& front = document.project().parts[eye].view(View::Front);
  std::string expected = front.drawingFile(1);
  expected = expected.substr(0, expected.size() - 4) + ".frame-1.joint-front_left.png";
  EXPECT_EQ(front.jointMasksOf(1)[0], expected);
  ASSERT_TRUE(document.undo());
  EXPECT_TRUE(document.project().parts[eye].view(View::Front).jointMasksOf(1)[0].empty());
  EXPECT_FALSE(document.images(eye, View::Front, 1).jointMasks[0].has_value());
  // Undoing the drop reads the proposal from its file again.
  ASSERT_TRUE(document.undo());
  EXPECT_TRUE(document.images(eye, View::Front, 1).jointMasks[0].has_value());
}

TEST_F(AnimatedCharacter, ProposingFrameMasksIsOneUndoStepOnTheDocument) {
  test::TempDir dir;
  authoring::EditDocument document = animatedDocumentCopy(*file_, dir);
  const auto eye = static_cast<std::size_t>(partIndex("eye_r"));
  EXPECT_EQ(authoring::proposeFrameMasks(document, eye, View::Front), 0) << "the proposals are current already";
  // Repaint drawing 0's mask toward front_left (clear it), then propose again.
  authoring::MaskStroke clear(document, eye, View::Front, 0);
  clear.clearAll();
  ASSERT_TRUE(clear.commit(document, "clear joint"));
  const Image before = *document.images(eye, View::Front, 1).jointMasks[0];
  const std::size_t steps = document.history().undoSteps();
  EXPECT_EQ(authoring::proposeFrameMasks(document, eye, View::Front), 1) << "one frame, one slot changed";
  EXPECT_EQ(document.history().undoSteps(), steps + 1);
  const PartView& front = document.project().parts[eye].view(View::Front);
  const Image expected =
      authoring::refitFrameMask(*document.images(eye, View::Front, 0).drawing, front.placement,
                                *document.images(eye, View::Front, 0).jointMasks[0],
                                *document.images(eye, View::Front, 1).drawing, front.drawingPlacement(1));
  EXPECT_EQ(*document.images(eye, View::Front, 1).jointMasks[0], expected);
  EXPECT_TRUE(front.jointMaskProposedOf(1)[0]);
  EXPECT_TRUE(document.maskUnsaved(eye, View::Front, 0, 1)) << "written on the next save";
  ASSERT_TRUE(document.undo());
  EXPECT_EQ(*document.images(eye, View::Front, 1).jointMasks[0], before);
}

TEST_F(AnimatedCharacter, AnUnsavedFrameMaskThatAStepDropsComesBackWithUndo) {
  test::TempDir dir;
  authoring::EditDocument document = animatedDocumentCopy(*file_, dir);
  const auto eye = static_cast<std::size_t>(partIndex("eye_r"));
  const auto& frame = *document.images(eye, View::Front, 1).drawing;
  authoring::MaskStroke stroke(document, eye, View::Front, 1, 1);
  ASSERT_TRUE(stroke.dab(frame.width / 2.0, frame.height / 2.0, 3, 1, true));
  const Image painted = stroke.mask();
  ASSERT_TRUE(stroke.commit(document, "erase joint"));
  // A step that removes the frames (a re-import of art without them would), then its undo.
  ASSERT_TRUE(authoring::editProject(document, "drop the frames", [&](Project& p) {
    p.parts[eye].view(View::Front).frames.clear();
    return true;
  }));
  EXPECT_FALSE(document.images(eye, View::Front, 1).drawing.has_value());
  ASSERT_TRUE(document.undo());
  ASSERT_TRUE(document.images(eye, View::Front, 1).jointMasks[1].has_value());
  EXPECT_EQ(*document.images(eye, View::Front, 1).jointMasks[1], painted) << "the painting, not the file";
  EXPECT_TRUE(document.maskUnsaved(eye, View::Front, 1, 1));
  ASSERT_TRUE(document.save().ok());
  auto written = loadPng(dir / "copy" / document.project().parts[eye].view(View::Front).jointMasksOf(1)[1]);
  ASSERT_TRUE(written.ok());
  EXPECT_EQ(*written, painted);
}

TEST(AnimationAuthoring, SettingDrawingsKeepsWhatDidNotChange) {
  test::TempDir dir;
  const auto file = test::sampleCopy(dir.path(), 3, "p.json");
  auto loaded = loadProject(file);
  ASSERT_TRUE(loaded.ok());
  Project project = loaded->project;
  const PartView before = project.parts[0].view(View::Front);
  auto drawing0 = loadPng(dir.path() / before.drawing);
  ASSERT_TRUE(drawing0.ok());
  Image other = *drawing0;
  other.pixel(other.width / 2, other.height / 2)[1] ^= 0x40;
  ASSERT_TRUE(authoring::setPartViewDrawings(project, file, project.parts[0].name, View::Front,
                                             {{*drawing0, before.placement}, {other, before.placement}})
                  .ok());
  const PartView& after = project.parts[0].view(View::Front);
  EXPECT_EQ(after.drawing, before.drawing);
  EXPECT_EQ(after.jointMasks, before.jointMasks) << "drawing 0 did not change: its masks stay";
  ASSERT_EQ(after.frames.size(), 1u);
  EXPECT_TRUE(after.frames[0].drawing.starts_with("frames/"));
  auto written = loadPng(dir.path() / after.frames[0].drawing);
  ASSERT_TRUE(written.ok());
  EXPECT_EQ(written->rgba, other.rgba);
  // The same call again names the same files (content-named: undo-safe).
  Project again = project;
  ASSERT_TRUE(authoring::setPartViewDrawings(again, file, project.parts[0].name, View::Front,
                                             {{*drawing0, before.placement}, {other, before.placement}})
                  .ok());
  EXPECT_EQ(again, project);
  EXPECT_FALSE(authoring::setPartViewDrawings(project, file, "nobody", View::Front, {{other, {}}}).ok());
  EXPECT_FALSE(authoring::setPartViewDrawings(project, file, project.parts[0].name, View::Front, {}).ok());
}

}  // namespace
}  // namespace standee
