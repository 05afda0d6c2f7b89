// standee-cli propose-joints.
#include <cstdio>
#include <filesystem>

#include "cli.h"
#include "standee/authoring/document/project_files.h"
#include "standee/authoring/mesh/mesh_build.h"

namespace standee::cli {
namespace {

int runProposeJoints(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {}, parsed) || parsed.positional.size() != 1) {
    std::fprintf(stderr, "usage: standee-cli propose-joints PROJECT.json\n");
    return 2;
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  auto loaded = orSay(authoring::openProject(projectPath));
  if (!loaded) return 1;
  auto proposed = orSay(authoring::proposeMissingJointMasks(loaded->project, projectPath));
  if (!proposed) return 1;
  if (*proposed > 0) {
    if (!orSay(authoring::saveProject(projectPath, loaded->project))) return 1;
  }
  std::printf("%d joint masks proposed in %s\n", *proposed, projectPath.c_str());
  return 0;
}

}  // namespace

Command proposeJointsCommand() {
  return {"propose-joints", "propose-joints PROJECT.json",
          "Proposes a joint mask for every unpainted joint whose neighbouring view has a drawing: the\n"
          "automatic joint the build uses, the whole drawing (its pieces are matched to the\n"
          "neighbour's when it is built). Writes drawings/<part>/<view>.joint-<nb>.png and\n"
          "marks each as proposed in the project (\"proposedJointMasks\"), for the artist to accept or\n"
          "repaint; painted masks are never touched. Saves the project (with backups).",
          runProposeJoints};
}

}  // namespace standee::cli
