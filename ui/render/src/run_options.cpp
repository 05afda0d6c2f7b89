#include "standee/render/run_options.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace standee::render {

Status saveScreenshot(const std::string& path, int width, int height) {
  const std::vector<std::uint8_t> bytes = encodePng(readFramebuffer(width, height));
  std::FILE* out = std::fopen(path.c_str(), "wb");
  if (!out) return Error{path, "", std::string("cannot write the screenshot: ") + std::strerror(errno)};
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size();
  if (std::fclose(out) != 0 || !written) return Error{path, "", "cannot write the screenshot"};
  return Done{};
}

}  // namespace standee::render
