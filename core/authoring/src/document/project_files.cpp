#include "standee/authoring/document/project_files.h"

#include <optional>

#include "standee/authoring/document/atomic_file.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/image.h"
#include "standee/runtime/limits.h"

namespace standee::authoring {

Status saveProject(const std::filesystem::path& path, const Project& project) {
  return writeFileAtomic(path, projectToJson(project), AtomicWriteOptions{.keepBackups = kProjectBackups});
}

Expected<LoadedProject> openProject(const std::filesystem::path& path) {
  if (Status s = recoverInterruptedSave(path, {kProjectBackups}); !s) return s.error();
  return loadProject(path);
}

Expected<std::filesystem::path> copyProject(const Project& project, const std::filesystem::path& projectFile,
                                            const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  const auto copy = [&](const std::string& relative) -> bool {
    if (relative.empty()) return true;
    const auto to = folder / relative;
    std::filesystem::create_directories(to.parent_path(), ec);
    return std::filesystem::copy_file(projectFile.parent_path() / relative, to,
                                      std::filesystem::copy_options::overwrite_existing, ec);
  };
  for (const Part& part : project.parts) {
    for (View view : kAllViews) {
      const PartView& pv = part.view(view);
      if (pv.absent) continue;
      bool copied = copy(pv.drawing) && copy(pv.jointMasks[0]) && copy(pv.jointMasks[1]);
      for (const DrawingFrame& frame : pv.frames) {
        copied = copied && copy(frame.drawing) && copy(frame.jointMasks[0]) && copy(frame.jointMasks[1]);
      }
      if (!copied) return Error{displayPath(projectFile), part.name, "cannot copy a drawing or mask: " + ec.message()};
    }
  }
  const auto file = folder / projectFile.filename();
  if (Status s = writeFileAtomic(file, projectToJson(project)); !s) return s.error();
  return file;
}

namespace {

std::string partViewLabel(const Part& part, View view) {
  return "part '" + part.name + "', view '" + std::string(viewName(view)) + "'";
}

}  // namespace

void checkProjectFiles(const Project& project, const std::filesystem::path& projectFile,
                       ProjectDiagnostics& diagnostics) {
  const std::filesystem::path folder = projectFile.parent_path();
  for (const Part& part : project.parts) {
    std::array<ImageSize, kViewCount> sizes{};
    int present = 0;
    for (View view : kAllViews) {
      const PartView& pv = part.view(view);
      if (pv.absent) continue;
      ++present;
      const std::string where = partViewLabel(part, view);
      // One drawing (0, or a frame) with its masks; its size, or none when it cannot be read.
      auto checkDrawing = [&](const std::string& label, const std::string& drawing, Vec2 placement,
                              const std::array<std::string, 2>& masks) -> std::optional<ImageSize> {
        const std::filesystem::path drawingPath = folder / drawing;
        auto image = loadPng(drawingPath);
        if (!image) {
          diagnostics.errors.push_back({image.error().file, label, image.error().what});
          return std::nullopt;
        }
        if (opaqueBounds(*image).empty()) {
          diagnostics.errors.push_back(
              {displayPath(drawingPath), label,
               "drawing is fully transparent (mark the view absent if the part is hidden there)"});
        }
        if (placement.x < 0 || placement.y < 0 || placement.x + image->width > project.canvasWidth ||
            placement.y + image->height > project.canvasHeight) {
          diagnostics.errors.push_back(
              {displayPath(drawingPath), label,
               "drawing (" + std::to_string(image->width) + "x" + std::to_string(image->height) + " at " +
                   std::to_string(placement.x) + ", " + std::to_string(placement.y) + ") extends outside the " +
                   std::to_string(project.canvasWidth) + "x" + std::to_string(project.canvasHeight) + " canvas"});
        }
        for (int slot = 0; slot < 2; ++slot) {
          const std::string& maskName = masks[static_cast<std::size_t>(slot)];
          if (maskName.empty()) continue;
          const View toward = slot == 0 ? previousView(view) : nextView(view);
          const std::string maskWhere = label + ", joint mask toward '" + std::string(viewName(toward)) + "'";
          const std::filesystem::path maskPath = folder / maskName;
          auto mask = loadPng(maskPath);
          if (!mask) {
            diagnostics.errors.push_back({mask.error().file, maskWhere, mask.error().what});
            continue;
          }
          if (mask->width != image->width || mask->height != image->height) {
            diagnostics.errors.push_back({displayPath(maskPath), maskWhere,
                                          "mask is " + std::to_string(mask->width) + "x" +
                                              std::to_string(mask->height) + " but its drawing is " +
                                              std::to_string(image->width) + "x" + std::to_string(image->height)});
            continue;
          }
          bool anySet = false;
          for (std::size_t i = 3; i < mask->rgba.size() && !anySet; i += 4)
            anySet = mask->rgba[i] >= kMaskAlphaThreshold;
          if (!anySet) diagnostics.warnings.push_back({displayPath(maskPath), maskWhere, "joint mask is empty"});
        }
        return ImageSize{image->width, image->height};
      };
      if (auto size = checkDrawing(where, pv.drawing, pv.placement, pv.jointMasks)) {
        sizes[static_cast<std::size_t>(viewIndex(view))] = *size;
      }
      for (std::size_t k = 0; k < pv.frames.size(); ++k) {
        const DrawingFrame& frame = pv.frames[k];
        checkDrawing(where + ", drawing " + std::to_string(k + 1), frame.drawing, frame.placement, frame.jointMasks);
      }
    }
    if (present == 0) {
      diagnostics.errors.push_back(
          {displayPath(projectFile), "part '" + part.name + "'", "part is absent in every view"});
    }
    for (std::size_t i = 0; i < part.pins.size(); ++i) {
      const Pin& pin = part.pins[i];
      for (int side = 0; side < 2; ++side) {
        const View view = pin.views[static_cast<std::size_t>(side)];
        const std::string where = "part '" + part.name + "', pin " + std::to_string(i);
        if (part.view(view).absent) {
          diagnostics.errors.push_back(
              {displayPath(projectFile), where,
               "pin refers to view '" + std::string(viewName(view)) + "', where the part is absent"});
          continue;
        }
        const ImageSize size = sizes[static_cast<std::size_t>(viewIndex(view))];
        const Vec2 p = pin.points[static_cast<std::size_t>(side)];
        if (size.width > 0 && (p.x < 0 || p.y < 0 || p.x > size.width || p.y > size.height)) {
          diagnostics.errors.push_back(
              {displayPath(projectFile), where,
               "pin point lies outside the drawing of view '" + std::string(viewName(view)) + "'"});
        }
      }
    }
  }
}

ProjectDiagnostics validateProjectFile(const std::filesystem::path& projectFile) {
  ProjectDiagnostics diagnostics;
  auto text = readFileText(projectFile, limits::kMaxJsonFileBytes);
  if (!text) {
    diagnostics.errors.push_back(text.error());
    return diagnostics;
  }
  Project project;
  diagnostics = parseProjectDiagnostics(*text, displayPath(projectFile), &project);
  if (diagnostics.ok()) checkProjectFiles(project, projectFile, diagnostics);
  return diagnostics;
}

}  // namespace standee::authoring
