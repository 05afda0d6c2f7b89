// standee-cli: the pipeline without a window (product.md §7). Thin: parse arguments, call core.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "allocation_counter.h"
#include "standee/authoring/build/auto_lambda.h"
#include "standee/authoring/build/package_export.h"
#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/edit_document.h"
#include "standee/authoring/document/project_files.h"
#include "standee/authoring/import/import_art.h"
#include "standee/authoring/import/reimport.h"
#include "standee/authoring/mesh/mesh_build.h"
#include "standee/authoring/reports/interpolation_report.h"
#include "standee/authoring/reports/quality_report.h"
#include "standee/authoring/reports/real_art_report.h"
#include "standee/authoring/sample/mannequin.h"
#include "standee/runtime/character.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/image.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"
#include "standee/runtime/software_raster.h"
#if STANDEE_CLI_HAS_GL
#include "standee/render/offscreen.h"
#endif

#include <unistd.h>
#include <cstdlib>
#include <nlohmann/json.hpp>

namespace {

using Args = std::vector<std::string_view>;

struct Command {
  std::string_view name;
  std::string_view usage;
  std::string_view help;
  std::function<int(const Args&)> run;
};

void printDiagnostic(const char* kind, const standee::Error& error) {
  std::fprintf(stderr, "%s%s\n", kind, error.message().c_str());
}

bool wantsHelp(const Args& args) {
  for (auto a : args) {
    if (a == "--help" || a == "-h") return true;
  }
  return false;
}

// Splits "-o X" style options from positional arguments. Returns false on a malformed option.
struct Parsed {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> options;
  [[nodiscard]] const std::string* option(std::string_view name) const {
    for (const auto& [key, value] : options) {
      if (key == name) return &value;
    }
    return nullptr;
  }
  std::vector<std::string> flags;
  [[nodiscard]] bool flag(std::string_view name) const {
    return std::find(flags.begin(), flags.end(), name) != flags.end();
  }
};

bool parseArgs(const Args& args, std::initializer_list<std::string_view> valueOptions, Parsed& out,
               std::initializer_list<std::string_view> flagOptions = {}) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (std::find(flagOptions.begin(), flagOptions.end(), a) != flagOptions.end()) {
      out.flags.emplace_back(a);
      continue;
    }
    if (a.size() > 1 && a[0] == '-') {
      bool known = false;
      for (auto o : valueOptions) known = known || o == a;
      if (!known) {
        std::fprintf(stderr, "standee-cli: unknown option '%.*s'\n", static_cast<int>(a.size()), a.data());
        return false;
      }
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "standee-cli: option '%.*s' needs a value\n", static_cast<int>(a.size()), a.data());
        return false;
      }
      out.options.emplace_back(std::string(a), std::string(args[++i]));
    } else {
      out.positional.emplace_back(a);
    }
  }
  return true;
}

int runValidate(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {}, parsed) || parsed.positional.size() != 1) {
    std::fprintf(stderr, "usage: standee-cli validate PROJECT.json\n");
    return 2;
  }
  const auto diagnostics = standee::authoring::validateProjectFile(parsed.positional[0]);
  for (const auto& w : diagnostics.warnings) printDiagnostic("warning: ", w);
  for (const auto& e : diagnostics.errors) printDiagnostic("", e);
  if (!diagnostics.ok()) {
    std::fprintf(stderr, "%zu error(s)\n", diagnostics.errors.size());
    return 1;
  }
  std::printf("%s: ok\n", parsed.positional[0].c_str());
  return 0;
}

int runImport(const Args& args) {
  Parsed parsed;
  const char* usage =
      "usage: standee-cli import SOURCE (-o NEW.json | --into PROJECT.json) [--names PATTERN] [--grid COLUMNS]\n"
      "                          [--fps N] [--dry-run]\n";
  if (!parseArgs(args, {"-o", "--into", "--names", "--grid", "--fps"}, parsed, {"--dry-run"}) ||
      parsed.positional.size() != 1 || (!parsed.option("-o") == !parsed.option("--into"))) {
    std::fputs(usage, stderr);
    return 2;
  }
  standee::authoring::ImportOptions options;
  if (const auto* pattern = parsed.option("--names")) {
    if (auto ok = standee::authoring::checkNamePattern(*pattern); !ok) {
      printDiagnostic("", ok.error());
      return 2;
    }
    options.namePattern = *pattern;
  }
  if (const auto* grid = parsed.option("--grid")) {
    char* end = nullptr;
    const long columns = std::strtol(grid->c_str(), &end, 10);
    if (end == grid->c_str() || *end != 0 || columns < 1 || columns > 4096) {
      std::fprintf(stderr, "standee-cli: --grid needs a number of columns (1-4096), not '%s'\n", grid->c_str());
      return 2;
    }
    options.gridColumns = static_cast<int>(columns);
  }
  if (const auto* fps = parsed.option("--fps")) {
    char* end = nullptr;
    options.clipFrameRate = std::strtod(fps->c_str(), &end);
    if (end == fps->c_str() || *end != 0 || !(options.clipFrameRate > 0 && options.clipFrameRate <= 240)) {
      std::fprintf(stderr, "standee-cli: --fps needs a frame rate in (0, 240], not '%s'\n", fps->c_str());
      return 2;
    }
  }
  const std::filesystem::path source = parsed.positional[0];
  auto art = standee::authoring::readArt(source, options);
  if (!art) {
    printDiagnostic("", art.error());
    return 1;
  }
  for (const auto& w : art->warnings) printDiagnostic("warning: ", w);
  std::printf("%s: %s, %zu parts, %d drawings, %d further frames, %d joint masks%s%s\n", source.c_str(),
              std::string(standee::authoring::artFormatName(art->format)).c_str(), art->stack.parts.size(),
              art->drawingsFound(), art->extraFrames, art->masksFound, art->patternUsed.empty() ? "" : ", names ",
              art->patternUsed.c_str());
  if (const auto* into = parsed.option("--into")) {
    auto document = standee::authoring::EditDocument::load(*into);
    if (!document) {
      printDiagnostic("", document.error());
      return 1;
    }
    auto plan = standee::authoring::planReimport(*document, *art);
    if (!plan) {
      printDiagnostic("", plan.error());
      return 1;
    }
    for (const auto& w : plan->warnings) printDiagnostic("warning: ", w);
    std::printf("re-import into %s: %s\n", into->c_str(), plan->summary().c_str());
    if (parsed.flag("--dry-run")) return 0;
    if (standee::Status applied = standee::authoring::applyReimport(*document, std::move(*plan)); !applied) {
      printDiagnostic("", applied.error());
      return 1;
    }
    if (standee::Status saved = document->save(); !saved) {
      printDiagnostic("", saved.error());
      return 1;
    }
    std::printf("saved %s\n", into->c_str());
    return 0;
  }
  if (parsed.flag("--dry-run")) return 0;
  const std::filesystem::path target = *parsed.option("-o");
  std::error_code ec;
  if (std::filesystem::exists(target, ec)) {
    std::fprintf(stderr, "%s: already exists; to update its art keeping masks and settings use --into\n",
                 target.c_str());
    return 1;
  }
  auto imported = standee::authoring::importArt(source, target, options);
  if (!imported) {
    printDiagnostic("", imported.error());
    return 1;
  }
  std::printf("imported %zu parts into %s\n", imported->project.parts.size(), target.c_str());
  return 0;
}

// Creates an output folder (and its parents); says why on stderr when it cannot.
bool createOutputFolder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) std::fprintf(stderr, "%s: cannot create folder: %s\n", folder.c_str(), ec.message().c_str());
  return !ec;
}

int runMannequin(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"-o"}, parsed, {"--clips"}) || !parsed.positional.empty() || !parsed.option("-o")) {
    std::fprintf(stderr, "usage: standee-cli mannequin -o DIR [--clips]\n");
    return 2;
  }
  const std::filesystem::path folder = *parsed.option("-o");
  if (!createOutputFolder(folder)) return 1;
  if (auto written = standee::authoring::writeMannequinProject(folder); !written) {
    printDiagnostic("", written.error());
    return 1;
  }
  if (parsed.flag("--clips")) {
    if (standee::Status s = standee::authoring::addMannequinClips(folder / "mannequin.json"); !s) {
      printDiagnostic("", s.error());
      return 1;
    }
  }
  std::printf("wrote %s\n", (folder / "mannequin.json").c_str());
  return 0;
}

// The animated test character from an existing mannequin project (what `mannequin --clips` adds).
int runMannequinClips(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {}, parsed) || parsed.positional.size() != 1) {
    std::fprintf(stderr, "usage: standee-cli mannequin-clips MANNEQUIN.json\n");
    return 2;
  }
  const std::filesystem::path project = parsed.positional[0];
  if (standee::Status s = standee::authoring::addMannequinClips(project); !s) {
    printDiagnostic("", s.error());
    return 1;
  }
  std::printf("%s: added the blink frames and the clips idle and walk\n", project.c_str());
  return 0;
}

// Reads a number option; false (with a message) when it is not a number in [lo, hi].
bool numberOption(const Parsed& parsed, std::string_view name, double lo, double hi, double& out) {
  const std::string* text = parsed.option(name);
  if (!text) return true;
  char* end = nullptr;
  const double value = std::strtod(text->c_str(), &end);
  if (end == text->c_str() || *end != '\0' || !(value >= lo && value <= hi)) {
    std::fprintf(stderr, "standee-cli: %.*s expects a number in [%g, %g], got '%s'\n", static_cast<int>(name.size()),
                 name.data(), lo, hi, text->c_str());
    return false;
  }
  out = value;
  return true;
}

