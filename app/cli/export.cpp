// standee-cli export.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "cli.h"
#include "standee/authoring/build/package_export.h"
#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/runtime/image.h"
#include "standee/runtime/package.h"

namespace standee::cli {
namespace {

// "1 atlas page (1024x1011)": the pages of a package just written, from their PNG headers.
std::string atlasSummary(const std::string& package) {
  auto entries = decodePackage(package, "");
  if (!entries) return "no atlas";
  std::vector<std::string> sizes;
  for (const PackageEntry& e : *entries) {
    if (e.name.rfind("atlas/", 0) != 0 || e.name == kPackageAtlasTable) continue;
    auto size = probePng(std::span(reinterpret_cast<const std::uint8_t*>(e.bytes.data()), e.bytes.size()), e.name);
    if (size) sizes.push_back(std::to_string(size->width) + "x" + std::to_string(size->height));
  }
  std::string text = std::to_string(sizes.size()) + (sizes.size() == 1 ? " atlas page (" : " atlas pages (");
  for (std::size_t i = 0; i < sizes.size(); ++i) text += (i ? ", " : "") + sizes[i];
  return text + ")";
}

int runExport(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"-o"}, parsed) || parsed.positional.size() != 1 || !parsed.option("-o")) {
    std::fprintf(stderr, "usage: standee-cli export PROJECT.json -o PACKAGE.stdpkg [--json]\n");
    return 2;
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  if (isInput(*parsed.option("-o"), {projectPath})) return 1;
  // Build first (only what changed is rebuilt), so the package is never stale.
  auto loaded = orSay(authoring::openProject(projectPath));
  if (!loaded) return 1;
  std::vector<authoring::BuildIssue> fallbacks;
  const auto build = buildAndReport(loaded->project, projectPath, {}, fallbacks);
  if (!build.errors.empty()) return 1;
  authoring::PackageExportReport report;
  auto package = orSay(authoring::exportPackage(projectPath, &report));
  if (!package) return 1;
  if (!orSay(authoring::writeFileAtomic(*parsed.option("-o"), *package))) return 1;
  if (auto* json = jsonResult()) {
    *json = {{"project", projectPath.string()},
             {"package", *parsed.option("-o")},
             {"bytes", package->size()},
             {"parts", loaded->project.parts.size()},
             {"atlas", atlasSummary(*package)},
             {"transitions", build.transitions.size()},
             {"crossFades", fallbacks.size()},
             {"rebuilt", build.rebuilt},
             {"exactTransitions", report.exactTransitions},
             {"maxPositionChangePx", report.maxPositionChange}};
  }
  say("%s: %zu bytes, %zu parts, %s, %zu transitions (%d rebuilt)\n", parsed.option("-o")->c_str(), package->size(),
      loaded->project.parts.size(), atlasSummary(*package).c_str(), build.transitions.size(), build.rebuilt);
  say("  transitions quantised: positions within %.4f px of the build's at every checked t", report.maxPositionChange);
  if (report.exactTransitions > 0)
    say("; %d kept exact (quantised they moved more than %.2f px)", report.exactTransitions,
        authoring::kMaxPackagePositionChange);
  say("\n");
  return 0;
}

}  // namespace

Command exportCommand() {
  return {"export", "export PROJECT.json -o PACKAGE.stdpkg [--json]",
          "Builds the project if anything changed (reporting as `build` does: progress, every warning\n"
          "and cross-fade, every error), then writes its character package: the project,\n"
          "its drawings and the built transitions in one file the runtime loads (from a path or from\n"
          "memory). Never overwrites an input. --json prints the result as one JSON object.",
          runExport, true};
}

}  // namespace standee::cli
