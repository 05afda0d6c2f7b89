// Meshes from art: a quality constrained Delaunay triangulation (CGAL) of a drawing's alpha,
// split into joint and margin regions for each of its two transitions (product.md §2.1 step 2,
// §2.3). GUI-free; Params in, plain data out.
//
// Frame: drawing pixels (x right, y down), as in contours.h. Triangles have positive signed area
// in that frame. Vertices on the outline lie on the simplified alpha contour: by default the
// outward outline (OutlineMode::Outward), so the mesh covers the whole square of every pixel at
// least as opaque as the threshold, with a thin rim over transparent pixels (cover and spill in
// MeshStats).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "standee/authoring/mesh/contours.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"

namespace standee::authoring {

struct AlphaMeshParams {
  /// Outline extraction (threshold, speck area, simplification): outward by default.
  ContourParams contour{.mode = OutlineMode::Outward};
  double minAngleDeg = 25;  ///< Delaunay refinement angle bound (CGAL terminates reliably up to ~30°).
  double maxEdgePx = 12;    ///< Longest edge allowed inside the mesh, pixels (density); 0 = no bound.
  /// Small drawings get proportionally finer meshes: the longest edge is also at most the side of
  /// the drawing's opaque area (sqrt, pixels) over this, but not below minEdgePx; 0 = maxEdgePx
  /// alone. A 20-pixel foot at 12 px would be two triangles across, too coarse for a morph to
  /// follow the turn (effectiveMaxEdgePx()).
  double edgesAcross = 10;
  double minEdgePx = 2;
};

/// The longest edge the mesher allows in a drawing with `opaqueAreaPx` opaque pixels (maxEdgePx,
/// edgesAcross and minEdgePx); 0 = no bound.
double effectiveMaxEdgePx(const AlphaMeshParams& params, double opaqueAreaPx);

/// Which region of one transition a triangle belongs to (paper fig. 6: joint red, margins blue).
/// Left/right are along the drawing's x axis, relative to the joint.
enum class Region : std::uint8_t { Joint = 0, MarginLeft = 1, MarginRight = 2 };

/// The split of a mesh for one transition (one joint mask).
struct RegionSplit {
  bool hasMask = false;                ///< A mask (painted or proposed) was given for this side.
  std::vector<Region> triangleRegion;  ///< #F. Without a mask: every triangle is Joint.
  /// #V margin coordinate m in [0, 1]: 0 on the joint seam (and on joint-only vertices), 1 at the
  /// margin's far edge, measured along x (product.md §2.3).
  std::vector<double> marginCoordinate;
  std::vector<bool> seamVertex;  ///< #V: shared by a joint and a margin triangle.
};

struct DrawingMesh {
  std::vector<Vec2> vertices;                 ///< #V, drawing pixels.
  std::vector<std::array<int, 3>> triangles;  ///< #F, positive orientation.
  std::array<RegionSplit, 2> regions;         ///< [0] toward view k-1, [1] toward view k+1.
};

struct MeshStats {
  int vertices = 0;
  int triangles = 0;
  int components = 0;  ///< Connected pieces of the drawing.
  int holes = 0;
  double minAngleDeg = 0;        ///< Smallest triangle angle in the mesh.
  int degenerateTriangles = 0;   ///< |area| < 1e-9 px².
  int invertedTriangles = 0;     ///< Non-positive area.
  double outlineDistancePx = 0;  ///< Hausdorff distance, mesh outline vs exact alpha contour.
  double minAngleP5Deg = 0;      ///< 5th percentile of the triangles' smallest angles.
  // Cover and spill (measureCover), "opaque" meaning alpha >= the contour threshold.
  int opaquePixels = 0;     ///< Pixels at least as opaque as the threshold.
  int uncoveredPixels = 0;  ///< Of those, pixels whose square the mesh does not wholly cover.
  double cover = 0;         ///< 1 - uncoveredPixels / opaquePixels (1 when there are none).
  double spill = 0;         ///< Share of the mesh's area over pixels below the threshold or off the image.
};

/// Cover and spill of a mesh over a drawing, by rasterising its triangles exactly (each clipped
/// against every pixel square it touches): a pixel with alpha >= alphaThreshold is covered when
/// the triangles cover at least 99.9 % of its square (the rest is floating-point slack on an
/// outline that runs along the pixel edges); spill is the triangles' area over pixels below the
/// threshold or off the image, divided by the mesh's area. Fills those fields of MeshStats.
struct MeshCover {
  int opaquePixels = 0;
  int uncoveredPixels = 0;
  double cover = 1;
  double spill = 0;
  double meshArea = 0;  ///< px²
};
MeshCover measureCover(const DrawingMesh& mesh, const Image& drawing, int alphaThreshold);

struct MeshResult {
  DrawingMesh mesh;
  MeshStats stats;
  /// Problems an artist should fix (joint split into pieces, margin not touching the joint,
  /// slivers, mask outside the drawing); `where` names the transition side.
  std::vector<Warning> issues;
};

/// Meshes `drawing`. `jointMasks[s]` (may be null) has the drawing's size; a pixel is joint
/// where its alpha >= 128. `label` names the drawing in messages ("head/front"). Errors: no
/// opaque pixel, masks of the wrong size, a triangulation failure.
Expected<MeshResult> meshDrawing(const Image& drawing, const std::array<const Image*, 2>& jointMasks,
                                 const AlphaMeshParams& params, const std::string& label);

/// Constrained Delaunay triangulation (CGAL, no refinement) of `points` with `segments` (pairs of
/// indices into `points`) as constraints, keeping the triangles inside the simple CCW polygon
/// `outline` (indices; its edges are constraints too). Every point is the vertex of its index, but
/// a point given twice is the vertex of its first index (the later one is then in no triangle);
/// points the triangulation adds where two segments cross are appended to `points`. Triangles are
/// positively oriented. Errors (naming `file`): a triangulation failure.
Expected<std::vector<std::array<int, 3>>> constrainedTriangulation(std::vector<Vec2>& points,
                                                                   const std::vector<std::array<int, 2>>& segments,
                                                                   const std::vector<int>& outline,
                                                                   const std::string& file);

/// Smallest angle of a triangle, degrees.
double minAngleDeg(Vec2 a, Vec2 b, Vec2 c);

/// The automatic joint mask of a drawing that has none painted: the whole drawing (every painted
/// pixel), whose pieces the transition build matches to the neighbouring view's (real-art.md
/// §1.4; the overlap of the two placed drawings, proposed before, splits into pieces on real art).
/// Same size as `drawing`, red where set; the artist accepts or repaints it.
Image proposeJointMask(const Image& drawing);

}  // namespace standee::authoring
