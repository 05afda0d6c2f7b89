// The viewer's plain-data pieces, headless: scene files, camera paths, head poses and eyes.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "standee/render/camera_path.h"
#include "standee/render/scene_file.h"
#include "standee/render/view_target.h"
#include "test_support.h"

namespace standee::render {
namespace {

const char* const kThreeCharacters = R"({
  "format": {"name": "standee-scene", "version": 1},
  "sky": {"zenith": [0.2, 0.4, 0.8], "sun": [1, 2, 0]},
  "props": [
    {"type": "box", "position": [1, 2], "size": [0.5, 1, 0.5], "rotation": 30},
    {"type": "column", "position": [-1, 0, -2]},
    {"type": "tree", "position": [4, 4], "colour": [0.1, 0.5, 0.1]}
  ],
  "characters": [
    {"package": "chars/a.stdpkg", "position": [0, 0], "facing": 90},
    {"package": "/abs/b.stdpkg", "position": [1, 0.5, 2], "clip": "walk"},
    {"package": "c.json"}
  ],
  "camera": {"position": [0, 1.6, 5], "target": [0, 1, 0]}
})";

TEST(SceneFile, ReadsCharactersPropsAndCameraAndResolvesPathsAgainstTheScene) {
  auto load = parseScene(kThreeCharacters, "/scenes/park/scene.json");
  ASSERT_TRUE(load.ok()) << load.error().message();
  EXPECT_TRUE(load->problems.empty()) << load->problems.front().message();
  const SceneDescription& scene = load->scene;
  ASSERT_EQ(scene.characters.size(), 3u);
  EXPECT_EQ(scene.characters[0].resolved, std::filesystem::path("/scenes/park/chars/a.stdpkg"));
  EXPECT_EQ(scene.characters[1].resolved, std::filesystem::path("/abs/b.stdpkg"));
  EXPECT_EQ(scene.characters[2].resolved, std::filesystem::path("/scenes/park/c.json"));
  EXPECT_EQ(scene.characters[0].facingDeg, 90);
  EXPECT_EQ(scene.characters[1].position, glm::vec3(1, 0.5f, 2));
  EXPECT_EQ(scene.characters[1].clip, "walk");
  EXPECT_EQ(scene.characters[2].entry, "characters[2]");
  ASSERT_EQ(scene.environment.props.size(), 3u);
  EXPECT_EQ(scene.environment.props[0].kind, SceneProp::Kind::Box);
  EXPECT_EQ(scene.environment.props[0].position, glm::vec3(1, 0, 2));  // [x, z] stands on the ground
  EXPECT_EQ(scene.environment.props[1].kind, SceneProp::Kind::Column);
  EXPECT_EQ(scene.environment.props[1].position, glm::vec3(-1, 0, -2));
  EXPECT_EQ(scene.environment.props[2].colour, glm::vec3(0.1f, 0.5f, 0.1f));
  EXPECT_NEAR(glm::length(scene.environment.sunDirection), 1.0f, 1e-5f);
  EXPECT_EQ(scene.environment.skyZenith, glm::vec3(0.2f, 0.4f, 0.8f));
  ASSERT_TRUE(scene.hasStartHead);
  const glm::vec3 toTarget = glm::normalize(glm::vec3(0, 1, 0) - glm::vec3(0, 1.6f, 5));
  EXPECT_NEAR(glm::length(scene.startHead.forward() - toTarget), 0.0f, 1e-5f) << "looks at the target";
}

TEST(SceneFile, ABadEntryIsLeftOutAndNamedAndTheRestLoads) {
  const std::string text = R"({
    "format": {"name": "standee-scene", "version": 1},
    "props": [{"type": "pyramid", "position": [0, 0]}, {"type": "box", "position": [0, 0]}],
    "characters": [
      {"package": "good.stdpkg"},
      {"position": [0, 0]},
      {"package": "x.stdpkg", "position": "here"},
      {"package": "y.stdpkg", "clip": 3},
      {"package": "z.stdpkg", "facnig": 10},
      7
    ]
  })";
  auto load = parseScene(text, "park.json");
  ASSERT_TRUE(load.ok()) << load.error().message();
  ASSERT_EQ(load->scene.characters.size(), 1u);
  EXPECT_EQ(load->scene.characters[0].package, "good.stdpkg");
  ASSERT_EQ(load->scene.environment.props.size(), 1u);
  std::vector<std::string> messages;
  for (const Error& e : load->problems) messages.push_back(e.message());
  ASSERT_EQ(messages.size(), 6u);
  EXPECT_NE(messages[0].find("park.json: /props/0/type: unknown prop type \"pyramid\""), std::string::npos)
      << messages[0];
  EXPECT_NE(messages[1].find("park.json: /characters/1/package: missing"), std::string::npos) << messages[1];
  EXPECT_NE(messages[2].find("park.json: /characters/2/position: expected an array"), std::string::npos) << messages[2];
  EXPECT_NE(messages[3].find("park.json: /characters/3/clip: expected a string"), std::string::npos) << messages[3];
  EXPECT_NE(messages[4].find("park.json: /characters/4/facnig: unknown field"), std::string::npos) << messages[4];
  EXPECT_NE(messages[5].find("park.json: /characters/5: expected an object"), std::string::npos) << messages[5];
  for (const std::string& m : messages) EXPECT_NE(m.find("left out"), std::string::npos) << m;
}

