// Meshing every drawing of a project (what `standee-cli build` runs before fitting), and the
// text forms of a drawing mesh (OBJ, JSON report).
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "standee/authoring/mesh/alpha_mesh.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

/// The mesh of one part in one view, with what was used for its joint masks.
struct PartViewMesh {
  int part = 0;
  View view = View::Front;
  MeshResult result;
  std::array<bool, 2> maskProposed{};  ///< The side had no painted mask; an automatic proposal was used.
  double milliseconds = 0;
};

struct ProjectMeshes {
  std::vector<PartViewMesh> meshes;
  std::vector<Error> errors;    ///< Drawings that could not be meshed (the rest still are).
  std::vector<Warning> issues;  ///< Region problems an artist should look at.
};

/// Every drawing of a project by part and view (empty where absent or unreadable).
using PartViewDrawings = PerPartView<std::optional<Image>>;

/// Decodes every present drawing (errors collected; a failed drawing stays empty).
PartViewDrawings loadDrawings(const Project& project, const std::filesystem::path& projectFile,
                              std::vector<Error>& errors);

/// Meshes one drawing with its joint masks; an unpainted mask is proposed from the neighbouring
/// drawing in `drawings` (from loadDrawings()).
Expected<PartViewMesh> meshPartView(const Project& project, const std::filesystem::path& projectFile, int part,
                                    View view, const PartViewDrawings& drawings, const AlphaMeshParams& params);

/// Meshes every present drawing. Unpainted joint masks are replaced by proposals (the overlap
/// with the neighbouring view's drawing on the canvas). `progress(done, total)` may return false
/// to cancel; then the result holds what was done so far.
ProjectMeshes meshProject(const Project& project, const std::filesystem::path& projectFile,
                          const AlphaMeshParams& params, const std::function<bool(int, int)>& progress = {});

/// Writes a proposed joint mask for every unpainted joint whose neighbouring view has a drawing
/// (the overlap of the two drawings on the canvas), as drawings/<part>/<view>.joint-<nb>.png
/// beside the project, and records it in `project` marked as proposed. Returns how many were
/// proposed. Painted masks are never touched; the caller saves the project. The frames of a part
/// view (animation drawings) get drawing 0's masks re-fitted (propagateFrameMasks), also proposed.
Expected<int> proposeMissingJointMasks(Project& project, const std::filesystem::path& projectFile);

/// Wavefront OBJ of the mesh: `v x y 0` per vertex (drawing pixels), `f a b c` (1-based).
std::string meshToObj(const DrawingMesh& mesh);

/// JSON report of a mesh: statistics (MeshStats, including cover and spill), issues, and per side
/// the region of every triangle ("joint", "margin_left", "margin_right") and the margin
/// coordinate of every vertex.
nlohmann::ordered_json meshReport(const MeshResult& result);

}  // namespace standee::authoring