// --clip NAME [--time S]: the clip's index in `project` (-1 without --clip), or false (with a
// message) for an unknown clip or a bad time.
bool clipOptions(const Parsed& parsed, const standee::Project& project, standee::RigOptions& rig) {
  const std::string* name = parsed.option("--clip");
  if (!name) {
    if (parsed.option("--time")) {
      std::fprintf(stderr, "standee-cli: --time needs --clip NAME\n");
      return false;
    }
    return true;
  }
  rig.clip = -1;
  for (std::size_t i = 0; i < project.clips.size(); ++i) {
    if (project.clips[i].name == *name) rig.clip = static_cast<int>(i);
  }
  if (rig.clip < 0) {
    std::string known;
    for (const auto& clip : project.clips) known += (known.empty() ? "" : ", ") + clip.name;
    std::fprintf(stderr, "standee-cli: no clip named '%s' (the character has %s)\n", name->c_str(),
                 known.empty() ? "no clips" : known.c_str());
    return false;
  }
  return numberOption(parsed, "--time", -1e6, 1e6, rig.clipTime);
}

bool meshParams(const Parsed& parsed, standee::authoring::AlphaMeshParams& params) {
  double threshold = params.contour.alphaThreshold;
  if (!numberOption(parsed, "--max-edge", 0, 1e5, params.maxEdgePx) ||
      !numberOption(parsed, "--edges-across", 0, 1000, params.edgesAcross) ||
      !numberOption(parsed, "--min-angle", 1, 33, params.minAngleDeg) ||
      !numberOption(parsed, "--alpha-threshold", 1, 255, threshold)) {
    return false;
  }
  params.contour.alphaThreshold = static_cast<int>(threshold);
  return true;
}

// mesh's own options: --outline outward|centred, --spill PX.
bool meshOutlineParams(const Parsed& parsed, standee::authoring::AlphaMeshParams& params) {
  using standee::authoring::OutlineMode;
  if (const std::string* outline = parsed.option("--outline")) {
    if (*outline == "outward") {
      params.contour.mode = OutlineMode::Outward;
    } else if (*outline == "centred") {
      params.contour.mode = OutlineMode::Centred;
    } else {
      std::fprintf(stderr, "standee-cli: --outline expects outward or centred, got '%s'\n", outline->c_str());
      return false;
    }
  }
  return numberOption(parsed, "--spill", 0, 0.99, params.contour.outwardSpillPx);
}

// Refuses to write over an input file.
bool isSameFile(const std::filesystem::path& candidate, const std::vector<std::filesystem::path>& inputs);

bool isInput(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs) {
  if (!isSameFile(output, inputs)) return false;
  std::fprintf(stderr, "%s: is an input; choose another output\n", output.c_str());
  return true;
}

int runMesh(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args,
                 {"-o", "--joint", "--joint-previous", "--max-edge", "--edges-across", "--min-angle",
                  "--alpha-threshold", "--report", "--outline", "--spill"},
                 parsed) ||
      parsed.positional.size() != 1 || !parsed.option("-o")) {
    std::fprintf(
        stderr,
        "usage: standee-cli mesh IMAGE.png [--joint MASK.png] [--max-edge PX] [--edges-across N] [--min-angle DEG] "
        "[--outline outward|centred] [--spill PX] -o OUT.obj [--report R.json]\n");
    return 2;
  }
  standee::authoring::AlphaMeshParams params;
  if (!meshParams(parsed, params) || !meshOutlineParams(parsed, params)) return 2;
  const std::filesystem::path imagePath = parsed.positional[0];
  std::vector<std::filesystem::path> inputs{imagePath};
  auto image = standee::loadPng(imagePath);
  if (!image) {
    printDiagnostic("", image.error());
    return 1;
  }
  std::array<std::optional<standee::Image>, 2> masks;
  const char* maskOptions[2] = {"--joint-previous", "--joint"};
  for (std::size_t s = 0; s < 2; ++s) {
    const std::string* maskPath = parsed.option(maskOptions[s]);
    if (!maskPath) continue;
    inputs.emplace_back(*maskPath);
    auto mask = standee::loadPng(*maskPath);
    if (!mask) {
      printDiagnostic("", mask.error());
      return 1;
    }
    masks[s] = std::move(*mask);
  }
  const std::filesystem::path out = *parsed.option("-o");
  const std::string* reportPath = parsed.option("--report");
  if (isInput(out, inputs) || (reportPath && isInput(*reportPath, inputs))) return 1;
  auto meshed = standee::authoring::meshDrawing(
      *image, {masks[0] ? &*masks[0] : nullptr, masks[1] ? &*masks[1] : nullptr}, params, imagePath.generic_string());
  if (!meshed) {
    printDiagnostic("", meshed.error());
    return 1;
  }
  for (const auto& issue : meshed->issues) printDiagnostic("warning: ", issue);
  if (auto written = standee::authoring::writeFileAtomic(out, standee::authoring::meshToObj(meshed->mesh)); !written) {
    printDiagnostic("", written.error());
    return 1;
  }
  if (reportPath) {
    const std::string text = standee::authoring::meshReport(*meshed).dump(2) + "\n";
    if (auto written = standee::authoring::writeFileAtomic(*reportPath, text); !written) {
      printDiagnostic("", written.error());
      return 1;
    }
  }
  const auto& s = meshed->stats;
  std::printf(
      "%s: %d vertices, %d triangles, min angle %.1f deg (5th percentile %.1f), outline within %.2f px, "
      "cover %.2f %% (%d of %d opaque pixels uncovered), spill %.2f %%\n",
      out.c_str(), s.vertices, s.triangles, s.minAngleDeg, s.minAngleP5Deg, s.outlineDistancePx, 100 * s.cover,
      s.uncoveredPixels, s.opaquePixels, 100 * s.spill);
  return 0;
}

