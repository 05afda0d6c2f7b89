#include "standee/authoring/document/build_staging.h"

#include <string>

#include "standee/authoring/document/atomic_file.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project_json.h"

namespace standee::authoring {

std::filesystem::path stagedProjectFile(const std::filesystem::path& projectFile) {
  const std::string stem = projectFile.stem().string();
  return projectFile.parent_path() / ("." + stem + ".editing") / (stem + ".json");
}

Expected<BuildInput> stageForBuild(const EditDocument& document) {
  STANDEE_ASSERT(!document.path().empty(), "stageForBuild(): an untitled document has no files to build from");
  if (!document.dirty()) return BuildInput{document.project(), document.path(), false};
  const std::filesystem::path folder = document.path().parent_path();
  const std::string stem = document.path().stem().string();
  const std::filesystem::path stagedFile = stagedProjectFile(document.path());
  const std::filesystem::path staging = stagedFile.parent_path();
  Project staged = document.project();
  std::error_code ec;
  std::filesystem::create_directories(staging / "masks", ec);
  for (std::size_t p = 0; p < staged.parts.size(); ++p) {
    for (View view : kAllViews) {
      PartView& pv = staged.parts[p].view(view);
      if (pv.absent) continue;
      for (int k = 0; k < pv.drawingCount(); ++k) {
        pv.drawingFile(k) = "../" + pv.drawingFile(k);
        for (int s = 0; s < 2; ++s) {
          std::string& mask = pv.jointMasksOf(k)[static_cast<std::size_t>(s)];
          if (mask.empty()) continue;
          const auto& image = document.images(p, view, k).jointMasks[static_cast<std::size_t>(s)];
          if (document.maskUnsaved(p, view, s, k) && image) {
            const std::string stagedMask = "masks/" + mask;
            std::filesystem::create_directories((staging / stagedMask).parent_path(), ec);
            if (Status w = writeFileAtomic(staging / stagedMask, encodePng(*image)); !w) return w.error();
            mask = stagedMask;
          } else {
            mask = "../" + mask;
          }
        }
      }
    }
  }
  if (Status w = writeFileAtomic(stagedFile, projectToJson(staged)); !w) return w.error();
  // Seed the staged build cache with the project's: the transitions and the drawings' region
  // problems (every entry is keyed by its inputs).
  for (const char* kind : {"transitions", "drawings"}) {
    const auto cache = folder / (stem + ".build") / kind;
    const auto stagedCache = staging / (stem + ".build") / kind;
    if (!std::filesystem::exists(cache, ec) || std::filesystem::exists(stagedCache, ec)) continue;
    std::filesystem::create_directories(stagedCache, ec);
    for (const auto& entry : std::filesystem::directory_iterator(cache, ec)) {
      std::filesystem::create_hard_link(entry.path(), stagedCache / entry.path().filename(), ec);
      if (ec) std::filesystem::copy_file(entry.path(), stagedCache / entry.path().filename(), ec);
    }
  }
  return BuildInput{std::move(staged), stagedFile, true};
}

}  // namespace standee::authoring
