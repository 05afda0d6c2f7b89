#include "cli.h"

#include <unistd.h>

#include <cstdarg>

#include "command_line.h"

#include <algorithm>
#include <cstdlib>

namespace standee::cli {

namespace {
nlohmann::ordered_json* currentJson = nullptr;
nlohmann::ordered_json* currentDiagnostics = nullptr;  // {"warnings": [], "errors": []}
}  // namespace

nlohmann::ordered_json* jsonResult() { return currentJson; }

void say(const char* format, ...) {
  if (currentJson) return;
  va_list arguments;
  va_start(arguments, format);
  std::vprintf(format, arguments);
  va_end(arguments);
}

int runCommand(const Command& command, const Args& args) {
  const auto json = std::find(args.begin(), args.end(), std::string_view("--json"));
  if (!command.json || json == args.end()) return command.run(args);
  Args rest(args.begin(), json);
  rest.insert(rest.end(), json + 1, args.end());
  nlohmann::ordered_json result = nlohmann::ordered_json::object();
  nlohmann::ordered_json diagnostics = {{"warnings", nlohmann::ordered_json::array()},
                                        {"errors", nlohmann::ordered_json::array()}};
  currentJson = &result;
  currentDiagnostics = &diagnostics;
  const int code = command.run(rest);
  currentJson = nullptr;
  currentDiagnostics = nullptr;
  nlohmann::ordered_json out = {{"command", std::string(command.name)}, {"exitCode", code}};
  for (auto& [key, value] : result.items()) out[key] = value;
  out["warnings"] = diagnostics["warnings"];
  out["errors"] = diagnostics["errors"];
  std::printf("%s\n", out.dump(2).c_str());
  return code;
}

void printDiagnostic(const char* kind, const Error& error) {
  std::fprintf(stderr, "%s%s\n", kind, error.message().c_str());
  if (currentDiagnostics) {
    (*currentDiagnostics)[kind[0] ? "warnings" : "errors"].push_back(
        {{"file", error.file}, {"where", error.where}, {"what", error.what}, {"message", error.message()}});
  }
}

void printDiagnostics(const std::vector<Error>& warnings, const std::vector<Error>& errors) {
  for (const Error& w : warnings) printDiagnostic("warning: ", w);
  for (const Error& e : errors) printDiagnostic("", e);
}

const std::string* Parsed::option(std::string_view name) const {
  for (const auto& [key, value] : options) {
    if (key == name) return &value;
  }
  return nullptr;
}

bool Parsed::flag(std::string_view name) const { return std::find(flags.begin(), flags.end(), name) != flags.end(); }

bool parseArgs(const Args& args, std::initializer_list<std::string_view> valueOptions, Parsed& out,
               std::initializer_list<std::string_view> flagOptions) {
  // The programs' one parser: "--name VALUE" and "--name=VALUE", flags, "--" before positional
  // arguments that start with '-'.
  std::vector<app::OptionSpec> specs;
  for (std::string_view name : valueOptions) specs.push_back({name, "VALUE", ""});
  for (std::string_view name : flagOptions) specs.push_back({name, "", ""});
  app::CommandLine line("standee-cli", std::move(specs));
  if (!line.parse(std::vector<std::string_view>(args.begin(), args.end()))) return false;
  out.positional = line.positional();
  out.options = line.values();
  for (std::string_view name : flagOptions)
    if (line.flag(name)) out.flags.emplace_back(name);
  return true;
}

authoring::ProjectBuild buildAndReport(const Project& project, const std::filesystem::path& projectPath,
                                       const authoring::ProjectBuildParams& params,
                                       std::vector<authoring::BuildIssue>& fallbacks) {
  const bool terminal = isatty(STDERR_FILENO) != 0;
  auto build = authoring::buildProject(project, projectPath, params, [&](int done, int total) {
    if (terminal) std::fprintf(stderr, "\rbuilding %d/%d", done, total);
    return true;
  });
  if (terminal) std::fprintf(stderr, "\n");
  for (const auto& issue : build.issues) printDiagnostic("warning: ", issue);
  for (const auto& error : build.errors) printDiagnostic("", error);
  fallbacks = authoring::buildFallbacks(build);
  for (const auto& fallback : fallbacks) printDiagnostic("warning: ", fallback);
  return build;
}

bool wantsHelp(const Args& args) {
  return std::any_of(args.begin(), args.end(), [](std::string_view a) { return a == "--help" || a == "-h"; });
}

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

bool parsePositiveInt(const std::string& text, int& value) {
  try {
    std::size_t used = 0;
    value = std::stoi(text, &used);
    return used == text.size() && value >= 1;
  } catch (...) {
    return false;
  }
}

bool poseOption(const Parsed& parsed, authoring::MannequinPose& pose) {
  const std::string* word = parsed.option("--pose");
  if (!word) return true;
  if (*word == "walking" || *word == "reaching") {
    pose = *word == "walking" ? authoring::MannequinPose::Walking : authoring::MannequinPose::Reaching;
    return true;
  }
  std::fprintf(stderr, "standee-cli: --pose is walking or reaching, not '%s'\n", word->c_str());
  return false;
}

bool clipOptions(const Parsed& parsed, const Project& project, RigOptions& rig) {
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

bool meshParams(const Parsed& parsed, authoring::AlphaMeshParams& params) {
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

bool meshOutlineParams(const Parsed& parsed, authoring::AlphaMeshParams& params) {
  using authoring::OutlineMode;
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

bool isSameFile(const std::filesystem::path& candidate, const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  const auto target = std::filesystem::weakly_canonical(candidate, ec);
  for (const auto& input : inputs) {
    std::error_code ec2;
    if (!ec && target == std::filesystem::weakly_canonical(input, ec2)) return true;
  }
  return false;
}

bool isInput(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs) {
  if (!isSameFile(output, inputs)) return false;
  std::fprintf(stderr, "%s: is an input; choose another output\n", output.c_str());
  return true;
}

bool createOutputFolder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) std::fprintf(stderr, "%s: cannot create folder: %s\n", folder.c_str(), ec.message().c_str());
  return !ec;
}

}  // namespace standee::cli
