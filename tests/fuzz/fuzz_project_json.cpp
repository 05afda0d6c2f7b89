// The project JSON loader (parseProjectDiagnostics: what loadProject runs on a file's text).
// Property: a project that loads is written canonically, and that text loads to the same project.
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "standee/runtime/project_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace standee;
  Project project;
  const ProjectDiagnostics diagnostics = parseProjectDiagnostics(fuzz::text(data, size), "fuzz.json", &project);
  if (!diagnostics.ok()) {
    fuzz::require(!diagnostics.errors.front().message().empty(), "a refused project says why");
    return 0;
  }
  const std::string canonical = projectToJson(project);
  Project again;
  fuzz::require(parseProjectDiagnostics(canonical, "canonical.json", &again).ok(), "the canonical text loads");
  fuzz::require(again == project, "the canonical text loads to the same project");
  fuzz::require(projectToJson(again) == canonical, "writing is byte-stable");
  return 0;
}
