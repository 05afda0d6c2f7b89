// save_torture: drives the real save routine so that tests can kill it or make its I/O fail.
//
//   save_torture make <sample.json> <a.json> <b.json>   write the two large versions (canonical JSON)
//   save_torture measure <target> <a.json> <b.json> <n>  n saves alternating A/B; prints timings
//   save_torture loop <target> <a.json> <b.json>        saves forever, alternating, starting with the
//                                                      version the target does not hold; writes one
//                                                      byte to stdout as each save starts ('A'
//                                                      or 'B') and 'e' as it ends
//   save_torture once <target> <source.json>            loadProject(source), saveProject(target)
//
// `measure` and `loop` write the reference bytes with writeFileAtomic and kProjectBackups, which is
// exactly what saveProject does after serialising (the test checks that saveProject writes the same
// bytes); `once` goes through loadProject and saveProject themselves.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "large_project.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"

namespace {

using standee::authoring::AtomicWriteOptions;
using standee::authoring::kProjectBackups;

int usage() {
  std::fputs("usage: save_torture make|measure|loop|once ... (see the source)\n", stderr);
  return 2;
}

int make(const char* sample, const char* a, const char* b) {
  auto loaded = standee::loadProject(sample);
  if (!loaded) {
    std::fprintf(stderr, "%s\n", loaded.error().message().c_str());
    return 1;
  }
  const char* outputs[2] = {a, b};
  for (int variant = 0; variant < 2; ++variant) {
    const std::string text = standee::projectToJson(standee::test::largeProject(loaded->project, variant));
    std::ofstream(outputs[variant], std::ios::binary) << text;
    std::printf("%s: %zu bytes\n", outputs[variant], text.size());
  }
  return 0;
}

int measure(const char* target, const char* a, const char* b, int count) {
  const std::string versions[2] = {standee::test::readWholeFile(a), standee::test::readWholeFile(b)};
  std::vector<double> ms;
  for (int i = 0; i < count; ++i) {
    const auto start = std::chrono::steady_clock::now();
    auto status = standee::authoring::writeFileAtomic(target, versions[i % 2],
                                                      AtomicWriteOptions{.keepBackups = kProjectBackups});
    if (!status) {
      std::fprintf(stderr, "%s\n", status.error().message().c_str());
      return 1;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(ms.begin(), ms.end());
  std::printf("saves %d median_ms %.3f max_ms %.3f\n", count, ms[ms.size() / 2], ms.back());
  return 0;
}

int loop(const char* target, const char* a, const char* b) {
  const std::string versions[2] = {standee::test::readWholeFile(a), standee::test::readWholeFile(b)};
  int next = standee::test::readWholeFile(target) == versions[0] ? 1 : 0;
  for (;;) {
    const char marker = static_cast<char>('A' + next);
    if (::write(STDOUT_FILENO, &marker, 1) != 1) return 1;
    auto status =
        standee::authoring::writeFileAtomic(target, versions[next], AtomicWriteOptions{.keepBackups = kProjectBackups});
    if (!status) {
      std::fprintf(stderr, "%s\n", status.error().message().c_str());
      return 1;
    }
    if (::write(STDOUT_FILENO, "e", 1) != 1) return 1;
    next = 1 - next;
  }
}

int once(const char* target, const char* source) {
  auto loaded = standee::loadProject(source);
  if (!loaded) {
    std::fprintf(stderr, "%s\n", loaded.error().message().c_str());
    return 3;
  }
  auto status = standee::authoring::saveProject(target, loaded->project);
  if (!status) {
    std::fprintf(stderr, "save failed: %s\n", status.error().message().c_str());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  if (args.size() == 4 && args[0] == "make") return make(argv[2], argv[3], argv[4]);
  if (args.size() == 5 && args[0] == "measure") return measure(argv[2], argv[3], argv[4], std::stoi(argv[5]));
  if (args.size() == 4 && args[0] == "loop") return loop(argv[2], argv[3], argv[4]);
  if (args.size() == 3 && args[0] == "once") return once(argv[2], argv[3]);
  return usage();
}
