#include "standee/authoring/package_export.h"

#include "standee/runtime/character.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"
#include "standee/runtime/transition_io.h"

namespace standee::authoring {

Expected<std::string> exportPackage(const std::filesystem::path& projectFile) {
  auto asset = loadBuiltCharacter(projectFile);
  if (!asset) return asset.error();
  Project project = asset->project;
  const std::filesystem::path folder = projectFile.parent_path();
  std::vector<PackageEntry> entries;
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    for (View view : kAllViews) {
      PartView& pv = project.parts[p].view(view);
      pv.jointMasks = {};
      pv.jointMaskProposed = {};
      if (pv.absent) continue;
      auto bytes = readFileBytes(folder / pv.drawing, limits::kMaxImageFileBytes);
      if (!bytes) return bytes.error();
      // Named by index: part names are the artist's and need not be safe file names.
      pv.drawing = "drawings/" + std::to_string(p) + "/" + std::string(viewName(view)) + ".png";
      entries.push_back({pv.drawing, std::string(bytes->begin(), bytes->end())});
    }
    for (View from : kAllViews) {
      entries.push_back({packageTransitionName(static_cast<int>(p), from),
                         encodeTransition(asset->transition(static_cast<int>(p), from))});
    }
  }
  entries.insert(entries.begin(), PackageEntry{"project.json", projectToJson(project)});
  return encodePackage(entries);
}

}  // namespace standee::authoring
