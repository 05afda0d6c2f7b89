// The only translation unit that includes CGAL (it compiles slowly): constrained Delaunay
// triangulation with Delaunay refinement of a drawing's outline and its joint seams, then the
// region split and margin coordinates; and the plain constrained triangulation that the fold-free
// map's common refinement needs (fold_free_map.cpp).
#include "standee/authoring/mesh/alpha_mesh.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <set>

namespace standee::authoring {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Delaunay_mesh_vertex_base_2<Kernel>;
using FaceBase = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Constraints are handed over already split at every crossing (see buildPlanarGraph), so the
// triangulation never has to construct an intersection point itself (doing that with inexact
// constructions could corrupt the mesher; exact constructions were far too slow).
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
using Mesher = CGAL::Delaunay_mesher_2<Cdt, Criteria>;
using Point = Cdt::Point;

constexpr double kPi = std::numbers::pi;

double triangleArea(Vec2 a, Vec2 b, Vec2 c) { return ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)) / 2; }

void insertRing(Cdt& cdt, const Ring& ring) {
  std::vector<Point> points;
  for (Vec2 p : ring.points) points.emplace_back(p.x, p.y);
  cdt.insert_constraint(points.begin(), points.end(), true);
}

// Faces of the bounded components that lie outside the shape (holes), found by the parity of
// constrained outline edges crossed from the unbounded face. Returns a point inside each.
std::vector<Point> holeSeeds(const Cdt& cdt) {
  std::map<Cdt::Face_handle, int> nesting;
  std::vector<std::pair<Cdt::Face_handle, int>> queue{{cdt.infinite_face(), 0}};
  std::vector<Point> seeds;
  // Breadth by level: faces reachable without crossing a constraint share a level.
  while (!queue.empty()) {
    std::vector<std::pair<Cdt::Face_handle, int>> next;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      auto [start, level] = queue[q];
      if (nesting.count(start)) continue;
      // Flood fill one component.
      std::vector<Cdt::Face_handle> stack{start};
      nesting[start] = level;
      bool seeded = false;
      while (!stack.empty()) {
        Cdt::Face_handle f = stack.back();
        stack.pop_back();
        if (level > 0 && level % 2 == 0 && !seeded && !cdt.is_infinite(f)) {
          seeds.push_back(CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
          seeded = true;
        }
        for (int i = 0; i < 3; ++i) {
          Cdt::Face_handle n = f->neighbor(i);
          if (nesting.count(n)) continue;
          if (cdt.is_constrained(Cdt::Edge(f, i))) {
            next.emplace_back(n, level + 1);
          } else {
            nesting[n] = level;
            stack.push_back(n);
          }
        }
      }
    }
    queue = std::move(next);
  }
  return seeds;
}

bool insideShape(Vec2 p, const std::vector<const Ring*>& outline) {
  bool inside = false;
  for (const Ring* ring : outline) {
    const auto& pts = ring->points;
    for (std::size_t i = 0, j = pts.size() - 1; i < pts.size(); j = i++) {
      if ((pts[i].y > p.y) != (pts[j].y > p.y) &&
          p.x < (pts[j].x - pts[i].x) * (p.y - pts[i].y) / (pts[j].y - pts[i].y) + pts[i].x) {
        inside = !inside;
      }
    }
  }
  return inside;
}

// Douglas-Peucker on an open polyline (end points kept).
std::vector<Vec2> simplifyPolyline(const std::vector<Vec2>& points, double tolerance) {
  if (points.size() < 3) return points;
  std::vector<bool> keep(points.size(), false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, points.size() - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    double worst = -1;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const Vec2 p = points[i], u = points[a], v = points[b];
      const double dx = v.x - u.x, dy = v.y - u.y, length2 = dx * dx + dy * dy;
      const double t = length2 > 0 ? std::clamp(((p.x - u.x) * dx + (p.y - u.y) * dy) / length2, 0.0, 1.0) : 0.0;
      const double d = std::hypot(p.x - u.x - dx * t, p.y - u.y - dy * t);
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (worst > tolerance) {
      keep[at] = true;
      stack.emplace_back(a, at);
      stack.emplace_back(at, b);
    }
  }
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (keep[i]) out.push_back(points[i]);
  }
  return out;
}

