// What the windowed programs (editor, viewer) run with: window size and the headless mode
// (--frames N --screenshot OUT.png) that tests run under xvfb-run (read by app/window_options.h).
#pragma once

#include <string>

#include "standee/render/window.h"
#include "standee/runtime/expected.h"

namespace standee::render {

struct RunOptions {
  WindowOptions window;
  int frames = -1;         ///< Render this many frames and exit (-1: run until closed).
  std::string screenshot;  ///< Save the last frame here (implies a few frames when set alone).
};

/// Reads the default framebuffer and writes it as a PNG.
Status saveScreenshot(const std::string& path, int width, int height);

}  // namespace standee::render
