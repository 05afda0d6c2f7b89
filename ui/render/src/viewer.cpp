#include "standee/render/viewer.h"

#include <GLFW/glfw3.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "standee/render/camera_path.h"
#include "standee/render/environment_renderer.h"
#include "standee/render/offscreen.h"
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

namespace standee::render {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kHeadlessStep = 1.0 / 60.0;  // simulated seconds per frame when --frames is given

void say(const std::string& text) { std::fprintf(stderr, "standee-viewer: %s\n", text.c_str()); }

struct LoadedAsset {
  CharacterAsset asset;
  AtlasTextures textures;        // mipmapped pages: characters are seen from afar
  float height = 2, middle = 1;  // metres: canvas height, and its middle above the feet
  float radius = 1.2f;           // of a sphere around the canvas middle that holds the card
};

struct SceneCharacterState {
  SceneCharacter spec;
  LoadedAsset* loaded = nullptr;
  std::unique_ptr<CharacterInstance> instance;
  CharacterPlacement placement;
  ViewAngles angles;     // in the character's own frame (facing applied)
  RigOptions rig;        // the clip it plays (rig.clip; -1: rest pose) and its time
  double clipStart = 0;  // scene time the clip started
  double evaluateMs = 0;
  float distance = 0;  // from the head, metres
};

/// The head relative to a character that faces `facingDeg`: its own frame, where it faces +z.
ViewAngles anglesInCharacterFrame(const glm::vec3& head, const SceneCharacterState& c) {
  const glm::dvec3 d = glm::dvec3(head) - glm::dvec3(c.spec.position);
  const double f = c.spec.facingDeg * kRadiansPerDegree;
  const double x = d.x * std::cos(f) - d.z * std::sin(f), z = d.x * std::sin(f) + d.z * std::cos(f);
  return viewAnglesFrom(x, d.y - c.loaded->middle, z);
}

/// One evaluation per character for the head (centre eye), then the billboard that faces it.
void evaluateCharacters(std::vector<SceneCharacterState>& characters, const HeadPose& head, double time) {
  for (SceneCharacterState& c : characters) {
    c.angles = anglesInCharacterFrame(head.position, c);
    c.rig.clipTime = time - c.clipStart;
    const auto start = Clock::now();
    c.instance->evaluate(c.angles, c.rig);
    c.evaluateMs = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    const glm::vec3 centre = c.spec.position + glm::vec3(0, c.loaded->middle, 0);
    const ViewAngles world =
        viewAnglesFrom(head.position.x, head.position.y, head.position.z, centre.x, centre.y, centre.z);
    c.placement = placementFor(c.angles, c.loaded->asset.project);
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

std::string describeFrame(const CharacterFrame& frame, const ViewAngles& angles) {
  // The transition of the first part in a zone (parts share zones unless overridden), else the view.
  for (const PartState& part : frame.parts) {
    if (!part.inZone) continue;
    char text[96];
    std::snprintf(text, sizeof text, "%s>%s T %.2f", std::string(viewName(part.from)).c_str(),
                  std::string(viewName(nextView(part.from))).c_str(), part.t);
    return text;
  }
  return std::string(viewName(sectorView(angles.azimuthDeg))) + " T 0";
}

/// The scene's characters and their packages, each package loaded once however many use it.
/// standee-cli, beside this program (as a build tree and an install place them) or on PATH.
std::filesystem::path standeeCli() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto beside = self.parent_path() / "standee-cli";
    if (std::filesystem::exists(beside, ec)) return beside;
  }
  if (const char* path = std::getenv("PATH")) {
    std::string folders = path;
    for (std::size_t start = 0; start <= folders.size();) {
      const std::size_t end = std::min(folders.find(':', start), folders.size());
      const auto candidate = std::filesystem::path(folders.substr(start, end - start)) / "standee-cli";
      if (end > start && access(candidate.c_str(), X_OK) == 0) return candidate;
      start = end + 1;
    }
  }
  return {};
}

/// A scene may name a project: it is brought up to date (`standee-cli build`, in its own process,
/// so the viewer links no authoring code; its progress goes to our output) before it loads.
/// Returns an empty string when it built, or why not.
std::string buildForScene(const std::filesystem::path& project) {
  const auto cli = standeeCli();
  if (cli.empty())
    return "it names a project, and building it needs standee-cli (beside standee-viewer or on PATH); or export "
           "it: standee-cli export PROJECT.json -o PACKAGE.stdpkg";
  say("building " + displayPath(project) + " for the scene (" + displayPath(cli) + " build)");
  std::fflush(stdout);
  const std::string cliPath = cli.string(), command = "build", projectPath = project.string();
  char* const argv[] = {const_cast<char*>(cliPath.c_str()), const_cast<char*>(command.c_str()),
                        const_cast<char*>(projectPath.c_str()), nullptr};
  pid_t child = 0;
  if (posix_spawn(&child, cliPath.c_str(), nullptr, nullptr, argv, environ) != 0)
    return "cannot start " + displayPath(cli);
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "standee-cli build failed (its messages are above)";
  return {};
}

struct SceneCast {
  std::map<std::filesystem::path, std::unique_ptr<LoadedAsset>> assets;
  std::vector<std::pair<SceneCharacter, LoadedAsset*>> placed;
};

/// In a scene a character that does not load is reported and left out; a single character that
/// does not load is an error (false).
bool loadCast(const SceneDescription& scene, bool sceneFile, const ViewerOptions& options, SceneCast& cast) {
  std::map<std::filesystem::path, std::string> failed;
  std::vector<SceneCharacter> wanted = scene.characters;
  for (const SceneCharacter& spec : wanted) {
    std::error_code ec;
    std::filesystem::path key = std::filesystem::weakly_canonical(spec.resolved, ec);
    if (ec) key = spec.resolved;
    if (!cast.assets.count(key) && !failed.count(key)) {
      const bool namesProject = sceneFile && spec.resolved.extension() == ".json";
      const std::string unbuilt = namesProject ? buildForScene(spec.resolved) : std::string();
      auto asset = unbuilt.empty() ? loadCharacter(spec.resolved)
                                   : Expected<CharacterAsset>(Error{displayPath(spec.resolved), "", unbuilt});
      if (!asset) {
        failed[key] = asset.error().message();
      } else {
        auto loaded = std::make_unique<LoadedAsset>();
        loaded->asset = std::move(*asset);
        const Project& project = loaded->asset.project;
        const double ppu = project.pixelsPerUnit > 0 ? project.pixelsPerUnit : 100.0;
        loaded->height = static_cast<float>(project.canvasHeight / ppu);
        loaded->middle = static_cast<float>((project.anchor.y - 0.5 * project.canvasHeight) / ppu);
        // Half the canvas diagonal, plus room for parallax shifts and the tilt.
        loaded->radius = static_cast<float>(0.5 * std::hypot(project.canvasWidth, project.canvasHeight) / ppu + 0.3);
        cast.assets[key] = std::move(loaded);
      }
    }
    if (failed.count(key)) {
      if (!sceneFile) {
        say(failed[key]);
        return false;
      }
      say(displayPath(scene.file) + ": " + spec.entry + " (package '" + spec.package +
          "'): the character is left out: " + failed[key]);
      continue;
    }
    SceneCharacter chosen = spec;
    if (!options.clip.empty()) chosen.clip = options.clip;
    if (!chosen.clip.empty() && !cast.assets[key]->asset.project.findClip(chosen.clip)) {
      say(displayPath(scene.file) + ": " + spec.entry + ": package '" + spec.package + "' has no clip '" + chosen.clip +
          "'; the character stands at rest");
      chosen.clip.clear();
    }
    cast.placed.emplace_back(chosen, cast.assets[key].get());
  }
  if (options.crowd > 0) {
    if (cast.placed.empty()) {
      say("--crowd needs at least one character that loads");
      return false;
    }
    LoadedAsset* model = cast.placed.front().second;
    const auto crowd = crowdOf(cast.placed.front().first, options.crowd);
    cast.placed.clear();
    for (const auto& spec : crowd) cast.placed.emplace_back(spec, model);
  }

  return true;
}

struct ScrollInput {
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

/// Frame time, the runtime's time, the head, and per character its time, azimuth and transition.
void drawOverlay(TextOverlay& overlay, const std::vector<SceneCharacterState>& characters, const Navigation& nav,
                 const HeadPose& head, bool onPath, bool stereo, double lastFrameMs, double runtimeThisFrame,
                 const std::array<int, 2>& size, float uiScale) {
  struct Line {
    std::string text;
    glm::vec4 colour;
  };
  const glm::vec4 white(0.95f, 0.96f, 0.98f, 1.0f), dim(0.70f, 0.78f, 0.86f, 1.0f), gold(1.0f, 0.85f, 0.4f, 1.0f);
  std::vector<Line> lines;
  char text[160];
  const char* modeName = onPath                             ? "PATH"
                         : nav.mode == NavigationMode::Walk ? "WALK"
                         : nav.mode == NavigationMode::Auto ? "AUTO ORBIT"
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
  // Pixel-font cells: doubled on a tall window, and by the monitor's content scale.
  const int scale = std::max(1, static_cast<int>(std::lround((size[1] >= 600 ? 2 : 1) * uiScale)));
  const float lineHeight = static_cast<float>(TextOverlay::cellHeight(scale) + scale);
  std::size_t longest = 0;
  for (const Line& l : lines) longest = std::max(longest, l.text.size());
  const float pad = 6.0f * static_cast<float>(scale);
  overlay.panel(8, 8, static_cast<float>(TextOverlay::cellWidth(scale) * longest) + 2 * pad,
                lineHeight * static_cast<float>(lines.size()) + 2 * pad, glm::vec4(0.04f, 0.06f, 0.09f, 0.62f));
  float y0 = 8 + pad;
  for (const Line& l : lines) {
    overlay.text(8 + pad, y0, l.text, l.colour, scale);
    y0 += lineHeight;
  }
  overlay.draw(size[0], size[1]);
}

void printBench(int frames, const std::array<int, 2>& size, bool stereo, std::size_t characters,
                const std::vector<double>& frameMs, const std::vector<double>& runtimeMs) {
  const double medianFrame = percentile(frameMs, 0.5), p95 = percentile(frameMs, 0.95);
  const double medianRuntime = percentile(runtimeMs, 0.5);
  std::printf("standee-viewer bench: %d frames, %dx%d %s, %zu characters\n", frames, size[0], size[1],
              stereo ? "stereo (two eyes side by side)" : "mono", characters);
  std::printf("  frame   median %.2f ms  p95 %.2f ms  (%.1f frames/s at the median)\n", medianFrame, p95,
              medianFrame > 0 ? 1000.0 / medianFrame : 0.0);
  std::printf("  runtime median %.3f ms per frame (%.3f ms per character), %.1f %% of the frame\n", medianRuntime,
              characters == 0 ? 0.0 : medianRuntime / static_cast<double>(characters),
              medianFrame > 0 ? 100.0 * medianRuntime / medianFrame : 0.0);
}

/// Times must increase: keys that repeat a time (a frame faster than the clock's step) are dropped.
bool writeRecordedPath(const std::string& file, const CameraPath& recorded) {
  CameraPath cleaned;
  for (const CameraKey& key : recorded.keys) {
    if (cleaned.keys.empty() || key.time > cleaned.keys.back().time) cleaned.keys.push_back(key);
  }
  std::FILE* out = std::fopen(file.c_str(), "wb");
  const std::string text = cameraPathToJson(cleaned);
  if (!out || std::fwrite(text.data(), 1, text.size(), out) != text.size() || std::fclose(out) != 0) {
    say(file + ": cannot write the recorded path");
    return false;
  }
  return true;
}

}  // namespace

int runViewer(const ViewerOptions& options) {
  // The scene: a scene file, or one character at the origin.
  SceneDescription scene;
  const std::filesystem::path inputFile(options.input);
  const bool sceneFile = looksLikeSceneFile(inputFile);
  if (sceneFile) {
    auto loaded = loadSceneFile(inputFile);
    if (!loaded) {
      say(loaded.error().message());
      return 1;
    }
    for (const Error& problem : loaded->problems) say(problem.message());
    scene = loaded->scene;
  } else {
    scene = singleCharacterScene(inputFile);
  }
  CameraPath path;
  if (!options.path.empty()) {
    auto loaded = loadCameraPath(options.path);
    if (!loaded) {
      say(loaded.error().message());
      return 1;
    }
    path = *loaded;
  }
  SceneCast cast;
  if (!loadCast(scene, sceneFile, options, cast)) return 1;

  auto opened = Window::open(options.run.window);
  if (!opened) {
    say(opened.error().message());
    return 1;
  }
  Window& win = **opened;
  if (options.benchFrames > 0) glfwSwapInterval(0);
  auto characterRenderer = SceneRenderer::create();
  auto environment = EnvironmentRenderer::create(scene.environment);
  auto overlay = TextOverlay::create();
  for (const Error* problem : {characterRenderer ? nullptr : &characterRenderer.error(),
                               environment ? nullptr : &environment.error(), overlay ? nullptr : &overlay.error()}) {
    if (!problem) continue;
    say(problem->message());
    return 1;
  }
  for (auto& [key, loaded] : cast.assets) {
    loaded->textures = AtlasTextures(loaded->asset.drawings.slots());
  }
  std::vector<SceneCharacterState> characters;
  characters.reserve(cast.placed.size());
  for (auto& [spec, loaded] : cast.placed) {
    SceneCharacterState c;
    c.spec = spec;
    c.loaded = loaded;
    c.instance = std::make_unique<CharacterInstance>(loaded->asset);
    const auto& clips = loaded->asset.project.clips;
    for (std::size_t k = 0; k < clips.size(); ++k)
      if (clips[k].name == spec.clip) c.rig.clip = static_cast<int>(k);
    characters.push_back(std::move(c));
  }

  Navigation nav;
  nav.mode = options.mode;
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
    nav.walkFromOrbit(focusTarget());
  }