// Open polylines of the joint region's boundary that run through the inside of the drawing
// (the seams between joint and margins), each end pushed a little past the outline so the
// triangulation splits the outline exactly where the seam meets it. The mesh outline may run up
// to `outlineSpillPx` outside `exactOutline` (outward outlines): the ends are pushed past that too.
std::vector<std::vector<Vec2>> seamPolylines(const std::vector<ContourComponent>& jointContours,
                                             const std::vector<Ring>& exactOutline, double outlineSpillPx) {
  const double overshoot = 1.5 + outlineSpillPx;
  std::vector<const Ring*> outlinePointers;
  for (const Ring& r : exactOutline) outlinePointers.push_back(&r);
  // Nearest point of the drawing's exact edge, and its distance.
  const RingDistanceIndex outlineIndex(exactOutline);
  auto nearestOnOutline = [&](Vec2 p) { return outlineIndex.nearest(p); };
  // Within one pixel of the drawing's own edge: the joint boundary follows the outline there.
  auto onOutline = [&](Vec2 p) { return nearestOnOutline(p).first <= 1.0; };
  auto extend = [](Vec2 from, Vec2 to, double by) {
    const double dx = to.x - from.x, dy = to.y - from.y, length = std::hypot(dx, dy);
    return length > 0 ? Vec2{to.x + dx / length * by, to.y + dy / length * by} : to;
  };
  std::vector<std::vector<Vec2>> seams;
  for (const ContourComponent& component : jointContours) {
    std::vector<const Ring*> rings{&component.outer};
    for (const Ring& hole : component.holes) rings.push_back(&hole);
    for (const Ring* ring : rings) {
      const auto& pts = ring->points;
      const std::size_t n = pts.size();
      // An edge of the joint contour is a seam edge when it leaves the drawing's edge: some point
      // of it more than one pixel inside. (Vertices alone do not tell: a straight seam from edge
      // to edge has both its vertices on the outline.)
      std::vector<bool> seamEdge(n);
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2 a = pts[i], b = pts[(i + 1) % n];
        for (double t : {0.25, 0.5, 0.75}) {
          if (!onOutline({a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t})) seamEdge[i] = true;
        }
      }
      if (std::all_of(seamEdge.begin(), seamEdge.end(), [](bool b) { return b; })) {
        // The whole ring is inside the drawing: a closed seam (a joint island or a margin island).
        std::vector<Vec2> closed(pts.begin(), pts.end());
        closed.push_back(pts.front());
        seams.push_back(std::move(closed));
        continue;
      }
      // Chains of consecutive seam edges.
      std::size_t start = 0;
      while (seamEdge[start]) ++start;  // an edge that follows the outline
      for (std::size_t k = 1; k <= n; ++k) {
        const std::size_t i = (start + k) % n;
        if (!seamEdge[i]) continue;
        std::vector<Vec2> chain{pts[i]};
        std::size_t j = i;
        while (seamEdge[j] && k <= n) {
          chain.push_back(pts[(j + 1) % n]);
          j = (j + 1) % n;
          ++k;
        }
        // Meet the outline squarely: drop end points that creep along the edge (within 2 px of
        // it), then run straight to the nearest edge point and a little past it. A grazing
        // junction would leave needle triangles that no refinement can fix.
        while (chain.size() > 2 && nearestOnOutline(chain[1]).first < 2.0) chain.erase(chain.begin());
        while (chain.size() > 2 && nearestOnOutline(chain[chain.size() - 2]).first < 2.0) chain.pop_back();
        chain = simplifyPolyline(chain, 1.0);  // painted masks are binary: drop their pixel staircase
        double deepest = 0;
        for (Vec2 p : chain) deepest = std::max(deepest, nearestOnOutline(p).first);
        for (std::size_t e = 0; e + 1 < chain.size(); ++e) {
          deepest = std::max(
              deepest, nearestOnOutline({(chain[e].x + chain[e + 1].x) / 2, (chain[e].y + chain[e + 1].y) / 2}).first);
        }
        // A seam that never gets 2 px away from the edge separates nothing an artist painted.
        if (deepest < 2.0) continue;
        // Carry the seam on in its own direction until it is past the outline; only if that
        // runs along the edge instead, turn it straight toward the nearest edge point.
        auto squaredEnd = [&](Vec2 end, Vec2 neighbour) {
          const auto [distance, foot] = nearestOnOutline(end);
          const Vec2 straight = extend(neighbour, end, distance + 1.5);
          if (!insideShape(straight, outlinePointers) && nearestOnOutline(straight).first > 0.5) {
            return extend(neighbour, end, distance + overshoot);
          }
          if (distance <= 0.25) return extend(neighbour, end, overshoot);
          return insideShape(end, outlinePointers) ? extend(end, foot, overshoot) : extend(foot, end, overshoot);
        };
        chain.front() = squaredEnd(chain.front(), chain[1]);
        chain.back() = squaredEnd(chain.back(), chain[chain.size() - 2]);
        seams.push_back(std::move(chain));
      }
    }
  }
  return seams;
}

// A planar straight-line graph: the outline rings and the seams, split at every crossing so that
// no two segments meet except at shared end points, with the seams' stubs outside the drawing
// removed.
struct PlanarGraph {
  std::vector<Vec2> points;
  std::vector<std::array<int, 2>> segments;
};

