// standee-cli quality.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "cli.h"
#include "standee/authoring/reports/quality_report.h"

namespace standee::cli {
namespace {

int runQuality(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"-o", "--step", "--threads", "--pose"}, parsed) || parsed.positional.size() != 1 ||
      !parsed.option("-o")) {
    std::fprintf(stderr,
                 "usage: standee-cli quality MANNEQUIN.json -o REPORT.md [--step DEG] [--threads N] [--pose "
                 "walking|reaching]\n");
    return 2;
  }
  authoring::QualityParams params;
  if (!poseOption(parsed, params.pose)) return 2;
  if (const auto* threads = parsed.option("--threads"); threads && !parsePositiveInt(*threads, params.threads)) {
    std::fprintf(stderr, "standee-cli quality: --threads needs a positive integer\n");
    return 2;
  }
  if (const auto* step = parsed.option("--step")) {
    try {
      params.stepDeg = std::stod(*step);
    } catch (...) {
      params.stepDeg = 0;
    }
    if (!(params.stepDeg >= 0.1 && params.stepDeg <= 45)) {
      std::fprintf(stderr, "standee-cli quality: --step needs degrees in [0.1, 45]\n");
      return 2;
    }
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  if (isInput(*parsed.option("-o"), {projectPath})) return 1;
  // Progress as build shows it: one line rewritten on a terminal.
  const bool terminal = isatty(STDERR_FILENO) != 0;
  if (terminal) {
    params.progress = [](std::string_view stage, int done, int total) {
      std::fprintf(stderr, "\r%.*s %d/%d   ", static_cast<int>(stage.size()), stage.data(), done, total);
      if (done == total) std::fprintf(stderr, "\n");
    };
  }
  auto report = orSay(authoring::measureQuality(projectPath, params));
  if (!report) return 1;
  auto written = orSay(authoring::writeQualityReport(*report, *parsed.option("-o"), params));
  if (!written) return 1;
  for (const auto& b : report->builds) {
    std::printf(
        "build %s: %d joint masks, %d transitions, %d morphs (%d certified), %d cross-fades, %d fades, %.1f s\n",
        b.variant.empty() ? "as is" : b.variant.c_str(), b.jointMasks, b.transitions, b.morphs, b.certifiedMorphs,
        b.crossFades, b.fades, b.milliseconds / 1000.0);
  }
  for (const auto& c : report->curves) {
    std::printf(
        "%-40s mean IoU %.4f  min IoU %.4f  colour %.4f  smoothness %.1f  part IoU %.4f (worst %s %.4f)  "
        "centroid %.2f / %.2f px  elevations",
        c.label().c_str(), c.meanIoU, c.minIoU, c.meanColourError, c.smoothness, c.meanPartIoU, c.worstPart.c_str(),
        c.worstPartIoU, c.meanCentroidError, c.maxCentroidError);
    for (std::size_t e = 0; e < c.elevation.meanIoU.size(); ++e) {
      std::printf(" %g: %.4f", report->elevations[e], c.elevation.meanIoU[e]);
      if (e < c.elevationVertical.meanIoU.size()) std::printf(" (+vertical %.4f)", c.elevationVertical.meanIoU[e]);
    }
    std::printf("\n");
  }
  std::printf("%.0f s (truth renders %.0f s)\n", report->milliseconds / 1000.0, report->truthMilliseconds / 1000.0);
  return 0;
}

}  // namespace

Command qualityCommand() {
  return {"quality", "quality MANNEQUIN.json -o REPORT.md [--step DEG] [--threads N] [--pose walking|reaching]",
          "Regenerates the quality report (docs/quality.md and its plots): the mannequin, built afresh in a\n"
          "scratch folder, at every --step degrees (default 1) against its true 3D render, per method\n"
          "(snap, cross-fade, linear, ARAP, BDH, each with and without parallax): silhouette IoU, colour\n"
          "error, smoothness; and the same mannequin with its joint masks deleted (the automatic path).\n"
          "--pose: the figure the project was made from (`mannequin --pose`; default walking).",
          runQuality};
}

}  // namespace standee::cli
