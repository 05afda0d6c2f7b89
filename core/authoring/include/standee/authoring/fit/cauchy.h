// Cauchy (complex barycentric) coordinates on a virtual cage (bdh.md §1.2-1.4), and the polygon
// tools that build the cage: orientation, Douglas-Peucker simplification, miter offset.
//
// Why authoring and not runtime: these are precompute-only (transition build). The per-frame
// runtime never evaluates Cauchy coordinates; it consumes the per-vertex fields they produce
// (standee::BdhTransition). The code is Eigen-only, so it could move to the runtime if an engine
// ever needs to build transitions itself.
//
// Points and polygons are complex numbers z = x + i y (Eigen::VectorXcd), in the working frame of
// the caller (y up: a CCW polygon has positive signed area). Polygons are closed implicitly: no
// repeated end point.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "standee/runtime/expected.h"

namespace standee::authoring {

/// Signed area of a closed polygon (#n). Positive for CCW.
double polygonSignedArea(const Eigen::VectorXcd& polygon);

/// True if no two non-adjacent edges of the closed polygon intersect (O(n^2), for cages).
bool isSimplePolygon(const Eigen::VectorXcd& polygon);

/// Distance from z to the boundary of the closed polygon.
double distanceToPolygon(const Eigen::VectorXcd& polygon, std::complex<double> z);

/// Douglas-Peucker simplification of a closed polygon: indices (increasing) of the vertices kept,
/// so that every dropped vertex is within `tolerance` of the simplified polygon. Keeps >= 3.
std::vector<int> simplifyClosedPolygon(const Eigen::VectorXcd& polygon, double tolerance);

/// Outward offset of a CCW polygon: each edge moves out by `distance` along its normal, vertices
/// at the miter point. Convex corners whose miter would be longer than 4 x distance are bevelled
/// (two vertices). Precondition: polygon is CCW and has no zero-length edge.
Eigen::VectorXcd offsetPolygon(const Eigen::VectorXcd& ccwPolygon, double distance);

/// Splits every edge into `factor` equal parts (n * factor vertices, the original ones kept).
Eigen::VectorXcd subdividePolygon(const Eigen::VectorXcd& polygon, int factor);

/// Outward offset distance at each vertex of a CCW outline, bounded by the exterior local feature
/// size (real-art.md §5): h_i = distance from vertex i to the nearest outline edge that lies in its
/// outward half-plane beyond an arc-length window of 2 maxOffset (half the gap of a notch is h/2),
/// d_i = clamp(0.4 h_i, minOffset, maxOffset), then smoothed so d_i <= d_j + 0.5 |v_i - v_j| along
/// the outline. Offsetting each side of a gap of width g by at most 0.4 g keeps the fronts apart.
Eigen::VectorXd featureBoundedOffsets(const Eigen::VectorXcd& ccwOutline, double maxOffset, double minOffset);

/// Outward offset of a CCW polygon with a distance per edge: edge i -> i+1 moves out by
/// edgeDistances[i], each vertex at the intersection of its two offset edges; convex corners whose
/// miter is longer than 2 x the larger edge offset are bevelled (two vertices). `firstOfVertex`
/// (optional) receives, per polygon vertex, the index of its first offset vertex.
Eigen::VectorXcd offsetPolygon(const Eigen::VectorXcd& ccwPolygon, const Eigen::VectorXd& edgeDistances,
                               std::vector<Eigen::Index>* firstOfVertex = nullptr);

struct VirtualCageParams {
  double offsetFraction = 0.005;  ///< Offset as a fraction of the shape size (bbox diagonal).
  /// Bound the offset by the exterior local feature size (featureBoundedOffsets()), so outlines with
  /// gaps or notches narrower than twice the offset still get a simple cage. Off: one uniform offset.
  bool boundByFeatureSize = true;
  double minOffsetFraction = 0.0005;  ///< Smallest offset in narrow gaps, fraction of the shape size.
  int targetVertices = 64;            ///< Aim for at most this many cage vertices (simplified outline).
  int minVertices = 48;               ///< Subdivide long cage edges up to this many vertices.
  int maxVertices = 256;              ///< Refuse outlines that need more (at tolerance offset / 2).
};

/// Builds the virtual cage around a CCW outline (#P): simplify (tolerance <= offset / 2 at each
/// vertex, chosen to give about targetVertices), offset outward by offsetFraction * shapeSize
/// (bounded by the local feature size if params.boundByFeatureSize; if that cage still
/// self-intersects, retried at half and a quarter of the offset), subdivide to at least
/// minVertices. The result is CCW and simple, or an Error (where = "outline"). `outlineOffsets`
/// (optional) receives the offset used at each outline vertex (#P), for clearance checks.
Expected<Eigen::VectorXcd> buildVirtualCage(const Eigen::VectorXcd& outline, double shapeSize,
                                            const VirtualCageParams& params, Eigen::VectorXd* outlineOffsets = nullptr);

/// Which matrices cauchyCoordinates() computes.
enum CauchyPart : unsigned { kCauchyC = 1u, kCauchyD = 2u, kCauchyE = 4u };

/// #P x n complex matrices: C_j(z), D_j(z) = C_j'(z), E_j(z) = C_j''(z). Empty if not requested.
struct CauchyMatrices {
  Eigen::MatrixXcd c;
  Eigen::MatrixXcd d;
  Eigen::MatrixXcd e;
};

/// Cauchy coordinates of the cage (#n >= 3, CCW) at the points (#P) in closed form, double
/// precision (bdh.md §1.2): with B_j = v_j - z and L_j = Log(B_{j+1} / B_j) (principal log of the
/// ratio, which is the signed angle edge j subtends at z, so no branch issue for z inside),
///   C_j = 1/(2 pi i) [ B_{j+1}/A_{j+1} L_j - B_{j-1}/A_j L_{j-1} ],  A_j = v_j - v_{j-1},
///   D_j = 1/(2 pi i) [ L_{j-1}/A_j - L_j/A_{j+1} ],
///   E_j = 1/(2 pi i) (B_{j+1} - B_{j-1}) / (B_{j-1} B_j B_{j+1}).
/// Precondition: every point lies strictly inside the cage (not checked; use
/// cauchyPartitionOfUnityError() on C to verify: it is ~1e-15 inside and ~1 outside).
CauchyMatrices cauchyCoordinates(const Eigen::VectorXcd& cage, const Eigen::VectorXcd& points, unsigned parts);

/// max over rows of |sum_j C_j - 1|: the self-check "sum C_j = 1 inside a CCW cage".
double cauchyPartitionOfUnityError(const Eigen::MatrixXcd& c);

}  // namespace standee::authoring
