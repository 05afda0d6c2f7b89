// Shared helpers for Standee tests: temporary folders, file helpers, running programs.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "standee/runtime/project_json.h"

namespace standee::test {

/// A fresh folder under the system temp dir, removed when the object goes away.
class TempDir {
 public:
  TempDir() {
    std::random_device entropy;
    path_ = std::filesystem::temp_directory_path() /
            ("standee-test-" + std::to_string(entropy()) + std::to_string(entropy()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all, std::filesystem::perm_options::add, ec);
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void writeText(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::filesystem::path sourceDir() { return STANDEE_SOURCE_DIR; }
inline std::filesystem::path binaryDir() { return STANDEE_BINARY_DIR; }
inline std::filesystem::path mannequinProject() { return sourceDir() / "projects" / "mannequin" / "mannequin.json"; }

/// A copy of the sample character in `dir`: its drawings and its project saved as `name` (with
/// `parts` > 0, only the first `parts` parts). Tests build and edit copies, never the sample.
inline std::filesystem::path sampleCopy(const std::filesystem::path& dir, int parts = 0,
                                        const std::string& name = "mannequin.json") {
  std::filesystem::copy(mannequinProject().parent_path() / "drawings", dir / "drawings",
                        std::filesystem::copy_options::recursive);
  auto loaded = loadProject(mannequinProject());
  EXPECT_TRUE(loaded.ok());
  Project project = loaded.ok() ? loaded->project : Project{};
  if (parts > 0) project.parts.resize(static_cast<std::size_t>(parts));
  std::ofstream(dir / name, std::ios::binary) << projectToJson(project);
  return dir / name;
}

/// Seeds the build folder of `projectFile` (a sampleCopy) with the cache entries of the tests'
/// built mannequin (the animated_package fixture's build folder: transitions and drawing reports,
/// never an index), as an artist's second session finds them: a build then reuses every
/// transition whose inputs are unchanged and builds the rest. For tests of the editor, not of the
/// build; the test needs FIXTURES_REQUIRED animated_package.
inline void seedBuildCache(const std::filesystem::path& projectFile) {
  const auto from = binaryDir() / "tests" / "animated_data" / "mannequin.build";
  const auto to = projectFile.parent_path() / (projectFile.stem().string() + ".build");
  for (const char* entries : {"transitions", "drawings"}) {
    std::error_code ec;
    std::filesystem::create_directories(to / entries, ec);
    std::filesystem::copy(from / entries, to / entries, std::filesystem::copy_options::recursive, ec);
    EXPECT_FALSE(ec) << "seeding " << (to / entries) << " from " << (from / entries) << ": " << ec.message();
  }
}

struct RunResult {
  int exitCode = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command, capturing its output and exit code.
inline RunResult run(const std::string& command) {
  RunResult result;
  std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

}  // namespace standee::test
