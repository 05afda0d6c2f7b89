// standee-viewer: characters standing in a 3D scene. Links the runtime and the renderer only
// (no authoring code, no CGAL), which is the proof that the runtime stands alone.
//
// Each frame: the head pose (orbit, walk, automatic orbit or a recorded path), every character
// evaluated once for the head, then the scene drawn into each eye of the view target (one for
// mono, two side by side for the headset view), characters back to front over the props.
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "standee/render/camera_path.h"
#include "standee/render/environment_renderer.h"
#include "standee/render/offscreen.h"
#include "standee/render/run_options.h"
#include "standee/render/scene_file.h"
#include "standee/render/scene_renderer.h"
#include "standee/render/text_overlay.h"
#include "standee/render/view_target.h"
#include "standee/render/window.h"
#include "standee/runtime/character.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/frame.h"
#include "standee/runtime/package.h"
#include "standee/runtime/views.h"

namespace {

namespace render = standee::render;
using Clock = std::chrono::steady_clock;
constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kHeadlessStep = 1.0 / 60.0;  // simulated seconds per frame when --frames is given

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: standee-viewer SCENE.json|PROJECT.json|PACKAGE [options]\n\n"
               "Shows characters standing in a 3D scene: a scene file (format standee-scene, see app/README.md)\n"
               "or a single built project or package at the origin.\n\n"
               "  --size WxH            window size (default 1280x720; 1920x1080 gives two 960x1080 eyes in stereo)\n"
               "  --mode orbit|walk|auto  navigation at start (default orbit)\n"
               "  --focus N             the character to orbit (scene order, from 0)\n"
               "  --azimuth DEG --elevation DEG --distance M   orbit camera around the focus\n"
               "  --orbit DEG_PER_S     automatic orbit speed (default 20)\n"
               "  --fov DEG             vertical field of view (default 40 mono, 90 per eye in stereo)\n"
               "  --stereo              headset view: two eyes side by side\n"
               "  --ipd MM              interpupillary distance (default 63)\n"
               "  --path FILE           replay a recorded head path (standee-camera-path JSON)\n"
               "  --record-path FILE    write the head path of this run on exit\n"
               "  --crowd N             replace the scene's characters by N copies of the first one (benchmarks)\n"
               "  --clip NAME           every character plays this animation clip (else each its scene clip)\n"
               "  --overlay / --no-overlay   the frame-time overlay at start (default on, off with --screenshot)\n"
               "  --frames N            render N frames (simulated time, 1/60 s a frame) and exit\n"
               "  --screenshot OUT.png  save the last frame\n"
               "  --bench-frames N      render N frames as fast as possible and print median and p95 frame time\n"
               "                        and the runtime's share\n\n"
               "Keys: M cycles orbit / walk / automatic orbit; Tab picks the next character to orbit; drag with\n"
               "the left mouse button to orbit or look, wheel to zoom; W A S D walk (Shift runs); F3 toggles\n"
               "stereo; C plays the next animation clip (then none); H toggles the overlay; Esc quits.\n");
}

struct Options {
  render::RunOptions run;
  std::string input;
  std::string mode = "orbit";
  int focus = 0;
  double azimuthDeg = 20, elevationDeg = 8, distance = -1;
  double orbitSpeed = 20;
  double fovDeg = -1;
  bool stereo = false;
  double ipdMm = 63;
  std::string path, recordPath;
  int crowd = 0;
  std::string clip;  // overrides every character's clip
  int overlay = -1;  // -1: default
  int benchFrames = 0;
};

bool parseNumber(const char* text, double lowest, double highest, double& out) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v < lowest || v > highest) return false;
  out = v;
  return true;
}

