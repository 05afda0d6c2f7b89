// standee: the editor. Window, main loop, headless screenshot flags; everything else is in ui/.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "standee/render/run_options.h"
#include "standee/render/window.h"
#include "standee/ui/editor.h"

namespace {

void usage(std::FILE* to) {
  std::fprintf(
      to,
      "usage: standee [PROJECT.json] [--size WxH] [--azimuth DEG] [--select PART[/VIEW]]\n"
      "               [--clip NAME] [--time SECONDS]\n"
      "               [--frames N] [--screenshot OUT.png] [--wait-build] [--bench-frames N]\n"
      "               [--autosave-seconds S] [--import ART]\n\n"
      "Opens the Standee editor. The project is built in the background (transitions for the\n"
      "preview; an unchanged project only reads its build folder); --wait-build finishes that\n"
      "before the first frame. --frames N renders N frames and exits; with --screenshot the\n"
      "last frame is saved as a PNG (use under xvfb-run for headless checks). --bench-frames N\n"
      "plays the orbit for N frames (after the build) and prints the median and 95th percentile\n"
      "frame time and the time from launch to the first frame. --autosave-seconds sets how often\n"
      "unsaved work goes to the recovery file (default 60). --import ART opens the import dialog\n"
      "on ART (a layer folder, sprite sheet, atlas .json, OpenRaster .ora or Photoshop .psd), as dropping it on the\n"
      "window does. --clip NAME chooses a clip in the timeline (its keys are edited there), at\n"
      "--time SECONDS.\n");
}

}  // namespace

int main(int argc, char** argv) {
  const auto launched = std::chrono::steady_clock::now();
  int benchFrames = 0;
  standee::ui::EditorOptions options;
  standee::render::RunOptions run;
  run.window.title = "Standee";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto shared = standee::render::parseRunOption("standee", argc, argv, i, run, 320, 240);
    if (shared == standee::render::ArgResult::Error) return 2;
    if (shared == standee::render::ArgResult::Handled) continue;
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "standee: option '%s' needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      usage(stdout);
      return 0;
    } else if (arg == "--azimuth") {
      options.azimuthDeg = std::atof(value());
    } else if (arg == "--wait-build") {
      options.waitForBuild = true;
    } else if (arg == "--bench-frames") {
      benchFrames = std::atoi(value());
      if (benchFrames < 1) {
        std::fprintf(stderr, "standee: --bench-frames needs a positive count\n");
        return 2;
      }
      options.waitForBuild = true;
      options.playOrbit = true;
    } else if (arg == "--autosave-seconds") {
      options.autosaveSeconds = std::atof(value());
      if (!(options.autosaveSeconds > 0)) {
        std::fprintf(stderr, "standee: --autosave-seconds needs a positive number\n");
        return 2;
      }
    } else if (arg == "--import") {
      options.importArt = std::filesystem::path(value());
    } else if (arg == "--clip") {
      options.clip = value();
    } else if (arg == "--time") {
      options.clipTime = std::atof(value());
    } else if (arg == "--select") {
      const std::string selection = value();
      const auto slash = selection.find('/');
      options.selectPart = selection.substr(0, slash);
      if (slash != std::string::npos) {
        options.selectView = standee::viewFromName(selection.substr(slash + 1));
        if (!options.selectView) {
          std::fprintf(stderr, "standee: unknown view in --select '%s'\n", selection.c_str());
          return 2;
        }
      }
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "standee: unknown option '%s'\n", arg.c_str());
      usage(stderr);
      return 2;
    } else {
      options.project = arg;
    }
  }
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
        std::printf(
            "%d frames at %dx%d while orbiting: median %.2f ms (%.0f frames/s), 95th percentile %.2f ms; "
            "launch to first frame %.0f ms (including the build)\n",
            benchFrames, size[0], size[1], median, 1000.0 / median, p95, firstFrameMs);
        break;
      }
    }
  }
  return 0;
}