PlanarGraph buildPlanarGraph(const std::vector<const Ring*>& outline, const std::vector<std::vector<Vec2>>& seams) {
  struct Piece {
    Vec2 a, b;
    bool seam;
    std::vector<std::pair<double, Vec2>> splits;  // parameter along a->b and the shared point
  };
  std::vector<Piece> pieces;
  for (const Ring* ring : outline) {
    const auto& pts = ring->points;
    for (std::size_t i = 0; i < pts.size(); ++i) pieces.push_back({pts[i], pts[(i + 1) % pts.size()], false, {}});
  }
  for (const auto& seam : seams) {
    for (std::size_t i = 0; i + 1 < seam.size(); ++i) pieces.push_back({seam[i], seam[i + 1], true, {}});
  }
  // Crossings, found through a uniform grid of 8 px cells.
  std::map<std::pair<long long, long long>, std::vector<int>> grid;
  constexpr double kCell = 8.0;
  auto cellsOf = [&](const Piece& piece, auto&& f) {
    const auto x0 = static_cast<long long>(std::floor(std::min(piece.a.x, piece.b.x) / kCell));
    const auto x1 = static_cast<long long>(std::floor(std::max(piece.a.x, piece.b.x) / kCell));
    const auto y0 = static_cast<long long>(std::floor(std::min(piece.a.y, piece.b.y) / kCell));
    const auto y1 = static_cast<long long>(std::floor(std::max(piece.a.y, piece.b.y) / kCell));
    for (long long y = y0; y <= y1; ++y) {
      for (long long x = x0; x <= x1; ++x) f(std::make_pair(x, y));
    }
  };
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    cellsOf(pieces[i], [&](auto key) { grid[key].push_back(static_cast<int>(i)); });
  }
  std::set<std::pair<int, int>> tested;
  for (const auto& [key, members] : grid) {
    for (std::size_t m = 0; m < members.size(); ++m) {
      for (std::size_t n = m + 1; n < members.size(); ++n) {
        const int i = std::min(members[m], members[n]), j = std::max(members[m], members[n]);
        if (!pieces[static_cast<std::size_t>(i)].seam && !pieces[static_cast<std::size_t>(j)].seam) continue;
        if (!tested.insert({i, j}).second) continue;
        Piece& p = pieces[static_cast<std::size_t>(i)];
        Piece& q = pieces[static_cast<std::size_t>(j)];
        const double rx = p.b.x - p.a.x, ry = p.b.y - p.a.y, sx = q.b.x - q.a.x, sy = q.b.y - q.a.y;
        const double denominator = rx * sy - ry * sx;
        if (std::abs(denominator) < 1e-12) {
          // Parallel. Collinear and overlapping (a seam along a pixel edge the outline follows
          // too, or two masks' seams on one line): split each at the other's end points, so the
          // overlap becomes shared pieces (dropped or merged below) instead of overlapping
          // constraints, which the mesher cannot take.
          const double qpx = q.a.x - p.a.x, qpy = q.a.y - p.a.y;
          if (std::abs(qpx * ry - qpy * rx) > 1e-9 * std::max(1.0, std::hypot(rx, ry))) continue;
          auto splitAt = [](Piece& piece, Vec2 at) {
            const double dx = piece.b.x - piece.a.x, dy = piece.b.y - piece.a.y, length2 = dx * dx + dy * dy;
            const double t = length2 > 0 ? ((at.x - piece.a.x) * dx + (at.y - piece.a.y) * dy) / length2 : 0.0;
            const double endT = 0.05 / std::max(1e-12, std::sqrt(length2));
            if (t > endT && t < 1 - endT) piece.splits.emplace_back(t, at);
          };
          splitAt(p, q.a);
          splitAt(p, q.b);
          splitAt(q, p.a);
          splitAt(q, p.b);
          continue;
        }
        const double qpx = q.a.x - p.a.x, qpy = q.a.y - p.a.y;
        const double t = (qpx * sy - qpy * sx) / denominator;
        const double u = (qpx * ry - qpy * rx) / denominator;
        // Crossings within 0.05 px of an end point snap to it: a new vertex that close to an
        // existing one would only make slivers (and near-degenerate input for the mesher).
        const double pEndT = 0.05 / std::max(1e-12, std::hypot(rx, ry)),
                     qEndT = 0.05 / std::max(1e-12, std::hypot(sx, sy));
        if (t < -pEndT || t > 1 + pEndT || u < -qEndT || u > 1 + qEndT) continue;
        const bool pEnd = t <= pEndT || t >= 1 - pEndT, qEnd = u <= qEndT || u >= 1 - qEndT;
        if (pEnd && qEnd) continue;  // they meet at end points already
        const Vec2 point =
            pEnd ? (t <= pEndT ? p.a : p.b) : (qEnd ? (u <= qEndT ? q.a : q.b) : Vec2{p.a.x + rx * t, p.a.y + ry * t});
        if (!pEnd) p.splits.emplace_back(t, point);
        if (!qEnd) q.splits.emplace_back(u, point);
      }
    }
  }
  auto onOutlineEdge = [&](Vec2 m) {
    for (const Ring* ring : outline) {
      const auto& pts = ring->points;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Vec2 a = pts[i], b = pts[(i + 1) % pts.size()];
        const double dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
        const double t = length2 > 0 ? std::clamp(((m.x - a.x) * dx + (m.y - a.y) * dy) / length2, 0.0, 1.0) : 0.0;
        if (std::hypot(m.x - a.x - dx * t, m.y - a.y - dy * t) < 1e-9) return true;
      }
    }
    return false;
  };
  PlanarGraph graph;
  std::vector<bool> seamSegment;
  std::map<std::pair<double, double>, int> index;
  auto pointIndex = [&](Vec2 v) {
    auto [it, inserted] = index.emplace(std::make_pair(v.x, v.y), static_cast<int>(graph.points.size()));
    if (inserted) graph.points.push_back(v);
    return it->second;
  };
  std::set<std::pair<int, int>> seen;
  for (Piece& piece : pieces) {
    std::sort(piece.splits.begin(), piece.splits.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<Vec2> chain{piece.a};
    for (const auto& split : piece.splits) chain.push_back(split.second);
    chain.push_back(piece.b);
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
      const Vec2 a = chain[k], b = chain[k + 1];
      if (a.x == b.x && a.y == b.y) continue;
      // A seam piece outside the drawing is the stub that reached past the outline; one along
      // the outline adds nothing.
      if (piece.seam && !insideShape({(a.x + b.x) / 2, (a.y + b.y) / 2}, outline)) continue;
      if (piece.seam && onOutlineEdge({(a.x + b.x) / 2, (a.y + b.y) / 2})) continue;
      const int ia = pointIndex(a), ib = pointIndex(b);
      if (seen.insert({std::min(ia, ib), std::max(ia, ib)}).second) {
        graph.segments.push_back({ia, ib});
        seamSegment.push_back(piece.seam);
      }
    }
  }
  // Degenerate geometry is what breaks a floating-point mesher: drop any seam segment that is
  // tiny or whose end lies almost on another segment it does not share a point with.
  constexpr double kClearance = 0.05;
  std::vector<std::array<int, 2>> kept;
  for (std::size_t k = 0; k < graph.segments.size(); ++k) {
    const auto [ia, ib] = graph.segments[k];
    const Vec2 a = graph.points[static_cast<std::size_t>(ia)], b = graph.points[static_cast<std::size_t>(ib)];
    bool ok = true;
    if (seamSegment[k]) {
      ok = std::hypot(b.x - a.x, b.y - a.y) >= kClearance;
      for (std::size_t other = 0; ok && other < graph.segments.size(); ++other) {
        const auto [oa, ob] = graph.segments[other];
        if (other == k) continue;
        const Vec2 c = graph.points[static_cast<std::size_t>(oa)], d = graph.points[static_cast<std::size_t>(ob)];
        for (int end : {ia, ib}) {
          if (end == oa || end == ob) continue;
          const Vec2 p = graph.points[static_cast<std::size_t>(end)];
          const double dx = d.x - c.x, dy = d.y - c.y, length2 = dx * dx + dy * dy;
          const double t = length2 > 0 ? std::clamp(((p.x - c.x) * dx + (p.y - c.y) * dy) / length2, 0.0, 1.0) : 0.0;
          if (std::hypot(p.x - c.x - dx * t, p.y - c.y - dy * t) < kClearance) ok = false;
        }
      }
    }
    if (ok) kept.push_back(graph.segments[k]);
  }
  graph.segments = std::move(kept);
  return graph;
}

