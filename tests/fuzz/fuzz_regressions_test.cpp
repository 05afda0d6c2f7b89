// Every input a fuzz target ever crashed on (tests/fuzz/regressions/TARGET/) and its seeds, replayed through
// the same harness in the normal suite and under ASan + UBSan in the sanitizer suite: the
// harnesses are compiled in here under other names. A harness aborts when its property fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

// clang-format off
#define LLVMFuzzerTestOneInput fuzzProjectJson
#include "fuzz_project_json.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzzPng
#include "fuzz_png.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzzPackage
#include "fuzz_package.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzzTransition
#include "fuzz_transition.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzzRecovery
#include "fuzz_recovery.cpp"
#undef LLVMFuzzerTestOneInput
#if __has_include("standee/authoring/import/import_art.h")
#define STANDEE_HAS_IMPORTERS 1
#define LLVMFuzzerTestOneInput fuzzOra
#include "fuzz_ora.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzzAtlas
#include "fuzz_atlas.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzzGridSheet
#include "fuzz_grid_sheet.cpp"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzzPsd
#include "fuzz_psd.cpp"
#undef LLVMFuzzerTestOneInput
#endif
// clang-format on

namespace standee {
namespace {

using Harness = int (*)(const std::uint8_t*, std::size_t);

struct Replayed {
  int regressions = 0;
  int seeds = 0;
};

// The seed files of a target (tests/fuzz/seeds.cmake, listed by CMake as "target path" lines).
std::vector<std::filesystem::path> seedFiles(const std::string& target) {
  std::vector<std::filesystem::path> files;
  std::istringstream lines(test::readText(STANDEE_FUZZ_SEED_LIST));
  std::string name, path;
  while (lines >> name && std::getline(lines >> std::ws, path)) {
    if (name == target) files.emplace_back(path);
  }
  return files;
}

// Replays every file of tests/fuzz/regressions/TARGET, then the target's seeds (a harness whose
// property fails on our own files would make every fuzz run report a crash at once).
Replayed replay(const std::string& target, Harness harness) {
  Replayed replayed;
  auto run = [&](const std::filesystem::path& file) {
    SCOPED_TRACE(file.string());
    const std::string bytes = test::readText(file);
    EXPECT_EQ(harness(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
  };
  const std::filesystem::path folder = test::sourceDir() / "tests" / "fuzz" / "regressions" / target;
  if (std::filesystem::exists(folder)) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& file : files) run(file);
    replayed.regressions = static_cast<int>(files.size());
  }
  const std::vector<std::filesystem::path> seeds = seedFiles(target);
  for (const auto& file : seeds) run(file);
  replayed.seeds = static_cast<int>(seeds.size());
  return replayed;
}

const std::vector<std::pair<std::string, Harness>>& harnesses() {
  static const std::vector<std::pair<std::string, Harness>> all = {
      {"fuzz_project_json", &fuzzProjectJson},
      {"fuzz_png", &fuzzPng},
      {"fuzz_package", &fuzzPackage},
      {"fuzz_transition", &fuzzTransition},
      {"fuzz_recovery", &fuzzRecovery},
#ifdef STANDEE_HAS_IMPORTERS
      {"fuzz_ora", &fuzzOra},
      {"fuzz_atlas", &fuzzAtlas},
      {"fuzz_grid_sheet", &fuzzGridSheet},
      {"fuzz_psd", &fuzzPsd},
#endif
  };
  return all;
}

// No replay runs zero inputs: every target has seeds, and the ones that crashed keep their inputs.
TEST(FuzzRegressions, EveryTargetReplaysItsRegressionsAndSeeds) {
  for (const auto& [target, harness] : harnesses()) {
    SCOPED_TRACE(target);
    const Replayed replayed = replay(target, harness);
    EXPECT_GT(replayed.seeds, 0) << "no seeds listed for " << target;
    if (target == "fuzz_project_json" || target == "fuzz_recovery") {
      EXPECT_GE(replayed.regressions, 2);
    }
  }
}

// Every target the fuzz build knows (seeds.cmake) has a harness here.
TEST(FuzzRegressions, EveryListedTargetIsReplayed) {
  std::istringstream lines(test::readText(STANDEE_FUZZ_SEED_LIST));
  std::string name, path;
  std::set<std::string> listed;
  while (lines >> name && std::getline(lines >> std::ws, path)) listed.insert(name);
  EXPECT_FALSE(listed.empty());
  for (const std::string& target : listed) {
    EXPECT_TRUE(std::any_of(harnesses().begin(), harnesses().end(), [&](const auto& h) { return h.first == target; }))
        << target;
  }
}

}  // namespace
}  // namespace standee
