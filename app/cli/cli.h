// What every standee-cli command shares: the argument parser, the option readers and the one way
// a command reports a problem (a diagnostic naming the file) and loads or writes a file. Each
// command is one file of this folder that defines its Command (name, usage, help, run).
#pragma once

#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "standee/authoring/build/project_build.h"
#include "standee/authoring/mesh/alpha_mesh.h"
#include "standee/authoring/sample/mannequin.h"
#include "standee/runtime/character.h"
#include "standee/runtime/expected.h"

namespace standee::cli {

using Args = std::vector<std::string_view>;

struct Command {
  std::string_view name;
  std::string_view usage;  ///< After "standee-cli ", one line per form.
  std::string_view help;   ///< What --help prints below the usage.
  std::function<int(const Args&)> run;
  /// Takes --json: the result as one JSON object on stdout instead of the human lines (jsonResult).
  bool json = false;
};

/// With --json (main sets it up for the commands that take it): the object the command fills with
/// its result; main adds "command", "exitCode" and every diagnostic printed ("warnings",
/// "errors": file, where, what, message) and prints it. Null without --json.
nlohmann::ordered_json* jsonResult();
/// Runs `command` with --json handled: strips it from the arguments, collects, prints.
int runCommand(const Command& command, const Args& args);
/// A human line on stdout: printf, unless the result goes out as JSON.
[[gnu::format(printf, 1, 2)]] void say(const char* format, ...);

/// Every command, in the order of the usage text.
const std::vector<Command>& commands();

/// "KIND FILE: where: what" on stderr (kind "" for errors, "warning: " for warnings).
void printDiagnostic(const char* kind, const Error& error);
/// printDiagnostic of each, warnings first.
void printDiagnostics(const std::vector<Error>& warnings, const std::vector<Error>& errors = {});

/// Positional arguments, "-o X" style options and flags.
struct Parsed {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> options;
  std::vector<std::string> flags;
  [[nodiscard]] const std::string* option(std::string_view name) const;
  [[nodiscard]] bool flag(std::string_view name) const;
};
/// Splits `args`; false (with a message) on an unknown option or one without its value.
bool parseArgs(const Args& args, std::initializer_list<std::string_view> valueOptions, Parsed& out,
               std::initializer_list<std::string_view> flagOptions = {});
bool wantsHelp(const Args& args);

/// Reads a number option into `out` when present; false (with a message) when it is not a number
/// in [lo, hi].
bool numberOption(const Parsed& parsed, std::string_view name, double lo, double hi, double& out);
bool parsePositiveInt(const std::string& text, int& value);
/// --clip NAME [--time S]: the clip's index in `project` (-1 without --clip), or false (with a
/// message) for an unknown clip or a bad time.
bool clipOptions(const Parsed& parsed, const Project& project, RigOptions& rig);
/// --pose walking|reaching (the mannequin's figure); false (with a message) for another word.
bool poseOption(const Parsed& parsed, authoring::MannequinPose& pose);
/// --max-edge, --edges-across, --min-angle, --alpha-threshold.
bool meshParams(const Parsed& parsed, authoring::AlphaMeshParams& params);
/// --outline outward|centred, --spill PX.
bool meshOutlineParams(const Parsed& parsed, authoring::AlphaMeshParams& params);

/// Builds the project (only what changed), with a progress line on a terminal, and prints what an
/// artist must look at: every region or pin problem and every cross-fade (with its reason) as a
/// warning, every error. `fallbacks` receives the cross-fades' diagnostics. `build` and `export`
/// report the same way.
authoring::ProjectBuild buildAndReport(const Project& project, const std::filesystem::path& projectPath,
                                       const authoring::ProjectBuildParams& params,
                                       std::vector<authoring::BuildIssue>& fallbacks);

/// True if `candidate` names the same file as any input (no message).
bool isSameFile(const std::filesystem::path& candidate, const std::vector<std::filesystem::path>& inputs);
/// isSameFile, saying "is an input; choose another output" when it is.
bool isInput(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs);
/// Creates a folder and its parents; says why when it cannot.
bool createOutputFolder(const std::filesystem::path& folder);

/// The value of `result`, or nullopt after printing its error: the one load-and-diagnose path of
/// every command (`auto loaded = orSay(authoring::openProject(path)); if (!loaded) return 1;`),
/// and of every write (`if (!orSay(authoring::writeFileAtomic(path, bytes))) return 1;`).
template <class T>
std::optional<T> orSay(Expected<T>&& result) {
  if (result) return std::move(*result);
  printDiagnostic("", result.error());
  return std::nullopt;
}

}  // namespace standee::cli
