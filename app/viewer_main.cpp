// standee-viewer: characters standing in a 3D scene. Links the runtime and the renderer only
// (no authoring code, no CGAL), which is the proof that the runtime stands alone.
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "standee/render/offscreen.h"
#include "standee/render/run_options.h"
#include "standee/render/scene_renderer.h"
#include "standee/render/window.h"
#include "standee/runtime/character.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/frame.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"

namespace {

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: standee-viewer PROJECT.json [--size WxH] [--azimuth DEG] [--elevation DEG]\n"
               "                      [--orbit DEG_PER_S] [--clip NAME] [--frames N] [--screenshot OUT.png]\n\n"
               "Shows the character standing in a 3D scene. Drag with the left mouse button to orbit,\n"
               "wheel to zoom, O toggles the automatic orbit, C plays the next animation clip (then\n"
               "none), Esc quits. --clip plays that clip from the start.\n");
}

struct Scroll {
  double delta = 0;
};

}  // namespace

int main(int argc, char** argv) {
  standee::render::RunOptions run;
  run.window.title = "Standee viewer";
  standee::render::OrbitCamera camera;
  double orbitSpeed = 0;
  std::string projectPath, clipName;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto shared = standee::render::parseRunOption("standee-viewer", argc, argv, i, run);
    if (shared == standee::render::ArgResult::Error) return 2;
    if (shared == standee::render::ArgResult::Handled) continue;
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "standee-viewer: option '%s' needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      usage(stdout);
      return 0;
    } else if (arg == "--azimuth") {
      camera.azimuthDeg = std::atof(value());
    } else if (arg == "--elevation") {
      camera.elevationDeg = std::atof(value());
    } else if (arg == "--orbit") {
      orbitSpeed = std::atof(value());
    } else if (arg == "--clip") {
      clipName = value();
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "standee-viewer: unknown option '%s'\n", arg.c_str());
      usage(stderr);
      return 2;
    } else {
      projectPath = arg;
    }
  }
  if (projectPath.empty()) {
    usage(stderr);
    return 2;
  }
  // The runtime shows built characters only: the transitions come from `standee-cli build`.
  auto asset = standee::loadCharacter(projectPath);
  if (!asset) {
    std::fprintf(stderr, "standee-viewer: %s\n", asset.error().message().c_str());
    return 1;
  }
  const standee::Project& project = asset->project;
  auto opened = standee::render::Window::open(run.window);
  if (!opened) {
    std::fprintf(stderr, "standee-viewer: %s\n", opened.error().message().c_str());
    return 1;
  }
  standee::render::Window& win = **opened;
  auto renderer = standee::render::SceneRenderer::create();
  if (!renderer) {
    std::fprintf(stderr, "standee-viewer: %s\n", renderer.error().message().c_str());
    return 1;
  }
  std::vector<standee::render::Texture> textures(asset->drawings.size());
  for (std::size_t i = 0; i < textures.size(); ++i) {
    if (!asset->drawings[i].empty()) textures[i] = standee::render::Texture(asset->drawings[i]);
  }
  standee::CharacterInstance character(*asset);
  standee::RigOptions rig;
  if (!clipName.empty()) {
    for (std::size_t c = 0; c < project.clips.size(); ++c) {
      if (project.clips[c].name == clipName) rig.clip = static_cast<int>(c);
    }
    if (rig.clip < 0) {
      std::fprintf(stderr, "standee-viewer: %s has no clip named '%s'\n", projectPath.c_str(), clipName.c_str());
      return 2;
    }
  }

  Scroll scroll;
  glfwSetWindowUserPointer(win.handle(), &scroll);
  glfwSetScrollCallback(win.handle(), [](GLFWwindow* w, double, double dy) {
    static_cast<Scroll*>(glfwGetWindowUserPointer(w))->delta += dy;
  });
  double lastX = 0, lastY = 0, lastTime = glfwGetTime();
  bool dragging = false, orbitKeyDown = false, clipKeyDown = false;
  double clipStart = lastTime;
  for (int rendered = 0; !win.shouldClose(); ++rendered) {
    standee::render::Window::pollEvents();
    const double now = glfwGetTime();
    camera.azimuthDeg += orbitSpeed * (now - lastTime);
    lastTime = now;
    double x = 0, y = 0;
    glfwGetCursorPos(win.handle(), &x, &y);
    if (glfwGetMouseButton(win.handle(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
      if (dragging) {
        camera.azimuthDeg -= (x - lastX) * 0.4;
        camera.elevationDeg = std::clamp(camera.elevationDeg + (y - lastY) * 0.3, -60.0, 80.0);
      }
      dragging = true;
    } else {
      dragging = false;
    }
    lastX = x;
    lastY = y;
    camera.distance = std::clamp(camera.distance * (1.0 - scroll.delta * 0.1), 0.8, 30.0);
    scroll.delta = 0;
    const bool orbitKey = glfwGetKey(win.handle(), GLFW_KEY_O) == GLFW_PRESS;
    if (orbitKey && !orbitKeyDown) orbitSpeed = orbitSpeed == 0 ? 30 : 0;
    orbitKeyDown = orbitKey;
    const bool clipKey = glfwGetKey(win.handle(), GLFW_KEY_C) == GLFW_PRESS;
    if (clipKey && !clipKeyDown && !project.clips.empty()) {
      rig.clip = rig.clip + 1 < static_cast<int>(project.clips.size()) ? rig.clip + 1 : -1;
      clipStart = now;
    }
    clipKeyDown = clipKey;
    rig.clipTime = now - clipStart;
    if (glfwGetKey(win.handle(), GLFW_KEY_ESCAPE) == GLFW_PRESS) break;

    const auto size = win.framebufferSize();
    standee::render::RenderTarget::bindDefault(size[0], size[1]);
    (*renderer)->clear(size[0], size[1], glm::vec3(0.55f, 0.68f, 0.82f));
    const glm::mat4 viewProjection =
        camera.projection(static_cast<float>(size[0]) / static_cast<float>(std::max(1, size[1]))) * camera.view();
    (*renderer)->drawGround(viewProjection);
    const glm::vec3 eye = camera.eye();
    const standee::ViewAngles angles = standee::viewAnglesFrom(eye.x, eye.y - camera.target.y, eye.z);
    const standee::CharacterFrame& frame = character.evaluate(angles, rig);
    (*renderer)->drawCharacterFrame(frame, project, textures, standee::render::placementFor(angles, project),
                                    viewProjection);
    if (run.frames >= 0 && rendered + 1 >= run.frames) {
      if (!run.screenshot.empty()) {
        if (auto saved = standee::render::saveScreenshot(run.screenshot, size[0], size[1]); !saved) {
          std::fprintf(stderr, "standee-viewer: %s\n", saved.error().message().c_str());
          return 1;
        }
      }
      break;
    }
    win.swapBuffers();
  }
  return 0;
}
