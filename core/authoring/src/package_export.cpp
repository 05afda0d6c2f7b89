#include "standee/authoring/package_export.h"

#include "standee/runtime/atlas.h"
#include "standee/runtime/character.h"
#include "standee/runtime/image.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"
#include "standee/runtime/transition_io.h"

namespace standee::authoring {

Expected<std::string> exportPackage(const std::filesystem::path& projectFile) {
  auto asset = loadBuiltCharacter(projectFile);
  if (!asset) return asset.error();
  Project project = asset->project;
  std::vector<PackageEntry> entries;
  entries.push_back({"project.json", ""});  // written last, once the drawing names are set
  // The drawings, packed into atlas pages (loadBuiltCharacter packed them: deterministic).
  const AtlasLayout& atlas = asset->atlas;
  entries.push_back({kPackageAtlasTable, encodeAtlasTable(atlas)});
  for (std::size_t page = 0; page < atlas.pages.size(); ++page) {
    const auto png = encodePng(asset->atlasPage(static_cast<int>(page)));
    entries.push_back({packageAtlasPageName(static_cast<int>(page)), std::string(png.begin(), png.end())});
  }
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    for (View view : kAllViews) {
      PartView& pv = project.parts[p].view(view);
      pv.jointMasks = {};
      pv.jointMaskProposed = {};
      // The drawing's name (by index: part names are the artist's and need not be safe file
      // names); its pixels are in the atlas, not in an entry of that name.
      if (!pv.absent) pv.drawing = "drawings/" + std::to_string(p) + "/" + std::string(viewName(view)) + ".png";
    }
    for (View from : kAllViews) {
      entries.push_back({packageTransitionName(static_cast<int>(p), from),
                         encodeTransition(asset->transition(static_cast<int>(p), from))});
    }
  }
  entries.front().bytes = projectToJson(project);
  return encodePackage(entries);
}

}  // namespace standee::authoring