  bool stereo = options.stereo;
  const double monoFov = options.fovDeg > 0 ? options.fovDeg : 40;
  const double eyeFov = options.fovDeg > 0 ? options.fovDeg : 90;
  MonoWindowTarget mono(options.run.window.width, options.run.window.height, monoFov);
  SideBySideStereoTarget sideBySide(options.run.window.width, options.run.window.height, options.ipdMm / 1000.0,
                                    eyeFov);
  bool showOverlay = options.overlay;

  ScrollInput scroll;
  glfwSetWindowUserPointer(win.handle(), &scroll);
  glfwSetScrollCallback(win.handle(), [](GLFWwindow* w, double, double dy) {
    static_cast<ScrollInput*>(glfwGetWindowUserPointer(w))->scroll += dy;
  });
  std::map<int, bool> keysDown;
  double lastX = 0, lastY = 0;
  bool dragging = false;
  const bool headless = options.run.frames > 0 || options.benchFrames > 0;
  const int warmup = options.benchFrames > 0 ? 5 : 0;
  const int totalFrames = options.benchFrames > 0 ? warmup + options.benchFrames : options.run.frames;
  const auto startTime = Clock::now();
  double previousTime = 0;
  CameraPath recorded;
  std::vector<double> frameMs, runtimeMs;
  double lastFrameMs = 0;

