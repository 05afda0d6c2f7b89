// Per-frame cost of the character rig (product.md §6: median <= 0.25 ms for the sample character,
// 0 heap allocations per frame, cost linear in vertices), and the transition build.
//
// Run: build/tests/standee_bench_runtime [--benchmark_filter=...]. The mannequin is copied to a
// temporary folder and built there at a few mesh densities (once per process).
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <filesystem>
#include <map>
#include <random>

#include "allocation_counter.h"
#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/project_files.h"
#include "standee/runtime/character.h"
#include "standee/runtime/project_json.h"

namespace {

using namespace standee;

// A built copy of the mannequin at a mesh density (longest edge in pixels).
const CharacterAsset& mannequinAt(double maxEdgePx) {
  static std::map<double, std::unique_ptr<CharacterAsset>> cache;
  auto& slot = cache[maxEdgePx];
  if (slot) return *slot;
  const auto source = std::filesystem::path(STANDEE_SOURCE_DIR) / "projects" / "mannequin";
  const auto folder =
      std::filesystem::temp_directory_path() / ("standee-bench-" + std::to_string(static_cast<int>(maxEdgePx * 10)) +
                                                "-" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(folder);
  std::filesystem::copy(source / "drawings", folder / "drawings", std::filesystem::copy_options::recursive);
  std::filesystem::copy_file(source / "mannequin.json", folder / "mannequin.json");
  auto loaded = loadProject(folder / "mannequin.json");
  authoring::ProjectBuildParams params;
  params.mesh.maxEdgePx = maxEdgePx;
  authoring::buildProject(loaded->project, folder / "mannequin.json", params);
  auto asset = loadBuiltCharacter(folder / "mannequin.json");
  if (!asset) {
    std::fprintf(stderr, "%s\n", asset.error().message().c_str());
    std::abort();
  }
  slot = std::make_unique<CharacterAsset>(std::move(*asset));
  std::filesystem::remove_all(folder);
  return *slot;
}

long long morphVertices(const CharacterAsset& asset) {
  long long total = 0;
  for (const auto& t : asset.transitions)
    total += t.morphVertexCount() + t.sourceMargin.vertexCount() + t.targetMargin.vertexCount();
  return total;
}

// One frame of the whole character, sweeping the azimuth so every zone and sector is visited.
void BM_CharacterFrame(benchmark::State& state) {
  const double edge = static_cast<double>(state.range(0));
  const CharacterAsset& asset = mannequinAt(edge);
  CharacterInstance instance(asset);
  for (double a = 0; a < 360; a += 5) instance.evaluate({a, 0});  // warm up
  double azimuth = 0;
  const long long before = cli::allocationCount();
  for (auto _ : state) {
    benchmark::DoNotOptimize(instance.evaluate({azimuth, 2.0}).parts.data());
    azimuth += 0.37;
    if (azimuth >= 360) azimuth -= 360;
  }
  state.counters["allocs_per_frame"] =
      static_cast<double>(cli::allocationCount() - before) / static_cast<double>(state.iterations());
  state.counters["vertices_per_8_transitions"] = static_cast<double>(morphVertices(asset)) / 8.0;
}
BENCHMARK(BM_CharacterFrame)->Arg(12)->Arg(6)->Arg(4)->Unit(benchmark::kMicrosecond);

// A frame inside the zones only (every part morphing): the expensive case.
void BM_CharacterFrameInZones(benchmark::State& state) {
  const CharacterAsset& asset = mannequinAt(static_cast<double>(state.range(0)));
  CharacterInstance instance(asset);
  const double delta = narrowestZoneHalfWidthDeg(asset.project);
  int k = 0;
  for (auto _ : state) {
    const double a = zoneAzimuth(viewAt(k), delta, ((k * 7919) % 1000) / 1000.0);
    benchmark::DoNotOptimize(instance.evaluate({a, 0}).parts.data());
    ++k;
  }
}
BENCHMARK(BM_CharacterFrameInZones)->Arg(12)->Arg(6)->Arg(4)->Unit(benchmark::kMicrosecond);

// Heap bytes in use (glibc: arena and mmapped blocks).
double heapBytes() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd);
}

// 100 characters sharing one asset, each with its own instance and camera angle.
void BM_HundredCharacters(benchmark::State& state) {
  const CharacterAsset& asset = mannequinAt(12);
  const double heapBefore = heapBytes();
  std::vector<std::unique_ptr<CharacterInstance>> crowd;
  for (int i = 0; i < 100; ++i) crowd.push_back(std::make_unique<CharacterInstance>(asset));
  state.counters["instance_kB"] = (heapBytes() - heapBefore) / 100.0 / 1024.0;
  double azimuth = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < crowd.size(); ++i) {
      benchmark::DoNotOptimize(crowd[i]->evaluate({azimuth + 3.6 * static_cast<double>(i), 0}).parts.data());
    }
    azimuth += 0.5;
  }
}
BENCHMARK(BM_HundredCharacters)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
