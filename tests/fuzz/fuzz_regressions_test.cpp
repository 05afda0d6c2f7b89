// Every input a fuzz target ever crashed on (tests/fuzz/regressions/TARGET/), replayed through
// the same harness in the normal suite and under ASan + UBSan in the sanitizer suite: the
// harnesses are compiled in here under other names. A harness aborts when its property fails.
#include <gtest/gtest.h>

#include <filesystem>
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
#if __has_include("standee/authoring/import_art.h")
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
#endif
// clang-format on

namespace standee {
namespace {

using Harness = int (*)(const std::uint8_t*, std::size_t);

// Replays every file of tests/fuzz/regressions/TARGET and returns how many there were.
int replay(const std::string& target, Harness harness) {
  const std::filesystem::path folder = test::sourceDir() / "tests" / "fuzz" / "regressions" / target;
  if (!std::filesystem::exists(folder)) return 0;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const std::string bytes = test::readText(file);
    EXPECT_EQ(harness(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
  }
  return static_cast<int>(files.size());
}

TEST(FuzzRegressions, ProjectJson) { EXPECT_GE(replay("fuzz_project_json", &fuzzProjectJson), 2); }
TEST(FuzzRegressions, Png) { replay("fuzz_png", &fuzzPng); }
TEST(FuzzRegressions, Package) { replay("fuzz_package", &fuzzPackage); }
TEST(FuzzRegressions, Transition) { replay("fuzz_transition", &fuzzTransition); }
TEST(FuzzRegressions, Recovery) { EXPECT_GE(replay("fuzz_recovery", &fuzzRecovery), 2); }
#ifdef STANDEE_HAS_IMPORTERS
TEST(FuzzRegressions, Importers) {
  replay("fuzz_ora", &fuzzOra);
  replay("fuzz_atlas", &fuzzAtlas);
  replay("fuzz_grid_sheet", &fuzzGridSheet);
  // Their seeds must pass too (see below).
  const std::filesystem::path seeds = test::sourceDir() / "tests" / "fuzz" / "seeds";
  for (const auto& [folder, harness] : std::vector<std::pair<std::string, Harness>>{
           {"ora", &fuzzOra}, {"atlas", &fuzzAtlas}, {"grid_sheet", &fuzzGridSheet}}) {
    for (const auto& entry : std::filesystem::directory_iterator(seeds / folder)) {
      SCOPED_TRACE(entry.path().string());
      const std::string bytes = test::readText(entry.path());
      EXPECT_EQ(harness(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
    }
  }
}
#endif

// The seeds go through the harnesses too: a harness whose property fails on our own files would
// make every fuzz run report a crash at once.
TEST(FuzzRegressions, FormatSamplesPassTheHarnesses) {
  const std::filesystem::path formats = test::sourceDir() / "tests" / "formats";
  const std::vector<std::pair<std::string, Harness>> samples = {
      {"project/v1.json", &fuzzProjectJson},  {"transition/v1.sdt", &fuzzTransition},
      {"transition/v2.sdt", &fuzzTransition}, {"package/v1.stdpkg", &fuzzPackage},
      {"package/v2.stdpkg", &fuzzPackage},    {"recovery/v1.recovery.json", &fuzzRecovery},
      {"recovery/v1.mask.png", &fuzzPng}};
  for (const auto& [name, harness] : samples) {
    SCOPED_TRACE(name);
    const std::string bytes = test::readText(formats / name);
    ASSERT_FALSE(bytes.empty());
    EXPECT_EQ(harness(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
  }
}

}  // namespace
}  // namespace standee