/// Returns 0 to run, or the exit code.
int parseOptions(int argc, char** argv, Options& o) {
  o.run.window.title = "Standee viewer";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto shared = render::parseRunOption("standee-viewer", argc, argv, i, o.run);
    if (shared == render::ArgResult::Error) return 2;
    if (shared == render::ArgResult::Handled) continue;
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "standee-viewer: option '%s' needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    auto number = [&](double lowest, double highest) {
      double v = 0;
      const char* text = value();
      if (!parseNumber(text, lowest, highest, v)) {
        std::fprintf(stderr, "standee-viewer: %s expects a number from %g to %g, not '%s'\n", arg.c_str(), lowest,
                     highest, text);
        std::exit(2);
      }
      return v;
    };
    if (arg == "--help" || arg == "-h") {
      usage(stdout);
      return -1;
    } else if (arg == "--azimuth") {
      o.azimuthDeg = number(-1e6, 1e6);
    } else if (arg == "--elevation") {
      o.elevationDeg = number(-85, 85);
    } else if (arg == "--distance") {
      o.distance = number(0.3, 200);
    } else if (arg == "--orbit") {
      o.orbitSpeed = number(-3600, 3600);
      if (o.mode == "orbit") o.mode = "auto";
    } else if (arg == "--mode") {
      o.mode = value();
      if (o.mode != "orbit" && o.mode != "walk" && o.mode != "auto") {
        std::fprintf(stderr, "standee-viewer: --mode expects orbit, walk or auto\n");
        return 2;
      }
    } else if (arg == "--focus") {
      o.focus = static_cast<int>(number(0, render::kMaxSceneCharacters));
    } else if (arg == "--fov") {
      o.fovDeg = number(10, 150);
    } else if (arg == "--stereo") {
      o.stereo = true;
    } else if (arg == "--ipd") {
      o.ipdMm = number(0, 200);
    } else if (arg == "--path") {
      o.path = value();
    } else if (arg == "--record-path") {
      o.recordPath = value();
    } else if (arg == "--clip") {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "standee-viewer: option '--clip' needs a value\n");
        return 2;
      }
      o.clip = argv[++i];
    } else if (arg == "--crowd") {
      o.crowd = static_cast<int>(number(1, render::kMaxSceneCharacters));
    } else if (arg == "--overlay") {
      o.overlay = 1;
    } else if (arg == "--no-overlay") {
      o.overlay = 0;
    } else if (arg == "--bench-frames") {
      o.benchFrames = static_cast<int>(number(1, 100000));
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "standee-viewer: unknown option '%s'\n", arg.c_str());
      usage(stderr);
      return 2;
    } else if (o.input.empty()) {
      o.input = arg;
    } else {
      std::fprintf(stderr, "standee-viewer: one scene or character at a time ('%s' and '%s')\n", o.input.c_str(),
                   arg.c_str());
      return 2;
    }
  }
  if (o.input.empty()) {
    usage(stderr);
    return 2;
  }
  if (o.overlay < 0) o.overlay = o.run.screenshot.empty() && o.benchFrames == 0 ? 1 : 0;
  return 0;
}

// ---- Characters ----------------------------------------------------------------------------
struct LoadedAsset {
  standee::CharacterAsset asset;
  std::vector<render::Texture> textures;
  float height = 2, middle = 1;  // metres: canvas height, and its middle above the feet
  float radius = 1.2f;           // of a sphere around the canvas middle that holds the card
};

struct SceneCharacterState {
  render::SceneCharacter spec;
  LoadedAsset* loaded = nullptr;
  std::unique_ptr<standee::CharacterInstance> instance;
  render::CharacterPlacement placement;
  standee::ViewAngles angles;  // in the character's own frame (facing applied)
  standee::RigOptions rig;     // the clip it plays (rig.clip; -1: rest pose) and its time
  double clipStart = 0;        // scene time the clip started
  double evaluateMs = 0;
  float distance = 0;  // from the head, metres
};

/// The head relative to a character that faces `facingDeg`: its own frame, where it faces +z.
standee::ViewAngles anglesInCharacterFrame(const glm::vec3& head, const SceneCharacterState& c) {
  const glm::dvec3 d = glm::dvec3(head) - glm::dvec3(c.spec.position);
  const double f = c.spec.facingDeg * kDegree;
  const double x = d.x * std::cos(f) - d.z * std::sin(f), z = d.x * std::sin(f) + d.z * std::cos(f);
  return standee::viewAnglesFrom(x, d.y - c.loaded->middle, z);
}

