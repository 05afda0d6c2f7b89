// The viewer's scene file (JSON, format "standee-scene" version 1; app/README.md documents it):
// the environment (sky, ground, sun, props) and the characters placed in it. Plain data, no GL.
//
// Loading is forgiving per entry: a character or prop entry with a problem is left out and its
// problem reported (file, JSON pointer, what), so the rest of the scene still loads. Only a file
// that cannot be read, is not JSON, or is not a scene of a version we read is refused.
#pragma once

#include <filesystem>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "standee/render/view_target.h"
#include "standee/runtime/expected.h"

namespace standee::render {

inline constexpr const char* kSceneFormat = "standee-scene";
inline constexpr int kSceneFormatVersion = 1;
/// Counts a scene may hold (a hostile file cannot make us allocate without bound).
inline constexpr int kMaxSceneCharacters = 1024;
inline constexpr int kMaxSceneProps = 4096;

struct SceneProp {
  enum class Kind { Box, Column, Tree, Sphere };
  Kind kind = Kind::Box;
  glm::vec3 position{0.0f};  ///< Centre of the footprint, on the ground (y is the base height).
  glm::vec3 size{1.0f};    ///< Box: width, height, depth. Column: diameter, height, -. Tree: crown diameter, height, -.
  double rotationDeg = 0;  ///< About +y.
  glm::vec3 colour{0.7f};  ///< Linear RGB 0..1.
};

struct SceneCharacter {
  std::string entry;               ///< "characters[2]", for messages.
  std::string package;             ///< As written in the file.
  std::filesystem::path resolved;  ///< Relative paths resolved against the scene file's folder.
  glm::vec3 position{0.0f};
  double facingDeg = 0;  ///< About +y: 0 faces +z, 90 faces +x.
  std::string clip;      ///< Animation clip name; accepted and kept, not played (no clips in the runtime yet).
};

struct SceneEnvironment {
  glm::vec3 skyZenith{0.24f, 0.45f, 0.78f};
  glm::vec3 skyHorizon{0.72f, 0.82f, 0.92f};
  glm::vec3 groundColour{0.36f, 0.52f, 0.25f};   ///< Tint of the ground texture.
  glm::vec3 sunDirection{-0.45f, 0.75f, 0.48f};  ///< Toward the sun (normalised on load).
  double groundSize = 80;                        ///< Side of the square ground, metres.
  std::vector<SceneProp> props;
};

struct SceneDescription {
  std::filesystem::path file;
  SceneEnvironment environment;
  std::vector<SceneCharacter> characters;
  bool hasStartHead = false;  ///< "camera" given: where the head starts.
  HeadPose startHead;
};

struct SceneLoad {
  SceneDescription scene;
  std::vector<Error> problems;  ///< Entries left out (or fields ignored), each naming the file and the entry.
};

/// True when `file` is JSON whose format name is "standee-scene" or that holds a "characters"
/// array (for dispatch between a scene and a single character).
bool looksLikeSceneFile(const std::filesystem::path& file);

/// Reads a scene file. Errors name the file; per-entry problems are in SceneLoad::problems.
Expected<SceneLoad> loadSceneFile(const std::filesystem::path& file);
/// The same from text (`file` names it and anchors relative package paths).
Expected<SceneLoad> parseScene(const std::string& text, const std::filesystem::path& file);

/// The scene of one character (a project or package) at the origin, without props.
SceneDescription singleCharacterScene(const std::filesystem::path& character);

/// `count` copies of `model` on rings around the origin (benchmarks: --crowd), facing varied.
std::vector<SceneCharacter> crowdOf(const SceneCharacter& model, int count);

}  // namespace standee::render
