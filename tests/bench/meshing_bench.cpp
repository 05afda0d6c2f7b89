// Meshing cost per drawing (Google Benchmark; not part of the test suite):
//   build/tests/standee_bench_meshing [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
#include <benchmark/benchmark.h>

#include "shapes.h"
#include "standee/authoring/mesh/alpha_mesh.h"
#include "standee/runtime/image.h"

namespace {

using standee::Image;
using standee::authoring::AlphaMeshParams;
using standee::authoring::meshDrawing;

const std::string kSample = std::string(STANDEE_SOURCE_DIR) + "/projects/mannequin/drawings/";

void meshOnce(benchmark::State& state, const Image& drawing, const Image* previous, const Image* next, double maxEdge) {
  AlphaMeshParams params;
  params.maxEdgePx = maxEdge;
  int vertices = 0;
  for (auto _ : state) {
    auto meshed = meshDrawing(drawing, {previous, next}, params, "bench");
    if (!meshed) state.SkipWithError(meshed.error().message().c_str());
    vertices = meshed ? meshed->stats.vertices : 0;
    benchmark::DoNotOptimize(vertices);
  }
  state.counters["vertices"] = vertices;
}

void BM_MannequinTorsoFrontRight(benchmark::State& state) {
  static const Image drawing = *standee::loadPng(kSample + "torso/front_right.png");
  static const Image previous = *standee::loadPng(kSample + "torso/front_right.joint-front.png");
  static const Image next = *standee::loadPng(kSample + "torso/front_right.joint-right.png");
  meshOnce(state, drawing, &previous, &next, static_cast<double>(state.range(0)));
}
BENCHMARK(BM_MannequinTorsoFrontRight)->Arg(12)->Arg(4)->Unit(benchmark::kMillisecond);

void BM_PixelArtSprite24x32(benchmark::State& state) {
  static const Image sprite = standee::test::paint(
      24, 32,
      [](double x, double y) {
        return std::hypot(x - 12, y - 6) < 5 || (x > 7 && x < 17 && y > 11 && y < 26) ||
               (x > 3 && x < 21 && y > 13 && y < 16);
      },
      false);
  meshOnce(state, sprite, nullptr, nullptr, 3);
}
BENCHMARK(BM_PixelArtSprite24x32)->Unit(benchmark::kMillisecond);

void BM_LargeDrawing2048(benchmark::State& state) {
  static const Image drawing = standee::test::blob(2048, 7);
  static const Image mask = standee::test::mask(2048, 2048, [](double x, double) { return x < 1100; });
  meshOnce(state, drawing, nullptr, &mask, static_cast<double>(state.range(0)));
}
BENCHMARK(BM_LargeDrawing2048)->Arg(24)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
