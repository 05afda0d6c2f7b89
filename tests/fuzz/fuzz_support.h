// Shared by the libFuzzer targets of tests/fuzz: a failed property is reported and aborts, so
// libFuzzer records the input as a crash (a plain assert() would vanish in release builds).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace standee::fuzz {

[[noreturn]] inline void fail(const char* property) {
  std::fprintf(stderr, "fuzz property failed: %s\n", property);
  std::abort();
}

inline void require(bool holds, const char* property) {
  if (!holds) fail(property);
}

inline std::string_view text(const unsigned char* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace standee::fuzz
