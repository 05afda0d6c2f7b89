#include "standee/render/run_options.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace standee::render {

ArgResult parseRunOption(const char* program, int argc, char** argv, int& i, RunOptions& options, int minWidth,
                         int minHeight) {
  const std::string arg = argv[i];
  if (arg != "--size" && arg != "--frames" && arg != "--screenshot") return ArgResult::NotMine;
  if (i + 1 >= argc) {
    std::fprintf(stderr, "%s: option '%s' needs a value\n", program, arg.c_str());
    return ArgResult::Error;
  }
  const char* value = argv[++i];
  if (arg == "--size") {
    if (std::sscanf(value, "%dx%d", &options.window.width, &options.window.height) != 2 ||
        options.window.width < minWidth || options.window.height < minHeight) {
      std::fprintf(stderr, "%s: --size expects WxH, at least %dx%d\n", program, minWidth, minHeight);
      return ArgResult::Error;
    }
  } else if (arg == "--frames") {
    char* end = nullptr;
    const long frames = std::strtol(value, &end, 10);
    if (end == value || *end != '\0' || frames < 1 || frames > 1000000) {
      std::fprintf(stderr, "%s: --frames expects a positive number\n", program);
      return ArgResult::Error;
    }
    options.frames = static_cast<int>(frames);
  } else {
    options.screenshot = value;
  }
  if (!options.screenshot.empty() && options.frames < 0) options.frames = 3;
  options.window.vsync = options.frames < 0;
  return ArgResult::Handled;
}

Status saveScreenshot(const std::string& path, int width, int height) {
  const std::vector<std::uint8_t> bytes = encodePng(readFramebuffer(width, height));
  std::FILE* out = std::fopen(path.c_str(), "wb");
  if (!out) return Error{path, "", std::string("cannot write the screenshot: ") + std::strerror(errno)};
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size();
  if (std::fclose(out) != 0 || !written) return Error{path, "", "cannot write the screenshot"};
  return Done{};
}

}  // namespace standee::render