bool parsePositiveInt(const std::string& text, int& value);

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
        "[--min-angle DEG] [--outline centred|outward] [--spill PX] [--threads N] [--no-cache]\n");
    return 2;
  }
  standee::authoring::ProjectBuildParams params;
  if (!meshParams(parsed, params.mesh) || !meshOutlineParams(parsed, params.mesh)) return 2;
  if (const std::string* threads = parsed.option("--threads")) {
    if (!parsePositiveInt(*threads, params.threads)) {
      std::fprintf(stderr, "standee-cli build: --threads needs a positive integer\n");
      return 2;
    }
  }
  params.useCache = !parsed.flag("--no-cache");
  const std::filesystem::path projectPath = parsed.positional[0];
  auto loaded = standee::authoring::openProject(projectPath);
  if (!loaded) {
    printDiagnostic("", loaded.error());
    return 1;
  }
  const std::string* reportPath = parsed.option("--report");
  if (reportPath && isInput(*reportPath, {projectPath})) return 1;
  const auto build = standee::authoring::buildProject(loaded->project, projectPath, params, [](int done, int total) {
    if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\rbuilding %d/%d", done, total);
    return true;
  });
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
  for (const auto& issue : build.issues) printDiagnostic("warning: ", issue);
  for (const auto& error : build.errors) printDiagnostic("", error);
  const auto fallbackIssues = standee::authoring::buildFallbacks(build);
  for (const auto& fallback : fallbackIssues) printDiagnostic("warning: ", fallback);
  int morphs = 0, fallbacks = 0, fades = 0, flipped = 0;
  double worstGap = 0, worstExcess = 0, worstMs = 0, totalMs = 0;
  nlohmann::ordered_json report;
  report["project"] = projectPath.generic_string();
  report["buildFolder"] = standee::authoring::buildFolderFor(projectPath).generic_string();
  report["transitions"] = nlohmann::ordered_json::array();
  for (const auto& t : build.transitions) {
    const auto& r = t.report;
    if (r.kind == standee::TransitionKind::Morph) ++morphs;
    if (r.kind == standee::TransitionKind::CrossFade) ++fallbacks;
    if (r.kind == standee::TransitionKind::FadeIn || r.kind == standee::TransitionKind::FadeOut) ++fades;
    flipped = std::max(flipped, r.flippedTriangles);
    worstGap = std::max(worstGap, r.seamGap1024Px);
    worstExcess = std::max(worstExcess, r.envelopeExcess);
    if (!t.reused) {
      worstMs = std::max(worstMs, r.milliseconds);
      totalMs += r.milliseconds;
    }
    auto entry = standee::authoring::transitionReportJson(r);
    entry["reused"] = t.reused;
    entry["key"] = t.key;
    report["transitions"].push_back(std::move(entry));
  }
  report["summary"] = {{"transitions", build.transitions.size()},
                       {"morphs", morphs},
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
  const auto located = [&](const standee::authoring::BuildIssue& issue) {
    nlohmann::ordered_json entry;
    entry["message"] = issue.message();
    if (issue.part >= 0) {
      entry["drawing"] = issue.file;
      entry["view"] = std::string(standee::viewName(issue.view));
    }
    return entry;
  };
  report["fallbacks"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0, f = 0; i < build.transitions.size(); ++i) {
    const auto& r = build.transitions[i].report;
    if (r.kind != standee::TransitionKind::CrossFade) continue;
    report["fallbacks"].push_back({{"part", r.part},
                                   {"from", std::string(standee::viewName(r.from))},
                                   {"to", std::string(standee::viewName(r.to))},
                                   {"reason", r.reason},
                                   {"message", fallbackIssues[f++].message()}});
  }
  report["issues"] = nlohmann::ordered_json::array();
  for (const auto& issue : build.issues) report["issues"].push_back(located(issue));
  report["errors"] = nlohmann::ordered_json::array();
  for (const auto& error : build.errors) report["errors"].push_back(error.message());
  std::printf(
      "%zu transitions: %d morphs, %d cross-fades, %d fades; %d rebuilt, %d reused; max %d flipped triangles, "
      "seam gap %.3f px at 1024 px, envelope excess %.2f%%; slowest transition %.0f ms, %.0f ms of transition "
      "builds, %.0f ms wall\n",
      build.transitions.size(), morphs, fallbacks, fades, build.rebuilt, build.reused, flipped, worstGap,
      100 * worstExcess, worstMs, totalMs, build.milliseconds);
  if (reportPath) {
    if (auto written = standee::authoring::writeFileAtomic(*reportPath, report.dump(2) + "\n"); !written) {
      printDiagnostic("", written.error());
      return 1;
    }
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

bool parsePositiveInt(const std::string& text, int& value) {
  try {
    std::size_t used = 0;
    value = std::stoi(text, &used);
    return used == text.size() && value >= 1;
  } catch (...) {
    return false;
  }
}

// True if `candidate` names the same file as any input (no message; callers word it).
bool isSameFile(const std::filesystem::path& candidate, const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  const auto target = std::filesystem::weakly_canonical(candidate, ec);
  for (const auto& input : inputs) {
    std::error_code ec2;
    if (!ec && target == std::filesystem::weakly_canonical(input, ec2)) return true;
  }
  return false;
}

int runInterpolate(const Args& args) {
  constexpr const char* kUsage =
      "usage: standee-cli interpolate A.obj B.obj --method bdh|bdh-eta|bdh-nu|arap|linear --steps N -o DIR "
      "[--report R.json]\n";
  Parsed parsed;
  if (!parseArgs(args, {"--method", "--steps", "-o", "--report"}, parsed) || parsed.positional.size() != 2 ||
      !parsed.option("-o")) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  standee::InterpolationMethod method = standee::InterpolationMethod::kBdhMetric;
  if (const auto* m = parsed.option("--method"); m && !standee::parseMethodName(*m, method)) {
    std::fprintf(stderr, "standee-cli: unknown method '%s'\n%s", m->c_str(), kUsage);
    return 2;
  }
  int steps = 10;
  if (const auto* s = parsed.option("--steps"); s && !parsePositiveInt(*s, steps)) {
    std::fprintf(stderr, "standee-cli: --steps needs a positive integer, got '%s'\n", s->c_str());
    return 2;
  }
  const std::string& fileA = parsed.positional[0];
  const std::string& fileB = parsed.positional[1];
  auto a = standee::authoring::readObj(fileA);
  if (!a) {
    printDiagnostic("", a.error());
    return 1;
  }
  auto b = standee::authoring::readObj(fileB);
  if (!b) {
    printDiagnostic("", b.error());
    return 1;
  }
  if (b->vertexCount() != a->vertexCount() || b->triangles != a->triangles) {
    printDiagnostic("", {fileB, "faces",
                         "connectivity differs from " + fileA +
                             " (the two meshes must have the same vertices and faces, in order)"});
    return 1;
  }
  const std::filesystem::path folder = *parsed.option("-o");
  const std::vector<std::filesystem::path> inputs = {fileA, fileB};
  std::vector<std::filesystem::path> outputs;
  for (int i = 0; i <= steps; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "step_%04d.obj", i);
    outputs.push_back(folder / name);
  }
  const std::string* reportPath = parsed.option("--report");
  for (const auto& out : outputs) {
    if (isSameFile(out, inputs)) {
      printDiagnostic("", {out.string(), "", "refusing to overwrite an input file"});
      return 1;
    }
  }
  if (reportPath && isSameFile(*reportPath, inputs)) {
    printDiagnostic("", {*reportPath, "", "refusing to overwrite an input file"});
    return 1;
  }
  std::vector<Eigen::MatrixX2d> frames;
  auto report = standee::authoring::runInterpolationSequence(*a, b->vertices, method, {}, steps, &frames, fileA, fileB);
  if (!report) {
    printDiagnostic("", report.error());
    return 1;
  }
  if (!createOutputFolder(folder)) return 1;
  standee::TriMesh2 frame{Eigen::MatrixX2d(), a->triangles};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    frame.vertices = frames[i];
    char comment[96];
    std::snprintf(comment, sizeof comment, "standee-cli interpolate --method %s, t = %.6g",
                  std::string(standee::methodName(method)).c_str(), report->steps[i].t);
    if (auto written = standee::authoring::writeFileAtomic(outputs[i], standee::authoring::objText(frame, comment));
        !written) {
      printDiagnostic("", written.error());
      return 1;
    }
  }
  if (reportPath) {
    if (auto written =
            standee::authoring::writeFileAtomic(*reportPath, standee::authoring::sequenceReportJson(*report));
        !written) {
      printDiagnostic("", written.error());
      return 1;
    }
  }
  std::printf("%s: %zu meshes in %s; flipped triangle-frames %d, max k %.4f, max sigma1 %.4f, min sigma2 %.4f\n",
              std::string(standee::methodName(method)).c_str(), frames.size(), folder.c_str(), report->overall.flipped,
              report->overall.maxK, report->overall.maxSigma1, report->overall.minSigma2);
  return 0;
}

int runInterpolateTable(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"-o", "--vertices", "--steps"}, parsed) || !parsed.positional.empty() || !parsed.option("-o")) {
    std::fprintf(stderr, "usage: standee-cli interpolate-table -o FILE.md [--vertices N] [--steps N]\n");
    return 2;
  }
  int vertices = 3000;
  int steps = 20;
  if (const auto* v = parsed.option("--vertices"); v && !parsePositiveInt(*v, vertices)) {
    std::fprintf(stderr, "standee-cli: --vertices needs a positive integer\n");
    return 2;
  }
  if (const auto* s = parsed.option("--steps"); s && !parsePositiveInt(*s, steps)) {
    std::fprintf(stderr, "standee-cli: --steps needs a positive integer\n");
    return 2;
  }
  const std::string markdown = standee::authoring::interpolationTableMarkdown(vertices, steps, {});
  if (auto written = standee::authoring::writeFileAtomic(*parsed.option("-o"), markdown); !written) {
    printDiagnostic("", written.error());
    return 1;
  }
  std::printf("wrote %s\n", parsed.option("-o")->c_str());
  return 0;
}

int runShapePair(const Args& args) {
  constexpr const char* kUsage = "usage: standee-cli shape-pair NAME -o DIR [--vertices N]\n";
  Parsed parsed;
  if (!parseArgs(args, {"-o", "--vertices"}, parsed) || parsed.positional.size() != 1 || !parsed.option("-o")) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  std::vector<std::string> names = standee::authoring::shapePairNames();
  for (const std::string& n : standee::authoring::animalPairNames()) names.push_back(n);
  const std::string& name = parsed.positional[0];
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    std::fprintf(stderr, "standee-cli: unknown shape pair '%s' (known: %s)\n%s", name.c_str(), known.c_str(), kUsage);
    return 2;
  }
  int vertices = 5000;
  if (const auto* v = parsed.option("--vertices"); v && !parsePositiveInt(*v, vertices)) {
    std::fprintf(stderr, "standee-cli: --vertices needs a positive integer\n");
    return 2;
  }
  const standee::authoring::ShapePair pair = standee::authoring::makeShapePair(name, vertices);
  const std::filesystem::path folder = *parsed.option("-o");
  if (!createOutputFolder(folder)) return 1;
  const standee::TriMesh2 b{pair.b, pair.a.triangles};
  for (const auto& [file, mesh] : {std::pair{"a.obj", &pair.a}, std::pair{"b.obj", &b}}) {
    const std::string comment = "standee-cli shape-pair " + name + ": " + pair.description;
    if (auto written = standee::authoring::writeFileAtomic(folder / file, standee::authoring::objText(*mesh, comment));
        !written) {
      printDiagnostic("", written.error());
      return 1;
    }
  }
  std::printf("%s: %d vertices, %d triangles -> %s/a.obj, b.obj\n", name.c_str(), pair.a.vertexCount(),
              pair.a.triangleCount(), folder.c_str());
  return 0;
}

// "1 atlas page (1024x1011)": the pages of a package just written, from their PNG headers.
std::string atlasSummary(const std::string& package) {
  auto entries = standee::decodePackage(package, "");
  if (!entries) return "no atlas";
  std::vector<std::string> sizes;
  for (const standee::PackageEntry& e : *entries) {
    if (e.name.rfind("atlas/", 0) != 0 || e.name == standee::kPackageAtlasTable) continue;
    auto size =
        standee::probePng(std::span(reinterpret_cast<const std::uint8_t*>(e.bytes.data()), e.bytes.size()), e.name);
    if (size) sizes.push_back(std::to_string(size->width) + "x" + std::to_string(size->height));
  }
  std::string text = std::to_string(sizes.size()) + (sizes.size() == 1 ? " atlas page (" : " atlas pages (");
  for (std::size_t i = 0; i < sizes.size(); ++i) text += (i ? ", " : "") + sizes[i];
  return text + ")";
}

