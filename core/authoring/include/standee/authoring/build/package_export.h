// `standee-cli export`: the character package of a built project (standee/runtime/package.h).
#pragma once

#include <filesystem>
#include <string>

#include "standee/runtime/expected.h"

namespace standee::authoring {

/// The largest position change the runtime encoding of a package's transitions may make (canvas
/// pixels, at any sampled t); a transition that would move more is stored exactly.
inline constexpr double kMaxPackagePositionChange = 0.05;

/// What exportPackage() did to the transitions.
struct PackageExportReport {
  int transitions = 0;
  int exactTransitions = 0;        ///< Stored exactly: their runtime encoding moved too much.
  double maxPositionChange = 0.0;  ///< Largest change of the kept runtime encodings, px.
};

/// The package bytes of the built project at `projectFile`: the project (joint masks dropped,
/// drawing paths renamed into the package), the drawings as they are on disk, and the built
/// transitions in the runtime encoding (TransitionEncoding::kRuntime), each checked against the
/// build's at 33 values of t. Refuses a project that was never built or whose build data is stale.
Expected<std::string> exportPackage(const std::filesystem::path& projectFile, PackageExportReport* report = nullptr);

}  // namespace standee::authoring