  for (int frame = 0; !win.shouldClose(); ++frame) {
    const auto frameStart = Clock::now();
    Window::pollEvents();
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
      if (nav.mode == NavigationMode::Walk) nav.mode = NavigationMode::Orbit;
    }
    if (pressedOnce(w, GLFW_KEY_M, keysDown)) nav.cycleMode(focusTarget());
    double x = 0, y = 0;
    glfwGetCursorPos(w, &x, &y);
    const bool button = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    NavigationInput input;
    input.dx = dragging && button ? x - lastX : 0;
    input.dy = dragging && button ? y - lastY : 0;
    dragging = button;
    lastX = x;
    lastY = y;
    input.scroll = scroll.scroll;
    scroll.scroll = 0;
    input.forward = glfwGetKey(w, GLFW_KEY_W) == GLFW_PRESS;
    input.back = glfwGetKey(w, GLFW_KEY_S) == GLFW_PRESS;
    input.right = glfwGetKey(w, GLFW_KEY_D) == GLFW_PRESS;
    input.left = glfwGetKey(w, GLFW_KEY_A) == GLFW_PRESS;
    input.run = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS;
    nav.step(input, dt);
    const HeadPose head = path.keys.empty() ? nav.head(focusTarget()) : path.at(time);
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
    std::vector<GroundShadow> shadows;
    shadows.reserve(characters.size());
    for (const SceneCharacterState& c : characters) {
      shadows.push_back((*environment)->characterShadow(c.spec.position, c.loaded->height));
    }

