// standee-viewer: characters standing in a 3D scene. Thin: the options, then render::runViewer.
// Links the runtime and the renderer only (no authoring code, no CGAL), which is the proof that
// the runtime stands alone.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "standee/render/run_options.h"
#include "standee/render/scene_file.h"
#include "standee/render/viewer.h"

namespace {

namespace render = standee::render;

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

bool parseNumber(const char* text, double lowest, double highest, double& out) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v < lowest || v > highest) return false;
  out = v;
  return true;
}

/// Returns 0 to run, or the exit code.
int parseOptions(int argc, char** argv, render::ViewerOptions& o) {
  o.run.window.title = "Standee viewer";
  int overlay = -1;  // -1: on, unless the run is headless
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
      if (o.mode == render::NavigationMode::Orbit) o.mode = render::NavigationMode::Auto;
    } else if (arg == "--mode") {
      const std::string mode = value();
      if (mode != "orbit" && mode != "walk" && mode != "auto") {
        std::fprintf(stderr, "standee-viewer: --mode expects orbit, walk or auto\n");
        return 2;
      }
      o.mode = mode == "walk"   ? render::NavigationMode::Walk
               : mode == "auto" ? render::NavigationMode::Auto
                                : render::NavigationMode::Orbit;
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
      overlay = 1;
    } else if (arg == "--no-overlay") {
      overlay = 0;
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
  o.overlay = overlay < 0 ? o.run.screenshot.empty() && o.benchFrames == 0 : overlay == 1;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  standee::render::ViewerOptions options;
  if (const int code = parseOptions(argc, argv, options); code != 0) return code < 0 ? 0 : code;
  return standee::render::runViewer(options);
}
