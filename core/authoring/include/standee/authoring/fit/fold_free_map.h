// A fold-free piecewise-linear map of a disk mesh onto a target polygon with a prescribed
// one-to-one outline correspondence (real-art.md §4.3, route A): the harmonic extension when it
// does not fold, else the PL homeomorphism through a common convex polygon, sampled at the
// vertices and, where the sampling folds, untangled with the foldover-free energy of Garanzha et
// al. (2021) with the outline fixed; where that stalls, the same homeomorphism on the common
// refinement of the two outline triangulations, exact (route F). CGAL only through
// constrainedTriangulation() of mesh/alpha_mesh.h.
//
// Frame: any, as stored; the domain's triangles must all have positive signed area in it, and its
// outline loop runs with the interior on the left (standee::boundaryLoop). The target outline must
// be a simple polygon of the same orientation.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "standee/runtime/expected.h"
#include "standee/runtime/mesh2.h"

namespace standee::authoring {

/// How foldFreeMap() found its map.
enum class FoldFreeMethod {
  kHarmonic,       ///< Cotangent harmonic extension of the outline (0 flips as solved).
  kConvexPolygon,  ///< PL homeomorphism through a common convex polygon, 0 flips as sampled (then smoothed).
  kUntangled,      ///< The convex-polygon map, folds removed by the foldover-free energy (then smoothed).
  /// Where untangling stalls: the convex-polygon map itself on the common refinement of the two
  /// outline triangulations (real-art.md §4.4), exact and so fold-free (then smoothed).
  kCommonRefinement,
};

/// "harmonic", "convex-polygon", "untangled" or "common-refinement".
const char* foldFreeMethodName(FoldFreeMethod method);

struct FoldFreeMapParams {
  /// Whole call, a guard only: the iteration budgets below end the work first on any ordinary
  /// machine, so the result does not depend on the machine's speed or load.
  double deadlineMs = 2000.0;
  bool tryHarmonic = true;  ///< Step 1: keep the cotangent harmonic extension if it has 0 flips.
  bool untangle = true;     ///< Step 3 (off only to show what it does).
  bool splitChords = true;  ///< Before untangling, split chords (off only to show what it does).
  /// After untangling, lower the whole map's distortion: at most this many epsilon updates of
  /// smoothingInnerIterations L-BFGS iterations each (never past the deadline); 0 = no smoothing.
  /// It stops earlier when it converges.
  int smoothingOuterIterations = 8;
  int smoothingInnerIterations = 50;
  /// Smoothing reference triangles at the sampled map's local area scale (else at the mean scale).
  bool localAreaScale = true;
  /// Untangling reference triangles: the sampled map's own unfolded triangles (else the source's).
  bool mapReference = true;
  /// When the untangler stalls with folds left: split the folded triangles' interior edges and
  /// untangle again, at most this many times (0 = never).
  int refinementRounds = 2;
  /// When untangling fails even so: remesh on the common refinement (kCommonRefinement).
  bool commonRefinement = true;
  int untangleRings = 2;         ///< First untangling region: vertices this many edges from a fold.
  int maxOuterIterations = 60;   ///< Untangler: epsilon updates.
  int maxInnerIterations = 100;  ///< Untangler: L-BFGS iterations per epsilon.
  /// Untangler: smallest sigma of the epsilon update. The reference code's 0.1 shrinks epsilon by
  /// about 5 % per solve when the energy barely changes (a nearly valid start); 0.5 by about 30 %.
  double minSigma = 0.5;
  double theta = 1.0 / 128.0;  ///< Weight of the area term against the conformal term.
};

struct FoldFreeMapReport {
  FoldFreeMethod method = FoldFreeMethod::kHarmonic;
  int harmonicFlips = -1;           ///< Flipped triangles of the harmonic extension (-1: not tried).
  int flipsBeforeUntangle = 0;      ///< Flipped triangles of the convex-polygon map as sampled (after splits).
  int splitChords = 0;              ///< Chords (interior edges joining two outline vertices) split.
  int splitAroundFolds = 0;         ///< Interior edges of folded triangles split after a stall.
  int flipped = 0;                  ///< Flipped triangles of the result (0 on success).
  double minDet = 0.0;              ///< Smallest det J (target area / source area) over the triangles.
  DistortionStats distortion;       ///< Of the result (maxK, minSigma2 relative to the domain).
  int outerIterations = 0;          ///< Untangler epsilon updates (untangling and smoothing).
  int lbfgsIterations = 0;          ///< Untangler L-BFGS iterations, all solves.
  double foldFreeMs = 0.0;          ///< Time from the call until the map was first fold-free.
  bool smoothingConverged = false;  ///< The smoothing after untangling converged before the deadline.
  double milliseconds = 0.0;        ///< The whole call.
};

/// The result. When `refined` is false, `domain` is a copy of the input. When it is true, the
/// untangler needed more freedom than the input connectivity has (a chord maps to a straight
/// segment between two fixed outline points, which may leave a concave target; or it stalled
/// with folds left): `domain` keeps every input vertex at its index with its rest position,
/// appends the new vertices (midpoints of the split chords and of the folded triangles' interior
/// edges, or, with kCommonRefinement, the crossings of the two outline triangulations that survive
/// the simplification; rest positions in domain.vertices), and replaces the triangles. The outline
/// loop is unchanged (new vertices are interior).
struct FoldFreeMap {
  TriMesh2 domain;
  bool refined = false;
  Eigen::MatrixX2d target;  ///< domain.vertexCount() x 2; loop vertices exactly at their targets.
  FoldFreeMapReport report;
};

/// Maps `domain` onto the polygon `loopTargets` (row k: the target of vertex loop[k]).
/// Errors (file: `file`, where "joint"): a malformed domain or loop, a loop target polygon that is
/// degenerate, self-intersecting or wrongly oriented, or no fold-free map within the deadline
/// (with the number of triangles that still fold).
Expected<FoldFreeMap> foldFreeMap(const TriMesh2& domain, const std::vector<int>& loop,
                                  const Eigen::MatrixX2d& loopTargets, const FoldFreeMapParams& params = {},
                                  const std::string& file = "");

/// Triangulates the simple counterclockwise polygon points[polygon[0]], points[polygon[1]], ...
/// without new points, clipping the best-shaped ear each time (collinearity with a relative
/// tolerance, so no triangle is flat). Appends triangles of indices into `points`; false if no ear
/// is found (a degenerate or self-touching polygon).
bool triangulatePolygon(const std::vector<Eigen::Vector2d>& points, const std::vector<int>& polygon,
                        std::vector<std::array<int, 3>>& out);

/// The cotangent harmonic extension of values fixed where `fixed` is set (weights clamped below at
/// a small positive value, as transition_build's keyframe fill). #V x 2.
Eigen::MatrixX2d harmonicExtension(const TriMesh2& domain, const Eigen::MatrixX2d& values,
                                   const std::vector<bool>& fixed);

/// Per-vertex differentials of the PL map domain.vertices -> target (area-weighted over the
/// incident triangles, real-art.md §4.5 step 4): a = f_z and b = conj(f_zbar), #V each.
struct VertexDifferentials {
  Eigen::VectorXcd a;
  Eigen::VectorXcd b;
};
VertexDifferentials vertexDifferentials(const TriMesh2& domain, const Eigen::MatrixX2d& target);

}  // namespace standee::authoring
