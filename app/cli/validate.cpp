// standee-cli validate.
#include <cstdio>

#include "cli.h"
#include "standee/authoring/document/project_files.h"

namespace standee::cli {
namespace {

int runValidate(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {}, parsed) || parsed.positional.size() != 1) {
    std::fprintf(stderr, "usage: standee-cli validate PROJECT.json\n");
    return 2;
  }
  const auto diagnostics = authoring::validateProjectFile(parsed.positional[0]);
  for (const auto& w : diagnostics.warnings) printDiagnostic("warning: ", w);
  for (const auto& e : diagnostics.errors) printDiagnostic("", e);
  if (!diagnostics.ok()) {
    std::fprintf(stderr, "%zu error(s)\n", diagnostics.errors.size());
    return 1;
  }
  std::printf("%s: ok\n", parsed.positional[0].c_str());
  return 0;
}

}  // namespace

Command validateCommand() {
  return {"validate", "validate PROJECT.json",
          "Checks a project file and every file it refers to. Prints one line per problem as\n"
          "\"FILE: where: what\" and exits 1 if there is any error, 0 otherwise. Warnings (unknown\n"
          "fields, empty joint masks) do not fail validation.",
          runValidate};
}

}  // namespace standee::cli
