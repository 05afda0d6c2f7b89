#include "command_line.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "standee/standee.h"

namespace standee::app {

std::string versionLine(std::string_view program) {
  return std::string(program) + " " + std::to_string(STANDEE_VERSION_MAJOR) + "." +
         std::to_string(STANDEE_VERSION_MINOR) + "." + std::to_string(STANDEE_VERSION_PATCH) + " (C ABI " +
         std::to_string(STANDEE_ABI_VERSION) + ")";
}

CommandLine::CommandLine(std::string program, std::vector<OptionSpec> options)
    : program_(std::move(program)), options_(std::move(options)) {}

void CommandLine::complain(const std::string& what) const {
  std::fprintf(stderr, "%s: %s\n", program_.c_str(), what.c_str());
}

const OptionSpec* CommandLine::find(std::string_view name) const {
  for (const OptionSpec& spec : options_)
    if (spec.name == name) return &spec;
  return nullptr;
}

bool CommandLine::parse(int argc, char** argv) {
  std::vector<std::string_view> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return parse(args);
}

std::optional<int> CommandLine::parseOrExit(int argc, char** argv, std::string_view about, std::string_view epilogue) {
  if (!parse(argc, argv)) return 2;
  if (help_) {
    std::printf("%.*s%s%.*s", static_cast<int>(about.size()), about.data(), optionsHelp().c_str(),
                static_cast<int>(epilogue.size()), epilogue.data());
    return 0;
  }
  if (version_) {
    std::printf("%s\n", versionLine(program_).c_str());
    return 0;
  }
  return std::nullopt;
}

bool CommandLine::parse(const std::vector<std::string_view>& args) {
  bool optionsEnded = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (optionsEnded || arg.size() < 2 || arg[0] != '-') {
      positional_.emplace_back(arg);
      continue;
    }
    if (arg == "--") {
      optionsEnded = true;
      continue;
    }
    if (arg == "--help" || arg == "-h") {
      help_ = true;
      continue;
    }
    if (arg == "--version") {
      version_ = true;
      continue;
    }
    const std::size_t equals = arg.find('=');
    const std::string_view name = arg.substr(0, equals);
    const OptionSpec* spec = find(name);
    if (!spec) {
      complain("unknown option '" + std::string(name) + "' (--help lists them)");
      return false;
    }
    if (spec->value.empty()) {
      if (equals != std::string_view::npos) {
        complain("option '" + std::string(name) + "' takes no value");
        return false;
      }
      flags_.emplace_back(name);
      continue;
    }
    if (equals != std::string_view::npos) {
      values_.emplace_back(std::string(name), std::string(arg.substr(equals + 1)));
    } else if (i + 1 < args.size()) {
      values_.emplace_back(std::string(name), std::string(args[++i]));
    } else {
      complain("option '" + std::string(name) + "' needs a value (" + std::string(spec->value) + ")");
      return false;
    }
  }
  return true;
}

bool CommandLine::flag(std::string_view name) const {
  return std::find(flags_.begin(), flags_.end(), name) != flags_.end();
}

const std::string* CommandLine::value(std::string_view name) const {
  for (auto it = values_.rbegin(); it != values_.rend(); ++it)
    if (it->first == name) return &it->second;
  return nullptr;
}

bool CommandLine::number(std::string_view name, double lowest, double highest, double& out) const {
  const std::string* text = value(name);
  if (!text) return true;
  char* end = nullptr;
  const double v = std::strtod(text->c_str(), &end);
  if (text->empty() || end != text->c_str() + text->size() || !std::isfinite(v) || v < lowest || v > highest) {
    char range[96];
    std::snprintf(range, sizeof range, "%g to %g", lowest, highest);
    complain(std::string(name) + " expects a number from " + range + ", not '" + *text + "'");
    return false;
  }
  out = v;
  return true;
}

bool CommandLine::integer(std::string_view name, long lowest, long highest, int& out) const {
  const std::string* text = value(name);
  if (!text) return true;
  char* end = nullptr;
  const long v = std::strtol(text->c_str(), &end, 10);
  if (text->empty() || end != text->c_str() + text->size() || v < lowest || v > highest) {
    complain(std::string(name) + " expects a whole number from " + std::to_string(lowest) + " to " +
             std::to_string(highest) + ", not '" + *text + "'");
    return false;
  }
  out = static_cast<int>(v);
  return true;
}

bool CommandLine::choice(std::string_view name, std::initializer_list<std::string_view> choices,
                         std::string& out) const {
  const std::string* text = value(name);
  if (!text) return true;
  if (std::find(choices.begin(), choices.end(), *text) != choices.end()) {
    out = *text;
    return true;
  }
  std::string list;
  for (std::string_view c : choices) list += (list.empty() ? "" : ", ") + std::string(c);
  complain(std::string(name) + " expects one of " + list + ", not '" + *text + "'");
  return false;
}

bool CommandLine::size(std::string_view name, int minWidth, int minHeight, int maximum, int& width, int& height) const {
  const std::string* text = value(name);
  if (!text) return true;
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(text->c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < minWidth || h < minHeight || w > maximum ||
      h > maximum) {
    complain(std::string(name) + " expects WxH from " + std::to_string(minWidth) + "x" + std::to_string(minHeight) +
             " to " + std::to_string(maximum) + "x" + std::to_string(maximum) + ", not '" + *text + "'");
    return false;
  }
  width = w;
  height = h;
  return true;
}

std::string CommandLine::optionsHelp() const {
  std::vector<std::pair<std::string, std::string_view>> lines;
  std::size_t widest = 0;
  for (const OptionSpec& spec : options_) {
    if (spec.help.empty()) continue;
    std::string left = std::string(spec.name) + (spec.value.empty() ? "" : " " + std::string(spec.value));
    widest = std::max(widest, left.size());
    lines.emplace_back(std::move(left), spec.help);
  }
  lines.emplace_back("--help, -h", "this help");
  lines.emplace_back("--version", "the release and the C ABI version");
  widest = std::max<std::size_t>(widest, 10);
  std::string out;
  for (const auto& [left, help] : lines)
    out += "  " + left + std::string(widest + 2 - left.size(), ' ') + std::string(help) + "\n";
  return out;
}

}  // namespace standee::app
