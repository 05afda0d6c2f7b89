// standee-cli build.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"

namespace standee::cli {
namespace {

int runBuild(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args,
                 {"--report", "--max-edge", "--edges-across", "--min-angle", "--alpha-threshold", "--threads",
                  "--outline", "--spill"},
                 parsed, {"--no-cache", "--strict"}) ||
      parsed.positional.size() != 1) {
    std::fprintf(
        stderr,
        "usage: standee-cli build PROJECT.json [--report R.json] [--strict] [--max-edge PX] [--edges-across N] "
        "[--min-angle DEG] [--outline centred|outward] [--spill PX] [--threads N] [--no-cache] [--json]\n");
    return 2;
  }
  authoring::ProjectBuildParams params;
  if (!meshParams(parsed, params.mesh) || !meshOutlineParams(parsed, params.mesh)) return 2;
  if (const std::string* threads = parsed.option("--threads")) {
    if (!parsePositiveInt(*threads, params.threads)) {
      std::fprintf(stderr, "standee-cli build: --threads needs a positive integer\n");
      return 2;
    }
  }
  params.useCache = !parsed.flag("--no-cache");
  const std::filesystem::path projectPath = parsed.positional[0];
  auto loaded = orSay(authoring::openProject(projectPath));
  if (!loaded) return 1;
  const std::string* reportPath = parsed.option("--report");
  if (reportPath && isInput(*reportPath, {projectPath})) return 1;
  std::vector<authoring::BuildIssue> fallbackIssues;
  const auto build = buildAndReport(loaded->project, projectPath, params, fallbackIssues);
  int morphs = 0, certified = 0, certifiedByFrames = 0, fallbacks = 0, fades = 0, flipped = 0;
  double worstGap = 0, worstExcess = 0, worstMs = 0, totalMs = 0;
  nlohmann::ordered_json report;
  report["project"] = projectPath.generic_string();
  report["buildFolder"] = authoring::buildFolderFor(projectPath).generic_string();
  report["transitions"] = nlohmann::ordered_json::array();
  for (const auto& t : build.transitions) {
    const auto& r = t.report;
    if (r.kind == TransitionKind::Morph) {
      ++morphs;
      if (r.certified) {
        ++certified;
        const bool byFrames = std::any_of(r.pieces.begin(), r.pieces.end(),
                                          [](const authoring::PieceReport& p) { return p.certificate == "frames"; });
        if (byFrames) ++certifiedByFrames;
      }
    }
    if (r.kind == TransitionKind::CrossFade) ++fallbacks;
    if (r.kind == TransitionKind::FadeIn || r.kind == TransitionKind::FadeOut) ++fades;
    flipped = std::max(flipped, r.flippedTriangles);
    worstGap = std::max(worstGap, r.seamGap1024Px);
    worstExcess = std::max(worstExcess, r.envelopeExcess);
    if (!t.reused) {
      worstMs = std::max(worstMs, r.milliseconds);
      totalMs += r.milliseconds;
    }
    auto entry = authoring::transitionReportJson(r);
    entry["reused"] = t.reused;
    entry["key"] = t.key;
    report["transitions"].push_back(std::move(entry));
  }
  report["summary"] = {{"transitions", build.transitions.size()},
                       {"morphs", morphs},
                       {"certifiedMorphs", certified},
                       {"certifiedFrameByFrame", certifiedByFrames},
                       {"crossFades", fallbacks},
                       {"fades", fades},
                       {"rebuilt", build.rebuilt},
                       {"reused", build.reused},
                       {"maxFlippedTriangles", flipped},
                       {"maxSeamGap1024Px", worstGap},
                       {"maxEnvelopeExcess", worstExcess},
                       {"maxTransitionMilliseconds", worstMs},
                       {"wallMilliseconds", build.milliseconds}};
  // Everything an artist should look at, with the drawing it concerns ("part/view" as in the
  // transitions; a drawing frame's part is "<part>#<k>").
  const auto located = [&](const authoring::BuildIssue& issue) {
    nlohmann::ordered_json entry;
    entry["message"] = issue.message();
    if (issue.part >= 0) {
      entry["drawing"] = issue.file;
      entry["view"] = std::string(viewName(issue.view));
    }
    return entry;
  };
  report["fallbacks"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0, f = 0; i < build.transitions.size(); ++i) {
    const auto& r = build.transitions[i].report;
    if (r.kind != TransitionKind::CrossFade) continue;
    report["fallbacks"].push_back({{"part", r.part},
                                   {"from", std::string(viewName(r.from))},
                                   {"to", std::string(viewName(r.to))},
                                   {"reason", r.reason},
                                   {"message", fallbackIssues[f++].message()}});
  }
  // The elevation ring's transitions: each view of a part toward the same view from above.
  int verticalMorphs = 0, verticalFallbacks = 0, verticalFades = 0;
  if (!build.verticalTransitions.empty()) {
    report["verticalTransitions"] = nlohmann::ordered_json::array();
    for (const auto& t : build.verticalTransitions) {
      verticalMorphs += t.report.kind == TransitionKind::Morph;
      verticalFallbacks += t.report.kind == TransitionKind::CrossFade;
      verticalFades += t.report.kind == TransitionKind::FadeIn || t.report.kind == TransitionKind::FadeOut;
      auto entry = authoring::transitionReportJson(t.report);
      entry["reused"] = t.reused;
      entry["key"] = t.key;
      report["verticalTransitions"].push_back(std::move(entry));
    }
  }
  report["issues"] = nlohmann::ordered_json::array();
  for (const auto& issue : build.issues) report["issues"].push_back(located(issue));
  report["errors"] = nlohmann::ordered_json::array();
  for (const auto& error : build.errors) report["errors"].push_back(error.message());
  if (auto* json = jsonResult()) *json = report;
  say("%zu transitions: %d morphs, %d cross-fades, %d fades; %d rebuilt, %d reused; max %d flipped triangles, "
      "seam gap %.3f px at 1024 px, envelope excess %.2f%%; slowest transition %.0f ms, %.0f ms of transition "
      "builds, %.0f ms wall\n",
      build.transitions.size(), morphs, fallbacks, fades, build.rebuilt, build.reused, flipped, worstGap,
      100 * worstExcess, worstMs, totalMs, build.milliseconds);
  if (!build.verticalTransitions.empty()) {
    say("%zu transitions to the same view from above (the elevation ring): %d morphs, %d cross-fades, %d fades\n",
        build.verticalTransitions.size(), verticalMorphs, verticalFallbacks, verticalFades);
  }
  say("certified morphs: %d of %d (%d by BDH's bounds, %d frame by frame)\n", certified, morphs,
      certified - certifiedByFrames, certifiedByFrames);
  if (reportPath) {
    if (!orSay(authoring::writeFileAtomic(*reportPath, report.dump(2) + "\n"))) return 1;
  }
  if (!build.errors.empty() || build.cancelled) return 1;
  if (parsed.flag("--strict") && !fallbackIssues.empty()) {
    std::fprintf(stderr,
                 "standee-cli build: --strict: %zu transition%s between two drawn views fell back to a "
                 "cross-fade\n",
                 fallbackIssues.size(), fallbackIssues.size() == 1 ? "" : "s");
    return 3;
  }
  return 0;
}

}  // namespace

