// Disk meshes and concave target outlines for the fold-free map (fold_free_map.h): the test and
// the benchmark share them.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "shapes.h"
#include "standee/authoring/mesh/alpha_mesh.h"
#include "standee/runtime/mesh2.h"

namespace standee::test {

/// A CGAL mesh of a disc drawing (radius in pixels; maxEdgePx sets the density), as a TriMesh2
/// (positive triangles) with its outline loop.
struct DiskDomain {
  TriMesh2 mesh;
  std::vector<int> loop;
};

/// A CGAL mesh of a drawing (one piece without holes) as a TriMesh2 with its outline loop.
inline DiskDomain meshedDrawing(const Image& drawing, double maxEdgePx) {
  authoring::AlphaMeshParams params;
  params.maxEdgePx = maxEdgePx;
  auto meshed = authoring::meshDrawing(drawing, {nullptr, nullptr}, params, "drawing");
  DiskDomain d;
  if (!meshed) return d;
  const auto& m = meshed->mesh;
  d.mesh.vertices.resize(static_cast<Eigen::Index>(m.vertices.size()), 2);
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    d.mesh.vertices.row(static_cast<Eigen::Index>(v)) << m.vertices[v].x, m.vertices[v].y;
  }
  d.mesh.triangles.resize(static_cast<Eigen::Index>(m.triangles.size()), 3);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    d.mesh.triangles.row(static_cast<Eigen::Index>(f)) << m.triangles[f][0], m.triangles[f][1], m.triangles[f][2];
  }
  d.loop = boundaryLoop(d.mesh.triangles, d.mesh.vertexCount());
  return d;
}

inline DiskDomain meshedDisc(double radius, double maxEdgePx) {
  return meshedDrawing(disc(static_cast<int>(2 * radius + 8), radius), maxEdgePx);
}

/// A closed polyline (positive signed area), densely sampled.
using Outline = std::vector<Eigen::Vector2d>;

/// An arc of radius r about c from angle a0 to a1 (either direction), `steps` segments, without
/// its last point.
inline void appendArc(Outline& out, Eigen::Vector2d c, double r, double a0, double a1, int steps) {
  for (int k = 0; k < steps; ++k) {
    const double a = a0 + (a1 - a0) * k / steps;
    out.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
}

/// A "C": the annulus sector between radii 20 and 60 about (0, 0), open on the +x side over
/// `gapDeg` degrees (a deep notch).
inline Outline cShape(double gapDeg = 60) {
  const double half = gapDeg * std::numbers::pi / 360.0;
  Outline out;
  appendArc(out, {0, 0}, 60, half, 2 * std::numbers::pi - half, 120);
  appendArc(out, {0, 0}, 20, 2 * std::numbers::pi - half, half, 40);
  return out;
}

/// A star with `points` tips at radius 60 and notches at radius `inner`.
inline Outline star(int points = 5, double inner = 15) {
  Outline out;
  for (int k = 0; k < 2 * points; ++k) {
    const double a = std::numbers::pi * k / points, r = k % 2 == 0 ? 60.0 : inner;
    out.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return out;
}

/// A body of radius 30 with a limb of `length` and width `width` along +x (length/width 15 by
/// default: harmonic measure along it is about exp(-47)).
inline Outline lollipop(double length = 150, double width = 10) {
  const double h = width / 2, alpha = std::asin(h / 30.0);
  Outline out;
  out.emplace_back(30 * std::cos(alpha) + length, -h);
  out.emplace_back(30 * std::cos(alpha) + length, h);
  appendArc(out, {0, 0}, 30, alpha, 2 * std::numbers::pi - alpha, 100);
  return out;
}

/// The outline of a drawing as CGAL meshes it (what a transition's target joint outline is): a
/// creature 120 px wide with two legs 60 px long and a gap between them, and a tail.
inline Outline creatureOutline() {
  const Image creature = paint(160, 140, [](double x, double y) {
    const bool body = std::hypot((x - 70) / 50, (y - 45) / 30) <= 1;
    const bool legs = y > 40 && y < 125 && ((x > 30 && x < 50) || (x > 90 && x < 110));
    const bool tail = y > 35 && y < 45 && x > 100 && x < 155;
    return body || legs || tail;
  });
  const DiskDomain d = meshedDrawing(creature, 6);
  Outline out;
  for (int v : d.loop) out.emplace_back(d.mesh.vertices(v, 0), d.mesh.vertices(v, 1));
  return out;
}

/// transition_build_test's fallback case: a thin horseshoe (ring 40-55 px, open at the bottom),
/// outlined as CGAL meshes it.
inline Outline horseshoeOutline() {
  const Image horseshoe = paint(120, 120, [](double x, double y) {
    const double r = std::hypot(x - 60, y - 60);
    return r < 55 && r > 40 && !(y > 60 && std::abs(x - 60) < 12);
  });
  const DiskDomain d = meshedDrawing(horseshoe, 12);
  Outline out;
  for (int v : d.loop) out.emplace_back(d.mesh.vertices(v, 0), d.mesh.vertices(v, 1));
  return out;
}

/// Points on the closed outline at normalised arc lengths `u` (in [0, 1)), starting from
/// outline point 0.
inline Eigen::MatrixX2d onOutline(const Outline& outline, const std::vector<double>& u) {
  std::vector<double> s(outline.size() + 1, 0.0);
  for (std::size_t k = 0; k < outline.size(); ++k) {
    s[k + 1] = s[k] + (outline[(k + 1) % outline.size()] - outline[k]).norm();
  }
  Eigen::MatrixX2d out(static_cast<Eigen::Index>(u.size()), 2);
  std::size_t edge = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double at = u[i] * s.back();
    while (edge + 1 < outline.size() && s[edge + 1] <= at) ++edge;
    const double t = (at - s[edge]) / (s[edge + 1] - s[edge]);
    const Eigen::Vector2d p = (1 - t) * outline[edge] + t * outline[(edge + 1) % outline.size()];
    out.row(static_cast<Eigen::Index>(i)) = p.transpose();
  }
  return out;
}

/// The loop's normalised arc lengths on the mesh (increasing from 0 at loop[0]): with
/// onOutline(), an arc-length correspondence, what transition_build uses without pins.
inline std::vector<double> loopArcLength(const DiskDomain& d) {
  std::vector<double> u(d.loop.size(), 0.0);
  double total = 0;
  for (std::size_t k = 0; k < d.loop.size(); ++k) {
    const int a = d.loop[k], b = d.loop[(k + 1) % d.loop.size()];
    if (k + 1 < d.loop.size()) u[k + 1] = u[k] + (d.mesh.vertices.row(a) - d.mesh.vertices.row(b)).norm();
    total += (d.mesh.vertices.row(a) - d.mesh.vertices.row(b)).norm();
  }
  for (double& x : u) x /= total;
  return u;
}

}  // namespace standee::test
