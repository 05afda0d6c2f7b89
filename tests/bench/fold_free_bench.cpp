// Fold-free map cost (Google Benchmark; not part of the test suite): a meshed disc mapped onto
// concave outlines by arc length, at about 1k and 5k triangles.
//   build/tests/standee_bench_fold_free [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
// Counters: triangles, harmonicFlips (the harmonic extension), flipsBefore (the convex-polygon map
// as sampled, after chord splits), chords (split), flipped (result), outer/lbfgs (untangler
// iterations), minDet, maxK, foldFreeMs (until the map was first fold-free), smoothed (the smoothing
// converged before the deadline), ok (1 when a fold-free map was found within the deadline).
#include <benchmark/benchmark.h>

#include <algorithm>

#include "fold_free_shapes.h"
#include "standee/authoring/fit/fold_free_map.h"

namespace {

using standee::authoring::foldFreeMap;
using standee::authoring::FoldFreeMapParams;

void mapOnto(benchmark::State& state, const standee::test::Outline& outline) {
  // Arg 0: 0 for about 1k triangles, 1 for about 5k. Arg 1: smoothing after untangling on (1) or off.
  const standee::test::DiskDomain d =
      state.range(0) == 0 ? standee::test::meshedDisc(40, 4.8) : standee::test::meshedDisc(60, 3.2);
  const Eigen::MatrixX2d targets = standee::test::onOutline(outline, standee::test::loopArcLength(d));
  FoldFreeMapParams params;
  params.smoothingOuterIterations = state.range(1) != 0 ? params.smoothingOuterIterations : 0;
  for (auto _ : state) {
    auto map = foldFreeMap(d.mesh, d.loop, targets, params);
    benchmark::DoNotOptimize(map);
    state.counters["ok"] = map ? 1 : 0;
    if (!map) continue;
    const auto& r = map->report;
    state.counters["harmonicFlips"] = r.harmonicFlips;
    state.counters["flipsBefore"] = r.flipsBeforeUntangle;
    state.counters["chords"] = r.splitChords;
    state.counters["flipped"] = r.flipped;
    state.counters["outer"] = r.outerIterations;
    state.counters["lbfgs"] = r.lbfgsIterations;
    state.counters["minDet"] = r.minDet;
    state.counters["maxK"] = r.distortion.maxK;
    state.counters["foldFreeMs"] = r.foldFreeMs;
    state.counters["smoothed"] = r.smoothingConverged;
  }
  state.counters["triangles"] = d.mesh.triangleCount();
}

void BM_CShape(benchmark::State& state) { mapOnto(state, standee::test::cShape()); }
void BM_Star(benchmark::State& state) { mapOnto(state, standee::test::star()); }
void BM_ThinLimb(benchmark::State& state) { mapOnto(state, standee::test::lollipop()); }
void BM_MeshedCreature(benchmark::State& state) {
  static const standee::test::Outline creature = standee::test::creatureOutline();
  mapOnto(state, creature);
}
BENCHMARK(BM_CShape)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Star)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThinLimb)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
void BM_MeshedHorseshoe(benchmark::State& state) {
  static const standee::test::Outline horseshoe = standee::test::horseshoeOutline();
  mapOnto(state, horseshoe);
}
BENCHMARK(BM_MeshedHorseshoe)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MeshedCreature)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

// 72 maps: four random blobs (meshed by CGAL) onto six concave outlines, each with three starting
// points of the arc-length correspondence, default parameters (300 ms deadline). Arg: 0 for about
// 1.5k triangles, 1 for about 5k. Counters: ok (maps found), slowestFoldFreeMs, meanMs.
void BM_BlobSweep(benchmark::State& state) {
  const std::vector<standee::test::Outline> outlines = {
      standee::test::cShape(),          standee::test::star(),
      standee::test::lollipop(),        standee::test::horseshoeOutline(),
      standee::test::creatureOutline(), standee::test::star(7, 20)};
  std::vector<standee::test::DiskDomain> blobs;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    blobs.push_back(standee::test::meshedDrawing(standee::test::blob(120, seed), state.range(0) == 0 ? 4.0 : 2.2));
  }
  for (auto _ : state) {
    int ok = 0, count = 0;
    double slowest = 0, total = 0;
    for (const auto& d : blobs) {
      for (const auto& outline : outlines) {
        for (int shift = 0; shift < 3; ++shift) {
          standee::test::Outline o = outline;
          std::rotate(o.begin(), o.begin() + static_cast<std::ptrdiff_t>(o.size() * shift / 3), o.end());
          auto map = foldFreeMap(d.mesh, d.loop, standee::test::onOutline(o, standee::test::loopArcLength(d)));
          ++count;
          if (!map) continue;
          ++ok;
          slowest = std::max(slowest, map->report.foldFreeMs);
          total += map->report.milliseconds;
        }
      }
    }
    state.counters["ok"] = ok;
    state.counters["maps"] = count;
    state.counters["slowestFoldFreeMs"] = slowest;
    state.counters["meanMs"] = total / std::max(ok, 1);
  }
  state.counters["triangles"] = blobs[0].mesh.triangleCount();
}
BENCHMARK(BM_BlobSweep)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