    // ---- Every eye.
    const auto size = win.framebufferSize();
    mono.resize(size[0], size[1]);
    sideBySide.resize(size[0], size[1]);
    ViewTarget& target = stereo ? static_cast<ViewTarget&>(sideBySide) : mono;
    for (int eyeIndex = 0; eyeIndex < target.eyeCount(); ++eyeIndex) {
      const EyeView eye = target.begin(eyeIndex, head);
      (*environment)->draw(eye, shadows);
      const glm::mat4 viewProjection = eye.viewProjection();
      for (std::size_t i : order) {
        const SceneCharacterState& c = characters[i];
        // Evaluated for the head whatever the eye sees; drawn only where an eye can see it.
        if (!sphereInView(viewProjection, c.spec.position + glm::vec3(0, c.loaded->middle, 0), c.loaded->radius))
          continue;
        (*characterRenderer)
            ->drawCharacterFrame(c.instance->frame(), c.loaded->asset.project, c.loaded->textures.regions(),
                                 c.placement, viewProjection);
      }
      target.end(eyeIndex);
    }
    if (showOverlay) {
      drawOverlay(**overlay, characters, nav, head, !path.keys.empty(), stereo, lastFrameMs, runtimeThisFrame, size,
                  options.uiScale > 0 ? static_cast<float>(options.uiScale) : win.contentScale());
    }

    const bool last = totalFrames > 0 && frame + 1 >= totalFrames;
    if (last && !options.run.screenshot.empty()) {
      if (auto saved = saveScreenshot(options.run.screenshot, size[0], size[1]); !saved) {
        say(saved.error().message());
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
    printBench(options.benchFrames, win.framebufferSize(), stereo, characters.size(), frameMs, runtimeMs);
  }
  if (!options.recordPath.empty() && !recorded.keys.empty() && !writeRecordedPath(options.recordPath, recorded)) {
    return 1;
  }
  return 0;
}

}  // namespace standee::render
