// standee-viewer: characters standing in a 3D scene. Thin: the options, then render::runViewer.
// Links the runtime and the renderer only (no authoring code, no CGAL), which is the proof that
// the runtime stands alone.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "command_line.h"
#include "standee/render/run_options.h"
#include "standee/render/scene_file.h"
#include "standee/render/viewer.h"
#include "window_options.h"

namespace {

namespace render = standee::render;

constexpr const char* kAbout =
    "usage: standee-viewer SCENE.json|PROJECT.json|PACKAGE [OPTIONS]\n\n"
    "Shows characters standing in a 3D scene: a scene file (format standee-scene, see app/README.md)\n"
    "or a single built project or package at the origin.\n\n";

constexpr const char* kKeys =
    "\nKeys: M cycles orbit / walk / automatic orbit; Tab picks the next character to orbit; drag with\n"
    "the left mouse button to orbit or look, wheel to zoom; W A S D walk (Shift runs); F3 toggles\n"
    "stereo; C plays the next animation clip (then none); H toggles the overlay; Esc quits.\n";

/// Returns 0 to run, -1 to exit with 0 (help, version), or the exit code.
int parseOptions(int argc, char** argv, render::ViewerOptions& o) {
  o.run.window.title = "Standee viewer";
  std::vector<standee::app::OptionSpec> specs = {
      {"--mode", "orbit|walk|auto", "navigation at start (default orbit)"},
      {"--focus", "N", "the character to orbit (scene order, from 0)"},
      {"--azimuth", "DEG", "orbit camera around the focus: azimuth"},
      {"--elevation", "DEG", "orbit camera: elevation"},
      {"--distance", "M", "orbit camera: distance"},
      {"--orbit", "DEG_PER_S", "automatic orbit speed (default 20)"},
      {"--fov", "DEG", "vertical field of view (default 40 mono, 90 per eye in stereo)"},
      {"--stereo", "", "headset view: two eyes side by side"},
      {"--ipd", "MM", "interpupillary distance (default 63)"},
      {"--path", "FILE", "replay a recorded head path (standee-camera-path JSON)"},
      {"--record-path", "FILE", "write the head path of this run on exit"},
      {"--crowd", "N", "replace the scene's characters by N copies of the first one (benchmarks)"},
      {"--clip", "NAME", "every character plays this animation clip (else each its scene clip)"},
      {"--overlay", "", "the frame-time overlay at start (default on, off with --screenshot)"},
      {"--no-overlay", "", "no overlay at start"},
      {"--bench-frames", "N", "render N frames as fast as possible; print median and p95 frame time"},
      {"--ui-scale", "S", "size of the overlay's text (default: the monitor's content scale)"}};
  for (const auto& spec : standee::app::windowOptionSpecs()) specs.push_back(spec);
  standee::app::CommandLine line("standee-viewer", specs);
  if (const auto exit = line.parseOrExit(argc, argv, kAbout, kKeys)) return *exit == 0 ? -1 : *exit;
  if (!standee::app::readWindowOptions(line, o.run)) return 2;
  std::string mode;
  if (!line.number("--azimuth", -1e6, 1e6, o.azimuthDeg) || !line.number("--elevation", -85, 85, o.elevationDeg) ||
      !line.number("--distance", 0.3, 200, o.distance) || !line.number("--orbit", -3600, 3600, o.orbitSpeed) ||
      !line.choice("--mode", {"orbit", "walk", "auto"}, mode) ||
      !line.integer("--focus", 0, render::kMaxSceneCharacters, o.focus) || !line.number("--fov", 10, 150, o.fovDeg) ||
      !line.number("--ipd", 0, 200, o.ipdMm) || !line.integer("--crowd", 1, render::kMaxSceneCharacters, o.crowd) ||
      !line.integer("--bench-frames", 1, 100000, o.benchFrames) || !line.number("--ui-scale", 0.5, 4, o.uiScale))
    return 2;
  if (line.has("--orbit")) o.mode = render::NavigationMode::Auto;
  if (!mode.empty())
    o.mode = mode == "walk"   ? render::NavigationMode::Walk
             : mode == "auto" ? render::NavigationMode::Auto
                              : render::NavigationMode::Orbit;
  o.stereo = line.flag("--stereo");
  if (const std::string* path = line.value("--path")) o.path = *path;
  if (const std::string* path = line.value("--record-path")) o.recordPath = *path;
  if (const std::string* clip = line.value("--clip")) o.clip = *clip;
  if (line.positional().size() != 1) {
    if (line.positional().size() > 1)
      line.complain("one scene or character at a time ('" + line.positional()[0] + "' and '" + line.positional()[1] +
                    "')");
    else
      std::fprintf(stderr, "%s%s", kAbout, line.optionsHelp().c_str());
    return 2;
  }
  o.input = line.positional()[0];
  const int overlay = line.flag("--no-overlay") ? 0 : line.flag("--overlay") ? 1 : -1;
  o.overlay = overlay < 0 ? o.run.screenshot.empty() && o.benchFrames == 0 : overlay == 1;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  standee::render::ViewerOptions options;
  if (const int code = parseOptions(argc, argv, options); code != 0) return code < 0 ? 0 : code;
  return standee::render::runViewer(options);
}
