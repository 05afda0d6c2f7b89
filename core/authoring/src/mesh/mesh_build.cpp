#include "standee/authoring/mesh/mesh_build.h"

#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>

#include "standee/authoring/document/animation_authoring.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/import/layers.h"
#include "standee/runtime/file_io.h"

namespace standee::authoring {

PartViewDrawings loadDrawings(const Project& project, const std::filesystem::path& projectFile,
                              std::vector<Error>& errors) {
  const std::filesystem::path folder = projectFile.parent_path();
  PartViewDrawings drawings(project.parts.size());
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    for (View view : kAllViews) {
      const PartView& pv = project.parts[p].view(view);
      if (pv.absent) continue;
      auto image = loadPng(folder / pv.drawing);
      if (!image) {
        errors.push_back(image.error());
        continue;
      }
      drawings(p, view) = std::move(*image);
    }
  }
  return drawings;
}

Expected<PartViewMesh> meshPartView(const Project& project, const std::filesystem::path& projectFile, int p, View view,
                                    const PartViewDrawings& drawings, const AlphaMeshParams& params) {
  const std::filesystem::path folder = projectFile.parent_path();
  const Part& part = project.parts[static_cast<std::size_t>(p)];
  const auto& drawing = drawings(p, view);
  const PartView& pv = part.view(view);
  const std::string label = part.name + "/" + std::string(viewName(view));
  if (!drawing) return Error{displayPath(folder / pv.drawing), "", "the drawing could not be loaded"};
  PartViewMesh entry;
  entry.part = p;
  entry.view = view;
  std::array<std::optional<Image>, 2> masks;
  for (std::size_t s = 0; s < 2; ++s) {
    if (pv.jointMaskPainted(0, static_cast<int>(s))) {
      auto mask = loadPng(folder / pv.jointMasks[s]);
      if (!mask) return mask.error();
      masks[s] = std::move(*mask);
    } else {
      // Unpainted, or only proposed (derived again, so an older proposal never stands in for a
      // painted mask): the automatic joint is the whole drawing, its pieces matched to the
      // neighbour's by the transition build (proposeJointMask).
      const View neighbour = s == 0 ? previousView(view) : nextView(view);
      if (!drawings(p, neighbour)) continue;  // absent neighbour: the part fades there
      entry.maskProposed[s] = true;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  auto meshed =
      meshDrawing(*drawing, {masks[0] ? &*masks[0] : nullptr, masks[1] ? &*masks[1] : nullptr}, params, label);
  entry.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!meshed) return meshed.error();
  entry.result = std::move(*meshed);
  return entry;
}

ProjectMeshes meshProject(const Project& project, const std::filesystem::path& projectFile,
                          const AlphaMeshParams& params, const std::function<bool(int, int)>& progress) {
  ProjectMeshes out;
  // Decode every drawing once: proposals need the neighbours' drawings.
  const PartViewDrawings drawings = loadDrawings(project, projectFile, out.errors);
  int total = 0;
  for (const auto& d : drawings) total += d ? 1 : 0;
  int done = 0;
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    for (View view : kAllViews) {
      if (!drawings(p, view)) continue;
      if (progress && !progress(done, total)) return out;
      auto meshed = meshPartView(project, projectFile, static_cast<int>(p), view, drawings, params);
      ++done;
      if (!meshed) {
        out.errors.push_back(meshed.error());
        continue;
      }
      for (const Warning& issue : meshed->result.issues) out.issues.push_back(issue);
      out.meshes.push_back(std::move(*meshed));
    }
  }
  if (progress) progress(done, total);
  return out;
}

Expected<int> proposeMissingJointMasks(Project& project, const std::filesystem::path& projectFile) {
  const std::filesystem::path folder = projectFile.parent_path();
  int proposed = 0;
  for (Part& part : project.parts) {
    for (View view : kAllViews) {
      PartView& pv = part.view(view);
      if (pv.absent) continue;
      std::optional<Image> drawing;
      for (std::size_t slot = 0; slot < 2; ++slot) {
        if (!pv.jointMasks[slot].empty()) continue;
        const View neighbour = slot == 0 ? previousView(view) : nextView(view);
        const PartView& other = part.view(neighbour);
        if (other.absent) continue;
        if (!drawing) {
          auto loaded = loadPng(folder / pv.drawing);
          if (!loaded) return loaded.error();
          drawing = std::move(*loaded);
        }
        const Image mask = proposeJointMask(*drawing);
        const std::string relative = jointMaskFileName(part.name, view, neighbour);
        std::error_code ec;
        std::filesystem::create_directories((folder / relative).parent_path(), ec);
        if (std::filesystem::exists(folder / relative, ec)) {
          return Error{displayPath(folder / relative), "",
                       "a file is already there; refusing to overwrite it with a proposal"};
        }
        if (Status written = writeFileAtomic(folder / relative, encodePng(mask)); !written) return written.error();
        pv.jointMasks[slot] = relative;
        pv.jointMaskProposed[slot] = true;
        ++proposed;
      }
    }
  }
  // The other drawings of a part view (animation frames) get drawing 0's masks, re-fitted.
  for (const Part& part : project.parts) {
    for (View view : kAllViews) {
      if (part.view(view).frames.empty()) continue;
      auto frames = propagateFrameMasks(project, projectFile, part.name, view);
      if (!frames) return frames.error();
      proposed += *frames;
    }
  }
  return proposed;
}

std::string meshToObj(const DrawingMesh& mesh) {
  std::ostringstream obj;
  obj.precision(17);
  obj << "# Standee drawing mesh: drawing pixels, x right, y down\n";
  for (const Vec2& v : mesh.vertices) obj << "v " << v.x << ' ' << v.y << " 0\n";
  for (const auto& t : mesh.triangles) obj << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  return obj.str();
}

nlohmann::ordered_json meshReport(const MeshResult& result) {
  nlohmann::ordered_json report;
  const MeshStats& s = result.stats;
  report["vertices"] = s.vertices;
  report["triangles"] = s.triangles;
  report["components"] = s.components;
  report["holes"] = s.holes;
  report["minAngleDeg"] = s.minAngleDeg;
  report["degenerateTriangles"] = s.degenerateTriangles;
  report["invertedTriangles"] = s.invertedTriangles;
  report["outlineDistancePx"] = s.outlineDistancePx;
  report["minAngleP5Deg"] = s.minAngleP5Deg;
  report["opaquePixels"] = s.opaquePixels;
  report["uncoveredPixels"] = s.uncoveredPixels;
  report["cover"] = s.cover;
  report["spill"] = s.spill;
  report["issues"] = nlohmann::ordered_json::array();
  for (const Warning& w : result.issues) report["issues"].push_back(w.message());
  static const char* names[] = {"joint", "margin_left", "margin_right"};
  for (std::size_t side = 0; side < 2; ++side) {
    const RegionSplit& split = result.mesh.regions[side];
    nlohmann::ordered_json j;
    j["hasMask"] = split.hasMask;
    j["triangleRegion"] = nlohmann::ordered_json::array();
    for (Region r : split.triangleRegion) j["triangleRegion"].push_back(names[static_cast<int>(r)]);
    j["marginCoordinate"] = split.marginCoordinate;
    report[side == 0 ? "towardPrevious" : "towardNext"] = std::move(j);
  }
  return report;
}

}  // namespace standee::authoring
