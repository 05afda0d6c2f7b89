// standee-cli validate.
#include <cstdio>

#include "cli.h"
#include "standee/authoring/document/project_files.h"

namespace standee::cli {
namespace {

int runValidate(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {}, parsed) || parsed.positional.size() != 1) {
    std::fprintf(stderr, "usage: standee-cli validate PROJECT.json [--json]\n");
    return 2;
  }
  const auto diagnostics = authoring::validateProjectFile(parsed.positional[0]);
  if (auto* json = jsonResult()) *json = {{"file", parsed.positional[0]}, {"ok", diagnostics.ok()}};
  for (const auto& w : diagnostics.warnings) printDiagnostic("warning: ", w);
  for (const auto& e : diagnostics.errors) printDiagnostic("", e);
  if (!diagnostics.ok()) {
    if (!jsonResult()) std::fprintf(stderr, "%zu error(s)\n", diagnostics.errors.size());
    return 1;
  }
  say("%s: ok\n", parsed.positional[0].c_str());
  return 0;
}

}  // namespace

Command validateCommand() {
  return {"validate", "validate PROJECT.json [--json]",
          "Checks a project file and every file it refers to. Prints one line per problem as\n"
          "\"FILE: where: what\" and exits 1 if there is any error, 0 otherwise. Warnings (unknown\n"
          "fields, empty joint masks) do not fail validation. --json prints the result as one JSON\n"
          "object (command, exitCode, file, ok, warnings and errors with file, where and what).",
          runValidate, true};
}

}  // namespace standee::cli
