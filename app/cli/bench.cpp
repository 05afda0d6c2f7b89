// standee-cli bench: the options, then authoring::benchRuntime, then its figures printed.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "allocation_counter.h"
#include "cli.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/reports/runtime_bench.h"
#include "standee/runtime/file_io.h"

namespace standee::cli {
namespace {

std::filesystem::path defaultBenchProject() {
  const std::filesystem::path local = "projects/mannequin/mannequin.json";
  std::error_code ec;
  if (std::filesystem::exists(local, ec)) return local;
  return std::filesystem::path(STANDEE_SOURCE_DIR) / local;
}

int runBench(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"--repetitions", "--frames", "--densities", "--crowd", "--threads", "--json"}, parsed) ||
      parsed.positional.size() > 1) {
    std::fprintf(stderr,
                 "usage: standee-cli bench [PROJECT.json|PACKAGE] [--repetitions N] [--frames N] [--crowd N] "
                 "[--threads N] [--densities PX,PX,..|none] [--json OUT.json]\n");
    return 2;
  }
  authoring::RuntimeBenchParams params;
  int& repetitions = params.repetitions;
  int& frames = params.frames;
  int& crowd = params.crowd;
  if ((parsed.option("--repetitions") && !parsePositiveInt(*parsed.option("--repetitions"), repetitions)) ||
      (parsed.option("--frames") && !parsePositiveInt(*parsed.option("--frames"), frames)) ||
      (parsed.option("--crowd") && !parsePositiveInt(*parsed.option("--crowd"), crowd)) ||
      (parsed.option("--threads") && !parsePositiveInt(*parsed.option("--threads"), params.threads))) {
    std::fprintf(stderr, "standee-cli bench: --repetitions, --frames, --crowd and --threads need positive integers\n");
    return 2;
  }
  std::vector<double>& densities = params.densities;
  if (const std::string* list = parsed.option("--densities")) {
    densities.clear();
    if (*list != "none") {
      std::stringstream in(*list);
      for (std::string item; std::getline(in, item, ',');) {
        char* end = nullptr;
        const double edge = std::strtod(item.c_str(), &end);
        if (end == item.c_str() || *end != '\0' || !(edge >= 2 && edge <= 1000)) {
          std::fprintf(stderr, "standee-cli bench: --densities needs max-edge lengths in [2, 1000] px, or none\n");
          return 2;
        }
        densities.push_back(edge);
      }
    }
  }
  const std::filesystem::path input =
      parsed.positional.empty() ? defaultBenchProject() : std::filesystem::path(parsed.positional[0]);
  const std::string* jsonPath = parsed.option("--json");
  if (jsonPath && isInput(*jsonPath, {input})) return 1;
  if (!allocationCounterWorks()) {
    std::fprintf(stderr, "standee-cli bench: the allocation counter misses allocations; refusing to report\n");
    return 1;
  }
  params.allocationCount = [] { return allocationCount(); };
  const auto bench = orSay(authoring::benchRuntime(input, params));
  if (!bench) return 1;
  const char* counter = countsMalloc() ? "operator new and malloc" : "operator new";
  std::printf("bench %s: %zu parts, %zu transitions (%d morphs), %.0f vertices per frame (orbit mean)\n",
              displayPath(input).c_str(), bench->parts, bench->transitions, bench->morphs, bench->verticesPerFrame);
  std::printf("  frame, orbit of %d poses, 1 thread:   median %.4f ms (min %.4f, max %.4f over %d repetitions)\n",
              frames, bench->orbit.medianMs(), bench->orbit.minMs(), bench->orbit.maxMs(), repetitions);
  std::printf("  frame, inside the zones, 1 thread:   median %.4f ms (min %.4f, max %.4f)\n", bench->zones.medianMs(),
              bench->zones.minMs(), bench->zones.maxMs());
  if (!bench->clips.empty()) {
    std::printf("  frame, orbit, no clip, measured again: median %.4f ms (min %.4f, max %.4f)\n",
                bench->orbitAfterClips.medianMs(), bench->orbitAfterClips.minMs(), bench->orbitAfterClips.maxMs());
  }
  for (const authoring::ClipBench& c : bench->clips) {
    std::printf("  frame, orbit, clip '%s' playing:%*s median %.4f ms (min %.4f, max %.4f); in the zones %.4f ms\n",
                c.name.c_str(), static_cast<int>(6 - std::min<std::size_t>(6, c.name.size())), "", c.orbit.medianMs(),
                c.orbit.minMs(), c.orbit.maxMs(), c.zones.medianMs());
  }
  std::printf("  %d characters, one asset, 1 thread:  median %.3f ms per frame (%.4f ms per character)\n", crowd,
              bench->crowdFrame.medianMs(), bench->crowdFrame.medianMs() / crowd);
  if (!bench->crowdFrameThreaded.msPerFrame.empty()) {
    const double one = bench->crowdFrame.medianMs(), many = bench->crowdFrameThreaded.medianMs();
    std::printf("  %d characters, one asset, %d threads: median %.3f ms per frame (%.4f ms per character, %.2fx)\n",
                crowd, bench->threads, many, many / crowd, many > 0 ? one / many : 0.0);
  }
  std::printf("  heap allocations per frame:          %g (%lld in %lld frames after warm-up; counting %s)\n",
              bench->allocationsPerFrame(), bench->allocations, bench->measuredFrames,
              countsMalloc() ? counter : "operator new only (sanitizer build)");
  std::printf(
      "  memory: asset %.2f MB of transitions + %.2f MB of precomputed models; per instance %.1f kB "
      "(draw data %.1f kB, scratch and the rest %.1f kB; measured heap %.1f kB)\n",
      bench->assetTransitionBytes / 1048576.0, bench->assetModelBytes / 1048576.0, bench->instanceBytes / 1024.0,
      bench->instanceDrawDataBytes / 1024.0, (bench->instanceBytes - bench->instanceDrawDataBytes) / 1024.0,
      bench->measuredHeapBytesPerInstance / 1024.0);
  if (bench->densitiesNeedAProject) {
    std::printf("  cost against vertices: needs a project (a package cannot be rebuilt); skipped\n");
  } else if (!densities.empty()) {
    std::printf("  cost against vertices (rebuilt in %s):\n", bench->densityScratch.generic_string().c_str());
    printDiagnostics({}, bench->problems);
    for (const authoring::DensityBench& d : bench->densities) {
      std::printf(
          "    max-edge %5.1f px: %7.0f vertices, orbit median %.4f ms (%.1f ns per vertex), inside the zones %.4f ms "
          "(built in %.0f s)\n",
          d.maxEdgePx, d.verticesPerFrame, d.frame.medianMs(), 1e6 * d.frame.medianMs() / d.verticesPerFrame,
          d.inZones.medianMs(), d.buildSeconds);
    }
    if (bench->fit) {
      std::printf("    linear fit: %.4f ms + %.1f ns per vertex, R^2 %.4f\n", bench->fit->interceptMs,
                  bench->fit->nsPerVertex, bench->fit->r2);
    }
  }
  if (jsonPath &&
      !orSay(authoring::writeFileAtomic(*jsonPath, authoring::runtimeBenchJson(*bench, counter).dump(2) + "\n"))) {
    return 1;
  }
  return 0;
}

}  // namespace

Command benchCommand() {
  return {
      "bench",
      "bench [PROJECT.json|PACKAGE] [--repetitions N] [--frames N] [--crowd N] [--threads N] [--densities PX,..|none] "
      "[--json OUT]",
      "Measures the runtime on a built project or a package (default: the mannequin sample), one\n"
      "thread, and prints medians over --repetitions (default 5): the per-frame cost of the whole\n"
      "character over an orbit of --frames poses (default 720) and inside the transition zones\n"
      "(every part morphing), --crowd characters (default 100) sharing the asset (on 1 thread, and\n"
      "again on --threads threads, default 2, each evaluating a slice of them), the heap\n"
      "allocations per frame after warm-up (counted by this program's own operator new and malloc,\n"
      "so the runtime's are included; must be 0), the memory of the asset and of one instance, and\n"
      "the cost against vertex count: the project rebuilt in a temporary folder at each --densities\n"
      "max-edge length (default 16,12,8,6,4 px; none skips it) with a least-squares line. A character\n"
      "with animation clips is also measured with each clip playing (orbit and zones, clip time at\n"
      "60 frames a second), beside the orbit without a clip measured again right after. --json\n"
      "writes every figure.",
      runBench};
}

}  // namespace standee::cli
