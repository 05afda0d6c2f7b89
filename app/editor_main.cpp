// standee: the editor. Window, main loop, headless screenshot flags; everything else is in ui/.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "standee/render/run_options.h"
#include "standee/render/window.h"
#include "standee/ui/editor.h"

namespace {

void usage(std::FILE* to) {
  std::fprintf(to,
               "usage: standee [PROJECT.json] [--size WxH] [--azimuth DEG] [--select PART[/VIEW]]\n"
               "               [--frames N] [--screenshot OUT.png] [--wait-build]\n\n"
               "Opens the Standee editor. The project is built in the background (transitions for the\n"
               "preview; an unchanged project only reads its build folder); --wait-build finishes that\n"
               "before the first frame. --frames N renders N frames and exits; with --screenshot the\n"
               "last frame is saved as a PNG (use under xvfb-run for headless checks).\n");
}

}  // namespace

int main(int argc, char** argv) {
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
  }
  return 0;
}
