// Clip evaluation (docs/animation.md): clip time by mode and frame rate, channel interpolation,
// mirrored sharing, the blend of two views' poses, and the frame expansion the build and runtime
// share.
#include "standee/runtime/animation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "standee/runtime/project.h"

namespace standee {
namespace {

Clip clipOf(double duration, ClipMode mode, double frameRate = 0) {
  Clip clip;
  clip.name = "c";
  clip.duration = duration;
  clip.mode = mode;
  clip.frameRate = frameRate;
  return clip;
}

TEST(ClipTime, LoopPingPongAndOnce) {
  const Clip loop = clipOf(2, ClipMode::Loop), ping = clipOf(2, ClipMode::PingPong), once = clipOf(2, ClipMode::Once);
  EXPECT_DOUBLE_EQ(clipLocalTime(loop, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(clipLocalTime(loop, 2.5), 0.5);
  EXPECT_DOUBLE_EQ(clipLocalTime(loop, -0.5), 1.5);
  EXPECT_DOUBLE_EQ(clipLocalTime(loop, 4.0), 0.0);
  EXPECT_DOUBLE_EQ(clipLocalTime(ping, 1.5), 1.5);
  EXPECT_DOUBLE_EQ(clipLocalTime(ping, 2.5), 1.5);
  EXPECT_DOUBLE_EQ(clipLocalTime(ping, 4.5), 0.5);
  EXPECT_DOUBLE_EQ(clipLocalTime(once, 7), 2);
  EXPECT_DOUBLE_EQ(clipLocalTime(once, -1), 0);
  EXPECT_DOUBLE_EQ(clipLocalTime(loop, std::numeric_limits<double>::quiet_NaN()), 0);
}

TEST(ClipTime, AFrameRateHoldsTimeOnItsGrid) {
  const Clip clip = clipOf(1, ClipMode::Loop, 10);
  EXPECT_DOUBLE_EQ(clipLocalTime(clip, 0.34), 0.3);
  EXPECT_DOUBLE_EQ(clipLocalTime(clip, 0.3), 0.3);  // a whole frame stays on that frame
  EXPECT_DOUBLE_EQ(clipLocalTime(clip, 0.399), 0.3);
  EXPECT_DOUBLE_EQ(clipLocalTime(clip, 1.05), 0.0);
}

TEST(Channel, StepLinearAndSmoothBetweenKeysHeldOutside) {
  const std::vector<Key> keys = {{1, 10, KeyInterpolation::Linear},
                                 {2, 20, KeyInterpolation::Step},
                                 {3, 0, KeyInterpolation::Smooth},
                                 {5, 10, KeyInterpolation::Linear}};
  EXPECT_DOUBLE_EQ(sampleChannel({}, 1, 7), 7);
  EXPECT_DOUBLE_EQ(sampleChannel(keys, 0, 0), 10);
  EXPECT_DOUBLE_EQ(sampleChannel(keys, 1.5, 0), 15);
  EXPECT_DOUBLE_EQ(sampleChannel(keys, 2.9, 0), 20);
  EXPECT_DOUBLE_EQ(sampleChannel(keys, 3, 0), 0);
  EXPECT_DOUBLE_EQ(sampleChannel(keys, 4, 0), 5);  // smoothstep at the middle is the middle
  EXPECT_LT(sampleChannel(keys, 3.5, 0), 2.5);     // and slower than linear near the key
  EXPECT_DOUBLE_EQ(sampleChannel(keys, 9, 0), 10);
}

TEST(Pose, MirroredSharingFlipsTranslationAndRotation) {
  PartTracks tracks;
  ViewTrack& right = tracks.view(View::Right);
  right.pivotX = 100;
  right.keys(Channel::X) = {{0, 6}};
  right.keys(Channel::Rotation) = {{0, 20}};
  right.keys(Channel::ScaleY) = {{0, 1.5}};
  right.keys(Channel::Drawing) = {{0, 2, KeyInterpolation::Step}};
  ViewTrack& left = tracks.view(View::Left);
  left.sharedFrom = View::Right;
  left.mirrored = true;
  left.pivotX = 380;
  ViewTrack& rear = tracks.view(View::Rear);
  rear.sharedFrom = View::Right;
  const PartPose r = sampleViewPose(&tracks, View::Right, 0);
  const PartPose l = sampleViewPose(&tracks, View::Left, 0);
  const PartPose same = sampleViewPose(&tracks, View::Rear, 0);
  EXPECT_EQ(r.x, 6);
  EXPECT_EQ(l.x, -6);
  EXPECT_EQ(l.rotationDeg, -20);
  EXPECT_EQ(l.scaleY, 1.5);
  EXPECT_EQ(l.drawing, 2);
  EXPECT_EQ(l.pivotX, 380);  // its own pivot
  EXPECT_EQ(same.x, 6);
  EXPECT_EQ(same.rotationDeg, 20);
  EXPECT_TRUE(sampleViewPose(nullptr, View::Front, 0).identityTransform());
  EXPECT_TRUE(sampleViewPose(&tracks, View::Front, 0).identityTransform());
}

TEST(Pose, TwoViewsBlendAlongTheShortestArcAndSwapDrawingsAtTheMiddle) {
  PartPose a, b;
  a.rotationDeg = 350;
  b.rotationDeg = 10;
  a.x = 0;
  b.x = 10;
  a.drawing = 0;
  b.drawing = 1;
  const PartPose half = blendPoses(a, b, 0.5);
  EXPECT_NEAR(std::remainder(half.rotationDeg, 360.0), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(half.x, 5);
  EXPECT_EQ(blendPoses(a, b, 0.49).drawing, 0);
  EXPECT_EQ(half.drawing, 1);
  // A view at rest lends no pivot: the other view's is kept.
  PartPose rest, moved;
  moved.rotationDeg = 30;
  moved.pivotX = 200;
  EXPECT_EQ(blendPoses(rest, moved, 0.25).pivotX, 200);
  EXPECT_TRUE(blendPoses(rest, rest, 0.3).identityTransform());
}

TEST(FrameExpansion, OnePartPerDrawingIndexClampedPerView) {
  Project project;
  Part head;
  head.name = "head";
  for (View v : kAllViews) head.view(v).drawing = "head_" + std::string(viewName(v)) + ".png";
  head.view(View::Rear).absent = true;
  head.view(View::Front).frames = {{"blink1.png", {1, 2}, {}, {}},
                                   {"blink2.png", {3, 4}, {"m.png", ""}, {true, false}}};
  head.view(View::FrontRight).frames = {{"fr1.png", {5, 6}, {}, {}}};
  head.pins.push_back({{View::Right, View::RearRight}, {}});
  head.pins.push_back({{View::Front, View::FrontRight}, {}});
  Part body;
  body.name = "body";
  project.parts = {head, body};
  const FrameExpansion e = expandDrawingFrames(project);
  ASSERT_EQ(e.project.parts.size(), 4u);
  EXPECT_EQ(e.project.parts[2].name, "head#1");
  EXPECT_EQ(e.project.parts[3].name, "head#2");
  EXPECT_EQ(e.layout.drawingCount, (std::vector<int>{3, 1}));
  EXPECT_EQ(e.layout.partFor(0, 0), 0);
  EXPECT_EQ(e.layout.partFor(0, 2), 3);
  EXPECT_EQ(e.layout.partFor(0, 9), 3);  // clamped
  EXPECT_EQ(e.layout.partFor(1, 1), 1);  // no frames
  const Part& second = e.project.parts[3];
  EXPECT_EQ(second.view(View::Front).drawing, "blink2.png");
  EXPECT_EQ(second.view(View::Front).placement, (Vec2{3, 4}));
  EXPECT_EQ(second.view(View::Front).jointMasks[0], "m.png");
  EXPECT_TRUE(second.view(View::Front).jointMaskProposed[0]);
  EXPECT_EQ(second.view(View::FrontRight).drawing, "fr1.png");    // its last drawing
  EXPECT_EQ(second.view(View::Right).drawing, "head_right.png");  // only drawing 0
  EXPECT_TRUE(second.view(View::Rear).absent);
  ASSERT_EQ(second.pins.size(), 1u) << "pins only between views that both show drawing 0";
  EXPECT_EQ(second.pins[0].views[0], View::Right);
  for (const Part& p : e.project.parts) {
    for (const PartView& v : p.views) EXPECT_TRUE(v.frames.empty());
  }
  EXPECT_TRUE(e.project.clips.empty());
}

}  // namespace
}  // namespace standee
