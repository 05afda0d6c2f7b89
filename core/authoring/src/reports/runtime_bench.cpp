#include "standee/authoring/reports/runtime_bench.h"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <random>
#include <thread>

#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/project_files.h"
#include "standee/runtime/character.h"
#include "standee/runtime/package.h"
#include "standee/runtime/views.h"

namespace standee::authoring {
namespace {

using BenchClock = std::chrono::steady_clock;

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

nlohmann::ordered_json seriesJson(const BenchSeries& s) {
  return {{"medianMs", s.medianMs()}, {"minMs", s.minMs()}, {"maxMs", s.maxMs()}, {"repetitionsMs", s.msPerFrame}};
}

// Counts allocations over the measured loops (after warm-up) and the frames they evaluated.
struct AllocationTally {
  const std::function<long long()>& count;
  long long allocations = 0;
  long long frames = 0;
  [[nodiscard]] long long now() const { return count ? count() : 0; }
};

// The azimuths of one orbit: `frames` poses around the character, shifted per repetition so that
// repetitions do not repeat the same poses; a gentle elevation change on the way.
ViewAngles orbitPose(int frame, int frames, int repetition) {
  const double azimuth = 360.0 * frame / frames + 0.37 * repetition;
  return {azimuth, 3.0 * std::sin(azimuth * std::numbers::pi / 180.0)};
}

// A pose inside a transition zone of every part (all parts morphing): the expensive case.
ViewAngles zonePose(const Project& project, int frame, int frames, int repetition) {
  const double u = std::fmod((frame + 0.5) / frames * 7.0 + 0.13 * repetition, 1.0);  // spread over each zone
  return {zoneAzimuth(viewAt(frame), narrowestZoneHalfWidthDeg(project), u), 0.0};
}

// Average vertices evaluated per frame over an orbit (what the cost should be linear in).
double verticesPerFrame(CharacterInstance& instance, int frames) {
  double total = 0;
  for (int f = 0; f < frames; ++f) {
    for (const auto& part : instance.evaluate(orbitPose(f, frames, 0)).parts) total += part.frame->vertices.size();
  }
  return total / frames;
}

template <class Pose>
BenchSeries timeFrames(CharacterInstance& instance, int repetitions, int frames, Pose pose, AllocationTally& tally,
                       const RigOptions& baseOptions = {}, double clipSecondsPerFrame = 0) {
  // With a clip: frame f of repetition r plays it at (f + r * frames) * clipSecondsPerFrame.
  RigOptions options = baseOptions;
  auto at = [&](int f, int r) -> const RigOptions& {
    options.clipTime = (f + static_cast<double>(r) * frames) * clipSecondsPerFrame;
    return options;
  };
  for (int f = 0; f < frames; ++f) instance.evaluate(pose(f, 0), at(f, 0));  // warm-up: caches, every transition
  BenchSeries series;
  series.msPerFrame.reserve(static_cast<std::size_t>(repetitions));
  for (int r = 0; r < repetitions; ++r) {
    const long long before = tally.now();
    const auto start = BenchClock::now();
    for (int f = 0; f < frames; ++f) {
      const auto& frame = instance.evaluate(pose(f, r), at(f, r));
      asm volatile("" : : "g"(&frame) : "memory");  // keep the result
    }
    const double ms = std::chrono::duration<double, std::milli>(BenchClock::now() - start).count();
    tally.allocations += tally.now() - before;
    tally.frames += frames;
    series.msPerFrame.push_back(ms / frames);
  }
  return series;
}

// Heap bytes in use (glibc's arenas and mmapped blocks).
double heapBytesInUse() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd);
}