int runExport(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"-o"}, parsed) || parsed.positional.size() != 1 || !parsed.option("-o")) {
    std::fprintf(stderr, "usage: standee-cli export PROJECT.json -o PACKAGE.stdpkg\n");
    return 2;
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  if (isInput(*parsed.option("-o"), {projectPath})) return 1;
  // Build first (only what changed is rebuilt), so the package is never stale.
  auto loaded = standee::authoring::openProject(projectPath);
  if (!loaded) {
    printDiagnostic("", loaded.error());
    return 1;
  }
  const auto build = standee::authoring::buildProject(loaded->project, projectPath, {});
  for (const auto& error : build.errors) printDiagnostic("", error);
  if (!build.errors.empty()) return 1;
  auto package = standee::authoring::exportPackage(projectPath);
  if (!package) {
    printDiagnostic("", package.error());
    return 1;
  }
  if (auto written = standee::authoring::writeFileAtomic(*parsed.option("-o"), *package); !written) {
    printDiagnostic("", written.error());
    return 1;
  }
  std::printf("%s: %zu bytes, %zu parts, %s, %zu transitions (%d rebuilt)\n", parsed.option("-o")->c_str(),
              package->size(), loaded->project.parts.size(), atlasSummary(*package).c_str(), build.transitions.size(),
              build.rebuilt);
  return 0;
}

int runRender(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args,
                 {"-o", "--azimuth", "--elevation", "--size", "--method", "--fov", "--distance", "--clip", "--time"},
                 parsed, {"--ortho", "--no-parallax", "--no-ground"}) ||
      parsed.positional.size() != 1 || !parsed.option("-o") || !parsed.option("--azimuth")) {
    std::fprintf(
        stderr,
        "usage: standee-cli render PROJECT.json|PACKAGE --azimuth DEG [--elevation DEG] [--ortho] [--size WxH] "
        "[--fov DEG] [--distance M] [--no-ground] [--method bdh|snap] [--no-parallax] [--clip NAME [--time S]] "
        "-o OUT.png\n");
    return 2;
  }
  const bool ortho = parsed.flag("--ortho");
  double azimuth = 0, elevation = 0, fov = 30, distance = 0;
  try {
    azimuth = std::stod(*parsed.option("--azimuth"));
    if (const auto* e = parsed.option("--elevation")) elevation = std::stod(*e);
    if (const auto* f = parsed.option("--fov")) fov = std::stod(*f);
    if (const auto* d = parsed.option("--distance")) distance = std::stod(*d);
  } catch (...) {
    std::fprintf(stderr, "standee-cli render: --azimuth, --elevation, --fov and --distance need numbers\n");
    return 2;
  }
  if (ortho &&
      (elevation != 0 || parsed.option("--fov") || parsed.option("--distance") || parsed.flag("--no-ground"))) {
    std::fprintf(stderr,
                 "standee-cli render: --ortho is the elevation-0 orthographic view of the canvas (no camera, no "
                 "ground)\n");
    return 2;
  }
  if (!(elevation > -89 && elevation < 89) || !(fov >= 5 && fov <= 120) || distance < 0) {
    std::fprintf(stderr,
                 "standee-cli render: --elevation must be in (-89, 89), --fov in [5, 120] degrees, --distance > 0\n");
    return 2;
  }
  standee::RigOptions rig;
  rig.parallax = !parsed.flag("--no-parallax");
  if (const auto* m = parsed.option("--method")) {
    if (*m != "bdh" && *m != "snap") {
      std::fprintf(stderr, "standee-cli render: --method is bdh or snap\n");
      return 2;
    }
    rig.snap = *m == "snap";
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  if (isInput(*parsed.option("-o"), {projectPath})) return 1;
  auto asset = standee::loadCharacter(projectPath);
  if (!asset) {
    printDiagnostic("", asset.error());
    return 1;
  }
  if (!clipOptions(parsed, asset->project, rig)) return 2;
  int width = ortho ? asset->project.canvasWidth : 512, height = ortho ? asset->project.canvasHeight : 512;
  if (const auto* size = parsed.option("--size")) {
    if (std::sscanf(size->c_str(), "%dx%d", &width, &height) != 2 || width < 1 || height < 1 ||
        width > standee::limits::kMaxCanvasSide || height > standee::limits::kMaxCanvasSide) {
      std::fprintf(stderr, "standee-cli render: --size needs WxH\n");
      return 2;
    }
  }
  standee::Image picture;
  if (ortho) {
    standee::CharacterInstance instance(*asset);
    const auto& frame = instance.evaluate({azimuth, 0.0}, rig);
    // Canvas scaled to fit the output, centred.
    const double scale = std::min(static_cast<double>(width) / asset->project.canvasWidth,
                                  static_cast<double>(height) / asset->project.canvasHeight);
    standee::RasterCanvas canvas(width, height);
    standee::rasterizeCharacter(
        frame, canvas, scale,
        {(width - scale * asset->project.canvasWidth) / 2, (height - scale * asset->project.canvasHeight) / 2});
    picture = canvas.toImage();
  } else {
#if STANDEE_CLI_HAS_GL
    standee::render::OffscreenShot shot;
    shot.camera = standee::render::framingCamera(asset->project, azimuth, elevation, fov);
    if (distance > 0) shot.camera.distance = distance;
    shot.width = width;
    shot.height = height;
    shot.ground = !parsed.flag("--no-ground");
    shot.rig = rig;
    auto rendered = standee::render::renderCharacterShot(*asset, shot);
    if (!rendered) {
      printDiagnostic("", rendered.error());
      return 1;
    }
    picture = std::move(*rendered);
#else
    std::fprintf(stderr,
                 "standee-cli render: this build has no OpenGL renderer (STANDEE_BUILD_GUI=OFF); use --ortho\n");
    return 2;
#endif
  }
  if (auto written = standee::authoring::writeFileAtomic(*parsed.option("-o"), standee::encodePng(picture)); !written) {
    printDiagnostic("", written.error());
    return 1;
  }
  std::printf("%s: azimuth %.2f deg, elevation %.2f deg, %s\n", parsed.option("-o")->c_str(), azimuth, elevation,
              ortho ? "orthographic (CPU)" : "perspective (OpenGL)");
  return 0;
}

int runQuality(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"-o", "--step", "--threads"}, parsed) || parsed.positional.size() != 1 ||
      !parsed.option("-o")) {
    std::fprintf(stderr, "usage: standee-cli quality MANNEQUIN.json -o REPORT.md [--step DEG] [--threads N]\n");
    return 2;
  }
  standee::authoring::QualityParams params;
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
  auto report = standee::authoring::measureQuality(projectPath, params);
  if (!report) {
    printDiagnostic("", report.error());
    return 1;
  }
  auto written = standee::authoring::writeQualityReport(*report, *parsed.option("-o"), params);
  if (!written) {
    printDiagnostic("", written.error());
    return 1;
  }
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
    for (std::size_t e = 0; e < c.elevationMeanIoU.size(); ++e) {
      std::printf(" %g: %.4f", report->elevations[e], c.elevationMeanIoU[e]);
    }
    std::printf("\n");
  }
  std::printf("%.0f s (truth renders %.0f s)\n", report->milliseconds / 1000.0, report->truthMilliseconds / 1000.0);
  return 0;
}

int runRealArt(const Args& args) {
  Parsed parsed;
  const char* usage = "usage: standee-cli real-art PROJECT.json... [--truth STEM=DIR]... -o PAGE.md\n";
  if (!parseArgs(args, {"-o", "--truth"}, parsed) || parsed.positional.empty() || !parsed.option("-o")) {
    std::fputs(usage, stderr);
    return 2;
  }
  std::vector<standee::authoring::RealArtCharacter> characters;
  std::vector<std::filesystem::path> inputs;
  for (const std::string& project : parsed.positional) {
    characters.push_back({project, {}});
    inputs.emplace_back(project);
  }
  for (const auto& [key, value] : parsed.options) {
    if (key != "--truth") continue;
    const auto equals = value.find('=');
    auto named = characters.end();
    if (equals != std::string::npos) {
      named = std::find_if(characters.begin(), characters.end(),
                           [&](const auto& c) { return c.project.stem().string() == value.substr(0, equals); });
    }
    if (named == characters.end()) {
      std::fprintf(stderr,
                   "standee-cli real-art: --truth %s: needs STEM=DIR, STEM a project's file name without .json\n",
                   value.c_str());
      return 2;
    }
    named->truth = value.substr(equals + 1);
  }
  if (isInput(*parsed.option("-o"), inputs)) return 1;
  const standee::authoring::RealArtParams params;
  auto report = standee::authoring::measureRealArt(characters, params);
  if (!report) {
    printDiagnostic("", report.error());
    return 1;
  }
  if (auto written = standee::authoring::writeRealArtPage(*report, *parsed.option("-o"), params); !written) {
    printDiagnostic("", written.error());
    return 1;
  }
  for (const auto& c : report->characters) {
    double worst = -1;
    for (double g : c.ghosting[0]) worst = std::max(worst, g);
    std::printf("%-16s %d of %d transitions morph; mid-turn ghosting as built max %.3f", c.name.c_str(), c.morphs,
                c.presentTransitions, worst);
    const auto whole = std::find(c.truthRows.begin(), c.truthRows.end(), "whole");
    if (whole != c.truthRows.end()) {
      const auto row = static_cast<std::size_t>(whole - c.truthRows.begin());
      for (std::size_t m = 0; m < c.iou.size(); ++m) {
        double sum = 0;
        int n = 0;
        for (double v : c.iou[m][row]) {
          if (v >= 0) sum += v, ++n;
        }
        std::printf("; whole IoU %s %.3f", standee::authoring::kRealArtMethods[m].c_str(), n ? sum / n : 0.0);
      }
    }
    std::printf("\n");
  }
  std::printf("%s written (%.1f s)\n", parsed.option("-o")->c_str(), report->milliseconds / 1000.0);
  return 0;
}

