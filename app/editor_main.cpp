// standee: the editor. Window, main loop, headless screenshot flags; everything else is in ui/.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "command_line.h"
#include "standee/render/run_options.h"
#include "standee/render/window.h"
#include "standee/ui/editor.h"
#include "window_options.h"

namespace {

constexpr const char* kAbout =
    "usage: standee [PROJECT.json] [OPTIONS]\n\n"
    "Opens the Standee editor. The project is built in the background (transitions for the\n"
    "preview; an unchanged project only reads its build folder); --wait-build finishes that\n"
    "before the first frame. --frames N renders N frames and exits; with --screenshot the\n"
    "last frame is saved as a PNG (use under xvfb-run for headless checks). --bench-frames N\n"
    "plays the orbit for N frames (after the build) and prints the median and 95th percentile\n"
    "frame time and the time from launch to the first frame; with --clip NAME --play the clip\n"
    "plays instead, and with --bench-stroke the eraser makes one long stroke on the canvas's left\n"
    "drawing (select it with --select PART/VIEW) while the orbit plays. --import ART opens the import\n"
    "dialog on ART (a layer folder, sprite sheet, atlas .json, OpenRaster .ora or Photoshop\n"
    ".psd), as dropping it on the window does.\n\n";

}  // namespace

int main(int argc, char** argv) {
  const auto launched = std::chrono::steady_clock::now();
  int benchFrames = 0;
  standee::ui::EditorOptions options;
  standee::render::RunOptions run;
  run.window.title = "Standee";
  std::vector<standee::app::OptionSpec> specs = {
      {"--azimuth", "DEG", "the preview's camera azimuth"},
      {"--select", "PART[/VIEW]", "select a part (and a view) at start"},
      {"--clip", "NAME", "choose a clip in the timeline (its keys are edited there)"},
      {"--time", "SECONDS", "the clip's time"},
      {"--wait-build", "", "finish the background build before the first frame"},
      {"--bench-frames", "N", "play the orbit for N frames and print the frame times"},
      {"--play", "", "start the --clip playing (with --bench-frames: instead of the orbit)"},
      {"--bench-stroke", "", "with --bench-frames: erase one long stroke on the canvas meanwhile"},
      {"--autosave-seconds", "S", "how often unsaved work goes to the recovery file (default 60)"},
      {"--import", "ART", "open the import dialog on ART"},
      {"--ui-scale", "S", "fonts and sizes (default: the monitor's content scale)"}};
  for (const auto& spec : standee::app::windowOptionSpecs()) specs.push_back(spec);
  standee::app::CommandLine line("standee", specs);
  if (const auto exit = line.parseOrExit(argc, argv, kAbout)) return *exit;
  if (!standee::app::readWindowOptions(line, run, 320, 240)) return 2;
  if (!line.number("--azimuth", -1e6, 1e6, options.azimuthDeg) || !line.number("--time", 0, 1e6, options.clipTime) ||
      !line.integer("--bench-frames", 1, 1000000, benchFrames) ||
      !line.number("--autosave-seconds", 0.1, 86400, options.autosaveSeconds) ||
      !line.number("--ui-scale", 0.5, 4, options.uiScale))
    return 2;
  options.waitForBuild = line.flag("--wait-build");
  options.playClip = line.flag("--play");
  options.benchStroke = benchFrames > 0 && line.flag("--bench-stroke");
  if (benchFrames > 0) {
    options.waitForBuild = true;
    options.playOrbit = !options.playClip;
  }
  if (const std::string* art = line.value("--import")) options.importArt = std::filesystem::path(*art);
  if (const std::string* clip = line.value("--clip")) options.clip = *clip;
  if (const std::string* selection = line.value("--select")) {
    const auto slash = selection->find('/');
    options.selectPart = selection->substr(0, slash);
    if (slash != std::string::npos) {
      options.selectView = standee::viewFromName(selection->substr(slash + 1));
      if (!options.selectView) {
        line.complain("unknown view in --select '" + *selection + "'");
        return 2;
      }
    }
  }
  if (line.positional().size() > 1) {
    line.complain("one project at a time ('" + line.positional()[0] + "' and '" + line.positional()[1] + "')");
    return 2;
  }
  if (!line.positional().empty()) options.project = line.positional()[0];
  auto opened = standee::render::Window::open(run.window);
  if (!opened) {
    std::fprintf(stderr, "standee: %s\n", opened.error().message().c_str());
    return 1;
  }
  auto editor = standee::ui::Editor::create(**opened, options);
  if (!editor) {
    std::fprintf(stderr, "standee: %s\n", editor.error().message().c_str());
    return 1;
  }
  int rendered = 0;
  std::vector<double> frameMs;
  double firstFrameMs = 0;
  auto last = std::chrono::steady_clock::now();
  while (!(*opened)->shouldClose() && !(*editor)->quitRequested()) {
    standee::render::Window::pollEvents();
    (*editor)->frame();
    ++rendered;
    if (run.frames >= 0 && rendered >= run.frames) {
      if (!run.screenshot.empty()) {
        const auto size = (*opened)->framebufferSize();
        if (auto saved = standee::render::saveScreenshot(run.screenshot, size[0], size[1]); !saved) {
          std::fprintf(stderr, "standee: %s\n", saved.error().message().c_str());
          return 1;
        }
      }
      break;
    }
    (*opened)->swapBuffers();
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last).count();
    last = now;
    if (rendered == 1) firstFrameMs = std::chrono::duration<double, std::milli>(now - launched).count();
    if (benchFrames > 0) {
      if (rendered > 1) frameMs.push_back(ms);  // the first frame includes start-up
      if (static_cast<int>(frameMs.size()) >= benchFrames) {
        std::sort(frameMs.begin(), frameMs.end());
        const double median = frameMs[frameMs.size() / 2];
        const double p95 = frameMs[std::min(frameMs.size() - 1, frameMs.size() * 95 / 100)];
        const auto size = (*opened)->framebufferSize();
        const std::string doing = options.playClip      ? "while the clip '" + options.clip + "' plays"
                                  : options.benchStroke ? "while orbiting and painting a stroke"
                                                        : "while orbiting";
        std::printf(
            "%d frames at %dx%d %s: median %.2f ms (%.0f frames/s), 95th percentile %.2f ms; "
            "launch to first frame %.0f ms (including the build)\n",
            benchFrames, size[0], size[1], doing.c_str(), median, 1000.0 / median, p95, firstFrameMs);
        break;
      }
    }
  }
  return 0;
}
