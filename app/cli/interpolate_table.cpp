// standee-cli interpolate-table.
#include <cstdio>
#include <string>

#include "cli.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/reports/interpolation_report.h"

namespace standee::cli {
namespace {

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
  const std::string markdown = authoring::interpolationTableMarkdown(vertices, steps, {});
  if (!orSay(authoring::writeFileAtomic(*parsed.option("-o"), markdown))) return 1;
  std::printf("wrote %s\n", parsed.option("-o")->c_str());
  return 0;
}

}  // namespace

Command interpolateTableCommand() {
  return {"interpolate-table", "interpolate-table -o FILE.md [--vertices N] [--steps N]",
          "Regenerates the interpolation quality table (docs/interpolation.md): the generated test\n"
          "pairs (bent bar, snake, star with a twisted arm, stretched blob, and the animal look-alikes of\n"
          "the BDH examples: a thin-legged quadruped, an elephant with narrow gaps) under every method, with\n"
          "flipped triangles, max k, max sigma1 and min sigma2 against the inputs' envelope.",
          runInterpolateTable};
}

}  // namespace standee::cli
