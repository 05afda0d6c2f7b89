#include "standee/runtime/mesh2.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <unordered_map>

namespace standee {

using Complex = std::complex<double>;

Eigen::VectorXcd toComplex(const Eigen::MatrixX2d& positions) {
  Eigen::VectorXcd z(positions.rows());
  for (Eigen::Index i = 0; i < positions.rows(); ++i) z[i] = Complex(positions(i, 0), positions(i, 1));
  return z;
}

Eigen::MatrixX2d fromComplex(const Eigen::VectorXcd& positions) {
  Eigen::MatrixX2d p(positions.size(), 2);
  for (Eigen::Index i = 0; i < positions.size(); ++i) {
    p(i, 0) = positions[i].real();
    p(i, 1) = positions[i].imag();
  }
  return p;
}

double signedTriangleArea(const Eigen::MatrixX2d& positions, const Eigen::MatrixX3i& triangles, int f) {
  const Eigen::Vector2d a = positions.row(triangles(f, 0));
  const Eigen::Vector2d b = positions.row(triangles(f, 1));
  const Eigen::Vector2d c = positions.row(triangles(f, 2));
  return 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
}

double boundingBoxDiagonal(const Eigen::MatrixX2d& positions) {
  if (positions.rows() == 0) return 0.0;
  const Eigen::Vector2d lo = positions.colwise().minCoeff();
  const Eigen::Vector2d hi = positions.colwise().maxCoeff();
  return (hi - lo).norm();
}

namespace {

std::uint64_t edgeKey(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

}  // namespace

Eigen::VectorXd lumpedAreaWeights(const TriMesh2& mesh) {
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(mesh.vertexCount());
  for (int f = 0; f < mesh.triangleCount(); ++f) {
    const double area = std::abs(signedTriangleArea(mesh.vertices, mesh.triangles, f));
    for (int k = 0; k < 3; ++k) weights[mesh.triangles(f, k)] += area / 3.0;
  }
  return weights / weights.sum();
}

Eigen::MatrixX2i uniqueEdges(const Eigen::MatrixX3i& triangles, int vertexCount) {
  (void)vertexCount;
  std::vector<std::uint64_t> keys;
  keys.reserve(static_cast<std::size_t>(triangles.rows()) * 3);
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    for (int k = 0; k < 3; ++k) keys.push_back(edgeKey(triangles(f, k), triangles(f, (k + 1) % 3)));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  Eigen::MatrixX2i edges(static_cast<Eigen::Index>(keys.size()), 2);
  for (std::size_t e = 0; e < keys.size(); ++e) {
    edges(static_cast<Eigen::Index>(e), 0) = static_cast<int>(keys[e] >> 32);
    edges(static_cast<Eigen::Index>(e), 1) = static_cast<int>(keys[e] & 0xffffffffu);
  }
  return edges;
}

Expected<int> checkDiskMesh(const TriMesh2& mesh, const std::string& file) {
  const int nv = mesh.vertexCount();
  const int nf = mesh.triangleCount();
  if (nv < 3 || nf < 1) return Error{file, "", "mesh needs at least 3 vertices and 1 triangle"};
  if (!mesh.vertices.allFinite()) return Error{file, "vertices", "a vertex coordinate is not a finite number"};
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles(f, k);
      if (v < 0 || v >= nv) {
        return Error{
            file, "triangle " + std::to_string(f),
            "vertex index " + std::to_string(v) + " is out of range (mesh has " + std::to_string(nv) + " vertices)"};
      }
    }
  }
  // Orientation: all alike, none degenerate (relative to the mesh size, so units do not matter).
  const double size = boundingBoxDiagonal(mesh.vertices);
  const double tinyArea = 1e-14 * size * size;
  int sign = 0;
  for (int f = 0; f < nf; ++f) {
    const double area = signedTriangleArea(mesh.vertices, mesh.triangles, f);
    if (std::abs(area) <= tinyArea) return Error{file, "triangle " + std::to_string(f), "triangle has zero area"};
    const int s = area > 0 ? 1 : -1;
    if (sign == 0) sign = s;
    if (s != sign) {
      return Error{file, "triangle " + std::to_string(f),
                   "triangle is inverted relative to triangle 0 (the source mesh must not fold)"};
    }
  }
  // Edge manifoldness and boundary: count directed half-edges.
  std::unordered_map<std::uint64_t, int> useCount;
  useCount.reserve(static_cast<std::size_t>(nf) * 3);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles(f, k);
      const int b = mesh.triangles(f, (k + 1) % 3);
      if (a == b) return Error{file, "triangle " + std::to_string(f), "triangle repeats a vertex"};
      if (++useCount[edgeKey(a, b)] > 2) {
        return Error{file, "edge " + std::to_string(a) + "-" + std::to_string(b),
                     "edge is shared by more than two triangles (non-manifold)"};
      }
    }
  }
  // Connectivity over vertices used by triangles; unused vertices are an error too (they would have
  // no defined position under any map).
  std::vector<int> parent(static_cast<std::size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  };
  std::vector<bool> used(static_cast<std::size_t>(nv), false);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      used[static_cast<std::size_t>(mesh.triangles(f, k))] = true;
      parent[static_cast<std::size_t>(find(mesh.triangles(f, k)))] = find(mesh.triangles(f, (k + 1) % 3));
    }
  }
  for (int v = 0; v < nv; ++v) {
    if (!used[static_cast<std::size_t>(v)]) {
      return Error{file, "vertex " + std::to_string(v), "vertex is not used by any triangle"};
    }
    if (find(v) != find(0)) return Error{file, "vertex " + std::to_string(v), "mesh is not connected"};
  }
  // Boundary: edges used once. A disk has exactly one boundary loop; V - E + F = 1.
  std::size_t boundaryEdges = 0;
  for (const auto& [key, count] : useCount) boundaryEdges += count == 1 ? 1 : 0;
  if (boundaryEdges < 3) return Error{file, "boundary", "mesh has no boundary (closed surface)"};
  const long long euler = static_cast<long long>(nv) - static_cast<long long>(useCount.size()) + nf;
  TriMesh2 positive = mesh;
  if (sign < 0) positive.vertices.col(1) *= -1.0;
  const std::vector<int> loop = boundaryLoop(positive.triangles, nv);
  if (euler != 1 || loop.size() != boundaryEdges) {
    return Error{file, "boundary",
                 "mesh is not a topological disk (holes or several boundary loops are not supported: Euler "
                 "characteristic " +
                     std::to_string(euler) + ", " + std::to_string(boundaryEdges) + " boundary edges, first loop " +
                     std::to_string(loop.size()) + ")"};
  }
  return sign;
}

