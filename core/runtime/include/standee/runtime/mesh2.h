// Planar triangle meshes and the per-triangle distortion of a piecewise-linear map between two of
// them (bdh.md §4.3). Shared by the interpolators (runtime), the transition build and the reports.
#pragma once

#include <complex>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "standee/runtime/expected.h"

namespace standee {

/// A planar triangle mesh.
/// Coordinates are in any unit (drawing pixels in practice) and in the frame as stored: the code
/// never assumes y up or y down. A triangle's orientation is the sign of its signed area
/// (x1 - x0) x (x2 - x0) in that frame ("CCW" = positive when y is up). The interpolators accept a
/// source mesh whose triangles are either all positive or all negative (y-down art drawn CCW on
/// screen is all negative) and handle the mirror internally.
struct TriMesh2 {
  Eigen::MatrixX2d vertices;   ///< #V x 2 positions.
  Eigen::MatrixX3i triangles;  ///< #F x 3 vertex indices, 0-based.

  [[nodiscard]] int vertexCount() const { return static_cast<int>(vertices.rows()); }
  [[nodiscard]] int triangleCount() const { return static_cast<int>(triangles.rows()); }
};

/// Positions as complex numbers z = x + i y (#V).
Eigen::VectorXcd toComplex(const Eigen::MatrixX2d& positions);
/// Inverse of toComplex (#V x 2).
Eigen::MatrixX2d fromComplex(const Eigen::VectorXcd& positions);

/// Signed area of triangle f of `mesh` with the given positions (#V x 2).
double signedTriangleArea(const Eigen::MatrixX2d& positions, const Eigen::MatrixX3i& triangles, int f);

/// Lumped area weights of the vertices (a third of each adjacent triangle's area), summing to 1:
/// the weights of a mesh's area centroid.
Eigen::VectorXd lumpedAreaWeights(const TriMesh2& mesh);

/// Length of the diagonal of the axis-aligned bounding box of the positions ("shape size").
double boundingBoxDiagonal(const Eigen::MatrixX2d& positions);

/// Unique undirected edges of the triangles, #E x 2 with (lower index, higher index), sorted.
Eigen::MatrixX2i uniqueEdges(const Eigen::MatrixX3i& triangles, int vertexCount);

/// Checks that `mesh` is a usable interpolation domain: indices in range, no degenerate triangle,
/// all triangles oriented alike, every edge shared by at most two triangles, connected, and the
/// boundary one closed loop (a topological disk). `file` names the mesh in the Error.
/// On success returns +1 (all triangles positive) or -1 (all negative).
Expected<int> checkDiskMesh(const TriMesh2& mesh, const std::string& file);

/// The boundary loop of a disk mesh whose triangles are all positively oriented, as vertex
/// indices in boundary order (CCW, interior on the left). Precondition: checkDiskMesh() returned +1
/// for this mesh (with y mirrored beforehand if it returned -1).
std::vector<int> boundaryLoop(const Eigen::MatrixX3i& triangles, int vertexCount);

/// Distortion of one triangle of a piecewise-linear map (bdh.md §4.3): fz, fzbar of the affine map
/// source triangle -> target triangle; k = |fzbar|/|fz|, sigma1,2 = |fz| ± |fzbar|.
struct TriangleJacobian {
  std::complex<double> fz;
  std::complex<double> fzbar;
};
TriangleJacobian triangleJacobian(std::complex<double> x0, std::complex<double> x1, std::complex<double> x2,
                                  std::complex<double> y0, std::complex<double> y1, std::complex<double> y2);

/// Summary of distortion over a set of triangles or field samples. `flipped` counts triangles whose
/// orientation changed or collapsed (|fz|^2 - |fzbar|^2 <= 0 relative to the source orientation).
/// maxK, maxSigma1 and minSigma2 are taken over the non-flipped triangles' values and the flipped
/// ones alike (a flipped triangle has k >= 1 and sigma2 <= 0, so the summary shows it).
struct DistortionStats {
  int count = 0;
  int flipped = 0;
  double maxK = 0.0;
  double maxSigma1 = 0.0;
  double minSigma2 = std::numeric_limits<double>::infinity();

  /// Widens this summary by `other` (max of maxima, min of minima, sum of counts).
  void merge(const DistortionStats& other);
  /// Adds one (fz, fzbar) sample.
  void add(std::complex<double> fz, std::complex<double> fzbar);
};

/// Per-triangle distortion of the map source.vertices -> target (#V x 2, same connectivity).
/// Works for either source orientation: the Jacobian is that of the affine map between the two
/// triangles, so "flipped" means the target triangle's signed area has the opposite sign or is 0.
DistortionStats triangleDistortion(const TriMesh2& source, const Eigen::MatrixX2d& target);

/// Largest vertex distance between two position sets (#V x 2 each).
double maxVertexDistance(const Eigen::MatrixX2d& a, const Eigen::MatrixX2d& b);

/// Union-find over the integers [0, count) (path halving): which vertices a set of edges or
/// triangles connects.
class DisjointSets {
 public:
  explicit DisjointSets(int count);
  /// The representative of v's set.
  int find(int v);
  /// Joins the sets of a and b; false if they were one already.
  bool unite(int a, int b);

 private:
  std::vector<int> parent_;
};

}  // namespace standee