std::optional<LinearFit> fitLine(const std::vector<DensityBench>& densities) {
  if (densities.size() < 2) return std::nullopt;
  const double n = static_cast<double>(densities.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const DensityBench& d : densities) {
    const double x = d.verticesPerFrame, y = d.frame.medianMs();
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
  double ssRes = 0, ssTot = 0;
  for (const DensityBench& d : densities) {
    const double x = d.verticesPerFrame, y = d.frame.medianMs();
    ssRes += (y - a - b * x) * (y - a - b * x);
    ssTot += (y - sy / n) * (y - sy / n);
  }
  return LinearFit{a, 1e6 * b, ssTot > 0 ? 1 - ssRes / ssTot : 1};
}

}  // namespace

double BenchSeries::medianMs() const { return median(msPerFrame); }
double BenchSeries::minMs() const {
  return msPerFrame.empty() ? 0 : *std::min_element(msPerFrame.begin(), msPerFrame.end());
}
double BenchSeries::maxMs() const {
  return msPerFrame.empty() ? 0 : *std::max_element(msPerFrame.begin(), msPerFrame.end());
}
double RuntimeBench::allocationsPerFrame() const {
  return measuredFrames ? static_cast<double>(allocations) / static_cast<double>(measuredFrames) : 0;
}

Expected<RuntimeBench> benchRuntime(const std::filesystem::path& input, const RuntimeBenchParams& params) {
  auto asset = loadCharacter(input);
  if (!asset) return asset.error();
  const Project& project = asset->project;
  const int repetitions = params.repetitions, frames = params.frames, crowd = params.crowd;
  RuntimeBench bench;
  bench.input = input;
  bench.parts = project.parts.size();
  bench.transitions = asset->transitions.size();
  for (const auto& t : asset->transitions) bench.morphs += t.kind == TransitionKind::Morph;
  bench.repetitions = repetitions;
  bench.frames = frames;
  AllocationTally tally{params.allocationCount};

  CharacterInstance instance(*asset);
  bench.verticesPerFrame = verticesPerFrame(instance, frames);
  const auto orbit = [&](int f, int r) { return orbitPose(f, frames, r); };
  const auto zones = [&](int f, int r) { return zonePose(project, f, frames, r); };
  bench.orbit = timeFrames(instance, repetitions, frames, orbit, tally);
  bench.zones = timeFrames(instance, repetitions, frames, zones, tally);
  // The same orbit with each clip playing (60 frames a second of clip time): the posed evaluation.
  for (std::size_t c = 0; c < project.clips.size(); ++c) {
    RigOptions playing;
    playing.clip = static_cast<int>(c);
    ClipBench clip{project.clips[c].name, {}, {}};
    clip.orbit = timeFrames(instance, repetitions, frames, orbit, tally, playing, 1.0 / 60);
    clip.zones = timeFrames(instance, repetitions, frames, zones, tally, playing, 1.0 / 60);
    bench.clips.push_back(std::move(clip));
  }
  // And without a clip again, right after: the baseline under the same conditions (a machine's
  // load and clock drift between series; compare the clip figures with this one).
  if (!bench.clips.empty()) bench.orbitAfterClips = timeFrames(instance, repetitions, frames, orbit, tally);

  // Many characters sharing the asset, each with its own instance and pose.
  const double heapBefore = heapBytesInUse();
  std::vector<std::unique_ptr<CharacterInstance>> many;
  for (int i = 0; i < crowd; ++i) many.push_back(std::make_unique<CharacterInstance>(*asset));
  bench.crowd = crowd;
  bench.measuredHeapBytesPerInstance = (heapBytesInUse() - heapBefore) / std::max(1, crowd);
  const int crowdFrames = std::max(1, frames / 20);
  // Character i of the crowd at frame f: its own instance, its own place on the orbit.
  auto evaluateMember = [&](int i, int f, int r) {
    ViewAngles pose = orbitPose(f, crowdFrames, r);
    pose.azimuthDeg += 360.0 * i / crowd;
    const auto& frame = many[static_cast<std::size_t>(i)]->evaluate(pose);
    asm volatile("" : : "g"(&frame) : "memory");
  };
  auto crowdFrame = [&](int f, int r) {
    for (int i = 0; i < crowd; ++i) evaluateMember(i, f, r);
  };
  for (int f = 0; f < crowdFrames; ++f) crowdFrame(f, 0);
  for (int r = 0; r < repetitions; ++r) {
    const long long before = tally.now();
    const auto start = BenchClock::now();
    for (int f = 0; f < crowdFrames; ++f) crowdFrame(f, r);
    const double ms = std::chrono::duration<double, std::milli>(BenchClock::now() - start).count();
    tally.allocations += tally.now() - before;
    tally.frames += static_cast<long long>(crowdFrames) * crowd;
    bench.crowdFrame.msPerFrame.push_back(ms / crowdFrames);
  }
  // The same crowd on several threads (instances are independent; they share the asset's models
  // read-only): each thread evaluates its slice of the characters for every frame. The threads
  // start and wait before the clock and the allocation count start, so neither counts them.
  bench.threads = std::max(1, params.threads);
  if (bench.threads > 1) {
    for (int r = 0; r < repetitions; ++r) {
      std::atomic<bool> go{false};
      std::atomic<int> ready{0}, finished{0};
      std::vector<std::thread> workers;
      workers.reserve(static_cast<std::size_t>(bench.threads));
      for (int t = 0; t < bench.threads; ++t) {
        workers.emplace_back([&, t] {
          ++ready;
          while (!go.load(std::memory_order_acquire)) std::this_thread::yield();
          for (int f = 0; f < crowdFrames; ++f) {
            for (int i = t; i < crowd; i += bench.threads) evaluateMember(i, f, r);
          }
          ++finished;
        });
      }
      while (ready.load() < bench.threads) std::this_thread::yield();
      const long long before = tally.now();
      const auto start = BenchClock::now();
      go.store(true, std::memory_order_release);
      while (finished.load() < bench.threads) std::this_thread::yield();
      const double ms = std::chrono::duration<double, std::milli>(BenchClock::now() - start).count();
      tally.allocations += tally.now() - before;
      tally.frames += static_cast<long long>(crowdFrames) * crowd;
      for (std::thread& w : workers) w.join();
      bench.crowdFrameThreaded.msPerFrame.push_back(ms / crowdFrames);
    }
  }
  bench.allocations = tally.allocations;
  bench.measuredFrames = tally.frames;
  bench.instanceBytes = many.empty() ? instance.bytes() : many.front()->bytes();
  many.clear();
  // Of which the draw data (one frame per part, sized for its largest transition); the rest is the
  // evaluation scratch shared by all transitions.
  for (const auto& part : instance.evaluate({0, 0}).parts) {
    bench.instanceDrawDataBytes += part.frame->vertices.capacity() * sizeof(TransitionVertex) +
                                   part.frame->indices.capacity() * sizeof(std::uint32_t) +
                                   part.frame->layers.capacity() * sizeof(TransitionLayer);
  }
  bench.assetTransitionBytes = asset->transitionBytes();
  bench.assetModelBytes = asset->modelBytes();

  // Cost against vertex count: the project rebuilt at several mesh densities.
  if (!params.densities.empty() && input.extension() != ".json") {
    bench.densitiesNeedAProject = true;
  } else if (!params.densities.empty()) {
    auto loaded = openProject(input);
    if (!loaded) return loaded.error();
    bench.densityScratch = std::filesystem::temp_directory_path() / ("standee-bench-" + std::to_string(::getpid()) +
                                                                     "-" + std::to_string(std::random_device{}()));
    for (double edge : params.densities) {
      const auto folder = bench.densityScratch / std::to_string(static_cast<int>(edge * 10));
      auto file = copyProject(loaded->project, input, folder);
      if (!file) {
        bench.problems.push_back(file.error());
        continue;
      }
      ProjectBuildParams buildParams;
      buildParams.mesh.maxEdgePx = edge;
      buildParams.mesh.edgesAcross = 0;  // the same density on every part
      const auto start = BenchClock::now();
      const auto build = buildProject(loaded->project, *file, buildParams);
      const double buildSeconds = std::chrono::duration<double>(BenchClock::now() - start).count();
      for (const auto& error : build.errors) bench.problems.push_back(error);
      auto rebuilt = loadBuiltCharacter(*file);
      if (!rebuilt) {
        bench.problems.push_back(rebuilt.error());
        continue;
      }
      CharacterInstance density(*rebuilt);
      AllocationTally ignored{params.allocationCount};
      DensityBench d;
      d.maxEdgePx = edge;
      d.verticesPerFrame = verticesPerFrame(density, frames);
      d.frame = timeFrames(density, repetitions, frames, orbit, ignored);
      d.inZones = timeFrames(density, repetitions, frames, zones, ignored);
      d.buildSeconds = buildSeconds;
      bench.densities.push_back(std::move(d));
    }
    std::error_code ec;
    std::filesystem::remove_all(bench.densityScratch, ec);
    bench.fit = fitLine(bench.densities);
  }
  return bench;
}

