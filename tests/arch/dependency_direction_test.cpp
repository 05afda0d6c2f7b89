// The dependency direction of product.md §8, checked on the sources: core/ never includes
// ImGui, GLFW or GL; core/runtime never includes CGAL (GPL) nor anything from authoring or ui.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Violation {
  std::string file;
  int line;
  std::string text;
};

std::vector<Violation> findIncludes(const std::filesystem::path& root, const std::regex& forbidden) {
  std::vector<Violation> found;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const auto ext = entry.path().extension();
    if (ext != ".h" && ext != ".hpp" && ext != ".cpp" && ext != ".cc" && ext != ".inl") continue;
    std::ifstream in(entry.path());
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (std::regex_search(line, forbidden)) found.push_back({entry.path().string(), number, line});
    }
  }
  return found;
}

std::string describe(const std::vector<Violation>& violations) {
  std::string text;
  for (const auto& v : violations) text += v.file + ":" + std::to_string(v.line) + ": " + v.text + "\n";
  return text;
}

const std::filesystem::path kSource = STANDEE_SOURCE_DIR;

// A GUI or GL include, in any spelling we know of.
const std::regex kGuiInclude(
    R"(^\s*#\s*include\s*[<"](imgui|GLFW/|GL/|glad/|epoxy/|backends/imgui|standee/render/|standee/ui/))");
const std::regex kCgalOrAuthoringInclude(
    R"(^\s*#\s*include\s*[<"](CGAL/|standee/authoring/|standee/render/|standee/ui/))");

}  // namespace

TEST(DependencyDirection, CoreIncludesNoGuiOrGl) {
  const auto violations = findIncludes(kSource / "core", kGuiInclude);
  EXPECT_TRUE(violations.empty()) << describe(violations);
}

TEST(DependencyDirection, RuntimeIncludesNoCgalNorAuthoring) {
  const auto violations = findIncludes(kSource / "core" / "runtime", kCgalOrAuthoringInclude);
  EXPECT_TRUE(violations.empty()) << describe(violations);
}

TEST(DependencyDirection, RuntimeBuildLinksNoCgalGlOrImgui) {
  // The target's link line as CMake generated it: nothing GPL or GUI may appear there.
  std::ifstream cmake(kSource / "core" / "runtime" / "CMakeLists.txt");
  ASSERT_TRUE(cmake) << "core/runtime/CMakeLists.txt not found";
  const std::string text((std::istreambuf_iterator<char>(cmake)), std::istreambuf_iterator<char>());
  for (const char* forbidden :
       {"CGAL", "OpenGL", "glfw", "imgui", "standee_authoring", "standee_render", "standee_ui"}) {
    // Comments may name them (to forbid them); only code lines count.
    std::istringstream lines(text);
    std::string line;
    while (std::getline(lines, line)) {
      const auto hash = line.find('#');
      const std::string code = line.substr(0, hash);
      EXPECT_EQ(code.find(forbidden), std::string::npos)
          << "core/runtime/CMakeLists.txt links " << forbidden << ": " << line;
    }
  }
}

TEST(DependencyDirection, DetectorCatchesForbiddenIncludes) {
  // Guard against a regex that can never match: feed it the lines it must reject.
  EXPECT_TRUE(std::regex_search("#include <imgui.h>", kGuiInclude));
  EXPECT_TRUE(std::regex_search("  #  include \"GLFW/glfw3.h\"", kGuiInclude));
  EXPECT_TRUE(std::regex_search("#include <GL/gl.h>", kGuiInclude));
  EXPECT_TRUE(std::regex_search("#include <CGAL/Constrained_Delaunay_triangulation_2.h>", kCgalOrAuthoringInclude));
  EXPECT_FALSE(std::regex_search("#include <Eigen/Dense>", kGuiInclude));
  EXPECT_FALSE(std::regex_search("// we never #include <imgui.h> here", kGuiInclude));
}