TEST(SceneFile, RefusesWhatIsNotASceneItCanRead) {
  auto broken = parseScene("{\n  \"format\": ", "a.json");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().message().find("a.json: line 2, column"), std::string::npos) << broken.error().message();
  auto newer = parseScene(R"({"format": {"name": "standee-scene", "version": 9}, "characters": []})", "b.json");
  ASSERT_FALSE(newer.ok());
  EXPECT_NE(newer.error().message().find("b.json: /format/version: written by a newer Standee (format version 9"),
            std::string::npos)
      << newer.error().message();
  auto project = parseScene(R"({"format": {"name": "standee-project", "version": 1}})", "c.json");
  ASSERT_FALSE(project.ok());
  EXPECT_EQ(project.error().where, "/format/name");
  auto noCharacters = parseScene(R"({"format": {"name": "standee-scene", "version": 1}})", "d.json");
  ASSERT_FALSE(noCharacters.ok());
  EXPECT_EQ(noCharacters.error().where, "/characters");
  std::string deep = R"({"format": {"name": "standee-scene", "version": 1}, "characters": [], "x": )";
  deep += std::string(200, '[') + std::string(200, ']') + "}";
  auto tooDeep = parseScene(deep, "e.json");
  ASSERT_FALSE(tooDeep.ok());
  EXPECT_NE(tooDeep.error().what.find("nesting"), std::string::npos) << tooDeep.error().message();
}

TEST(SceneFile, TheShippedSampleSceneLoadsWithoutProblems) {
  const auto sample = test::sourceDir() / "projects" / "scenes" / "garden.json";
  EXPECT_TRUE(looksLikeSceneFile(sample));
  EXPECT_FALSE(looksLikeSceneFile(test::mannequinProject()));
  test::TempDir dir;
  test::writeText(dir / "typo.json", R"({"format": {"name": "standee-scen", "version": 1}, "characters": []})");
  EXPECT_TRUE(looksLikeSceneFile(dir / "typo.json")) << "refused as a scene, with the format named";
  auto typo = loadSceneFile(dir / "typo.json");
  ASSERT_FALSE(typo.ok());
  EXPECT_EQ(typo.error().where, "/format/name");
  auto load = loadSceneFile(sample);
  ASSERT_TRUE(load.ok()) << load.error().message();
  EXPECT_TRUE(load->problems.empty()) << load->problems.front().message();
  EXPECT_GE(load->scene.characters.size(), 3u);
  EXPECT_GE(load->scene.environment.props.size(), 5u);
}

TEST(SceneFile, CrowdsKeepTheirDistance) {
  SceneCharacter model;
  model.entry = "characters[0]";
  const auto crowd = crowdOf(model, 50);
  ASSERT_EQ(crowd.size(), 50u);
  float closest = 1e9f;
  for (std::size_t i = 0; i < crowd.size(); ++i) {
    for (std::size_t j = i + 1; j < crowd.size(); ++j) {
      closest = std::min(closest, glm::length(crowd[i].position - crowd[j].position));
    }
  }
  EXPECT_GT(closest, 1.0f);
  EXPECT_LT(closest, 2.0f);
}