int runTransitionStrip(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"-o", "--part", "--from", "--frames", "--scale"}, parsed, {"--wire"}) ||
      parsed.positional.size() != 1 || !parsed.option("-o") || !parsed.option("--part") || !parsed.option("--from")) {
    std::fprintf(stderr,
                 "usage: standee-cli transition-strip PROJECT.json --part NAME --from VIEW [--frames N] [--scale S] "
                 "[--wire] -o OUT.png\n");
    return 2;
  }
  int frames = 9, scale = 2;
  if (const auto* f = parsed.option("--frames"); f && (!parsePositiveInt(*f, frames) || frames < 2)) {
    std::fprintf(stderr, "standee-cli: --frames needs an integer >= 2\n");
    return 2;
  }
  if (const auto* f = parsed.option("--scale"); f && !parsePositiveInt(*f, scale)) {
    std::fprintf(stderr, "standee-cli: --scale needs a positive integer\n");
    return 2;
  }
  const auto from = standee::viewFromName(*parsed.option("--from"));
  if (!from) {
    std::fprintf(stderr, "standee-cli: unknown view '%s'\n", parsed.option("--from")->c_str());
    return 2;
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  if (isInput(*parsed.option("-o"), {projectPath})) return 1;
  auto loaded = standee::authoring::openProject(projectPath);
  if (!loaded) {
    printDiagnostic("", loaded.error());
    return 1;
  }
  const standee::Project& project = loaded->project;
  int part = -1;
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    if (project.parts[p].name == *parsed.option("--part")) part = static_cast<int>(p);
  }
  if (part < 0) {
    std::fprintf(stderr, "standee-cli: %s has no part '%s'\n", projectPath.c_str(), parsed.option("--part")->c_str());
    return 1;
  }
  const auto build = standee::authoring::buildProject(project, projectPath, {});
  const standee::authoring::BuiltTransition* found = nullptr;
  for (const auto& t : build.transitions) {
    if (t.part == part && t.from == *from) found = &t;
  }
  if (!found) {
    for (const auto& e : build.errors) printDiagnostic("", e);
    return 1;
  }
  std::vector<standee::Error> errors;
  const auto drawings = standee::authoring::loadDrawings(project, projectPath, errors);
  const auto& sourceImage = drawings[standee::partViewSlot(part, found->from)];
  const auto& targetImage = drawings[standee::partViewSlot(part, found->to)];
  // The region both drawings cover on the canvas, padded.
  const standee::TransitionData& data = found->data;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto extend = [&](standee::Vec2 p, int w, int h) {
    if (w <= 0) return;
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x + w);
    y1 = std::max(y1, p.y + h);
  };
  extend(data.sourcePlacement, data.sourceWidth, data.sourceHeight);
  extend(data.targetPlacement, data.targetWidth, data.targetHeight);
  if (x1 <= x0) {
    std::fprintf(stderr, "standee-cli: the part is absent in both views\n");
    return 1;
  }
  const int pad = 8;
  const int cellW = static_cast<int>((x1 - x0) * scale) + 2 * pad,
            cellH = static_cast<int>((y1 - y0) * scale) + 2 * pad;
  standee::RasterCanvas canvas(cellW * frames, cellH);
  for (std::size_t i = 0; i < canvas.rgba.size(); i += 4) {  // light grey paper
    for (int k = 0; k < 3; ++k) canvas.rgba[i + static_cast<std::size_t>(k)] = 0.92f;
    canvas.rgba[i + 3] = 1.f;
  }
  standee::TransitionEvaluator evaluator(data);
  standee::TransitionFrame frame = evaluator.makeFrame();
  const bool wire = parsed.flag("--wire");
  for (int f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / (frames - 1);
    evaluator.evaluate(t, frame);
    const standee::Vec2 offset{f * cellW + pad - x0 * scale, pad - y0 * scale};
    standee::rasterizeFrame(frame, sourceImage ? &*sourceImage : nullptr, targetImage ? &*targetImage : nullptr, canvas,
                            scale, offset);
    if (!wire) continue;
    for (const auto& layer : frame.layers) {
      if (!layer.visible()) continue;
      const float colour[3] = {layer.kind == standee::LayerKind::Morph ? 0.1f : 0.9f, 0.3f,
                               layer.kind == standee::LayerKind::TargetMargin ? 0.9f : 0.2f};
      for (int i = layer.firstIndex; i + 2 < layer.firstIndex + layer.indexCount; i += 3) {
        for (int k = 0; k < 3; ++k) {
          const auto& a = frame.vertices[frame.indices[static_cast<std::size_t>(i + k)]];
          const auto& b = frame.vertices[frame.indices[static_cast<std::size_t>(i + (k + 1) % 3)]];
          const double ax = a.x * scale + offset.x, ay = a.y * scale + offset.y;
          const double bx = b.x * scale + offset.x, by = b.y * scale + offset.y;
          const int n = static_cast<int>(std::ceil(std::max(std::abs(bx - ax), std::abs(by - ay)))) + 1;
          for (int s = 0; s <= n; ++s) {
            const int x = static_cast<int>(ax + (bx - ax) * s / n), y = static_cast<int>(ay + (by - ay) * s / n);
            if (x < 0 || y < 0 || x >= canvas.width || y >= canvas.height) continue;
            float* px = canvas.rgba.data() + (static_cast<std::size_t>(y) * canvas.width + x) * 4;
            for (int c = 0; c < 3; ++c) px[c] = colour[c];
            px[3] = 1.f;
          }
        }
      }
    }
  }
  if (auto written = standee::authoring::writeFileAtomic(*parsed.option("-o"), standee::encodePng(canvas.toImage()));
      !written) {
    printDiagnostic("", written.error());
    return 1;
  }
  std::printf("%s: %s %s -> %s, %s%s%s\n", parsed.option("-o")->c_str(),
              project.parts[static_cast<std::size_t>(part)].name.c_str(),
              std::string(standee::viewName(found->from)).c_str(), std::string(standee::viewName(found->to)).c_str(),
              std::string(standee::transitionKindName(data.kind)).c_str(), data.reason.empty() ? "" : ": ",
              data.reason.c_str());
  return 0;
}

int runProposeJoints(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {}, parsed) || parsed.positional.size() != 1) {
    std::fprintf(stderr, "usage: standee-cli propose-joints PROJECT.json\n");
    return 2;
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  auto loaded = standee::authoring::openProject(projectPath);
  if (!loaded) {
    printDiagnostic("", loaded.error());
    return 1;
  }
  auto proposed = standee::authoring::proposeMissingJointMasks(loaded->project, projectPath);
  if (!proposed) {
    printDiagnostic("", proposed.error());
    return 1;
  }
  if (*proposed > 0) {
    if (auto saved = standee::authoring::saveProject(projectPath, loaded->project); !saved) {
      printDiagnostic("", saved.error());
      return 1;
    }
  }
  std::printf("%d joint masks proposed in %s\n", *proposed, projectPath.c_str());
  return 0;
}

int runLambda(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"--zero-part"}, parsed, {"--ranked", "--dry-run"}) || parsed.positional.size() != 1) {
    std::fprintf(stderr, "usage: standee-cli lambda PROJECT.json [--zero-part PART] [--ranked] [--dry-run]\n");
    return 2;
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  auto loaded = standee::authoring::openProject(projectPath);
  if (!loaded) {
    printDiagnostic("", loaded.error());
    return 1;
  }
  standee::Project& project = loaded->project;
  std::vector<standee::Error> errors;
  const auto drawings = standee::authoring::loadDrawings(project, projectPath, errors);
  for (const auto& e : errors) printDiagnostic("error", e);
  if (!errors.empty()) return 1;
  standee::authoring::AutoLambdaParams params;
  params.zeroPart = parsed.option("--zero-part") ? *parsed.option("--zero-part") : project.lambdaZeroPart;
  params.ranked = parsed.flag("--ranked");
  const auto automatic = standee::authoring::computeAutoLambda(project, drawings, params);
  for (const auto& w : automatic.warnings) printDiagnostic("warning", w);
  std::printf("%-16s", "part");
  for (standee::View view : standee::kAllViews) std::printf(" %11s", std::string(standee::viewName(view)).c_str());
  std::printf("\n");
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    std::printf("%-16s", project.parts[p].name.c_str());
    for (standee::View view : standee::kAllViews) {
      const standee::PartView& pv = project.parts[p].view(view);
      const double value = automatic.lambda[p][static_cast<std::size_t>(standee::viewIndex(view))];
      if (pv.absent)
        std::printf(" %11s", "-");
      else if (pv.lambdaOverride)
        std::printf(" %6.2f(%4.2f)", pv.lambda, value);
      else
        std::printf(" %11.2f", value);
    }
    std::printf("\n");
  }
  if (parsed.flag("--dry-run")) return 0;
  if (parsed.option("--zero-part") && project.findPart(*parsed.option("--zero-part")))
    project.lambdaZeroPart = *parsed.option("--zero-part");
  const int changed = standee::authoring::applyAutoLambda(project, automatic);
  if (changed > 0) {
    if (auto saved = standee::authoring::saveProject(projectPath, project); !saved) {
      printDiagnostic("", saved.error());
      return 1;
    }
  }
  std::printf("%d values changed in %s (overridden values kept, shown as set(automatic))\n", changed,
              projectPath.c_str());
  return 0;
}

// [SECTION] bench ---------------------------------------------------------------------------------

using BenchClock = std::chrono::steady_clock;

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Timing of one measured loop: per repetition, milliseconds per frame.
struct BenchSeries {
  std::vector<double> msPerFrame;
  [[nodiscard]] double medianMs() const { return median(msPerFrame); }
  [[nodiscard]] double minMs() const { return *std::min_element(msPerFrame.begin(), msPerFrame.end()); }
  [[nodiscard]] double maxMs() const { return *std::max_element(msPerFrame.begin(), msPerFrame.end()); }
  [[nodiscard]] nlohmann::ordered_json json() const {
    return {{"medianMs", medianMs()}, {"minMs", minMs()}, {"maxMs", maxMs()}, {"repetitionsMs", msPerFrame}};
  }
};

