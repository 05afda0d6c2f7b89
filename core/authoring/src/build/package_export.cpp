#include "standee/authoring/build/package_export.h"

#include <algorithm>
#include <limits>

#include "standee/authoring/fit/frame_certificate.h"
#include "standee/runtime/atlas.h"
#include "standee/runtime/character.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/image.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"

namespace standee::authoring {

namespace {

// The runtime encoding of `data` if it moves no vertex by more than kMaxPackagePositionChange at
// any sampled t (recorded in `report`) and keeps every frame certificate, else the exact one.
// A piece certified frame by frame (frame_certificate.h) as built stays certified as the runtime
// encoding stores it: a certificate with little margin (sigma2 near 0) may not survive rounding.
bool keepsFrameCertificates(const TransitionData& exact, const TransitionData& stored) {
  if (exact.kind != TransitionKind::Morph) return true;
  for (std::size_t k = 0; k < exact.pieces.size(); ++k) {
    if (certifyMorphPiece(exact, k).certified && !certifyMorphPiece(stored, k).certified) return false;
  }
  return true;
}

std::string packagedTransition(const TransitionData& data, PackageExportReport& report) {
  constexpr int kCheckedSteps = 32;
  ++report.transitions;
  std::string compact = encodeTransition(data, 0, TransitionEncoding::kRuntime);
  auto decoded = decodeTransition(compact, "");
  const double change =
      decoded ? maxTransitionPositionChange(data, *decoded, kCheckedSteps) : std::numeric_limits<double>::infinity();
  if (change <= kMaxPackagePositionChange && keepsFrameCertificates(data, *decoded)) {
    report.maxPositionChange = std::max(report.maxPositionChange, change);
    return compact;
  }
  ++report.exactTransitions;
  return encodeTransition(data);
}

}  // namespace

Expected<std::string> exportPackage(const std::filesystem::path& projectFile, PackageExportReport* report) {
  PackageExportReport local;
  PackageExportReport& done = report ? *report : local;
  done = {};
  auto asset = loadBuiltCharacter(projectFile);
  if (!asset) return asset.error();
  if (asset->project.hasRing()) {
    return Error{displayPath(projectFile), "",
                 "packages do not carry the elevation ring yet (parts drawn from above): show this character from "
                 "its project, or remove its ring views to export it"};
  }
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
  // The drawings' names (by expanded part index: part names are the artist's and need not be
  // safe file names); their pixels are in the atlas, not in entries of those names.
  auto drawingName = [](int part, View view) {
    return "drawings/" + std::to_string(part) + "/" + std::string(viewName(view)) + ".png";
  };
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    for (View view : kAllViews) {
      PartView& pv = project.parts[p].view(view);
      pv.jointMasks = {};
      pv.jointMaskProposed = {};
      if (pv.absent) continue;
      pv.drawing = drawingName(static_cast<int>(p), view);
      for (std::size_t k = 0; k < pv.frames.size(); ++k) {
        DrawingFrame& frame = pv.frames[k];
        frame.jointMasks = {};
        frame.jointMaskProposed = {};
        frame.drawing = drawingName(asset->drawingLayout.partFor(static_cast<int>(p), static_cast<int>(k + 1)), view);
      }
    }
  }
  for (int p = 0; p < asset->expandedPartCount(); ++p) {
    for (View from : kAllViews)
      entries.push_back({packageTransitionName(p, from), packagedTransition(asset->transition(p, from), done)});
  }
  entries.front().bytes = projectToJson(project);
  return encodePackage(entries, packageVersionFor(project, done.exactTransitions < done.transitions));
}

}  // namespace standee::authoring