Command buildCommand() {
  return {"build",
          "build PROJECT.json [--report R.json] [--strict] [--max-edge PX] [--edges-across N] [--min-angle DEG]\n"
          "      [--outline centred|outward] [--spill PX] [--threads N] [--no-cache] [--json]",
          "Meshes every drawing of the project with its joint masks (where a mask is unpainted or only\n"
          "proposed, the whole drawing is the joint: its pieces are matched to the neighbouring view's\n"
          "and each pair morphs, a piece with no partner fades) and builds every view transition (a\n"
          "morph, or a cross-fade with the reason; a fade where one view is absent), cached in\n"
          "PROJECT.build/ by content. Prints one \"warning: FILE: where: what\" line\n"
          "per region or pin problem and per cross-fade (with its reason), then a summary: how many\n"
          "transitions morph, cross-fade and fade. --report writes every transition's figures, every\n"
          "cross-fade with its reason (\"fallbacks\"), every warning (\"issues\") and error.\n"
          "Exit 0: built; 1: a drawing or mask could not be read or meshed (the rest still builds),\n"
          "or a file could not be written; 2: bad usage; 3: --strict and a transition between two\n"
          "drawn views is a cross-fade instead of a morph. --outline outward meshes around every\n"
          "half-opaque pixel as `mesh` does (the build keeps the centred outline by default for now).\n"
          "--max-edge, --edges-across and --min-angle set the meshes' density as for `mesh`. --json\n"
          "prints what --report writes, as one JSON object on stdout, with every warning and error.",
          runBuild, true};
}

}  // namespace standee::cli