// Counts allocations over the measured loops (after warm-up) and the frames they evaluated.
struct AllocationTally {
  long long allocations = 0;
  long long frames = 0;
  [[nodiscard]] double perFrame() const { return frames ? static_cast<double>(allocations) / frames : 0; }
};

// The azimuths of one orbit: `frames` poses around the character, shifted per repetition so that
// repetitions do not repeat the same poses; a gentle elevation change on the way.
standee::ViewAngles orbitPose(int frame, int frames, int repetition) {
  const double azimuth = 360.0 * frame / frames + 0.37 * repetition;
  return {azimuth, 3.0 * std::sin(azimuth * std::numbers::pi / 180.0)};
}

// A pose inside a transition zone of every part (all parts morphing): the expensive case.
standee::ViewAngles zonePose(const standee::Project& project, int frame, int frames, int repetition) {
  const double u = std::fmod((frame + 0.5) / frames * 7.0 + 0.13 * repetition, 1.0);  // spread over each zone
  return {standee::zoneAzimuth(standee::viewAt(frame), standee::narrowestZoneHalfWidthDeg(project), u), 0.0};
}

// Average vertices evaluated per frame over an orbit (what the cost should be linear in).
double verticesPerFrame(standee::CharacterInstance& instance, int frames) {
  double total = 0;
  for (int f = 0; f < frames; ++f) {
    for (const auto& part : instance.evaluate(orbitPose(f, frames, 0)).parts) total += part.frame->vertices.size();
  }
  return total / frames;
}

