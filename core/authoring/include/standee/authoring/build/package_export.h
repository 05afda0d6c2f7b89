// `standee-cli export`: the character package of a built project (standee/runtime/package.h).
#pragma once

#include <filesystem>
#include <string>

#include "standee/runtime/expected.h"

namespace standee::authoring {

/// The package bytes of the built project at `projectFile`: the project (joint masks dropped,
/// drawing paths renamed into the package), the drawings as they are on disk, and the built
/// transitions. Refuses a project that was never built or whose build data is stale.
Expected<std::string> exportPackage(const std::filesystem::path& projectFile);

}  // namespace standee::authoring