// Inside test of the joint raster (drawing opaque and mask set) at a point. A point of the
// outward outline's rim, over a pixel below the threshold, takes the mask of the nearest opaque
// pixel beside it: masks are painted on the art's pixels, and the rim belongs to them.
bool jointAt(const Image& drawing, const Image& mask, int threshold, Vec2 p) {
  const int px = static_cast<int>(std::floor(p.x)), py = static_cast<int>(std::floor(p.y));
  int bestX = -1, bestY = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int y = py - 1; y <= py + 1; ++y) {
    for (int x = px - 1; x <= px + 1; ++x) {
      if (x < 0 || y < 0 || x >= drawing.width || y >= drawing.height || drawing.alpha(x, y) < threshold) continue;
      const double dx = std::max({x - p.x, 0.0, p.x - (x + 1)}), dy = std::max({y - p.y, 0.0, p.y - (y + 1)});
      const double d = dx * dx + dy * dy;
      if (d < best) {
        best = d;
        bestX = x;
        bestY = y;
      }
    }
  }
  return bestX >= 0 && mask.alpha(bestX, bestY) >= 128;
}

// Connected components of triangles, joining neighbours for which `joins(f, g)` holds.
std::vector<int> components(const std::vector<std::array<int, 3>>& neighbours, int count,
                            const std::function<bool(int, int)>& joins, int* componentCount) {
  std::vector<int> label(static_cast<std::size_t>(count), -1);
  int next = 0;
  for (int seed = 0; seed < count; ++seed) {
    if (label[static_cast<std::size_t>(seed)] >= 0) continue;
    std::vector<int> stack{seed};
    label[static_cast<std::size_t>(seed)] = next;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int g : neighbours[static_cast<std::size_t>(f)]) {
        if (g >= 0 && label[static_cast<std::size_t>(g)] < 0 && joins(f, g)) {
          label[static_cast<std::size_t>(g)] = next;
          stack.push_back(g);
        }
      }
    }
    ++next;
  }
  *componentCount = next;
  return label;
}

}  // namespace

double minAngleDeg(Vec2 a, Vec2 b, Vec2 c) {
  auto angle = [](Vec2 p, Vec2 q, Vec2 r) {  // at p
    const double ux = q.x - p.x, uy = q.y - p.y, vx = r.x - p.x, vy = r.y - p.y;
    return std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy);
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)}) * 180.0 / kPi;
}

Image proposeJointMask(const Image& drawing) {
  // Every pixel with any paint: a superset of the mesh, so the accepted mask keeps the whole
  // drawing as the joint (no sliver of margin along an antialiased edge).
  Image mask(drawing.width, drawing.height);
  for (int y = 0; y < drawing.height; ++y) {
    for (int x = 0; x < drawing.width; ++x) {
      if (drawing.alpha(x, y) == 0) continue;
      std::uint8_t* p = mask.pixel(x, y);
      p[0] = 255;
      p[3] = 255;
    }
  }
  return mask;
}

namespace {
Expected<MeshResult> meshDrawingUnguarded(const Image& drawing, const std::array<const Image*, 2>& jointMasks,
                                          const AlphaMeshParams& params, const std::string& label, bool withSeams);
}  // namespace

double effectiveMaxEdgePx(const AlphaMeshParams& params, double opaqueAreaPx) {
  if (params.edgesAcross <= 0) return params.maxEdgePx;
  const double relative = std::max(params.minEdgePx, std::sqrt(std::max(opaqueAreaPx, 0.0)) / params.edgesAcross);
  return params.maxEdgePx > 0 ? std::min(params.maxEdgePx, relative) : relative;
}

Expected<MeshResult> meshDrawing(const Image& drawing, const std::array<const Image*, 2>& jointMasks,
                                 const AlphaMeshParams& params, const std::string& label) {
  // CGAL reports violated preconditions by throwing; no exception may leave the core API.
  try {
    auto result = meshDrawingUnguarded(drawing, jointMasks, params, label, true);
    if (result && (result->stats.degenerateTriangles > 0 || result->stats.invertedTriangles > 0)) {
      // Masks so fragmented that their seams crowd each other: mesh the outline alone and
      // assign regions triangle by triangle, and tell the artist.
      auto fallback = meshDrawingUnguarded(drawing, jointMasks, params, label, false);
      if (fallback) {
        fallback->issues.push_back({label, "joint masks",
                                    "the masks are too fragmented to follow with seams; regions were assigned "
                                    "triangle by triangle (clean up the masks for crisp joint edges)"});
      }
      return fallback;
    }
    return result;
  } catch (const std::exception& e) {
    return Error{label, "", std::string("triangulation failed: ") + e.what()};
  }
}