template <class Pose>
BenchSeries timeFrames(standee::CharacterInstance& instance, int repetitions, int frames, Pose pose,
                       AllocationTally& tally, const standee::RigOptions& baseOptions = {},
                       double clipSecondsPerFrame = 0) {
  // With a clip: frame f of repetition r plays it at (f + r * frames) * clipSecondsPerFrame.
  standee::RigOptions options = baseOptions;
  auto at = [&](int f, int r) -> const standee::RigOptions& {
    options.clipTime = (f + static_cast<double>(r) * frames) * clipSecondsPerFrame;
    return options;
  };
  for (int f = 0; f < frames; ++f) instance.evaluate(pose(f, 0), at(f, 0));  // warm-up: caches, every transition
  BenchSeries series;
  series.msPerFrame.reserve(static_cast<std::size_t>(repetitions));
  for (int r = 0; r < repetitions; ++r) {
    const long long before = standee::cli::allocationCount();
    const auto start = BenchClock::now();
    for (int f = 0; f < frames; ++f) {
      const auto& frame = instance.evaluate(pose(f, r), at(f, r));
      asm volatile("" : : "g"(&frame) : "memory");  // keep the result
    }
    const double ms = std::chrono::duration<double, std::milli>(BenchClock::now() - start).count();
    tally.allocations += standee::cli::allocationCount() - before;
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

std::filesystem::path defaultBenchProject() {
  const std::filesystem::path local = "projects/mannequin/mannequin.json";
  std::error_code ec;
  if (std::filesystem::exists(local, ec)) return local;
  return std::filesystem::path(STANDEE_SOURCE_DIR) / local;
}

int runBench(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"--repetitions", "--frames", "--densities", "--crowd", "--json"}, parsed) ||
      parsed.positional.size() > 1) {
    std::fprintf(stderr,
                 "usage: standee-cli bench [PROJECT.json|PACKAGE] [--repetitions N] [--frames N] [--crowd N] "
                 "[--densities PX,PX,..|none] [--json OUT.json]\n");
    return 2;
  }
  int repetitions = 5, frames = 720, crowd = 100;
  if ((parsed.option("--repetitions") && !parsePositiveInt(*parsed.option("--repetitions"), repetitions)) ||
      (parsed.option("--frames") && !parsePositiveInt(*parsed.option("--frames"), frames)) ||
      (parsed.option("--crowd") && !parsePositiveInt(*parsed.option("--crowd"), crowd))) {
    std::fprintf(stderr, "standee-cli bench: --repetitions, --frames and --crowd need positive integers\n");
    return 2;
  }
  std::vector<double> densities = {16, 12, 8, 6, 4};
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
  if (!standee::cli::allocationCounterWorks()) {
    std::fprintf(stderr, "standee-cli bench: the allocation counter misses allocations; refusing to report\n");
    return 1;
  }
  auto asset = standee::loadCharacter(input);
  if (!asset) {
    printDiagnostic("", asset.error());
    return 1;
  }
  const standee::Project& project = asset->project;
  int morphs = 0;
  for (const auto& t : asset->transitions) morphs += t.kind == standee::TransitionKind::Morph;
  nlohmann::ordered_json report;
  report["input"] = input.generic_string();
  report["parts"] = project.parts.size();
  report["transitions"] = asset->transitions.size();
  report["morphs"] = morphs;
  report["repetitions"] = repetitions;
  report["framesPerRepetition"] = frames;
  report["threads"] = 1;
  report["allocationCounter"] = standee::cli::countsMalloc() ? "operator new and malloc" : "operator new";
  AllocationTally tally;

  standee::CharacterInstance instance(*asset);
  const double vertices = verticesPerFrame(instance, frames);
  const BenchSeries orbit = timeFrames(
      instance, repetitions, frames, [&](int f, int r) { return orbitPose(f, frames, r); }, tally);
  const BenchSeries zones = timeFrames(
      instance, repetitions, frames, [&](int f, int r) { return zonePose(project, f, frames, r); }, tally);
  // The same orbit with each clip playing (60 frames a second of clip time): the posed evaluation.
  struct ClipSeries {
    std::string name;
    BenchSeries orbit, zones;
  };
  std::vector<ClipSeries> clipSeries;
  for (std::size_t c = 0; c < project.clips.size(); ++c) {
    standee::RigOptions playing;
    playing.clip = static_cast<int>(c);
    ClipSeries series{project.clips[c].name, {}, {}};
    series.orbit = timeFrames(
        instance, repetitions, frames, [&](int f, int r) { return orbitPose(f, frames, r); }, tally, playing, 1.0 / 60);
    series.zones = timeFrames(
        instance, repetitions, frames, [&](int f, int r) { return zonePose(project, f, frames, r); }, tally, playing,
        1.0 / 60);
    clipSeries.push_back(std::move(series));
  }
  // And without a clip again, right after: the baseline under the same conditions (a machine's
  // load and clock drift between series; compare the clip figures with this one).
  BenchSeries orbitAfter;
  if (!clipSeries.empty()) {
    orbitAfter = timeFrames(
        instance, repetitions, frames, [&](int f, int r) { return orbitPose(f, frames, r); }, tally);
  }

  // Many characters sharing the asset, each with its own instance and pose.
  const double heapBefore = heapBytesInUse();
  std::vector<std::unique_ptr<standee::CharacterInstance>> many;
  for (int i = 0; i < crowd; ++i) many.push_back(std::make_unique<standee::CharacterInstance>(*asset));
  const double heapPerInstance = (heapBytesInUse() - heapBefore) / crowd;
  const int crowdFrames = std::max(1, frames / 20);
  auto crowdFrame = [&](int f, int r) {
    for (int i = 0; i < crowd; ++i) {
      standee::ViewAngles pose = orbitPose(f, crowdFrames, r);
      pose.azimuthDeg += 360.0 * i / crowd;
      const auto& frame = many[static_cast<std::size_t>(i)]->evaluate(pose);
      asm volatile("" : : "g"(&frame) : "memory");
    }
  };
  for (int f = 0; f < crowdFrames; ++f) crowdFrame(f, 0);
  BenchSeries crowdSeries;
  for (int r = 0; r < repetitions; ++r) {
    const long long before = standee::cli::allocationCount();
    const auto start = BenchClock::now();
    for (int f = 0; f < crowdFrames; ++f) crowdFrame(f, r);
    const double ms = std::chrono::duration<double, std::milli>(BenchClock::now() - start).count();
    tally.allocations += standee::cli::allocationCount() - before;
    tally.frames += static_cast<long long>(crowdFrames) * crowd;
    crowdSeries.msPerFrame.push_back(ms / crowdFrames);
  }
  const std::size_t instanceBytes = many.empty() ? instance.bytes() : many.front()->bytes();
  many.clear();
  // Of which the draw data (one frame per part, sized for its largest transition); the rest is the
  // evaluation scratch shared by all transitions.
  std::size_t drawDataBytes = 0;
  for (const auto& part : instance.evaluate({0, 0}).parts) {
    drawDataBytes += part.frame->vertices.capacity() * sizeof(standee::TransitionVertex) +
                     part.frame->indices.capacity() * sizeof(std::uint32_t) +
                     part.frame->layers.capacity() * sizeof(standee::TransitionLayer);
  }

  std::printf("bench %s: %zu parts, %zu transitions (%d morphs), %.0f vertices per frame (orbit mean)\n",
              standee::displayPath(input).c_str(), project.parts.size(), asset->transitions.size(), morphs, vertices);
  std::printf("  frame, orbit of %d poses, 1 thread:   median %.4f ms (min %.4f, max %.4f over %d repetitions)\n",
              frames, orbit.medianMs(), orbit.minMs(), orbit.maxMs(), repetitions);
  std::printf("  frame, inside the zones, 1 thread:   median %.4f ms (min %.4f, max %.4f)\n", zones.medianMs(),
              zones.minMs(), zones.maxMs());
  if (!clipSeries.empty()) {
    std::printf("  frame, orbit, no clip, measured again: median %.4f ms (min %.4f, max %.4f)\n", orbitAfter.medianMs(),
                orbitAfter.minMs(), orbitAfter.maxMs());
  }
  for (const ClipSeries& c : clipSeries) {
    std::printf("  frame, orbit, clip '%s' playing:%*s median %.4f ms (min %.4f, max %.4f); in the zones %.4f ms\n",
                c.name.c_str(), static_cast<int>(std::max<std::size_t>(0, 6 - std::min<std::size_t>(6, c.name.size()))),
                "", c.orbit.medianMs(), c.orbit.minMs(), c.orbit.maxMs(), c.zones.medianMs());
  }
  std::printf("  %d characters, one asset, 1 thread:  median %.3f ms per frame (%.4f ms per character)\n", crowd,
              crowdSeries.medianMs(), crowdSeries.medianMs() / crowd);
  std::printf("  heap allocations per frame:          %g (%lld in %lld frames after warm-up; counting %s)\n",
              tally.perFrame(), tally.allocations, tally.frames,
              standee::cli::countsMalloc() ? "operator new and malloc" : "operator new only (sanitizer build)");
  std::printf(
      "  memory: asset %.2f MB of transitions + %.2f MB of precomputed models; per instance %.1f kB "
      "(draw data %.1f kB, scratch and the rest %.1f kB; measured heap %.1f kB)\n",
      asset->transitionBytes() / 1048576.0, asset->modelBytes() / 1048576.0, instanceBytes / 1024.0,
      drawDataBytes / 1024.0, (instanceBytes - drawDataBytes) / 1024.0, heapPerInstance / 1024.0);
  report["verticesPerFrame"] = vertices;
  report["frameOrbit"] = orbit.json();
  report["frameInZones"] = zones.json();
  report["clips"] = nlohmann::ordered_json::array();
  if (!clipSeries.empty()) report["frameOrbitNoClipAfterClips"] = orbitAfter.json();
  for (const ClipSeries& c : clipSeries) {
    report["clips"].push_back({{"clip", c.name}, {"frameOrbit", c.orbit.json()}, {"frameInZones", c.zones.json()}});
  }
  report["crowd"] = {{"characters", crowd}, {"frame", crowdSeries.json()}};
  report["allocationsPerFrame"] = tally.perFrame();
  report["allocations"] = tally.allocations;
  report["measuredFrames"] = tally.frames;
  report["memory"] = {{"assetTransitionBytes", asset->transitionBytes()},
                      {"assetModelBytes", asset->modelBytes()},
                      {"instanceBytes", instanceBytes},
                      {"instanceDrawDataBytes", drawDataBytes},
                      {"measuredHeapBytesPerInstance", heapPerInstance}};

  // Cost against vertex count: the project rebuilt at several mesh densities.
  report["density"] = nlohmann::ordered_json::array();
  if (!densities.empty() && input.extension() != ".json") {
    std::printf("  cost against vertices: needs a project (a package cannot be rebuilt); skipped\n");
  } else if (!densities.empty()) {
    auto loaded = standee::authoring::openProject(input);
    if (!loaded) {
      printDiagnostic("", loaded.error());
      return 1;
    }
    const auto scratch = std::filesystem::temp_directory_path() /
                         ("standee-bench-" + std::to_string(::getpid()) + "-" + std::to_string(std::random_device{}()));
    std::printf("  cost against vertices (rebuilt in %s):\n", scratch.generic_string().c_str());
    std::vector<double> xs, ys;
    for (double edge : densities) {
      const auto folder = scratch / std::to_string(static_cast<int>(edge * 10));
      auto file = standee::authoring::copyProject(loaded->project, input, folder);
      if (!file) {
        printDiagnostic("", file.error());
        continue;
      }
      standee::authoring::ProjectBuildParams params;
      params.mesh.maxEdgePx = edge;
      params.mesh.edgesAcross = 0;  // the same density on every part
      const auto start = BenchClock::now();
      const auto build = standee::authoring::buildProject(loaded->project, *file, params);
      const double buildS = std::chrono::duration<double>(BenchClock::now() - start).count();
      for (const auto& error : build.errors) printDiagnostic("", error);
      auto rebuilt = standee::loadBuiltCharacter(*file);
      if (!rebuilt) {
        printDiagnostic("", rebuilt.error());
        continue;
      }
      standee::CharacterInstance density(*rebuilt);
      const double v = verticesPerFrame(density, frames);
      AllocationTally ignored;
      const BenchSeries s = timeFrames(
          density, repetitions, frames, [&](int f, int r) { return orbitPose(f, frames, r); }, ignored);
      xs.push_back(v);
      ys.push_back(s.medianMs());
      std::printf("    max-edge %5.1f px: %7.0f vertices, median %.4f ms, %.1f ns per vertex (built in %.0f s)\n", edge,
                  v, s.medianMs(), 1e6 * s.medianMs() / v, buildS);
      report["density"].push_back(
          {{"maxEdgePx", edge}, {"verticesPerFrame", v}, {"frame", s.json()}, {"buildSeconds", buildS}});
    }
    std::error_code ec;
    std::filesystem::remove_all(scratch, ec);
    if (xs.size() >= 2) {
      // Least-squares line ms = a + b * vertices, and how much of the variation it explains.
      const double n = static_cast<double>(xs.size());
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (std::size_t i = 0; i < xs.size(); ++i) sx += xs[i], sy += ys[i], sxx += xs[i] * xs[i], sxy += xs[i] * ys[i];
      const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
      double ssRes = 0, ssTot = 0;
      for (std::size_t i = 0; i < xs.size(); ++i) {
        ssRes += (ys[i] - a - b * xs[i]) * (ys[i] - a - b * xs[i]);
        ssTot += (ys[i] - sy / n) * (ys[i] - sy / n);
      }
      const double r2 = ssTot > 0 ? 1 - ssRes / ssTot : 1;
      std::printf("    linear fit: %.4f ms + %.1f ns per vertex, R^2 %.4f\n", a, 1e6 * b, r2);
      report["linearFit"] = {{"interceptMs", a}, {"nsPerVertex", 1e6 * b}, {"r2", r2}};
    }
  }
  if (jsonPath) {
    if (auto written = standee::authoring::writeFileAtomic(*jsonPath, report.dump(2) + "\n"); !written) {
      printDiagnostic("", written.error());
      return 1;
    }
  }
  return 0;
}

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"validate", "validate PROJECT.json",
       "Checks a project file and every file it refers to. Prints one line per problem as\n"
       "\"FILE: where: what\" and exits 1 if there is any error, 0 otherwise. Warnings (unknown\n"
       "fields, empty joint masks) do not fail validation.",
       runValidate},
      {"import", "import SOURCE (-o NEW.json | --into PROJECT.json) [--names PATTERN] [--grid COLUMNS] [--dry-run]",
       "Imports a character's art (formats and naming: docs/import.md). SOURCE is one of:\n"
       "  DIR/<part>/<view>.png      full-canvas layers, optional <view>.joint-<neighbour>.png masks\n"
       "  SHEET.png or DIR/*.png     grid sprite sheets, one per part (rows = the 8 views, columns =\n"
       "                             frames; --grid COLUMNS, default square cells)\n"
       "  ATLAS.json                 TexturePacker / Aseprite atlas (frames array or object, trimmed\n"
       "                             and rotated frames); frame names say part and view\n"
       "  FILE.ora                   OpenRaster (Krita, GIMP, MyPaint): layer paths say part and view\n"
       "--names PATTERN maps names with {part} {view} {frame} {clip} {*} (default: tries \"{part}/{view}\",\n"
       "\"{part}/{view}/{clip}/{frame}\" and the usual separators); frames become drawing frames, and\n"
       "each {clip} a looping clip stepping through its frames at --fps (default 12).\n"
       "-o writes a new project (drawings trimmed into drawings/<part>/ beside it; missing views\n"
       "marked absent). --into updates an existing project's art and keeps its\n"
       "masks, pins, lambda, draw order and settings (masks and pins move with a drawing's trim).\n"
       "--dry-run prints what would be imported and writes nothing. Never overwrites an input.",
       runImport},
      {"mannequin", "mannequin -o DIR [--clips]",
       "Writes the procedural sample character: DIR/mannequin.json, its drawings and joint masks,\n"
       "and DIR/truth/ (true 3D renders every 22.5 degrees and true part depths). Deterministic:\n"
       "the same build writes byte-identical files. --clips: the animated test character (as\n"
       "mannequin-clips).",
       runMannequin},
      {"mannequin-clips", "mannequin-clips MANNEQUIN.json",
       "Turns a mannequin project into the animated test character (docs/animation.md): a closed-eye\n"
       "drawing for both eyes in every view that draws them (masks propagated from the open eye and\n"
       "marked proposed) and the clips idle (3 s: breathing, bob, blink by drawing swap) and walk\n"
       "(1 s: legs and arms swinging, body bob) in all eight views. Rewrites the project file.",
       runMannequinClips},
      {"mesh",
       "mesh IMAGE.png [--joint MASK.png] [--max-edge PX] [--edges-across N] [--min-angle DEG] [--outline "
       "outward|centred]\n"
       "      [--spill PX] -o OUT.obj [--report R.json]",
       "Meshes one drawing from its alpha: an outline around every pixel at least as opaque as the\n"
       "threshold (holes kept, specks under 4 px² dropped, simplified outward: it spills at most\n"
       "--spill px, default 0.75, past those pixels; --outline centred: the marching-squares outline\n"
       "through the edge pixels, simplified within 0.5 px), then a CGAL constrained Delaunay\n"
       "triangulation with Delaunay refinement (min angle, default 25; max edge in px, default 12, and\n"
       "in a small drawing at most the side of its opaque area over --edges-across, default 10, but not\n"
       "under 2 px; --edges-across 0: the max edge alone).\n"
       "--joint MASK.png (toward the next view) and --joint-previous MASK.png split the mesh into joint\n"
       "and margin regions along constrained seams. Writes OUT.obj (drawing pixels); prints and\n"
       "--report writes statistics (cover: share of the opaque pixels whose square the mesh covers;\n"
       "spill: share of the mesh's area over pixels that are not; the 5th-percentile min angle),\n"
       "issues, the region of every triangle and the margin coordinate of every vertex.\n"
       "--alpha-threshold N (default 128) sets what counts as opaque.",
       runMesh},
      {"build",
       "build PROJECT.json [--report R.json] [--strict] [--max-edge PX] [--edges-across N] [--min-angle DEG]\n"
       "      [--outline centred|outward] [--spill PX] [--threads N] [--no-cache]",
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
       "--max-edge, --edges-across and --min-angle set the meshes' density as for `mesh`.",
       runBuild},
      {"propose-joints", "propose-joints PROJECT.json",
       "Proposes a joint mask for every unpainted joint whose neighbouring view has a drawing: the\n"
       "automatic joint the build uses, the whole drawing (its pieces are matched to the\n"
       "neighbour's when it is built). Writes drawings/<part>/<view>.joint-<nb>.png and\n"
       "marks each as proposed in the project (\"proposedJointMasks\"), for the artist to accept or\n"
       "repaint; painted masks are never touched. Saves the project (with backups).",
       runProposeJoints},
      {"lambda", "lambda PROJECT.json [--zero-part PART] [--ranked] [--dry-run]",
       "Computes λ for every part and view from the drawings (product.md §2.1 step 5): depth toward\n"
       "the front from the horizontal positions in the left and right views, toward the right side\n"
       "from the front and rear views; each view gets the depth along its viewer's direction, in\n"
       "units of depthUnitPx (--ranked: the paper's consecutive integers), 0 at the character's axis\n"
       "or at --zero-part. Values marked lambdaOverride are kept; the draw order of each view is\n"
       "re-derived from λ except where drawOrderOverride is set. Prints the table; saves the\n"
       "project (with backups) unless --dry-run.",
       runLambda},
      {"interpolate",
       "interpolate A.obj B.obj --method bdh|bdh-eta|bdh-nu|arap|linear --steps N -o DIR [--report R.json]",
       "Interpolates between two triangle meshes with the same connectivity (OBJ 'v x y [z]' and 'f'\n"
       "lines; z is ignored). Writes N + 1 meshes DIR/step_0000.obj .. (t = 0, 1/N, .., 1) and, with\n"
       "--report, a JSON report: per step the flipped triangles, max k, max sigma1, min sigma2 and the\n"
       "milliseconds of the evaluation; for BDH also the keyframe bounds and the fit residual.\n"
       "Methods: bdh (metric variant, default), bdh-eta, bdh-nu, arap (Alexa 2000), linear.\n"
       "BDH's t = 0 and t = 1 are A and B exactly when its harmonic fits are close enough for the\n"
       "residual to be blended in safely (residual Jacobian <= half the inputs' min sigma2), else\n"
       "the certified fits.\n"
       "A keyframe whose harmonic fit is not locally injective is refused with its location.\n"
       "Never overwrites an input file.",
       runInterpolate},
      {"interpolate-table", "interpolate-table -o FILE.md [--vertices N] [--steps N]",
       "Regenerates the interpolation quality table (docs/interpolation.md): the generated test\n"
       "pairs (bent bar, snake, star with a twisted arm, stretched blob, and the animal look-alikes of\n"
       "the BDH examples: a thin-legged quadruped, an elephant with narrow gaps) under every method, with\n"
       "flipped triangles, max k, max sigma1 and min sigma2 against the inputs' envelope.",
       runInterpolateTable},
      {"shape-pair", "shape-pair NAME -o DIR [--vertices N]",
       "Writes one generated keyframe pair of the interpolation table as DIR/a.obj and DIR/b.obj\n"
       "(same connectivity), for `interpolate`: bent-bar, snake-curl, star-twist, blob-stretch, and\n"
       "the animal look-alikes of the BDH examples, quadruped and elephant-gaps (about N vertices).",
       runShapePair},
      {"export", "export PROJECT.json -o PACKAGE.stdpkg",
       "Builds the project if anything changed, then writes its character package: the project,\n"
       "its drawings and the built transitions in one file the runtime loads (from a path or from\n"
       "memory). Never overwrites an input.",
       runExport},
      {"render",
       "render PROJECT.json|PACKAGE --azimuth DEG [--elevation DEG] [--ortho] [--size WxH] [--fov DEG] [--distance M] "
       "[--no-ground] [--method bdh|snap] [--no-parallax] [--clip NAME [--time S]] -o OUT.png",
       "Renders the built character at an azimuth. By default as the scene shows it: OpenGL,\n"
       "perspective, the camera aimed at the middle of the canvas from --distance metres (default:\n"
       "the canvas fills 80 % of the height), on the ground, 512x512; needs a display (run under\n"
       "xvfb-run when headless). --ortho: elevation 0, orthographic, the canvas mapped 1:1 (scaled\n"
       "to --size) on the CPU rasterizer, transparent, so it compares pixel by pixel with the\n"
       "mannequin's truth renders. --method snap shows the nearest view only. --clip NAME plays\n"
       "that clip, posed at --time S seconds since it started (default 0).",
       runRender},
      {"bench",
       "bench [PROJECT.json|PACKAGE] [--repetitions N] [--frames N] [--crowd N] [--densities PX,..|none] [--json OUT]",
       "Measures the runtime on a built project or a package (default: the mannequin sample), one\n"
       "thread, and prints medians over --repetitions (default 5): the per-frame cost of the whole\n"
       "character over an orbit of --frames poses (default 720) and inside the transition zones\n"
       "(every part morphing), --crowd characters (default 100) sharing the asset, the heap\n"
       "allocations per frame after warm-up (counted by this program's own operator new and malloc,\n"
       "so the runtime's are included; must be 0), the memory of the asset and of one instance, and\n"
       "the cost against vertex count: the project rebuilt in a temporary folder at each --densities\n"
       "max-edge length (default 16,12,8,6,4 px; none skips it) with a least-squares line. A character\n"
       "with animation clips is also measured with each clip playing (orbit and zones, clip time at\n"
       "60 frames a second), beside the orbit without a clip measured again right after. --json\n"
       "writes every figure.",
       runBench},
      {"quality", "quality MANNEQUIN.json -o REPORT.md [--step DEG] [--threads N]",
       "Regenerates the quality report (docs/quality.md and its plots): the mannequin, built afresh in a\n"
       "scratch folder, at every --step degrees (default 1) against its true 3D render, per method\n"
       "(snap, cross-fade, linear, ARAP, BDH, each with and without parallax): silhouette IoU, colour\n"
       "error, smoothness; and the same mannequin with its joint masks deleted (the automatic path).",
       runQuality},
      {"real-art", "real-art PROJECT.json... [--truth STEM=DIR]... -o PAGE.md",
       "Writes the real-art page (docs/real_art.md; scripts/real_art_measure.sh --page runs it on the\n"
       "converted freedroidrpg characters) and its pictures beside it: per built character a turn\n"
       "strip every 5 degrees across two transition zones (as built, cross-fade, snap, all with\n"
       "parallax) and the mid-turn ghosting of real-art.md section 7 at the 8 zone centres. --truth\n"
       "STEM=DIR gives the project STEM.json held-out in-between drawings, DIR/<part>/<deg>.png and\n"
       "DIR/whole/<deg>.png at the zone centres (22.5, 67.5, ...), compared by silhouette IoU.",
       runRealArt},
      {"transition-strip",
       "transition-strip PROJECT.json --part NAME --from VIEW [--frames N] [--scale S] [--wire] -o OUT.png",
       "Builds the project (reusing its build folder) and draws one part's transition from VIEW to\n"
       "the next view as a strip of frames t = 0 .. 1 on the CPU rasterizer; --wire overlays the\n"
       "triangles (morph dark, disappearing margins orange, appearing margins violet).",
       runTransitionStrip},
  };
  return table;
}

void printUsage(std::FILE* to) {
  std::fprintf(to, "usage: standee-cli COMMAND [ARGS]   (standee-cli COMMAND --help for details)\n\ncommands:\n");
  for (const Command& c : commands())
    std::fprintf(to, "  standee-cli %.*s\n", static_cast<int>(c.usage.size()), c.usage.data());
}

}  // namespace

int main(int argc, char** argv) {
  Args args(argv + 1, argv + argc);
  if (args.empty()) {
    printUsage(stderr);
    return 2;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    printUsage(stdout);
    return 0;
  }
  for (const Command& c : commands()) {
    if (c.name != args[0]) continue;
    Args rest(args.begin() + 1, args.end());
    if (wantsHelp(rest)) {
      std::printf("usage: standee-cli %.*s\n\n%.*s\n", static_cast<int>(c.usage.size()), c.usage.data(),
                  static_cast<int>(c.help.size()), c.help.data());
      return 0;
    }
    return c.run(rest);
  }
  std::fprintf(stderr, "standee-cli: unknown command '%s'\n", argv[1]);
  printUsage(stderr);
  return 2;
}
