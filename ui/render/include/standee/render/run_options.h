// Command-line options shared by the windowed programs (editor, viewer): window size and the
// headless mode (--frames N --screenshot OUT.png) that tests run under xvfb-run.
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

enum class ArgResult { Handled, NotMine, Error };

/// Consumes argv[i] (and its value) when it is --size WxH, --frames N or --screenshot PATH.
/// On a bad value prints "PROGRAM: ..." to stderr and returns Error.
ArgResult parseRunOption(const char* program, int argc, char** argv, int& i, RunOptions& options, int minWidth = 16,
                         int minHeight = 16);

/// Reads the default framebuffer and writes it as a PNG.
Status saveScreenshot(const std::string& path, int width, int height);

}  // namespace standee::render