namespace {
Expected<MeshResult> meshDrawingUnguarded(const Image& drawing, const std::array<const Image*, 2>& jointMasks,
                                          const AlphaMeshParams& params, const std::string& label, bool withSeams) {
  const int threshold = params.contour.alphaThreshold;
  for (std::size_t s = 0; s < 2; ++s) {
    if (jointMasks[s] && (jointMasks[s]->width != drawing.width || jointMasks[s]->height != drawing.height)) {
      return Error{label, s == 0 ? "joint mask toward the previous view" : "joint mask toward the next view",
                   "mask size differs from the drawing"};
    }
  }
  const std::vector<ContourComponent> contours = traceAlphaContours(drawing, params.contour);
  if (contours.empty())
    return Error{label, "", "drawing has no opaque pixels (alpha >= " + std::to_string(threshold) + ")"};
  // The exact edge the outline follows: the pixel squares' edges (specks dropped, as the outline
  // does), or the marching-squares level set.
  const std::vector<Ring> exactOutline = params.contour.mode == OutlineMode::Outward
                                             ? tracePixelRings(drawing, threshold, params.contour.minAreaPx)
                                             : traceAlphaRings(drawing, threshold);

  MeshResult result;
  std::vector<const Ring*> outline;
  std::vector<Point> seeds;
  {
    Cdt outlineOnly;  // finds a point inside every hole, to tell the mesher what not to mesh
    for (const ContourComponent& component : contours) {
      insertRing(outlineOnly, component.outer);
      outline.push_back(&component.outer);
      for (const Ring& hole : component.holes) {
        insertRing(outlineOnly, hole);
        outline.push_back(&hole);
      }
      result.stats.holes += static_cast<int>(component.holes.size());
    }
    seeds = holeSeeds(outlineOnly);
  }
  result.stats.components = static_cast<int>(contours.size());
  std::vector<std::vector<Vec2>> seams;

  // Joint regions of both masks: their seams become constraints too.
  std::array<Image, 2> jointRaster;
  for (std::size_t s = 0; s < 2; ++s) {
    if (!jointMasks[s]) continue;
    const Image& mask = *jointMasks[s];
    jointRaster[s] = Image(drawing.width, drawing.height);
    long long outside = 0, set = 0;
    for (int y = 0; y < drawing.height; ++y) {
      for (int x = 0; x < drawing.width; ++x) {
        if (mask.alpha(x, y) < 128) continue;
        ++set;
        if (drawing.alpha(x, y) == 0) ++outside;  // fully transparent: clearly outside the art
        if (drawing.alpha(x, y) < threshold) continue;
        jointRaster[s].pixel(x, y)[3] = 255;
      }
    }
    const std::string side = s == 0 ? "joint toward the previous view" : "joint toward the next view";
    // Paint spilling past the drawing is harmless; a mask mostly off the drawing is misplaced.
    if (outside > 4 && outside * 2 > set) {
      result.issues.push_back(
          {label, side, "joint mask extends outside the drawing (" + std::to_string(outside) + " px)"});
    }
    ContourParams jointParams = params.contour;
    jointParams.alphaThreshold = 128;
    jointParams.mode = OutlineMode::Centred;
    // Exact contours: seams are told from the outline on the exact geometry, then simplified.
    jointParams.maxDeviationPx = 0;
    if (!withSeams) continue;
    for (auto& seam :
         seamPolylines(traceAlphaContours(jointRaster[s], jointParams), exactOutline,
                       params.contour.mode == OutlineMode::Outward ? params.contour.outwardSpillPx : 0.0)) {
      seams.push_back(std::move(seam));
    }
  }
  const PlanarGraph graph = buildPlanarGraph(outline, seams);
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles;
  handles.reserve(graph.points.size());
  for (Vec2 p : graph.points) handles.push_back(cdt.insert(Point(p.x, p.y)));
  for (const auto& segment : graph.segments) {
    if (handles[static_cast<std::size_t>(segment[0])] != handles[static_cast<std::size_t>(segment[1])]) {
      cdt.insert_constraint(handles[static_cast<std::size_t>(segment[0])],
                            handles[static_cast<std::size_t>(segment[1])]);
    }
  }

  // Refinement with a budget of inserted points: Delaunay refinement above ~20.7° is not
  // guaranteed to terminate, and speckled art can ask for endless points. The budget is generous
  // (many times what the area and density need); past it we say so instead of hanging.
  double opaqueArea = 0;
  for (std::size_t i = 3; i < drawing.rgba.size(); i += 4) opaqueArea += drawing.rgba[i] >= threshold ? 1.0 : 0.0;
  const double maxEdge = effectiveMaxEdgePx(params, opaqueArea);
  const double edge = maxEdge > 0 ? maxEdge : std::sqrt(std::max(1.0, opaqueArea));
  const auto budget = static_cast<std::size_t>(40.0 * opaqueArea / (edge * edge) +
                                               20.0 * static_cast<double>(graph.points.size()) + 20000.0);
  Mesher mesher(cdt);
  const double bound = std::pow(std::sin(std::clamp(params.minAngleDeg, 1.0, 33.0) * kPi / 180.0), 2);
  mesher.set_criteria(Criteria(bound, maxEdge));
  mesher.set_seeds(seeds.begin(), seeds.end(), false);
  mesher.init();
  std::size_t refinementPoints = 0;
  while (!mesher.is_refinement_done()) {
    mesher.step_by_step_refine_mesh();
    if (++refinementPoints > budget) {
      return Error{label, "",
                   "mesh refinement did not settle within " + std::to_string(budget) +
                       " points: the art (or a mask) has features far finer than the requested density; "
                       "raise the max edge length or clean up speckles"};
    }
  }

  // Plain arrays: vertices of domain faces, faces, neighbours, constrained edges.
  DrawingMesh& mesh = result.mesh;
  std::map<Cdt::Vertex_handle, int> vertexIndex;
  std::map<Cdt::Face_handle, int> faceIndex;
  for (Cdt::Face_handle f : cdt.finite_face_handles()) {
    if (!f->is_in_domain()) continue;
    std::array<int, 3> triangle{};
    for (int i = 0; i < 3; ++i) {
      auto [it, inserted] = vertexIndex.emplace(f->vertex(i), static_cast<int>(mesh.vertices.size()));
      if (inserted) mesh.vertices.push_back({f->vertex(i)->point().x(), f->vertex(i)->point().y()});
      triangle[static_cast<std::size_t>(i)] = it->second;
    }
    faceIndex[f] = static_cast<int>(mesh.triangles.size());
    mesh.triangles.push_back(triangle);
  }
  if (mesh.triangles.empty()) return Error{label, "", "triangulation produced no triangles (shape too thin?)"};
  const int faceCount = static_cast<int>(mesh.triangles.size());
  std::vector<std::array<int, 3>> neighbours(static_cast<std::size_t>(faceCount));
  std::vector<std::array<bool, 3>> constrained(static_cast<std::size_t>(faceCount));
  for (const auto& [f, index] : faceIndex) {
    for (int i = 0; i < 3; ++i) {
      auto it = faceIndex.find(f->neighbor(i));
      neighbours[static_cast<std::size_t>(index)][static_cast<std::size_t>(i)] =
          it == faceIndex.end() ? -1 : it->second;
      constrained[static_cast<std::size_t>(index)][static_cast<std::size_t>(i)] = cdt.is_constrained(Cdt::Edge(f, i));
    }
  }
  auto vertexOf = [&](int f, int k) {
    return mesh
        .vertices[static_cast<std::size_t>(mesh.triangles[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)])];
  };
  auto centroid = [&](int f) {
    const Vec2 a = vertexOf(f, 0), b = vertexOf(f, 1), c = vertexOf(f, 2);
    return Vec2{(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3};
  };
  auto area = [&](int f) { return triangleArea(vertexOf(f, 0), vertexOf(f, 1), vertexOf(f, 2)); };
  // Edge i of a CGAL face is opposite vertex i.
  auto edgeBetween = [&](int f, int g) {
    for (int i = 0; i < 3; ++i) {
      if (neighbours[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)] == g) return i;
    }
    return -1;
  };