TEST(CameraPath, InterpolatesPositionAndTurnsYawTheShortWay) {
  auto path = parseCameraPath(R"({"format": {"name": "standee-camera-path", "version": 1}, "keys": [
      {"time": 0, "position": [0, 1.6, 4], "yaw": 350, "pitch": 0},
      {"time": 2, "position": [2, 1.6, 4], "yaw": 10, "pitch": 20},
      {"time": 3, "position": [2, 1.6, 0], "target": [0, 1.6, 0]}]})",
                              "p.json");
  ASSERT_TRUE(path.ok()) << path.error().message();
  const HeadPose middle = path->at(1.0);
  EXPECT_NEAR(middle.position.x, 1.0f, 1e-5f);
  EXPECT_NEAR(std::fmod(middle.yawDeg + 360.0, 360.0), 0.0, 1e-6) << "350 -> 10 passes through 0, not 180";
  EXPECT_NEAR(middle.pitchDeg, 10.0, 1e-9);
  const HeadPose end = path->at(99.0);
  EXPECT_NEAR(end.forward().x, -1.0f, 1e-5f) << "target form: looks at the target";
  EXPECT_EQ(path->at(-1.0).position, glm::vec3(0, 1.6f, 4));
  // Round trip through the writer.
  auto again = parseCameraPath(cameraPathToJson(*path), "q.json");
  ASSERT_TRUE(again.ok()) << again.error().message();
  ASSERT_EQ(again->keys.size(), 3u);
  EXPECT_NEAR(again->at(2.5).position.z, path->at(2.5).position.z, 1e-5f);
}

TEST(CameraPath, BadKeysAreNamed) {
  auto backwards = parseCameraPath(R"({"format": {"name": "standee-camera-path", "version": 1}, "keys": [
      {"time": 1, "position": [0, 1, 0]}, {"time": 1, "position": [1, 1, 0]}]})",
                                   "p.json");
  ASSERT_FALSE(backwards.ok());
  EXPECT_EQ(backwards.error().message(), "p.json: /keys/1/time: times must increase from key to key");
  auto both = parseCameraPath(R"({"format": {"name": "standee-camera-path", "version": 1}, "keys": [
      {"time": 0, "position": [0, 1, 0], "yaw": 3, "target": [1, 1, 1]}]})",
                              "p.json");
  ASSERT_FALSE(both.ok());
  EXPECT_EQ(both.error().where, "/keys/0/target");
  auto empty = parseCameraPath(R"({"format": {"name": "standee-camera-path", "version": 1}, "keys": []})", "p.json");
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().where, "/keys");
}

TEST(ViewTarget, StereoEyesSitHalfTheIpdEitherSideOfTheHeadAndLookTheSameWay) {
  HeadPose head = HeadPose::lookingAt(glm::vec3(1, 1.6f, 5), glm::vec3(3, 1.0f, 0));
  const SideBySideStereoTarget stereo(1920, 1080, 0.064, 90);
  const EyeView left = stereo.eye(0, head), right = stereo.eye(1, head);
  EXPECT_NEAR(glm::length(left.position - right.position), 0.064f, 1e-5f);
  EXPECT_NEAR(glm::length(0.5f * (left.position + right.position) - head.position), 0.0f, 1e-5f);
  EXPECT_GT(glm::dot(right.position - left.position, head.right()), 0.0f) << "the right eye is on the right";
  EXPECT_EQ(left.x, 0);
  EXPECT_EQ(right.x, 960);
  EXPECT_EQ(left.width, 960);
  EXPECT_EQ(right.width, 960);
  // Parallel axes: the two views differ by a translation only.
  const glm::mat3 l(left.view), r(right.view);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(l[i][j], r[i][j], 1e-5f);
  }
  // A point straight ahead of the head projects right of centre in the left eye, left in the right.
  const glm::vec4 ahead(head.position + head.forward() * 2.0f, 1.0f);
  const glm::vec4 inLeft = left.viewProjection() * ahead, inRight = right.viewProjection() * ahead;
  EXPECT_GT(inLeft.x / inLeft.w, 0.0f);
  EXPECT_LT(inRight.x / inRight.w, 0.0f);
  // The mono eye is the head.
  const MonoWindowTarget mono(1280, 720, 40);
  EXPECT_EQ(mono.eye(0, head).position, head.position);
}

TEST(ViewTarget, LookingAtPointsTheHeadAtTheTarget) {
  const glm::vec3 eye(2, 3, -1), target(-4, 1, 5);
  const HeadPose head = HeadPose::lookingAt(eye, target);
  const glm::vec3 expected = glm::normalize(target - eye);
  EXPECT_NEAR(glm::length(head.forward() - expected), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::dot(head.right(), head.forward()), 0.0f, 1e-5f);
  EXPECT_NEAR(head.right().y, 0.0f, 1e-6f);
  EXPECT_GT(head.up().y, 0.0f);
}

}  // namespace
}  // namespace standee::render
