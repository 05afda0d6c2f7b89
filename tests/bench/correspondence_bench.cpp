// standee_bench_correspondence: outline correspondence (registration, landmarks, cyclic DTW,
// knots) per outline pair, at 128, 256 and 512 samples per outline. Not run by ctest.
//   build/tests/standee_bench_correspondence --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Pairs: a hand against a copy turned 5°, stretched 1.35 x 0.85 and renumbered; a torso against
// itself with an arm revealed; the hand pinned at three points. One thread.
#include <benchmark/benchmark.h>

#include <complex>

#include "outline_shapes.h"
#include "standee/authoring/fit/outline_correspondence.h"

namespace {

using namespace standee;

std::vector<Vec2> movedHand() {
  const std::vector<Vec2> h = test::hand();
  const std::complex<double> turn = std::polar(1.0, 5.0 * std::numbers::pi / 180);
  std::vector<Vec2> out;
  for (std::size_t k = 0; k < h.size(); ++k) {
    const Vec2 p = h[(k + h.size() / 3) % h.size()];
    const std::complex<double> q = turn * std::complex<double>(1.35 * p.x, 0.85 * p.y);
    out.push_back({q.real() + 412, q.imag() - 37});
  }
  return out;
}

void run(benchmark::State& state, const std::vector<Vec2>& a, const std::vector<Vec2>& b,
         const std::vector<authoring::OutlinePin>& pins) {
  authoring::OutlineCorrespondenceParams params;
  params.samples = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto result = authoring::correspondOutlines(a, b, params, pins);
    if (!result) state.SkipWithError(result.error().message().c_str());
    benchmark::DoNotOptimize(result);
  }
}

void handPair(benchmark::State& state) {
  static const std::vector<Vec2> a = test::hand(), b = movedHand();
  run(state, a, b, {});
}

void revealedArm(benchmark::State& state) {
  static const std::vector<Vec2> a = test::torso(0), b = test::torso(50);
  run(state, a, b, {});
}

void pinnedHand(benchmark::State& state) {
  static const std::vector<Vec2> a = test::hand(), b = movedHand();
  run(state, a, b, {{0.9, 0.31}, {0.12, 0.55}, {0.5, 0.07}});
}

}  // namespace

BENCHMARK(handPair)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK(revealedArm)->Arg(256)->Unit(benchmark::kMillisecond);
BENCHMARK(pinnedHand)->Arg(256)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