/// One evaluation per character for the head (centre eye), then the billboard that faces it.
void evaluateCharacters(std::vector<SceneCharacterState>& characters, const render::HeadPose& head, double time) {
  for (SceneCharacterState& c : characters) {
    c.angles = anglesInCharacterFrame(head.position, c);
    c.rig.clipTime = time - c.clipStart;
    const auto start = Clock::now();
    c.instance->evaluate(c.angles, c.rig);
    c.evaluateMs = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    const glm::vec3 centre = c.spec.position + glm::vec3(0, c.loaded->middle, 0);
    const standee::ViewAngles world =
        standee::viewAnglesFrom(head.position.x, head.position.y, head.position.z, centre.x, centre.y, centre.z);
    c.placement = render::placementFor(c.angles, c.loaded->asset.project);
    c.placement.billboardAzimuthDeg = world.azimuthDeg;  // the card faces the head whatever the facing
    c.placement.position = c.spec.position;
    c.distance = glm::length(head.position - centre);
  }
}

/// False when the sphere is entirely outside the eye's frustum (planes from the matrix's rows).
bool sphereInView(const glm::mat4& viewProjection, const glm::vec3& centre, float radius) {
  const glm::mat4 m = glm::transpose(viewProjection);  // rows as columns
  for (int axis = 0; axis < 3; ++axis) {
    for (float side : {1.0f, -1.0f}) {
      const glm::vec4 plane = m[3] + side * m[axis];
      const float length = glm::length(glm::vec3(plane));
      if (length > 0 && (glm::dot(glm::vec3(plane), centre) + plane.w) / length < -radius) return false;
    }
  }
  return true;
}

std::string describeFrame(const standee::CharacterFrame& frame, const standee::ViewAngles& angles) {
  // The transition of the first part in a zone (parts share zones unless overridden), else the view.
  for (const standee::PartState& part : frame.parts) {
    if (!part.inZone) continue;
    char text[96];
    std::snprintf(text, sizeof text, "%s>%s T %.2f", std::string(standee::viewName(part.from)).c_str(),
                  std::string(standee::viewName(standee::nextView(part.from))).c_str(), part.t);
    return text;
  }
  return std::string(standee::viewName(standee::sectorView(angles.azimuthDeg))) + " T 0";
}

// ---- Navigation ----------------------------------------------------------------------------
enum class Mode { Orbit, Walk, Auto };

struct Navigation {
  Mode mode = Mode::Orbit;
  int focus = 0;
  double azimuthDeg = 20, elevationDeg = 8, distance = 4.5, orbitSpeed = 20;
  render::HeadPose walk;

  [[nodiscard]] render::HeadPose orbitHead(const glm::vec3& target) const {
    const double a = azimuthDeg * kDegree, e = elevationDeg * kDegree;
    const glm::vec3 toViewer(static_cast<float>(-std::sin(a) * std::cos(e)), static_cast<float>(std::sin(e)),
                             static_cast<float>(std::cos(a) * std::cos(e)));
    return render::HeadPose::lookingAt(target + toViewer * static_cast<float>(distance), target);
  }
};

struct Input {
  double scroll = 0;
};

bool pressedOnce(GLFWwindow* window, int key, std::map<int, bool>& down) {
  const bool now = glfwGetKey(window, key) == GLFW_PRESS;
  const bool once = now && !down[key];
  down[key] = now;
  return once;
}