nlohmann::ordered_json runtimeBenchJson(const RuntimeBench& bench, const std::string& counter) {
  nlohmann::ordered_json report;
  report["input"] = bench.input.generic_string();
  report["parts"] = bench.parts;
  report["transitions"] = bench.transitions;
  report["morphs"] = bench.morphs;
  report["repetitions"] = bench.repetitions;
  report["framesPerRepetition"] = bench.frames;
  report["threads"] = 1;  // every series but crowd.threaded
  report["allocationCounter"] = counter;
  report["verticesPerFrame"] = bench.verticesPerFrame;
  report["frameOrbit"] = seriesJson(bench.orbit);
  report["frameInZones"] = seriesJson(bench.zones);
  report["clips"] = nlohmann::ordered_json::array();
  if (!bench.clips.empty()) report["frameOrbitNoClipAfterClips"] = seriesJson(bench.orbitAfterClips);
  for (const ClipBench& c : bench.clips) {
    report["clips"].push_back(
        {{"clip", c.name}, {"frameOrbit", seriesJson(c.orbit)}, {"frameInZones", seriesJson(c.zones)}});
  }
  report["crowd"] = {{"characters", bench.crowd}, {"frame", seriesJson(bench.crowdFrame)}};
  if (!bench.crowdFrameThreaded.msPerFrame.empty()) {
    report["crowd"]["threaded"] = {{"threads", bench.threads}, {"frame", seriesJson(bench.crowdFrameThreaded)}};
  }
  report["allocationsPerFrame"] = bench.allocationsPerFrame();
  report["allocations"] = bench.allocations;
  report["measuredFrames"] = bench.measuredFrames;
  report["memory"] = {{"assetTransitionBytes", bench.assetTransitionBytes},
                      {"assetModelBytes", bench.assetModelBytes},
                      {"instanceBytes", bench.instanceBytes},
                      {"instanceDrawDataBytes", bench.instanceDrawDataBytes},
                      {"measuredHeapBytesPerInstance", bench.measuredHeapBytesPerInstance}};
  report["density"] = nlohmann::ordered_json::array();
  for (const DensityBench& d : bench.densities) {
    report["density"].push_back({{"maxEdgePx", d.maxEdgePx},
                                 {"verticesPerFrame", d.verticesPerFrame},
                                 {"frame", seriesJson(d.frame)},
                                 {"frameInZones", seriesJson(d.inZones)},
                                 {"buildSeconds", d.buildSeconds}});
  }
  if (bench.fit) {
    report["linearFit"] = {
        {"interceptMs", bench.fit->interceptMs}, {"nsPerVertex", bench.fit->nsPerVertex}, {"r2", bench.fit->r2}};
  }
  return report;
}

}  // namespace standee::authoring
