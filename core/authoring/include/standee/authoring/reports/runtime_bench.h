// The runtime's speed and memory on one character (what `standee-cli bench` prints and writes):
// the per-frame cost over an orbit and inside the zones, with each clip playing, a crowd sharing
// one asset, heap allocations per frame, memory, and the cost against vertex count from rebuilds
// at several mesh densities. One thread (the crowd also on several); medians over repetitions.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "standee/runtime/expected.h"

namespace standee::authoring {

/// Timing of one measured loop: per repetition, milliseconds per frame.
struct BenchSeries {
  std::vector<double> msPerFrame;
  [[nodiscard]] double medianMs() const;
  [[nodiscard]] double minMs() const;
  [[nodiscard]] double maxMs() const;
};

struct RuntimeBenchParams {
  int repetitions = 5;
  int frames = 720;  ///< Poses per orbit.
  int crowd = 100;   ///< Characters sharing the asset.
  /// The crowd again on this many threads (each a slice of the characters), beside the one-thread
  /// figure; 1: not measured again.
  int threads = 2;
  /// Max-edge lengths (px) the project is rebuilt at for the cost against vertices (a package
  /// cannot be rebuilt: then none).
  std::vector<double> densities = {16, 12, 8, 6, 4};
  /// Heap allocations so far, from the program's allocator (the runtime cannot count its own);
  /// null: allocations are not counted.
  std::function<long long()> allocationCount;
};

struct ClipBench {
  std::string name;
  BenchSeries orbit, zones;
};

struct DensityBench {
  double maxEdgePx = 0;
  double verticesPerFrame = 0;
  BenchSeries frame;    ///< Over the orbit.
  BenchSeries inZones;  ///< With every part inside its zone.
  double buildSeconds = 0;
};

/// Least-squares line ms = interceptMs + nsPerVertex * 1e-6 * vertices.
struct LinearFit {
  double interceptMs = 0, nsPerVertex = 0, r2 = 0;
};

struct RuntimeBench {
  std::filesystem::path input;
  std::size_t parts = 0, transitions = 0;
  int morphs = 0;
  int repetitions = 0, frames = 0;
  double verticesPerFrame = 0;  ///< Mean over the orbit.
  BenchSeries orbit, zones;
  std::vector<ClipBench> clips;
  BenchSeries orbitAfterClips;  ///< The orbit without a clip again, right after the clips.
  int crowd = 0;
  BenchSeries crowdFrame;  ///< All `crowd` characters, one thread.
  int threads = 1;
  BenchSeries crowdFrameThreaded;  ///< The same on `threads` threads (empty with one).
  long long allocations = 0, measuredFrames = 0;
  [[nodiscard]] double allocationsPerFrame() const;
  std::size_t assetTransitionBytes = 0, assetModelBytes = 0, instanceBytes = 0, instanceDrawDataBytes = 0;
  double measuredHeapBytesPerInstance = 0;
  bool densitiesNeedAProject = false;  ///< Densities were asked for a package.
  std::filesystem::path densityScratch;
  std::vector<DensityBench> densities;
  std::optional<LinearFit> fit;  ///< With two densities or more.
  std::vector<Error> problems;   ///< Densities that could not be rebuilt (the rest is measured).
};

/// Loads `input` (a built project or a package) and measures it. Errors name the file.
Expected<RuntimeBench> benchRuntime(const std::filesystem::path& input, const RuntimeBenchParams& params);

/// Every figure, for --json; `counter` says what counted the allocations.
nlohmann::ordered_json runtimeBenchJson(const RuntimeBench& bench, const std::string& counter);

}  // namespace standee::authoring
