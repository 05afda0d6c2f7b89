// standee-cli: the pipeline without a window (product.md §7). Each command is a file of this
// folder; this one lists them and dispatches.
#include <cstdio>

#include "cli.h"
#include "command_line.h"

namespace standee::cli {

Command validateCommand();
Command importCommand();
Command mannequinCommand();
Command mannequinClipsCommand();
Command meshCommand();
Command buildCommand();
Command proposeJointsCommand();
Command lambdaCommand();
Command interpolateCommand();
Command interpolateTableCommand();
Command shapePairCommand();
Command exportCommand();
Command renderCommand();
Command benchCommand();
Command qualityCommand();
Command realArtCommand();
Command transitionStripCommand();

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      validateCommand(),
      importCommand(),
      mannequinCommand(),
      mannequinClipsCommand(),
      meshCommand(),
      buildCommand(),
      proposeJointsCommand(),
      lambdaCommand(),
      interpolateCommand(),
      interpolateTableCommand(),
      shapePairCommand(),
      exportCommand(),
      renderCommand(),
      benchCommand(),
      qualityCommand(),
      realArtCommand(),
      transitionStripCommand(),
  };
  return table;
}

}  // namespace standee::cli

namespace {

void printUsage(std::FILE* to) {
  std::fprintf(to, "usage: standee-cli COMMAND [ARGS]   (standee-cli COMMAND --help for details)\n\ncommands:\n");
  for (const standee::cli::Command& c : standee::cli::commands())
    std::fprintf(to, "  standee-cli %.*s\n", static_cast<int>(c.usage.size()), c.usage.data());
}

}  // namespace

int main(int argc, char** argv) {
  const standee::cli::Args args(argv + 1, argv + argc);
  if (args.empty()) {
    printUsage(stderr);
    return 2;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    printUsage(stdout);
    return 0;
  }
  if (args[0] == "--version") {
    std::printf("%s\n", standee::app::versionLine("standee-cli").c_str());
    return 0;
  }
  for (const standee::cli::Command& c : standee::cli::commands()) {
    if (c.name != args[0]) continue;
    const standee::cli::Args rest(args.begin() + 1, args.end());
    if (standee::cli::wantsHelp(rest)) {
      std::printf("usage: standee-cli %.*s\n\n%.*s\n", static_cast<int>(c.usage.size()), c.usage.data(),
                  static_cast<int>(c.help.size()), c.help.data());
      return 0;
    }
    return standee::cli::runCommand(c, rest);
  }
  std::fprintf(stderr, "standee-cli: unknown command '%s'\n", argv[1]);
  printUsage(stderr);
  return 2;
}
