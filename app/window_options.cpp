#include "window_options.h"

namespace standee::app {

std::vector<OptionSpec> windowOptionSpecs() {
  return {{"--size", "WxH", "window size"},
          {"--frames", "N", "render N frames and exit"},
          {"--screenshot", "OUT.png", "save the last frame (with --frames, or after 3 frames)"}};
}

bool readWindowOptions(const CommandLine& line, render::RunOptions& options, int minWidth, int minHeight) {
  if (!line.size("--size", minWidth, minHeight, 16384, options.window.width, options.window.height)) return false;
  if (!line.integer("--frames", 1, 1000000, options.frames)) return false;
  if (const std::string* shot = line.value("--screenshot")) options.screenshot = *shot;
  if (!options.screenshot.empty() && options.frames < 0) options.frames = 3;
  options.window.vsync = options.frames < 0;
  return true;
}

}  // namespace standee::app
