// standee-cli transition-strip.
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/authoring/reports/transition_strip.h"
#include "standee/runtime/image.h"

namespace standee::cli {
namespace {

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
  const auto from = viewFromName(*parsed.option("--from"));
  if (!from) {
    std::fprintf(stderr, "standee-cli: unknown view '%s'\n", parsed.option("--from")->c_str());
    return 2;
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  if (isInput(*parsed.option("-o"), {projectPath})) return 1;
  auto loaded = orSay(authoring::openProject(projectPath));
  if (!loaded) return 1;
  const Project& project = loaded->project;
  int part = -1;
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    if (project.parts[p].name == *parsed.option("--part")) part = static_cast<int>(p);
  }
  if (part < 0) {
    std::fprintf(stderr, "standee-cli: %s has no part '%s'\n", projectPath.c_str(), parsed.option("--part")->c_str());
    return 1;
  }
  authoring::TransitionStripParams params;
  params.frames = frames;
  params.scale = scale;
  params.wire = parsed.flag("--wire");
  const auto strip = orSay(authoring::drawTransitionStrip(project, projectPath, part, *from, params));
  if (!strip) return 1;
  if (!orSay(authoring::writeFileAtomic(*parsed.option("-o"), encodePng(strip->image)))) return 1;
  std::printf("%s: %s %s -> %s, %s%s%s\n", parsed.option("-o")->c_str(),
              project.parts[static_cast<std::size_t>(part)].name.c_str(), std::string(viewName(strip->from)).c_str(),
              std::string(viewName(strip->to)).c_str(), std::string(transitionKindName(strip->kind)).c_str(),
              strip->reason.empty() ? "" : ": ", strip->reason.c_str());
  return 0;
}

}  // namespace

Command transitionStripCommand() {
  return {"transition-strip",
          "transition-strip PROJECT.json --part NAME --from VIEW [--frames N] [--scale S] [--wire] -o OUT.png",
          "Builds the project (reusing its build folder) and draws one part's transition from VIEW to\n"
          "the next view as a strip of frames t = 0 .. 1 on the CPU rasterizer; --wire overlays the\n"
          "triangles (morph dark, disappearing margins orange, appearing margins violet).",
          runTransitionStrip};
}

}  // namespace standee::cli
