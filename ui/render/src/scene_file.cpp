#include "standee/render/scene_file.h"

#include <cmath>
#include <numbers>

#include "json_reading.h"
#include "standee/runtime/file_io.h"

namespace standee::render {
namespace {

using json_reading::FieldReader;
using json_reading::Json;

constexpr double kWorldLimit = 10000;  // metres: positions and sizes beyond are typos

std::optional<SceneProp> readProp(const Json& entry, const std::string& file, std::size_t index,
                                  std::vector<Error>& problems) {
  const std::string pointer = "/props/" + std::to_string(index);
  if (!entry.is_object()) {
    problems.push_back(Error{file, pointer, "expected an object, the prop is left out"});
    return std::nullopt;
  }
  FieldReader read{file, pointer, entry};
  SceneProp prop;
  const auto type = read.string("type");
  if (!type && !read.problem) read.fail("type", "missing: expected \"box\", \"column\", \"tree\" or \"sphere\"");
  if (type) {
    if (*type == "box") {
      prop.kind = SceneProp::Kind::Box;
      prop.colour = glm::vec3(0.62f, 0.45f, 0.28f);
    } else if (*type == "column") {
      prop.kind = SceneProp::Kind::Column;
      prop.size = glm::vec3(0.5f, 3.0f, 0.5f);
      prop.colour = glm::vec3(0.80f, 0.77f, 0.70f);
    } else if (*type == "tree") {
      prop.kind = SceneProp::Kind::Tree;
      prop.size = glm::vec3(2.4f, 4.5f, 2.4f);
      prop.colour = glm::vec3(0.22f, 0.45f, 0.20f);
    } else if (*type == "sphere") {
      prop.kind = SceneProp::Kind::Sphere;
      prop.colour = glm::vec3(0.75f, 0.70f, 0.62f);
    } else {
      read.fail("type", "unknown prop type \"" + *type + "\" (box, column, tree or sphere)");
    }
  }
  if (auto p = read.vector("position", 2, kWorldLimit, glm::vec3(0.0f))) {
    // [x, z] stands on the ground; [x, y, z] is explicit.
    prop.position = read.find("position")->size() == 2 ? glm::vec3((*p)[0], 0.0f, (*p)[1]) : *p;
  } else if (!read.problem) {
    read.fail("position", "missing: expected [x, z] or [x, y, z] in metres");
  }
  if (auto s = read.vector("size", 1, kWorldLimit, prop.size)) {
    if (read.find("size")->size() == 1) *s = glm::vec3((*s)[0]);
    if (glm::any(glm::lessThanEqual(*s, glm::vec3(0.0f)))) {
      read.fail("size", "sizes must be positive");
    } else {
      prop.size = *s;
    }
  }
  if (auto r = read.number("rotation", -36000, 36000)) prop.rotationDeg = *r;
  if (auto c = read.colour("colour")) prop.colour = *c;
  read.rejectUnknown({"type", "position", "size", "rotation", "colour"});
  if (read.problem) {
    Error e = *read.problem;
    e.what += ", the prop is left out";
    problems.push_back(e);
    return std::nullopt;
  }
  return prop;
}

std::optional<SceneCharacter> readCharacter(const Json& entry, const std::filesystem::path& sceneFile,
                                            const std::string& file, std::size_t index, std::vector<Error>& problems) {
  const std::string pointer = "/characters/" + std::to_string(index);
  SceneCharacter character;
  character.entry = "characters[" + std::to_string(index) + "]";
  if (!entry.is_object()) {
    problems.push_back(Error{file, pointer, "expected an object, the character is left out"});
    return std::nullopt;
  }
  FieldReader read{file, pointer, entry};
  if (auto package = read.string("package")) {
    if (package->empty()) read.fail("package", "empty path");
    character.package = *package;
    const std::filesystem::path path(*package);
    character.resolved = (path.is_absolute() ? path : sceneFile.parent_path() / path).lexically_normal();
  } else if (!read.problem) {
    read.fail("package", "missing: expected the path of a package (.stdpkg) or a project (.json)");
  }
  if (auto p = read.vector("position", 2, kWorldLimit, glm::vec3(0.0f))) {
    character.position = read.find("position")->size() == 2 ? glm::vec3((*p)[0], 0.0f, (*p)[1]) : *p;
  }
  if (auto f = read.number("facing", -36000, 36000)) character.facingDeg = *f;
  // Clips come with the animation issue; until the runtime has them the name is checked and kept.
  if (auto clip = read.string("clip")) character.clip = *clip;
  read.rejectUnknown({"package", "position", "facing", "clip"});
  if (read.problem) {
    Error e = *read.problem;
    e.what += ", the character is left out";
    problems.push_back(e);
    return std::nullopt;
  }
  return character;
}

void readEnvironment(const Json& root, const std::string& file, SceneEnvironment& environment,
                     std::vector<Error>& problems) {
  const auto ignored = [&](const std::optional<Error>& problem) {
    if (!problem) return;
    Error e = *problem;
    e.what += ", the default is used";
    problems.push_back(e);
  };
  if (const auto sky = root.find("sky"); sky != root.end()) {
    if (!sky->is_object()) {
      problems.push_back(Error{file, "/sky", "expected an object, the default sky is used"});
    } else {
      FieldReader read{file, "/sky", *sky};
      if (auto c = read.colour("zenith")) environment.skyZenith = *c;
      if (auto c = read.colour("horizon")) environment.skyHorizon = *c;
      if (auto d = read.vector("sun", 3, 1e6, glm::vec3(0.0f))) {
        if (d->y <= 0.05f * glm::length(*d) || glm::length(*d) <= 0) {
          read.fail("sun", "the sun must be above the horizon");
        } else {
          environment.sunDirection = *d;
        }
      }
      read.rejectUnknown({"zenith", "horizon", "sun"});
      ignored(read.problem);
    }
  }
  if (const auto ground = root.find("ground"); ground != root.end()) {
    if (!ground->is_object()) {
      problems.push_back(Error{file, "/ground", "expected an object, the default ground is used"});
    } else {
      FieldReader read{file, "/ground", *ground};
      if (auto c = read.colour("colour")) environment.groundColour = *c;
      if (auto s = read.number("size", 1, 2000)) environment.groundSize = *s;
      read.rejectUnknown({"colour", "size"});
      ignored(read.problem);
    }
  }
  environment.sunDirection = glm::normalize(environment.sunDirection);
}

}  // namespace

bool looksLikeSceneFile(const std::filesystem::path& file) {
  auto text = readFileText(file, limits::kMaxJsonFileBytes);
  if (!text) return false;
  auto root = json_reading::parse(*text, displayPath(file));
  if (!root || !root->is_object()) return false;
  // A "characters" array also makes it a scene, so a scene with a mistyped format is refused by
  // the scene reader with a message about its format, not read as a character project.
  if (const auto characters = root->find("characters"); characters != root->end() && characters->is_array()) {
    return true;
  }
  const auto format = root->find("format");
  if (format == root->end() || !format->is_object()) return false;
  const auto name = format->find("name");
  return name != format->end() && name->is_string() && name->get<std::string>() == kSceneFormat;
}

Expected<SceneLoad> loadSceneFile(const std::filesystem::path& file) {
  auto text = readFileText(file, limits::kMaxJsonFileBytes);
  if (!text) return text.error();
  return parseScene(*text, file);
}

Expected<SceneLoad> parseScene(const std::string& text, const std::filesystem::path& file) {
  const std::string name = displayPath(file);
  auto root = json_reading::parse(text, name);
  if (!root) return root.error();
  if (Status format = json_reading::checkFormat(*root, name, kSceneFormat, kSceneFormatVersion); !format) {
    return format.error();
  }
  SceneLoad load;
  load.scene.file = file;
  readEnvironment(*root, name, load.scene.environment, load.problems);

  if (const auto props = root->find("props"); props != root->end()) {
    if (!props->is_array()) {
      load.problems.push_back(Error{name, "/props", "expected an array, no props are shown"});
    } else if (props->size() > static_cast<std::size_t>(kMaxSceneProps)) {
      return Error{name, "/props", "more than " + std::to_string(kMaxSceneProps) + " props"};
    } else {
      for (std::size_t i = 0; i < props->size(); ++i) {
        if (auto prop = readProp((*props)[i], name, i, load.problems)) load.scene.environment.props.push_back(*prop);
      }
    }
  }
  const auto characters = root->find("characters");
  if (characters == root->end() || !characters->is_array()) {
    return Error{name, "/characters", "missing: expected an array of {\"package\": PATH, \"position\": [x, z], ...}"};
  }
  if (characters->size() > static_cast<std::size_t>(kMaxSceneCharacters)) {
    return Error{name, "/characters", "more than " + std::to_string(kMaxSceneCharacters) + " characters"};
  }
  for (std::size_t i = 0; i < characters->size(); ++i) {
    if (auto c = readCharacter((*characters)[i], file, name, i, load.problems)) load.scene.characters.push_back(*c);
  }
  if (const auto camera = root->find("camera"); camera != root->end()) {
    FieldReader read{name, "/camera", *camera};
    if (!camera->is_object()) {
      read.fail("", "expected an object");
    } else {
      const auto eye = read.vector("position", 3, kWorldLimit, glm::vec3(0.0f));
      const auto target = read.vector("target", 3, kWorldLimit, glm::vec3(0.0f));
      if (!read.problem && (!eye || !target)) read.fail("", "expected \"position\" and \"target\", [x, y, z] each");
      if (!read.problem && glm::length(*eye - *target) < 1e-3f) read.fail("target", "the target is at the position");
      read.rejectUnknown({"position", "target"});
      if (!read.problem) {
        load.scene.hasStartHead = true;
        load.scene.startHead = HeadPose::lookingAt(*eye, *target);
      }
    }
    if (read.problem) {
      Error e = *read.problem;
      e.what += ", the default camera is used";
      load.problems.push_back(e);
    }
  }
  for (auto it = root->begin(); it != root->end(); ++it) {
    const std::string& key = it.key();
    if (key != "format" && key != "sky" && key != "ground" && key != "props" && key != "characters" &&
        key != "camera") {
      load.problems.push_back(Error{name, "/" + key, "unknown field, ignored"});
    }
  }
  return load;
}

SceneDescription singleCharacterScene(const std::filesystem::path& character) {
  SceneDescription scene;
  scene.file = character;
  SceneCharacter one;
  one.entry = "the character";
  one.package = displayPath(character);
  one.resolved = character;
  scene.characters.push_back(one);
  return scene;
}

std::vector<SceneCharacter> crowdOf(const SceneCharacter& model, int count) {
  // Rings 1.6 m apart, about 1.4 m between neighbours: dense enough that cards overlap on screen.
  std::vector<SceneCharacter> crowd;
  int ring = 0, placedInRing = 0, ringSize = 1;
  for (int i = 0; i < count; ++i) {
    SceneCharacter c = model;
    c.entry = model.entry + " copy " + std::to_string(i);
    const double radius = 1.6 * ring;
    const double angle = 2 * std::numbers::pi * placedInRing / ringSize + 0.37 * ring;
    c.position =
        glm::vec3(static_cast<float>(radius * std::sin(angle)), 0.0f, static_cast<float>(radius * std::cos(angle)));
    c.facingDeg = std::fmod(model.facingDeg + 47.0 * i, 360.0);
    crowd.push_back(c);
    if (++placedInRing == ringSize) {
      ++ring;
      placedInRing = 0;
      ringSize = static_cast<int>(std::floor(2 * std::numbers::pi * 1.6 * ring / 1.4));
    }
  }
  return crowd;
}

}  // namespace standee::render
