// standee_bench_bdh: per-frame cost of every interpolation method at V = 1k, 10k, 100k vertices
// (BDH with its default tree integration, and with least squares for comparison), and the
// precompute (transition build) per keyframe pair at 1k and 10k. Not run by ctest.
//   build/tests/standee_bench_bdh --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The input is the generated "bent-bar" pair (270-degree bend plus stretch), one thread.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <tuple>

#include "standee/authoring/fit/bdh_build.h"
#include "standee/authoring/reports/interpolation_report.h"

namespace {

using namespace standee;

const InterpolationMethod kMethods[] = {InterpolationMethod::kLinear, InterpolationMethod::kArap,
                                        InterpolationMethod::kBdhNu, InterpolationMethod::kBdhEta,
                                        InterpolationMethod::kBdhMetric};

const authoring::ShapePair& pairFor(int vertices) {
  static std::map<int, authoring::ShapePair> cache;
  auto it = cache.find(vertices);
  if (it == cache.end()) it = cache.emplace(vertices, authoring::makeShapePair("bent-bar", vertices)).first;
  return it->second;
}

MeshInterpolator* interpolatorFor(int vertices, InterpolationMethod method,
                                  BdhIntegration integration = BdhIntegration::kTree) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<MeshInterpolator>> cache;
  const auto key = std::make_tuple(vertices, static_cast<int>(method), static_cast<int>(integration));
  auto it = cache.find(key);
  if (it == cache.end()) {
    const auto& pair = pairFor(vertices);
    authoring::InterpolationParams params;
    params.bdh.integration = integration;
    auto built = authoring::makeInterpolator(pair.a, pair.b, method, params);
    if (!built) return nullptr;
    it = cache.emplace(key, std::move(built->interpolator)).first;
  }
  return it->second.get();
}

void runFrames(benchmark::State& state, BdhIntegration integration, const char* suffix) {
  const int vertices = static_cast<int>(state.range(0));
  const InterpolationMethod method = kMethods[state.range(1)];
  MeshInterpolator* interpolator = interpolatorFor(vertices, method, integration);
  if (!interpolator) {
    state.SkipWithError("build failed");
    return;
  }
  Eigen::MatrixX2d positions(interpolator->vertexCount(), 2);
  double t = 0.0;
  for (auto _ : state) {
    interpolator->evaluate(t, positions);
    benchmark::DoNotOptimize(positions.data());
    benchmark::ClobberMemory();
    t += 0.0137;
    if (t > 1.0) t -= 1.0;
  }
  state.SetLabel(std::string(methodName(method)) + suffix + " V=" + std::to_string(interpolator->vertexCount()));
}

void perFrame(benchmark::State& state) { runFrames(state, BdhIntegration::kTree, ""); }
void perFrameLeastSquares(benchmark::State& state) {
  runFrames(state, BdhIntegration::kLeastSquares, " (least squares)");
}

void precompute(benchmark::State& state) {
  const int vertices = static_cast<int>(state.range(0));
  const InterpolationMethod method = kMethods[state.range(1)];
  const auto& pair = pairFor(vertices);
  for (auto _ : state) {
    auto built = authoring::makeInterpolator(pair.a, pair.b, method, {});
    if (!built) {
      state.SkipWithError("build failed");
      return;
    }
    benchmark::DoNotOptimize(built->interpolator.get());
  }
  state.SetLabel(std::string(methodName(method)) + " V=" + std::to_string(pair.a.vertexCount()));
}

BENCHMARK(perFrame)->ArgsProduct({{1000, 10000, 100000}, {0, 1, 2, 3, 4}})->Unit(benchmark::kMillisecond);
BENCHMARK(perFrameLeastSquares)->ArgsProduct({{1000, 10000, 100000}, {2, 3, 4}})->Unit(benchmark::kMillisecond);
BENCHMARK(precompute)->ArgsProduct({{1000, 10000}, {1, 2, 3, 4}})->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