  // Cells: pieces between constrained edges; each is wholly joint or margin for both masks.
  int cellCount = 0;
  std::vector<int> cell = components(
      neighbours, faceCount,
      [&](int f, int g) {
        return !constrained[static_cast<std::size_t>(f)][static_cast<std::size_t>(edgeBetween(f, g))];
      },
      &cellCount);

  if (!withSeams) {  // no seams: every triangle votes for itself
    for (int f = 0; f < faceCount; ++f) cell[static_cast<std::size_t>(f)] = f;
    cellCount = faceCount;
  }
  for (std::size_t s = 0; s < 2; ++s) {
    RegionSplit& split = mesh.regions[s];
    split.hasMask = jointMasks[s] != nullptr;
    split.triangleRegion.assign(static_cast<std::size_t>(faceCount), Region::Joint);
    split.marginCoordinate.assign(mesh.vertices.size(), 0.0);
    split.seamVertex.assign(mesh.vertices.size(), false);
    if (!split.hasMask) continue;
    const std::string side = s == 0 ? "joint toward the previous view" : "joint toward the next view";
    // Area-weighted vote of the joint raster per cell.
    std::vector<double> jointVote(static_cast<std::size_t>(cellCount), 0.0);
    for (int f = 0; f < faceCount; ++f) {
      const double weight = area(f);
      jointVote[static_cast<std::size_t>(cell[static_cast<std::size_t>(f)])] +=
          jointAt(drawing, *jointMasks[s], threshold, centroid(f)) ? weight : -weight;
    }
    std::vector<bool> isJoint(static_cast<std::size_t>(faceCount));
    double jointX = 0, jointArea = 0;
    for (int f = 0; f < faceCount; ++f) {
      isJoint[static_cast<std::size_t>(f)] = jointVote[static_cast<std::size_t>(cell[static_cast<std::size_t>(f)])] > 0;
      if (isJoint[static_cast<std::size_t>(f)]) {
        jointX += centroid(f).x * area(f);
        jointArea += area(f);
      }
    }
    if (jointArea <= 0) {
      result.issues.push_back(
          {label, side, "the joint region is empty: nothing of this drawing carries over to the neighbouring view"});
      for (auto& r : split.triangleRegion) r = Region::MarginRight;
      continue;
    }
    jointX /= jointArea;
    // Joint pieces: components of like-region faces, counted where they are joint.
    int jointPieces = 0, joinedPieces = 0;
    {
      std::vector<int> labels = components(
          neighbours, faceCount,
          [&](int f, int g) { return isJoint[static_cast<std::size_t>(f)] == isJoint[static_cast<std::size_t>(g)]; },
          &jointPieces);
      std::vector<bool> counted(static_cast<std::size_t>(jointPieces), false);
      for (int f = 0; f < faceCount; ++f) {
        if (isJoint[static_cast<std::size_t>(f)] &&
            !counted[static_cast<std::size_t>(labels[static_cast<std::size_t>(f)])]) {
          counted[static_cast<std::size_t>(labels[static_cast<std::size_t>(f)])] = true;
          ++joinedPieces;
        }
      }
    }
    if (joinedPieces > 1) {
      result.issues.push_back(
          {label, side, "the joint region is split into " + std::to_string(joinedPieces) + " pieces"});
    }
    // Margin components, each left or right of the joint.
    int marginCount = 0;
    const std::vector<int> margin = components(
        neighbours, faceCount,
        [&](int f, int g) { return !isJoint[static_cast<std::size_t>(f)] && !isJoint[static_cast<std::size_t>(g)]; },
        &marginCount);
    std::vector<double> marginX(static_cast<std::size_t>(marginCount), 0.0),
        marginArea(static_cast<std::size_t>(marginCount), 0.0);
    std::vector<double> marginPerimeter(static_cast<std::size_t>(marginCount), 0.0);
    std::vector<bool> touchesJoint(static_cast<std::size_t>(marginCount), false);
    for (int f = 0; f < faceCount; ++f) {
      if (isJoint[static_cast<std::size_t>(f)]) continue;
      const auto m = static_cast<std::size_t>(margin[static_cast<std::size_t>(f)]);
      marginX[m] += centroid(f).x * area(f);
      marginArea[m] += area(f);
      for (int i = 0; i < 3; ++i) {
        const int g = neighbours[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)];
        const Vec2 a = vertexOf(f, (i + 1) % 3), b = vertexOf(f, (i + 2) % 3);
        if (g < 0 || isJoint[static_cast<std::size_t>(g)]) marginPerimeter[m] += std::hypot(b.x - a.x, b.y - a.y);
        if (g >= 0 && isJoint[static_cast<std::size_t>(g)]) {
          touchesJoint[m] = true;
          split.seamVertex[static_cast<std::size_t>(
              mesh.triangles[static_cast<std::size_t>(f)][static_cast<std::size_t>((i + 1) % 3)])] = true;
          split.seamVertex[static_cast<std::size_t>(
              mesh.triangles[static_cast<std::size_t>(f)][static_cast<std::size_t>((i + 2) % 3)])] = true;
        }
      }
    }
    for (int f = 0; f < faceCount; ++f) {
      if (isJoint[static_cast<std::size_t>(f)]) continue;
      const auto m = static_cast<std::size_t>(margin[static_cast<std::size_t>(f)]);
      split.triangleRegion[static_cast<std::size_t>(f)] =
          marginX[m] / marginArea[m] < jointX ? Region::MarginLeft : Region::MarginRight;
    }
    std::vector<bool> isMarginComponent(static_cast<std::size_t>(marginCount), false);
    for (int f = 0; f < faceCount; ++f) {
      if (!isJoint[static_cast<std::size_t>(f)])
        isMarginComponent[static_cast<std::size_t>(margin[static_cast<std::size_t>(f)])] = true;
    }
    for (std::size_t m = 0; m < static_cast<std::size_t>(marginCount); ++m) {
      if (!isMarginComponent[m]) continue;
      if (!touchesJoint[m]) {
        result.issues.push_back({label, side,
                                 "a margin (" + std::to_string(static_cast<int>(marginArea[m])) +
                                     " px²) does not touch the joint; it cannot ride on the morph"});
      }
      if (marginPerimeter[m] > 0 && 2 * marginArea[m] / marginPerimeter[m] < 0.5) {
        result.issues.push_back({label, side, "a margin is a sliver thinner than a pixel"});
      }
    }
    // Margin coordinate m along x: 0 on the seam, 1 at the far edge of the margin.
    struct Segment {
      Vec2 a, b;
    };
    std::vector<std::vector<Segment>> seamOf(static_cast<std::size_t>(marginCount)),
        edgeOf(static_cast<std::size_t>(marginCount));
    for (int f = 0; f < faceCount; ++f) {
      if (isJoint[static_cast<std::size_t>(f)]) continue;
      const auto m = static_cast<std::size_t>(margin[static_cast<std::size_t>(f)]);
      for (int i = 0; i < 3; ++i) {
        const int g = neighbours[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)];
        const Segment segment{vertexOf(f, (i + 1) % 3), vertexOf(f, (i + 2) % 3)};
        if (g < 0) edgeOf[m].push_back(segment);
        if (g >= 0 && isJoint[static_cast<std::size_t>(g)]) seamOf[m].push_back(segment);
      }
    }
    std::vector<int> vertexMargin(mesh.vertices.size(), -1);
    for (int f = 0; f < faceCount; ++f) {
      if (isJoint[static_cast<std::size_t>(f)]) continue;
      for (int k : mesh.triangles[static_cast<std::size_t>(f)])
        vertexMargin[static_cast<std::size_t>(k)] = margin[static_cast<std::size_t>(f)];
    }
    // Outward normals of the margins' outline at their vertices: where the outline faces away
    // from the joint, the vertex is on the far edge (m = 1).
    std::vector<Vec2> outward(mesh.vertices.size());
    for (int f = 0; f < faceCount; ++f) {
      if (isJoint[static_cast<std::size_t>(f)]) continue;
      for (int i = 0; i < 3; ++i) {
        if (neighbours[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)] >= 0) continue;
        const auto& t = mesh.triangles[static_cast<std::size_t>(f)];
        const int ia = t[static_cast<std::size_t>((i + 1) % 3)], ib = t[static_cast<std::size_t>((i + 2) % 3)];
        const Vec2 a = mesh.vertices[static_cast<std::size_t>(ia)], b = mesh.vertices[static_cast<std::size_t>(ib)];
        const Vec2 normal{b.y - a.y, a.x - b.x};  // interior on the left of a->b
        for (int k : {ia, ib}) {
          outward[static_cast<std::size_t>(k)].x += normal.x;
          outward[static_cast<std::size_t>(k)].y += normal.y;
        }
      }
    }
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      if (vertexMargin[v] < 0 || split.seamVertex[v]) continue;
      const auto m = static_cast<std::size_t>(vertexMargin[v]);
      const Vec2 p = mesh.vertices[v];
      const bool left = marginX[m] / marginArea[m] < jointX;
      const double towardJoint = left ? 1.0 : -1.0;
      const Vec2 n = outward[v];
      const double nLength = std::hypot(n.x, n.y);
      if (nLength > 0 && -towardJoint * n.x > 0.5 * nLength) {
        split.marginCoordinate[v] = 1.0;
        continue;
      }
      // Nearest crossing of the horizontal line through p, on the given side, with segments.
      auto crossing = [&](const std::vector<Segment>& segments, double direction) {
        double best = std::numeric_limits<double>::infinity();
        for (const Segment& seg : segments) {
          // The vertex's own boundary edges start at it: they are not the edge it looks for.
          if ((seg.a.x == p.x && seg.a.y == p.y) || (seg.b.x == p.x && seg.b.y == p.y)) continue;
          if ((seg.a.y > p.y) == (seg.b.y > p.y)) continue;
          const double x = seg.a.x + (p.y - seg.a.y) * (seg.b.x - seg.a.x) / (seg.b.y - seg.a.y);
          const double d = (x - p.x) * direction;
          if (d >= -1e-9) best = std::min(best, std::max(0.0, d));
        }
        return best;
      };
      double toSeam = crossing(seamOf[m], towardJoint);
      if (!std::isfinite(toSeam)) {  // above or below the seam's extent: nearest seam point
        for (const Segment& seg : seamOf[m]) {
          for (Vec2 q : {seg.a, seg.b}) toSeam = std::min(toSeam, std::hypot(q.x - p.x, q.y - p.y));
        }
      }
      double toEdge = crossing(edgeOf[m], -towardJoint);
      if (!std::isfinite(toEdge)) {
        // On the margin's own top or bottom edge, where no far edge lies straight across: use the
        // margin's extent along x instead.
        double extreme = p.x;
        for (const Segment& seg : edgeOf[m]) {
          for (Vec2 q : {seg.a, seg.b}) extreme = left ? std::min(extreme, q.x) : std::max(extreme, q.x);
        }
        toEdge = std::abs(extreme - p.x);
      }
      split.marginCoordinate[v] =
          std::isfinite(toSeam) && toSeam + toEdge > 0 ? std::clamp(toSeam / (toSeam + toEdge), 0.0, 1.0) : 1.0;
    }
  }

  // Statistics.
  MeshStats& stats = result.stats;
  stats.vertices = static_cast<int>(mesh.vertices.size());
  stats.triangles = faceCount;
  stats.minAngleDeg = 180;
  std::vector<Ring> boundary;
  for (int f = 0; f < faceCount; ++f) {
    const double a = area(f);
    if (std::abs(a) < 1e-9) ++stats.degenerateTriangles;
    if (a <= 0) ++stats.invertedTriangles;
    stats.minAngleDeg = std::min(stats.minAngleDeg, minAngleDeg(vertexOf(f, 0), vertexOf(f, 1), vertexOf(f, 2)));
    for (int i = 0; i < 3; ++i) {
      if (neighbours[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)] < 0) {
        boundary.push_back(Ring{{vertexOf(f, (i + 1) % 3), vertexOf(f, (i + 2) % 3)}});
      }
    }
  }
  stats.outlineDistancePx = ringsHausdorffDistance(boundary, exactOutline);
  std::vector<double> angles;
  angles.reserve(static_cast<std::size_t>(faceCount));
  for (int f = 0; f < faceCount; ++f) angles.push_back(minAngleDeg(vertexOf(f, 0), vertexOf(f, 1), vertexOf(f, 2)));
  const auto p5 = angles.begin() + static_cast<std::ptrdiff_t>(0.05 * static_cast<double>(faceCount - 1));
  std::nth_element(angles.begin(), p5, angles.end());
  stats.minAngleP5Deg = *p5;
  const MeshCover cover = measureCover(mesh, drawing, threshold);
  stats.opaquePixels = cover.opaquePixels;
  stats.uncoveredPixels = cover.uncoveredPixels;
  stats.cover = cover.cover;
  stats.spill = cover.spill;
  return result;
}

}  // namespace

