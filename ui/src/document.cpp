#include "document.h"

#include "standee/runtime/frame.h"
#include "standee/runtime/project_json.h"

namespace standee::ui {

Expected<Document> loadDocument(const std::filesystem::path& path) {
  auto loaded = loadProject(path);
  if (!loaded) return loaded.error();
  Document document;
  document.path = path;
  document.project = std::move(loaded->project);
  document.warnings = std::move(loaded->warnings);
  const std::filesystem::path folder = path.parent_path();
  document.files.resize(document.project.parts.size() * kViewCount);
  for (std::size_t index = 0; index < document.project.parts.size(); ++index) {
    const Part& part = document.project.parts[index];
    for (View view : kAllViews) {
      const PartView& pv = part.view(view);
      DrawingFiles& files =
          document.files[static_cast<std::size_t>(drawingTextureIndex(static_cast<int>(index), view))];
      if (pv.absent) continue;
      auto drawing = loadPng(folder / pv.drawing);
      if (!drawing) {
        files.error = drawing.error().message();
        document.problems.push_back(drawing.error());
        continue;
      }
      files.drawing = std::move(*drawing);
      for (std::size_t slot = 0; slot < 2; ++slot) {
        if (pv.jointMasks[slot].empty()) continue;
        auto mask = loadPng(folder / pv.jointMasks[slot]);
        if (!mask) {
          files.error = mask.error().message();
          document.problems.push_back(mask.error());
          continue;
        }
        files.jointMasks[slot] = std::move(*mask);
      }
    }
  }
  return document;
}

}  // namespace standee::ui