/// For display: -0.0 prints as "-0".
double displayed(double v) { return std::abs(v) < 0.05 ? 0.0 : v; }

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(
      std::clamp(p * static_cast<double>(values.size() - 1) + 0.5, 0.0, static_cast<double>(values.size() - 1)));
  return values[index];
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (const int code = parseOptions(argc, argv, options); code != 0) return code < 0 ? 0 : code;

  // The scene: a scene file, or one character at the origin.
  render::SceneDescription scene;
  const std::filesystem::path inputFile(options.input);
  const bool sceneFile = render::looksLikeSceneFile(inputFile);
  if (sceneFile) {
    auto loaded = render::loadSceneFile(inputFile);
    if (!loaded) {
      std::fprintf(stderr, "standee-viewer: %s\n", loaded.error().message().c_str());
      return 1;
    }
    for (const standee::Error& problem : loaded->problems) {
      std::fprintf(stderr, "standee-viewer: %s\n", problem.message().c_str());
    }
    scene = loaded->scene;
  } else {
    scene = render::singleCharacterScene(inputFile);
  }
  render::CameraPath path;
  if (!options.path.empty()) {
    auto loaded = render::loadCameraPath(options.path);
    if (!loaded) {
      std::fprintf(stderr, "standee-viewer: %s\n", loaded.error().message().c_str());
      return 1;
    }
    path = *loaded;
  }

  // Packages, each loaded once however many characters use it. In a scene a character that does
  // not load is reported and left out; a single character that does not load is an error.
  std::map<std::filesystem::path, std::unique_ptr<LoadedAsset>> assets;
  std::map<std::filesystem::path, std::string> failed;
  std::vector<render::SceneCharacter> wanted = scene.characters;
  std::vector<std::pair<render::SceneCharacter, LoadedAsset*>> placed;
  for (const render::SceneCharacter& spec : wanted) {
    std::error_code ec;
    std::filesystem::path key = std::filesystem::weakly_canonical(spec.resolved, ec);
    if (ec) key = spec.resolved;
    if (!assets.count(key) && !failed.count(key)) {
      auto asset = standee::loadCharacter(spec.resolved);
      if (!asset) {
        failed[key] = asset.error().message();
      } else {
        auto loaded = std::make_unique<LoadedAsset>();
        loaded->asset = std::move(*asset);
        const standee::Project& project = loaded->asset.project;
        const double ppu = project.pixelsPerUnit > 0 ? project.pixelsPerUnit : 100.0;
        loaded->height = static_cast<float>(project.canvasHeight / ppu);
        loaded->middle = static_cast<float>((project.anchor.y - 0.5 * project.canvasHeight) / ppu);
        // Half the canvas diagonal, plus room for parallax shifts and the tilt.
        loaded->radius = static_cast<float>(0.5 * std::hypot(project.canvasWidth, project.canvasHeight) / ppu + 0.3);
        assets[key] = std::move(loaded);
      }
    }
    if (failed.count(key)) {
      if (!sceneFile) {
        std::fprintf(stderr, "standee-viewer: %s\n", failed[key].c_str());
        return 1;
      }
      std::fprintf(stderr, "standee-viewer: %s: %s (package '%s'): the character is left out: %s\n",
                   standee::displayPath(scene.file).c_str(), spec.entry.c_str(), spec.package.c_str(),
                   failed[key].c_str());
      continue;
    }
    render::SceneCharacter chosen = spec;
    if (!options.clip.empty()) chosen.clip = options.clip;
    if (!chosen.clip.empty() && !assets[key]->asset.project.findClip(chosen.clip)) {
      std::fprintf(stderr, "standee-viewer: %s: %s: package '%s' has no clip '%s'; the character stands at rest\n",
                   standee::displayPath(scene.file).c_str(), spec.entry.c_str(), spec.package.c_str(),
                   chosen.clip.c_str());
      chosen.clip.clear();
    }
    placed.emplace_back(chosen, assets[key].get());
  }
  if (options.crowd > 0) {
    if (placed.empty()) {
      std::fprintf(stderr, "standee-viewer: --crowd needs at least one character that loads\n");
      return 1;
    }
    LoadedAsset* model = placed.front().second;
    const auto crowd = render::crowdOf(placed.front().first, options.crowd);
    placed.clear();
    for (const auto& spec : crowd) placed.emplace_back(spec, model);
  }

  auto opened = render::Window::open(options.run.window);
  if (!opened) {
    std::fprintf(stderr, "standee-viewer: %s\n", opened.error().message().c_str());
    return 1;
  }
  render::Window& win = **opened;
  if (options.benchFrames > 0) glfwSwapInterval(0);
  auto characterRenderer = render::SceneRenderer::create();
  if (!characterRenderer) {
    std::fprintf(stderr, "standee-viewer: %s\n", characterRenderer.error().message().c_str());
    return 1;
  }
  auto environment = render::EnvironmentRenderer::create(scene.environment);
  if (!environment) {
    std::fprintf(stderr, "standee-viewer: %s\n", environment.error().message().c_str());
    return 1;
  }
  auto overlay = render::TextOverlay::create();
  if (!overlay) {
    std::fprintf(stderr, "standee-viewer: %s\n", overlay.error().message().c_str());
    return 1;
  }
  for (auto& [key, loaded] : assets) {
    loaded->textures.resize(loaded->asset.drawings.size());
    for (std::size_t i = 0; i < loaded->textures.size(); ++i) {
      if (!loaded->asset.drawings[i].empty()) loaded->textures[i] = render::Texture(loaded->asset.drawings[i]);
    }
  }
  std::vector<SceneCharacterState> characters;
  characters.reserve(placed.size());
  for (auto& [spec, loaded] : placed) {
    SceneCharacterState c;
    c.spec = spec;
    c.loaded = loaded;
    c.instance = std::make_unique<standee::CharacterInstance>(loaded->asset);
    const auto& clips = loaded->asset.project.clips;
    for (std::size_t k = 0; k < clips.size(); ++k)
      if (clips[k].name == spec.clip) c.rig.clip = static_cast<int>(k);
    characters.push_back(std::move(c));
  }

  Navigation nav;
  nav.mode = options.mode == "walk" ? Mode::Walk : options.mode == "auto" ? Mode::Auto : Mode::Orbit;
  nav.focus = characters.empty() ? 0 : std::min<int>(options.focus, static_cast<int>(characters.size()) - 1);
  nav.azimuthDeg = options.azimuthDeg;
  nav.elevationDeg = options.elevationDeg;
  nav.orbitSpeed = options.orbitSpeed;
  nav.distance = options.distance > 0 ? options.distance : 4.5;
  const auto focusTarget = [&]() {
    if (characters.empty()) return glm::vec3(0.0f, 1.0f, 0.0f);
    const SceneCharacterState& c = characters[static_cast<std::size_t>(nav.focus)];
    return c.spec.position + glm::vec3(0.0f, c.loaded->middle, 0.0f);
  };
  // Walking starts at the scene's camera, or where the orbit is, at eye height.
  if (scene.hasStartHead) {
    nav.walk = scene.startHead;
  } else {
    nav.walk = nav.orbitHead(focusTarget());
    nav.walk.position.y = 1.6f;
    nav.walk.pitchDeg = 0;
  }

  bool stereo = options.stereo;
  const double monoFov = options.fovDeg > 0 ? options.fovDeg : 40;
  const double eyeFov = options.fovDeg > 0 ? options.fovDeg : 90;
  render::MonoWindowTarget mono(options.run.window.width, options.run.window.height, monoFov);
  render::SideBySideStereoTarget sideBySide(options.run.window.width, options.run.window.height, options.ipdMm / 1000.0,
                                            eyeFov);
  bool showOverlay = options.overlay == 1;

  Input input;
  glfwSetWindowUserPointer(win.handle(), &input);
  glfwSetScrollCallback(win.handle(), [](GLFWwindow* w, double, double dy) {
    static_cast<Input*>(glfwGetWindowUserPointer(w))->scroll += dy;
  });
  std::map<int, bool> keysDown;
  double lastX = 0, lastY = 0;
  bool dragging = false;
  const bool headless = options.run.frames > 0 || options.benchFrames > 0;
  const int warmup = options.benchFrames > 0 ? 5 : 0;
  const int totalFrames = options.benchFrames > 0 ? warmup + options.benchFrames : options.run.frames;
  const auto startTime = Clock::now();
  double previousTime = 0;
  render::CameraPath recorded;
  std::vector<double> frameMs, runtimeMs;
  double lastFrameMs = 0;

  for (int frame = 0; !win.shouldClose(); ++frame) {
    const auto frameStart = Clock::now();
    render::Window::pollEvents();
    const double time =
        headless ? frame * kHeadlessStep : std::chrono::duration<double>(frameStart - startTime).count();
    const double dt = std::clamp(time - previousTime, 0.0, 0.1);
    previousTime = time;
    GLFWwindow* w = win.handle();

    // ---- Input and the head pose.
    if (pressedOnce(w, GLFW_KEY_ESCAPE, keysDown)) break;
    if (pressedOnce(w, GLFW_KEY_H, keysDown)) showOverlay = !showOverlay;
    if (pressedOnce(w, GLFW_KEY_C, keysDown)) {
      // Every character to its next clip (after the last: the rest pose), from the start.
      for (SceneCharacterState& c : characters) {
        const int count = static_cast<int>(c.loaded->asset.project.clips.size());
        c.rig.clip = c.rig.clip + 1 < count ? c.rig.clip + 1 : -1;
        c.clipStart = time;
      }
    }
    if (pressedOnce(w, GLFW_KEY_F3, keysDown)) stereo = !stereo;
    if (pressedOnce(w, GLFW_KEY_TAB, keysDown) && !characters.empty()) {
      nav.focus = (nav.focus + 1) % static_cast<int>(characters.size());
      if (nav.mode == Mode::Walk) nav.mode = Mode::Orbit;
    }
    if (pressedOnce(w, GLFW_KEY_M, keysDown)) {
      if (nav.mode == Mode::Orbit || nav.mode == Mode::Auto) {
        // Walk on from where the orbit is, at eye height, looking where it looked.
        const render::HeadPose from = nav.orbitHead(focusTarget());
        nav.walk = from;
        nav.walk.position.y = 1.6f;
        nav.walk.pitchDeg = 0;
      }
      nav.mode = nav.mode == Mode::Orbit ? Mode::Walk : nav.mode == Mode::Walk ? Mode::Auto : Mode::Orbit;
    }
    double x = 0, y = 0;
    glfwGetCursorPos(w, &x, &y);
    const bool button = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const double dx = dragging && button ? x - lastX : 0, dy = dragging && button ? y - lastY : 0;
    dragging = button;
    lastX = x;
    lastY = y;
    if (nav.mode == Mode::Walk) {
      nav.walk.yawDeg -= dx * 0.25;
      nav.walk.pitchDeg = std::clamp(nav.walk.pitchDeg - dy * 0.25, -80.0, 80.0);
      const glm::vec3 f = nav.walk.forward(), r = nav.walk.right();
      const glm::vec3 ahead = glm::normalize(glm::vec3(f.x, 0.0f, f.z) + glm::vec3(1e-6f, 0, 0));
      glm::vec3 move(0.0f);
      if (glfwGetKey(w, GLFW_KEY_W) == GLFW_PRESS) move += ahead;
      if (glfwGetKey(w, GLFW_KEY_S) == GLFW_PRESS) move -= ahead;
      if (glfwGetKey(w, GLFW_KEY_D) == GLFW_PRESS) move += r;
      if (glfwGetKey(w, GLFW_KEY_A) == GLFW_PRESS) move -= r;
      const bool run = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS;
      if (glm::length(move) > 0) {
        nav.walk.position += glm::normalize(move) * static_cast<float>((run ? 4.0 : 1.6) * dt);
      }
    } else {
      nav.azimuthDeg -= dx * 0.4;
      nav.elevationDeg = std::clamp(nav.elevationDeg + dy * 0.3, -10.0, 80.0);
      if (nav.mode == Mode::Auto) nav.azimuthDeg += nav.orbitSpeed * dt;
    }
    nav.distance = std::clamp(nav.distance * (1.0 - input.scroll * 0.1), 0.8, 40.0);
    input.scroll = 0;
    render::HeadPose head;
    if (!path.keys.empty()) {
      head = path.at(time);
    } else if (nav.mode == Mode::Walk) {
      head = nav.walk;
    } else {
      head = nav.orbitHead(focusTarget());
    }
    if (!options.recordPath.empty()) recorded.keys.push_back({time, head});

    // ---- The runtime: once per character for the head, shared by both eyes.
    evaluateCharacters(characters, head, time);
    double runtimeThisFrame = 0;
    for (const SceneCharacterState& c : characters) runtimeThisFrame += c.evaluateMs;
    std::vector<std::size_t> order(characters.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    // Back to front: the cards blend and do not write depth.
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return characters[a].distance > characters[b].distance; });
    std::vector<render::GroundShadow> shadows;
    shadows.reserve(characters.size());
    for (const SceneCharacterState& c : characters) {
      shadows.push_back((*environment)->characterShadow(c.spec.position, c.loaded->height));
    }

    // ---- Every eye.
    const auto size = win.framebufferSize();
    mono.resize(size[0], size[1]);
    sideBySide.resize(size[0], size[1]);
    render::ViewTarget& target = stereo ? static_cast<render::ViewTarget&>(sideBySide) : mono;
    for (int eyeIndex = 0; eyeIndex < target.eyeCount(); ++eyeIndex) {
      const render::EyeView eye = target.begin(eyeIndex, head);
      (*environment)->draw(eye, shadows);
      const glm::mat4 viewProjection = eye.viewProjection();
      for (std::size_t i : order) {
        const SceneCharacterState& c = characters[i];
        // Evaluated for the head whatever the eye sees; drawn only where an eye can see it.
        if (!sphereInView(viewProjection, c.spec.position + glm::vec3(0, c.loaded->middle, 0), c.loaded->radius))
          continue;
        (*characterRenderer)
            ->drawCharacterFrame(c.instance->frame(), c.loaded->asset.project, c.loaded->textures, c.placement,
                                 viewProjection);
      }
      target.end(eyeIndex);
    }

    // ---- The overlay.
    if (showOverlay) {
      struct Line {
        std::string text;
        glm::vec4 colour;
      };
      const glm::vec4 white(0.95f, 0.96f, 0.98f, 1.0f), dim(0.70f, 0.78f, 0.86f, 1.0f), gold(1.0f, 0.85f, 0.4f, 1.0f);
      std::vector<Line> lines;
      char text[160];
      const char* modeName = !path.keys.empty()       ? "PATH"
                             : nav.mode == Mode::Walk ? "WALK"
                             : nav.mode == Mode::Auto ? "AUTO ORBIT"
                                                      : "ORBIT";
      std::snprintf(text, sizeof text, "FRAME %.2f MS   RUNTIME %.3f MS   %s   %s", lastFrameMs, runtimeThisFrame,
                    stereo ? "STEREO" : "MONO", modeName);
      lines.push_back({text, white});
      std::snprintf(text, sizeof text, "HEAD %.1f %.1f %.1f  YAW %.0f  PITCH %.0f", displayed(head.position.x),
                    displayed(head.position.y), displayed(head.position.z), displayed(head.yawDeg),
                    displayed(head.pitchDeg));
      lines.push_back({text, dim});
      lines.push_back({"", dim});
      const std::size_t shown = std::min<std::size_t>(characters.size(), 14);
      for (std::size_t i = 0; i < shown; ++i) {
        const SceneCharacterState& c = characters[i];
        const bool focused = nav.focus == static_cast<int>(i);
        std::snprintf(text, sizeof text, "%c%2zu %-10.10s %6.3f MS  AZ %5.1f  %s", focused ? '>' : ' ', i,
                      c.loaded->asset.project.name.c_str(), c.evaluateMs, displayed(c.angles.azimuthDeg),
                      describeFrame(c.instance->frame(), c.angles).c_str());
        lines.push_back({text, focused ? gold : white});
      }
      if (characters.size() > shown) {
        std::snprintf(text, sizeof text, "  ... %zu MORE", characters.size() - shown);
        lines.push_back({text, dim});
      }
      lines.push_back({"", dim});
      lines.push_back({"H OVERLAY  M MODE  TAB NEXT  F3 STEREO  WASD WALK", dim});
      const int scale = size[1] >= 600 ? 2 : 1;
      const float lineHeight = static_cast<float>(render::TextOverlay::cellHeight(scale) + scale);
      std::size_t longest = 0;
      for (const Line& l : lines) longest = std::max(longest, l.text.size());
      const float pad = 6.0f * static_cast<float>(scale);
      (*overlay)->panel(8, 8, static_cast<float>(render::TextOverlay::cellWidth(scale) * longest) + 2 * pad,
                        lineHeight * static_cast<float>(lines.size()) + 2 * pad, glm::vec4(0.04f, 0.06f, 0.09f, 0.62f));
      float y0 = 8 + pad;
      for (const Line& l : lines) {
        (*overlay)->text(8 + pad, y0, l.text, l.colour, scale);
        y0 += lineHeight;
      }
      (*overlay)->draw(size[0], size[1]);
    }

    const bool last = totalFrames > 0 && frame + 1 >= totalFrames;
    if (last && !options.run.screenshot.empty()) {
      if (auto saved = render::saveScreenshot(options.run.screenshot, size[0], size[1]); !saved) {
        std::fprintf(stderr, "standee-viewer: %s\n", saved.error().message().c_str());
        return 1;
      }
    }
    if (options.benchFrames > 0) glFinish();  // the frame is done when the pixels are, not when queued
    lastFrameMs = std::chrono::duration<double, std::milli>(Clock::now() - frameStart).count();
    if (options.benchFrames > 0 && frame >= warmup) {
      frameMs.push_back(lastFrameMs);
      runtimeMs.push_back(runtimeThisFrame);
    }
    if (last) break;
    win.swapBuffers();
  }

  if (options.benchFrames > 0) {
    const double medianFrame = percentile(frameMs, 0.5), p95 = percentile(frameMs, 0.95);
    const double medianRuntime = percentile(runtimeMs, 0.5);
    const auto size = win.framebufferSize();
    std::printf("standee-viewer bench: %d frames, %dx%d %s, %zu characters\n", options.benchFrames, size[0], size[1],
                stereo ? "stereo (two eyes side by side)" : "mono", characters.size());
    std::printf("  frame   median %.2f ms  p95 %.2f ms  (%.1f frames/s at the median)\n", medianFrame, p95,
                medianFrame > 0 ? 1000.0 / medianFrame : 0.0);
    std::printf("  runtime median %.3f ms per frame (%.3f ms per character), %.1f %% of the frame\n", medianRuntime,
                characters.empty() ? 0.0 : medianRuntime / static_cast<double>(characters.size()),
                medianFrame > 0 ? 100.0 * medianRuntime / medianFrame : 0.0);
  }
  if (!options.recordPath.empty() && !recorded.keys.empty()) {
    // Times must increase: drop keys that repeat a time (a frame faster than the clock's step).
    render::CameraPath cleaned;
    for (const render::CameraKey& key : recorded.keys) {
      if (cleaned.keys.empty() || key.time > cleaned.keys.back().time) cleaned.keys.push_back(key);
    }
    std::FILE* out = std::fopen(options.recordPath.c_str(), "wb");
    const std::string text = render::cameraPathToJson(cleaned);
    if (!out || std::fwrite(text.data(), 1, text.size(), out) != text.size() || std::fclose(out) != 0) {
      std::fprintf(stderr, "standee-viewer: %s: cannot write the recorded path\n", options.recordPath.c_str());
      return 1;
    }
  }
  return 0;
}
