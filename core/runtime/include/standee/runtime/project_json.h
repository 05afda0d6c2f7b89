// Project file format v2 (docs/format.md; v1 is still read): parse with precise diagnostics, write canonically.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/project.h"

namespace standee {

inline constexpr std::string_view kProjectFormatName = "standee-project";
/// 2: clips and drawing frames (docs/animation.md); 3: the `verticalParallax` setting. A project
/// is written in the oldest version that holds what it uses (projectFormatVersionFor), so older
/// Standee builds keep reading what they can.
inline constexpr int kProjectFormatVersion = 4;
/// The version projectToJson writes for this project: 1, 2 with clips or drawing frames, 3 with
/// vertical parallax switched off.
int projectFormatVersionFor(const Project& project);

/// Everything a parse found: errors make the project unusable, warnings do not.
using ProjectDiagnostics = Diagnostics;

struct LoadedProject {
  Project project;
  std::vector<Warning> warnings;  ///< Unknown fields and similar; the project is usable.
};

/// Parses project JSON text and reports every problem found (not just the first), each naming
/// `fileName`, a JSON pointer and the problem. `out` is filled when there are no errors.
/// Never throws. Versions newer than kProjectFormatVersion are refused; older ones migrated.
ProjectDiagnostics parseProjectDiagnostics(std::string_view jsonText, std::string_view fileName, Project* out);

/// parseProjectDiagnostics reduced to value-or-first-error.
Expected<LoadedProject> parseProject(std::string_view jsonText, std::string_view fileName);

/// Reads (size-limited) and parses a project file. Does not touch the file.
Expected<LoadedProject> loadProject(const std::filesystem::path& path);

/// Canonical JSON text of the project: fixed key order, two-space indent, trailing newline.
/// Byte-stable: projectToJson(parse(projectToJson(p))) == projectToJson(p).
std::string projectToJson(const Project& project);

// ---- Migration hook -------------------------------------------------------------------------

/// Rewrites a document of version `fromVersion` into version fromVersion + 1, in place.
/// Pure: it reads and writes only the JSON it is given.
struct MigrationStep {
  int fromVersion = 0;
  Status (*apply)(nlohmann::ordered_json& document) = nullptr;
};

/// The project format's migration chain (1 -> 2: nothing to rewrite, version 2 only adds fields).
std::span<const MigrationStep> projectMigrations();

/// Runs the steps from `fromVersion` up to `toVersion`, updating format.version as it goes.
/// Fails if a step is missing or a step fails; the document may then be partially migrated.
Status migrateDocument(nlohmann::ordered_json& document, int fromVersion, int toVersion,
                       std::span<const MigrationStep> steps, std::string_view fileName);

}  // namespace standee