std::vector<int> boundaryLoop(const Eigen::MatrixX3i& triangles, int vertexCount) {
  // A boundary half-edge a->b is one whose twin b->a does not exist. For positive triangles the
  // boundary half-edges run CCW around the disk.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(static_cast<std::size_t>(triangles.rows()) * 3);
  auto key = [](int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); };
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    for (int k = 0; k < 3; ++k) directed[key(triangles(f, k), triangles(f, (k + 1) % 3))] = 1;
  }
  std::vector<int> next(static_cast<std::size_t>(vertexCount), -1);
  int start = -1;
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = triangles(f, k);
      const int b = triangles(f, (k + 1) % 3);
      if (!directed.count(key(b, a))) {
        next[static_cast<std::size_t>(a)] = b;
        if (start < 0 || a < start) start = a;
      }
    }
  }
  std::vector<int> loop;
  if (start < 0) return loop;
  int v = start;
  do {
    loop.push_back(v);
    v = next[static_cast<std::size_t>(v)];
  } while (v >= 0 && v != start && loop.size() <= static_cast<std::size_t>(vertexCount));
  return loop;
}

TriangleJacobian triangleJacobian(Complex x0, Complex x1, Complex x2, Complex y0, Complex y1, Complex y2) {
  // bdh.md §4.3: with e_k the edge opposite vertex k and 4A = 2 Im(conj(x1 - x0)(x2 - x0)),
  // fz = sum conj(i e_k) y_k / 4A and fzbar = sum (i e_k) y_k / 4A.
  const Complex i(0.0, 1.0);
  const Complex e0 = x2 - x1;
  const Complex e1 = x0 - x2;
  const Complex e2 = x1 - x0;
  const double fourA = 2.0 * (std::conj(x1 - x0) * (x2 - x0)).imag();
  const Complex fz = (std::conj(i * e0) * y0 + std::conj(i * e1) * y1 + std::conj(i * e2) * y2) / fourA;
  const Complex fzbar = ((i * e0) * y0 + (i * e1) * y1 + (i * e2) * y2) / fourA;
  return {fz, fzbar};
}

void DistortionStats::merge(const DistortionStats& other) {
  count += other.count;
  flipped += other.flipped;
  maxK = std::max(maxK, other.maxK);
  maxSigma1 = std::max(maxSigma1, other.maxSigma1);
  minSigma2 = std::min(minSigma2, other.minSigma2);
}

void DistortionStats::add(Complex fz, Complex fzbar) {
  const double a = std::abs(fz);
  const double b = std::abs(fzbar);
  ++count;
  if (a * a - b * b <= 0.0) ++flipped;
  maxK = std::max(maxK, a > 0.0 ? b / a : std::numeric_limits<double>::infinity());
  maxSigma1 = std::max(maxSigma1, a + b);
  minSigma2 = std::min(minSigma2, a - b);
}

DistortionStats triangleDistortion(const TriMesh2& source, const Eigen::MatrixX2d& target) {
  STANDEE_ASSERT(target.rows() == source.vertices.rows(),
                 "standee::triangleDistortion(): target and source have different vertex counts");
  DistortionStats stats;
  auto z = [](const Eigen::MatrixX2d& p, int v) { return Complex(p(v, 0), p(v, 1)); };
  for (int f = 0; f < source.triangleCount(); ++f) {
    const int i0 = source.triangles(f, 0);
    const int i1 = source.triangles(f, 1);
    const int i2 = source.triangles(f, 2);
    const TriangleJacobian j = triangleJacobian(z(source.vertices, i0), z(source.vertices, i1), z(source.vertices, i2),
                                                z(target, i0), z(target, i1), z(target, i2));
    stats.add(j.fz, j.fzbar);
  }
  return stats;
}

double maxVertexDistance(const Eigen::MatrixX2d& a, const Eigen::MatrixX2d& b) {
  STANDEE_ASSERT(a.rows() == b.rows(), "standee::maxVertexDistance(): different vertex counts");
  if (a.rows() == 0) return 0.0;
  return (a - b).rowwise().norm().maxCoeff();
}

DisjointSets::DisjointSets(int count) : parent_(static_cast<std::size_t>(std::max(count, 0))) {
  std::iota(parent_.begin(), parent_.end(), 0);
}

int DisjointSets::find(int v) {
  while (parent_[static_cast<std::size_t>(v)] != v) {
    parent_[static_cast<std::size_t>(v)] = parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(v)])];
    v = parent_[static_cast<std::size_t>(v)];
  }
  return v;
}

bool DisjointSets::unite(int a, int b) {
  a = find(a);
  b = find(b);
  if (a == b) return false;
  parent_[static_cast<std::size_t>(a)] = b;
  return true;
}

}  // namespace standee
