// The one command-line parser of standee, standee-viewer and standee-cli: declared options
// ("--name VALUE" or "--name=VALUE", flags), "--" before arguments that start with '-', typed
// values refused with a message that names the option, generated help, --help/-h and --version.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace standee::app {

struct OptionSpec {
  std::string_view name;   ///< "--azimuth".
  std::string_view value;  ///< What the value is ("DEG"); empty for a flag.
  std::string_view help;   ///< One line for the generated help; empty: not listed.
};

/// "PROGRAM 0.2.0 (C ABI 5)": what every program's --version prints.
std::string versionLine(std::string_view program);

class CommandLine {
 public:
  CommandLine(std::string program, std::vector<OptionSpec> options);

  /// Splits the arguments (after the program name). False, after "PROGRAM: ..." on stderr, for an
  /// unknown option, a missing value, or a value given to a flag.
  bool parse(const std::vector<std::string_view>& args);
  bool parse(int argc, char** argv);
  /// What a program does first: parse; on an error exit 2; for --help print `about`, the options
  /// and `epilogue` and exit 0; for --version print versionLine and exit 0. Nullopt: go on.
  std::optional<int> parseOrExit(int argc, char** argv, std::string_view about, std::string_view epilogue = "");

  [[nodiscard]] bool helpRequested() const { return help_; }
  [[nodiscard]] bool versionRequested() const { return version_; }
  [[nodiscard]] const std::vector<std::string>& positional() const { return positional_; }
  [[nodiscard]] bool flag(std::string_view name) const;
  /// The last value given for the option, or null.
  [[nodiscard]] const std::string* value(std::string_view name) const;
  [[nodiscard]] bool has(std::string_view name) const { return flag(name) || value(name); }
  /// Every (option, value) given, in order (an option may be repeated).
  [[nodiscard]] const std::vector<std::pair<std::string, std::string>>& values() const { return values_; }

  // Typed values: `out` keeps its value when the option is absent; false (after a message that
  // names the option, the range and what was given) when it is not what the option takes.
  bool number(std::string_view name, double lowest, double highest, double& out) const;
  bool integer(std::string_view name, long lowest, long highest, int& out) const;
  bool choice(std::string_view name, std::initializer_list<std::string_view> choices, std::string& out) const;
  /// "WxH" with each side in [minimum, maximum].
  bool size(std::string_view name, int minWidth, int minHeight, int maximum, int& width, int& height) const;

  /// The options' lines of the generated help (name, value, help), aligned.
  [[nodiscard]] std::string optionsHelp() const;
  [[nodiscard]] const std::string& program() const { return program_; }
  /// "PROGRAM: what" on stderr.
  void complain(const std::string& what) const;

 private:
  [[nodiscard]] const OptionSpec* find(std::string_view name) const;
  std::string program_;
  std::vector<OptionSpec> options_;
  std::vector<std::string> positional_;
  std::vector<std::pair<std::string, std::string>> values_;
  std::vector<std::string> flags_;
  bool help_ = false, version_ = false;
};

}  // namespace standee::app
