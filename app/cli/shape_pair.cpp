// standee-cli shape-pair.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/mesh/mesh_build.h"
#include "standee/authoring/reports/interpolation_report.h"

namespace standee::cli {
namespace {

int runShapePair(const Args& args) {
  constexpr const char* kUsage = "usage: standee-cli shape-pair NAME -o DIR [--vertices N]\n";
  Parsed parsed;
  if (!parseArgs(args, {"-o", "--vertices"}, parsed) || parsed.positional.size() != 1 || !parsed.option("-o")) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  std::vector<std::string> names = authoring::shapePairNames();
  for (const std::string& n : authoring::animalPairNames()) names.push_back(n);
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
  const authoring::ShapePair pair = authoring::makeShapePair(name, vertices);
  const std::filesystem::path folder = *parsed.option("-o");
  if (!createOutputFolder(folder)) return 1;
  const TriMesh2 b{pair.b, pair.a.triangles};
  for (const auto& [file, mesh] : {std::pair{"a.obj", &pair.a}, std::pair{"b.obj", &b}}) {
    const std::string comment = "standee-cli shape-pair " + name + ": " + pair.description;
    if (!orSay(authoring::writeFileAtomic(folder / file, authoring::objText(*mesh, comment)))) return 1;
  }
  std::printf("%s: %d vertices, %d triangles -> %s/a.obj, b.obj\n", name.c_str(), pair.a.vertexCount(),
              pair.a.triangleCount(), folder.c_str());
  return 0;
}

}  // namespace

Command shapePairCommand() {
  return {"shape-pair", "shape-pair NAME -o DIR [--vertices N]",
          "Writes one generated keyframe pair of the interpolation table as DIR/a.obj and DIR/b.obj\n"
          "(same connectivity), for `interpolate`: bent-bar, snake-curl, star-twist, blob-stretch, and\n"
          "the animal look-alikes of the BDH examples, quadruped and elephant-gaps (about N vertices).",
          runShapePair};
}

}  // namespace standee::cli
