#include "standee/authoring/import_folder.h"

#include <algorithm>
#include <map>

#include "standee/authoring/atomic_file.h"
#include "standee/authoring/layers.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/image.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/project_json.h"

namespace standee::authoring {
namespace {

bool validName(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-' || c == '.'; });
}

}  // namespace

Expected<FolderImport> importFolder(const std::filesystem::path& folder, const std::filesystem::path& projectFile) {
  FolderImport result;
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) return Error{displayPath(folder), "", "not a folder"};

  std::vector<std::filesystem::path> partFolders;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_directory()) {
      partFolders.push_back(entry.path());
    } else {
      result.warnings.push_back({displayPath(entry.path()), "", "not a part folder, ignored"});
    }
  }
  if (ec) return Error{displayPath(folder), "", "cannot list the folder: " + ec.message()};
  std::sort(partFolders.begin(), partFolders.end());
  if (partFolders.empty())
    return Error{displayPath(folder), "", "no part folders found (expected DIR/<part>/<view>.png)"};
  if (partFolders.size() > static_cast<std::size_t>(limits::kMaxParts)) {
    return Error{displayPath(folder), "", "more than " + std::to_string(limits::kMaxParts) + " part folders"};
  }

  LayerStack stack;
  std::filesystem::path canvasSource;
  std::vector<std::filesystem::path> inputs;
  for (const auto& partFolder : partFolders) {
    const std::string partName = partFolder.filename().string();
    if (!validName(partName)) {
      return Error{displayPath(partFolder), "", "part folder name must use only letters, digits, '_', '-' and '.'"};
    }
    // Collect the files of this part: <view>.png and <view>.joint-<neighbour>.png.
    std::map<std::string, std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(partFolder, ec)) {
      files[entry.path().filename().string()] = entry.path();
    }
    if (ec) return Error{displayPath(partFolder), "", "cannot list the folder: " + ec.message()};
    std::map<std::string, bool> used;
    auto loadCanvasImage = [&](const std::filesystem::path& path) -> Expected<Image> {
      auto image = loadPng(path);
      if (!image) return image.error();
      if (stack.canvasWidth == 0) {
        stack.canvasWidth = image->width;
        stack.canvasHeight = image->height;
        canvasSource = path;
      } else if (image->width != stack.canvasWidth || image->height != stack.canvasHeight) {
        return Error{displayPath(path), "",
                     "layer is " + std::to_string(image->width) + "x" + std::to_string(image->height) + " but " +
                         displayPath(canvasSource) + " is " + std::to_string(stack.canvasWidth) + "x" +
                         std::to_string(stack.canvasHeight) + "; every layer must share one canvas size"};
      }
      inputs.push_back(path);
      return image;
    };
    PartLayers layers{partName, {}};
    int present = 0;
    for (View view : kAllViews) {
      const std::string drawingName = std::string(viewName(view)) + ".png";
      auto found = files.find(drawingName);
      if (found == files.end()) {
        result.warnings.push_back(
            {displayPath(partFolder / drawingName), "",
             "no drawing for view '" + std::string(viewName(view)) + "': the part is marked absent there"});
        continue;
      }
      used[drawingName] = true;
      auto drawing = loadCanvasImage(found->second);
      if (!drawing) return drawing.error();
      std::array<std::optional<Image>, 2> masks;
      for (int slot = 0; slot < 2; ++slot) {
        const View toward = slot == 0 ? previousView(view) : nextView(view);
        const std::string maskName = std::string(viewName(view)) + ".joint-" + std::string(viewName(toward)) + ".png";
        auto mask = files.find(maskName);
        if (mask == files.end()) continue;
        used[maskName] = true;
        auto image = loadCanvasImage(mask->second);
        if (!image) return image.error();
        masks[static_cast<std::size_t>(slot)] = std::move(*image);
      }
      std::array<int, 2> lost{};
      auto layer = trimLayer(*drawing, masks, &lost);
      if (!layer) {
        result.warnings.push_back(
            {displayPath(found->second), "", "drawing is fully transparent: the part is marked absent there"});
        continue;
      }
      for (int slot = 0; slot < 2; ++slot) {
        if (lost[static_cast<std::size_t>(slot)] > 0) {
          const View toward = slot == 0 ? previousView(view) : nextView(view);
          result.warnings.push_back({displayPath(partFolder / (std::string(viewName(view)) + ".joint-" +
                                                               std::string(viewName(toward)) + ".png")),
                                     "",
                                     std::to_string(lost[static_cast<std::size_t>(slot)]) +
                                         " mask pixels lie outside the drawing and were dropped"});
        }
      }
      layers.views[static_cast<std::size_t>(viewIndex(view))] = std::move(layer);
      ++present;
    }
    for (const auto& [name, path] : files) {
      if (!used.count(name))
        result.warnings.push_back({displayPath(path), "", "not a view drawing or joint mask, ignored"});
    }
    if (present == 0) return Error{displayPath(partFolder), "", "part has no drawing in any view"};
    stack.parts.push_back(std::move(layers));
  }
  if (std::filesystem::exists(projectFile, ec)) {
    for (const auto& input : inputs) {
      if (std::filesystem::equivalent(input, projectFile, ec)) {
        return Error{displayPath(projectFile), "", "is one of the input layers; choose another output"};
      }
    }
  }
  const std::filesystem::path projectFolder = projectFile.parent_path().empty() ? "." : projectFile.parent_path();
  std::filesystem::create_directories(projectFolder, ec);
  auto project = writeLayerStack(stack, projectFolder, projectFile.stem().string(), inputs);
  if (!project) return project.error();
  // Defaults an artist will tune: origin at the bottom centre of the front view's figure.
  project->anchor = {stack.canvasWidth * 0.5, static_cast<double>(stack.canvasHeight)};
  int bottom = -1;
  for (const PartLayers& layers : stack.parts) {
    const auto& front = layers.views[0];
    if (front) bottom = std::max(bottom, front->rect.y + front->rect.height);
  }
  if (bottom > 0) project->anchor.y = bottom;
  project->pixelsPerUnit = stack.canvasHeight / 2.0;
  project->depthUnitPx = stack.canvasHeight / 40.0;
  if (Status saved = writeFileAtomic(projectFile, projectToJson(*project)); !saved) return saved.error();
  result.project = std::move(*project);
  return result;
}

}  // namespace standee::authoring