namespace {
struct PointIndex {
  int value = -1;  // -1: added by the triangulation
};
using IndexedVertexBase = CGAL::Triangulation_vertex_base_with_info_2<PointIndex, Kernel>;
using IndexedTds =
    CGAL::Triangulation_data_structure_2<IndexedVertexBase, CGAL::Constrained_triangulation_face_base_2<Kernel>>;
using IndexedCdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, IndexedTds, CGAL::Exact_predicates_tag>;
}  // namespace

Expected<std::vector<std::array<int, 3>>> constrainedTriangulation(std::vector<Vec2>& points,
                                                                   const std::vector<std::array<int, 2>>& segments,
                                                                   const std::vector<int>& outline,
                                                                   const std::string& file) {
  try {
    IndexedCdt cdt;
    std::vector<IndexedCdt::Vertex_handle> handle(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      handle[i] = cdt.insert(IndexedCdt::Point(points[i].x, points[i].y));
      if (handle[i]->info().value < 0) handle[i]->info().value = static_cast<int>(i);
    }
    auto constrain = [&](int a, int b) {
      const auto u = handle[static_cast<std::size_t>(a)], v = handle[static_cast<std::size_t>(b)];
      if (u != v) cdt.insert_constraint(u, v);  // both ends the same point: nothing to keep apart
    };
    for (std::size_t k = 0; k < outline.size(); ++k) constrain(outline[k], outline[(k + 1) % outline.size()]);
    for (const auto& [a, b] : segments) constrain(a, b);
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
      if (v->info().value < 0) {
        v->info().value = static_cast<int>(points.size());
        points.push_back({v->point().x(), v->point().y()});
      }
    }
    // Inside: the faces not reachable from the infinite face without crossing an outline edge
    // (a parity test of centroids misjudges slivers along nearly straight stretches).
    std::set<std::pair<int, int>> outlineEdges;
    for (std::size_t k = 0; k < outline.size(); ++k) {
      const int a = handle[static_cast<std::size_t>(outline[k])]->info().value;
      const int b = handle[static_cast<std::size_t>(outline[(k + 1) % outline.size()])]->info().value;
      outlineEdges.insert({std::min(a, b), std::max(a, b)});
    }
    std::set<IndexedCdt::Face_handle> outside{cdt.infinite_face()};
    std::vector<IndexedCdt::Face_handle> stack{cdt.infinite_face()};
    while (!stack.empty()) {
      const IndexedCdt::Face_handle f = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const int a = f->vertex(IndexedCdt::cw(i))->info().value, b = f->vertex(IndexedCdt::ccw(i))->info().value;
        const IndexedCdt::Face_handle g = f->neighbor(i);
        if (outside.count(g) || outlineEdges.count({std::min(a, b), std::max(a, b)})) continue;
        outside.insert(g);
        stack.push_back(g);
      }
    }
    std::vector<std::array<int, 3>> triangles;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      if (outside.count(f)) continue;
      triangles.push_back({f->vertex(0)->info().value, f->vertex(1)->info().value, f->vertex(2)->info().value});
    }
    return triangles;
  } catch (const std::exception& e) {
    return Error{file, "joint", std::string("the common refinement could not be triangulated: ") + e.what()};
  }
}

}  // namespace standee::authoring
