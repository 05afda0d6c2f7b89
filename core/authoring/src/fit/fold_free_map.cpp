#include "standee/authoring/fit/fold_free_map.h"

#include "standee/authoring/mesh/alpha_mesh.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "standee/authoring/fit/bdh_build.h"

namespace standee::authoring {

namespace {

using Point = Eigen::Vector2d;
using Clock = std::chrono::steady_clock;
using Triangle = std::array<int, 3>;

double cross(const Point& a, const Point& b) { return a.x() * b.y() - a.y() * b.x(); }
// Twice the signed area of (a, b, c): > 0 when c is left of a -> b.
double orient(const Point& a, const Point& b, const Point& c) { return cross(b - a, c - a); }

// Orientation with a relative tolerance (sine of the angle at a), so that points collinear up to
// rounding (outlines split into many collinear points) count as collinear.
constexpr double kCollinear = 1e-9;
// Smallest distance, relative to a diagonal's length, between it and any other outline vertex.
constexpr double kClearance = 1e-6;
bool clearlyLeft(const Point& a, const Point& b, const Point& p) {
  return orient(a, b, p) > kCollinear * (b - a).norm() * (p - a).norm();
}
bool leftOrOn(const Point& a, const Point& b, const Point& p) {
  return orient(a, b, p) >= -kCollinear * (b - a).norm() * (p - a).norm();
}
double distanceToSegment(const Point& a, const Point& b, const Point& p) {
  const Point d = b - a;
  const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
  return (a + t * d - p).norm();
}

double elapsedMs(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// [SECTION] Polygons ----------------------------------------------------------------------------

// Closed segments ab and cd share a point.
bool segmentsTouch(const Point& a, const Point& b, const Point& c, const Point& d) {
  const double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a), d4 = orient(c, d, b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto onSegment = [](const Point& p, const Point& q, const Point& r) {  // r on pq, given collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) && std::min(p.y(), q.y()) <= r.y() &&
           r.y() <= std::max(p.y(), q.y());
  };
  return (d1 == 0 && onSegment(a, b, c)) || (d2 == 0 && onSegment(a, b, d)) || (d3 == 0 && onSegment(c, d, a)) ||
         (d4 == 0 && onSegment(c, d, b));
}

double polygonArea(const std::vector<Point>& p) {
  double twice = 0;
  for (std::size_t i = 0; i < p.size(); ++i) twice += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * twice;
}

// Empty when `p` is a simple polygon with positive area, else the reason. Grid-bucketed edge
// pairs, so outlines of thousands of vertices stay fast.
std::string polygonProblem(const std::vector<Point>& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    if ((p[i] - p[(i + 1) % n]).norm() == 0.0) {
      return "has two consecutive points at the same place (outline point " + std::to_string(i) + ")";
    }
  }
  Eigen::AlignedBox2d box;
  for (const Point& q : p) box.extend(q);
  const int cells = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(n))));
  const Point size = box.sizes().cwiseMax(1e-300);
  auto cellOf = [&](const Point& q, int axis) {
    return std::clamp(static_cast<int>((q[axis] - box.min()[axis]) / size[axis] * cells), 0, cells - 1);
  };
  std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(cells * cells));
  for (std::size_t i = 0; i < n; ++i) {
    const Point &a = p[i], &b = p[(i + 1) % n];
    for (int gx = cellOf(a.cwiseMin(b), 0); gx <= cellOf(a.cwiseMax(b), 0); ++gx) {
      for (int gy = cellOf(a.cwiseMin(b), 1); gy <= cellOf(a.cwiseMax(b), 1); ++gy) {
        grid[static_cast<std::size_t>(gy * cells + gx)].push_back(i);
      }
    }
  }
  for (const auto& cell : grid) {
    for (std::size_t x = 0; x < cell.size(); ++x) {
      for (std::size_t y = x + 1; y < cell.size(); ++y) {
        const std::size_t i = std::min(cell[x], cell[y]), j = std::max(cell[x], cell[y]);
        const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
        const Point &a = p[i], &b = p[(i + 1) % n], &c = p[j], &d = p[(j + 1) % n];
        if (adjacent) {
          // Neighbouring edges share one end; they overlap only if they fold back on each other.
          const Point& shared = j == i + 1 ? b : a;
          const Point& u = j == i + 1 ? a : b;
          const Point& w = j == i + 1 ? d : c;
          if (orient(u, shared, w) == 0 && (u - shared).dot(w - shared) > 0) {
            return "folds back on itself at outline point " + std::to_string(j == i + 1 ? j : i);
          }
          continue;
        }
        if (segmentsTouch(a, b, c, d)) {
          return "self-intersects (outline edges " + std::to_string(i) + " and " + std::to_string(j) + " meet)";
        }
      }
    }
  }
  if (polygonArea(p) == 0) return "encloses no area";
  if (polygonArea(p) < 0) return "runs the wrong way round (clockwise where the mesh's outline is counterclockwise)";
  return "";
}

// Triangulates the simple CCW polygon p[polygon[0]], p[polygon[1]], ... without new points by
// clipping the best-shaped ear each time. Appends triangles of indices into p. False if no ear is
// found (a degenerate or self-touching polygon).
bool clipEars(const std::vector<Point>& p, std::vector<int> polygon, std::vector<Triangle>& out) {
  auto at = [&](int i) -> const Point& { return p[static_cast<std::size_t>(i)]; };
  // Quality of the ear at position k: smallest angle's sine proxy, area / longest edge².
  auto earQuality = [&](std::size_t k) -> double {
    const std::size_t n = polygon.size();
    const int a = polygon[(k + n - 1) % n], b = polygon[k], c = polygon[(k + 1) % n];
    const double area = orient(at(a), at(b), at(c));
    if (!clearlyLeft(at(a), at(b), at(c))) return -1;
    for (std::size_t m = 0; m < n; ++m) {
      const int v = polygon[m];
      if (v == a || v == b || v == c) continue;
      const int prev = polygon[(m + n - 1) % n], next = polygon[(m + 1) % n];
      if (clearlyLeft(at(prev), at(v), at(next))) continue;  // a convex vertex inside implies a reflex one
      if (leftOrOn(at(a), at(b), at(v)) && leftOrOn(at(b), at(c), at(v)) && leftOrOn(at(c), at(a), at(v))) {
        return -1;
      }
    }
    const double longest =
        std::max({(at(a) - at(b)).squaredNorm(), (at(b) - at(c)).squaredNorm(), (at(c) - at(a)).squaredNorm()});
    return area / longest;
  };
  std::vector<double> quality(polygon.size());
  for (std::size_t k = 0; k < polygon.size(); ++k) quality[k] = earQuality(k);
  while (polygon.size() > 3) {
    const std::size_t n = polygon.size();
    auto bestEar = [&] {
      return static_cast<std::size_t>(std::max_element(quality.begin(), quality.end()) - quality.begin());
    };
    std::size_t best = bestEar();
    if (quality[best] < 0) {
      // A reflex vertex that blocked an ear may have turned convex when its neighbour was clipped.
      for (std::size_t k = 0; k < n; ++k) quality[k] = earQuality(k);
      best = bestEar();
      if (quality[best] < 0) return false;
    }
    out.push_back({polygon[(best + n - 1) % n], polygon[best], polygon[(best + 1) % n]});
    polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(best));
    quality.erase(quality.begin() + static_cast<std::ptrdiff_t>(best));
    const std::size_t m = polygon.size();
    const std::size_t before = (best + m - 1) % m, after = best % m;
    quality[before] = earQuality(before);
    quality[after] = earQuality(after);
  }
  if (orient(at(polygon[0]), at(polygon[1]), at(polygon[2])) <= 0) return false;
  out.push_back({polygon[0], polygon[1], polygon[2]});
  return true;
}

// Segment p[i] p[j] (i, j not neighbours) is a diagonal of the simple CCW polygon p: it leaves i
// into the interior and crosses no edge.
bool isDiagonal(const std::vector<Point>& p, int i, int j) {
  const int n = static_cast<int>(p.size());
  auto at = [&](int k) -> const Point& { return p[static_cast<std::size_t>(((k % n) + n) % n)]; };
  const Point &a = at(i), &b = at(j), &prev = at(i - 1), &next = at(i + 1);
  const bool inCone = orient(prev, a, next) > 0 ? clearlyLeft(a, b, prev) && clearlyLeft(b, a, next)
                                                : !(leftOrOn(a, b, next) && leftOrOn(b, a, prev));
  if (!inCone) return false;
  const double clearance = kClearance * (b - a).norm();
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    if (k != i && k != j && distanceToSegment(a, b, at(k)) <= clearance) return false;
    if (k == i || k == j || k1 == i || k1 == j) continue;
    if (segmentsTouch(a, b, at(k), at(k1))) return false;
  }
  return true;
}

// A triangulation of the target polygon as compatible as possible with the source's: every
// diagonal of `sourceTriangles` that is also a diagonal of `target` is kept (they cannot cross,
// their ends interleave alike in both), the pieces between them are ear-clipped.
bool triangulateTarget(const std::vector<Point>& target, const std::vector<Triangle>& sourceTriangles,
                       std::vector<Triangle>& out) {
  const int n = static_cast<int>(target.size());
  std::vector<std::pair<int, int>> kept;
  std::set<std::pair<int, int>> seen;
  for (const Triangle& t : sourceTriangles) {
    for (int k = 0; k < 3; ++k) {
      int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (a > b) std::swap(a, b);
      if (b - a == 1 || (a == 0 && b == n - 1) || !seen.insert({a, b}).second) continue;
      if (isDiagonal(target, a, b)) kept.emplace_back(a, b);
    }
  }
  std::vector<int> whole(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) whole[static_cast<std::size_t>(k)] = k;
  std::vector<std::pair<std::vector<int>, std::vector<std::pair<int, int>>>> pieces{{whole, kept}};
  while (!pieces.empty()) {
    auto [polygon, diagonals] = std::move(pieces.back());
    pieces.pop_back();
    if (diagonals.empty()) {
      if (!clipEars(target, polygon, out)) return false;
      continue;
    }
    const auto [a, b] = diagonals.back();
    diagonals.pop_back();
    const auto ia = std::find(polygon.begin(), polygon.end(), a) - polygon.begin();
    const auto ib = std::find(polygon.begin(), polygon.end(), b) - polygon.begin();
    std::vector<int> first, second;  // a..b and b..a along the piece
    for (auto k = ia;; k = (k + 1) % static_cast<std::ptrdiff_t>(polygon.size())) {
      first.push_back(polygon[static_cast<std::size_t>(k)]);
      if (k == ib) break;
    }
    for (auto k = ib;; k = (k + 1) % static_cast<std::ptrdiff_t>(polygon.size())) {
      second.push_back(polygon[static_cast<std::size_t>(k)]);
      if (k == ia) break;
    }
    std::vector<std::pair<int, int>> inFirst, inSecond;
    const std::set<int> firstSet(first.begin(), first.end());
    for (const auto& d : diagonals)
      (firstSet.count(d.first) && firstSet.count(d.second) ? inFirst : inSecond).push_back(d);
    pieces.emplace_back(std::move(first), std::move(inFirst));
    pieces.emplace_back(std::move(second), std::move(inSecond));
  }
  return true;
}

// [SECTION] Point location ----------------------------------------------------------------------

// Barycentric coordinates of q in triangle (a, b, c).
Eigen::Vector3d barycentric(const Point& a, const Point& b, const Point& c, const Point& q) {
  const double area = orient(a, b, c);
  const double l0 = orient(b, c, q) / area, l1 = orient(c, a, q) / area;
  return {l0, l1, 1.0 - l0 - l1};
}

// The triangle of a polygon triangulation that contains q best (largest smallest barycentric
// coordinate; points a rounding error outside still land in their triangle) and the coordinates.
class Locator {
 public:
  Locator(const std::vector<Point>& p, const std::vector<Triangle>& triangles) : p_(p), triangles_(triangles) {
    for (const Triangle& t : triangles) {
      Eigen::AlignedBox2d box;
      for (int v : t) box.extend(p[static_cast<std::size_t>(v)]);
      boxes_.push_back(box);
    }
  }
  std::pair<std::size_t, Eigen::Vector3d> locate(const Point& q) const {
    std::size_t best = 0;
    Eigen::Vector3d bestCoordinates(-1e300, 0, 0);
    for (std::size_t f = 0; f < triangles_.size(); ++f) {
      if (boxes_[f].exteriorDistance(q) > -bestCoordinates.minCoeff() * boxes_[f].diagonal().norm()) continue;
      const Triangle& t = triangles_[f];
      const Eigen::Vector3d l = barycentric(at(t[0]), at(t[1]), at(t[2]), q);
      if (l.minCoeff() > bestCoordinates.minCoeff()) {
        best = f;
        bestCoordinates = l;
        if (l.minCoeff() >= 0) break;
      }
    }
    return {best, bestCoordinates};
  }

 private:
  const Point& at(int v) const { return p_[static_cast<std::size_t>(v)]; }
  const std::vector<Point>& p_;
  const std::vector<Triangle>& triangles_;
  std::vector<Eigen::AlignedBox2d> boxes_;
};

// The PL homeomorphism g = phi_t^-1 o phi_s from the source outline polygon onto the target one
// through their common convex polygon, vertex k of both on the unit circle at angle pi (u_k + w_k)
// (u, w: normalised arc lengths). Triangulations without interior points stay valid in convex
// position, so g is one-to-one by construction.
class ConvexPolygonMap {
 public:
  static Expected<ConvexPolygonMap> make(std::vector<Point> source, std::vector<Point> target,
                                         const std::string& file) {
    ConvexPolygonMap g;
    g.source_ = std::move(source);
    g.target_ = std::move(target);
    if (!clipEars(g.source_, iota(g.source_.size()), g.sourceTriangles_)) {
      return Error{file, "joint", "the source outline could not be triangulated (it is degenerate)"};
    }
    if (!triangulateTarget(g.target_, g.sourceTriangles_, g.targetTriangles_)) {
      return Error{file, "joint", "the target outline could not be triangulated (it is degenerate)"};
    }
    const std::vector<double> u = arcLength(g.source_), w = arcLength(g.target_);
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double angle = std::numbers::pi * (u[k] + w[k]);
      g.circle_.emplace_back(std::cos(angle), std::sin(angle));
    }
    return g;
  }

  [[nodiscard]] const std::vector<Triangle>& sourceTriangles() const { return sourceTriangles_; }
  [[nodiscard]] const std::vector<Triangle>& targetTriangles() const { return targetTriangles_; }
  [[nodiscard]] const std::vector<Point>& circle() const { return circle_; }

  // Maps many points with the locators built once.
  std::vector<Point> map(const std::vector<Point>& points) const {
    const Locator inSource(source_, sourceTriangles_), inCircle(circle_, targetTriangles_);
    std::vector<Point> out;
    out.reserve(points.size());
    for (const Point& x : points) out.push_back(apply(inSource, inCircle, x));
    return out;
  }

 private:
  static std::vector<int> iota(std::size_t n) {
    std::vector<int> v(n);
    for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<int>(k);
    return v;
  }
  static std::vector<double> arcLength(const std::vector<Point>& p) {
    std::vector<double> s(p.size(), 0.0);
    for (std::size_t k = 1; k < p.size(); ++k) s[k] = s[k - 1] + (p[k] - p[k - 1]).norm();
    const double total = s.back() + (p.front() - p.back()).norm();
    for (double& x : s) x /= total;
    return s;
  }
  Point apply(const Locator& inSource, const Locator& inCircle, const Point& x) const {
    const auto [fs, ls] = inSource.locate(x);
    const Triangle& ts = sourceTriangles_[fs];
    const Point c = ls[0] * circle_[static_cast<std::size_t>(ts[0])] +
                    ls[1] * circle_[static_cast<std::size_t>(ts[1])] + ls[2] * circle_[static_cast<std::size_t>(ts[2])];
    const auto [ft, lt] = inCircle.locate(c);
    const Triangle& tt = targetTriangles_[ft];
    return lt[0] * target_[static_cast<std::size_t>(tt[0])] + lt[1] * target_[static_cast<std::size_t>(tt[1])] +
           lt[2] * target_[static_cast<std::size_t>(tt[2])];
  }
  std::vector<Point> source_, target_, circle_;
  std::vector<Triangle> sourceTriangles_, targetTriangles_;
};

// [SECTION] Common refinement (real-art.md §4.4, route F) ---------------------------------------

// The diagonals (chords) of a triangulation of an n-gon, each once, (low, high).
std::set<std::pair<int, int>> diagonalsOf(const std::vector<Triangle>& triangles, int n) {
  std::set<std::pair<int, int>> out;
  for (const Triangle& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (a > b) std::swap(a, b);
      if (b - a != 1 && !(a == 0 && b == n - 1)) out.insert({a, b});
    }
  }
  return out;
}

// A mesh of the source polygon on which g = phi_t^-1 o phi_s is affine per triangle, so that g
// sampled at its vertices is g itself: fold-free by construction. In the common convex polygon both
// triangulations are straight; a source and a target chord cross iff their ends interleave around
// it. A crossing lies on the source chord (straight in the source polygon) and on the target chord
// (straight in the target polygon), so both of its images are read off the two chords' parameters,
// and the pieces of every chord between its crossings are straight in the source polygon (each
// within one source triangle). The domain's own vertices are kept at their indices (interior ones
// mapped by g); the constrained triangulation of everything gives the connectivity.
Expected<FoldFreeMap> commonRefinement(const TriMesh2& domain, const std::vector<int>& loop,
                                       const std::vector<bool>& onOutline, const Eigen::MatrixX2d& fixedValues,
                                       const ConvexPolygonMap& g, const std::string& file) {
  const int n = static_cast<int>(loop.size());
  const std::set<std::pair<int, int>> sourceChords = diagonalsOf(g.sourceTriangles(), n);
  const std::set<std::pair<int, int>> targetChords = diagonalsOf(g.targetTriangles(), n);
  const std::vector<Point>& circle = g.circle();
  auto sourceAt = [&](int k) -> Point { return domain.vertices.row(loop[static_cast<std::size_t>(k)]).transpose(); };
  auto targetAt = [&](int k) -> Point { return fixedValues.row(loop[static_cast<std::size_t>(k)]).transpose(); };
  // Points: the domain's vertices, then the crossings; their targets alongside.
  std::vector<Vec2> points;
  for (int v = 0; v < domain.vertexCount(); ++v) points.push_back({domain.vertices(v, 0), domain.vertices(v, 1)});
  std::vector<Point> interior;
  for (int v = 0; v < domain.vertexCount(); ++v) {
    if (!onOutline[static_cast<std::size_t>(v)]) interior.push_back(domain.vertices.row(v).transpose());
  }
  const std::vector<Point> mappedInterior = g.map(interior);
  std::vector<Point> targets;
  for (int v = 0, next = 0; v < domain.vertexCount(); ++v) {
    targets.push_back(onOutline[static_cast<std::size_t>(v)] ? Point(fixedValues.row(v).transpose())
                                                             : mappedInterior[static_cast<std::size_t>(next++)]);
  }
  // Crossings along each chord: (parameter, point index).
  std::map<std::pair<int, int>, std::vector<std::pair<double, int>>> along;
  auto between = [](int a, int b, int x) { return a < x && x < b; };
  for (const auto& s : sourceChords) {
    for (const auto& t : targetChords) {
      if (s == t || s.first == t.first || s.first == t.second || s.second == t.first || s.second == t.second) continue;
      if (between(s.first, s.second, t.first) == between(s.first, s.second, t.second)) continue;
      // Solve circle[s.first] + a (circle[s.second] - circle[s.first]) = circle[t.first] + b (...).
      const Point p = circle[static_cast<std::size_t>(s.first)], u = circle[static_cast<std::size_t>(s.second)] - p;
      const Point q = circle[static_cast<std::size_t>(t.first)], w = circle[static_cast<std::size_t>(t.second)] - q;
      const double det = cross(u, w);
      if (det == 0) continue;
      const double a = std::clamp(cross(q - p, w) / det, 0.0, 1.0), b = std::clamp(cross(q - p, u) / det, 0.0, 1.0);
      const Point x = sourceAt(s.first) + a * (sourceAt(s.second) - sourceAt(s.first));
      const Point y = targetAt(t.first) + b * (targetAt(t.second) - targetAt(t.first));
      const int index = static_cast<int>(points.size());
      points.push_back({x.x(), x.y()});
      targets.push_back(y);
      along[s].emplace_back(a, index);
      along[t].emplace_back(b, index);
    }
  }
  // Constraints: every chord of either triangulation, split at its crossings.
  std::vector<std::array<int, 2>> segments;
  std::set<std::pair<int, int>> chords = sourceChords;
  chords.insert(targetChords.begin(), targetChords.end());
  for (const auto& c : chords) {
    std::vector<std::pair<double, int>> stops = along[c];
    std::sort(stops.begin(), stops.end());
    int previous = loop[static_cast<std::size_t>(c.first)];
    for (const auto& [parameter, index] : stops) {
      segments.push_back({previous, index});
      previous = index;
    }
    segments.push_back({previous, loop[static_cast<std::size_t>(c.second)]});
  }
  const std::size_t given = points.size();
  auto triangles = constrainedTriangulation(points, segments, loop, file);
  if (!triangles) return triangles.error();
  // Points the triangulation added (two chords crossing by rounding) are mapped by g.
  std::vector<Point> added;
  for (std::size_t v = given; v < points.size(); ++v) added.emplace_back(points[v].x, points[v].y);
  for (const Point& y : g.map(added)) targets.push_back(y);
  // The domain's vertices keep their indices; new points that no triangle uses (a crossing that
  // coincides with another point) are dropped.
  std::vector<int> index(points.size(), -1);
  for (int v = 0; v < domain.vertexCount(); ++v) index[static_cast<std::size_t>(v)] = v;
  int count = domain.vertexCount();
  for (const auto& t : *triangles) {
    for (int v : t) {
      if (index[static_cast<std::size_t>(v)] < 0) index[static_cast<std::size_t>(v)] = count++;
    }
  }
  FoldFreeMap result;
  result.refined = true;
  result.domain.vertices.resize(count, 2);
  result.target.resize(count, 2);
  for (std::size_t v = 0; v < points.size(); ++v) {
    if (index[v] < 0) continue;
    result.domain.vertices.row(index[v]) << points[v].x, points[v].y;
    result.target.row(index[v]) = targets[v].transpose();
  }
  result.domain.triangles.resize(static_cast<Eigen::Index>(triangles->size()), 3);
  for (std::size_t f = 0; f < triangles->size(); ++f) {
    const auto& t = (*triangles)[f];
    result.domain.triangles.row(static_cast<Eigen::Index>(f)) << index[static_cast<std::size_t>(t[0])],
        index[static_cast<std::size_t>(t[1])], index[static_cast<std::size_t>(t[2])];
  }
  return result;
}

// Shape of a triangle: area over its longest edge squared (0 for a sliver, sqrt(3)/4 equilateral).
double shapeOf(const Point& a, const Point& b, const Point& c) {
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest > 0 ? 0.5 * orient(a, b, c) / longest : 0.0;
}

constexpr double kMinCollapsedShape = 1e-6;

// Removes interior vertices from index `firstRemovable` on (the common refinement's crossings) by
// collapsing each onto a neighbour where that keeps every triangle of its star positive in the
// domain and in the target and the star's worst shape does not get worse: fewer vertices and
// slivers, the map still fold-free. Compacts the mesh (vertices below firstRemovable keep their
// indices). Returns the number removed.
int collapseAddedVertices(TriMesh2& domain, Eigen::MatrixX2d& target, const std::vector<bool>& onOutline,
                          int firstRemovable) {
  const int nv = domain.vertexCount();
  std::vector<std::array<int, 3>> triangles(static_cast<std::size_t>(domain.triangleCount()));
  for (int f = 0; f < domain.triangleCount(); ++f) {
    triangles[static_cast<std::size_t>(f)] = {domain.triangles(f, 0), domain.triangles(f, 1), domain.triangles(f, 2)};
  }
  std::vector<std::vector<int>> star(static_cast<std::size_t>(nv));
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    for (int v : triangles[f]) star[static_cast<std::size_t>(v)].push_back(static_cast<int>(f));
  }
  std::vector<bool> alive(triangles.size(), true), removed(static_cast<std::size_t>(nv), false);
  auto point = [&](const Eigen::MatrixX2d& m, int v) -> Point { return m.row(v).transpose(); };
  auto worstShape = [&](const std::array<int, 3>& t, const Eigen::MatrixX2d& m) {
    return shapeOf(point(m, t[0]), point(m, t[1]), point(m, t[2]));
  };
  int count = 0;
  for (int v = firstRemovable; v < nv; ++v) {
    if (onOutline.size() > static_cast<std::size_t>(v) && onOutline[static_cast<std::size_t>(v)]) continue;
    std::vector<int> around;
    for (int f : star[static_cast<std::size_t>(v)]) {
      if (alive[static_cast<std::size_t>(f)]) around.push_back(f);
    }
    double before = std::numeric_limits<double>::infinity();
    std::set<int> neighbours;
    for (int f : around) {
      before = std::min(before, worstShape(triangles[static_cast<std::size_t>(f)], domain.vertices));
      for (int u : triangles[static_cast<std::size_t>(f)]) {
        if (u != v) neighbours.insert(u);
      }
    }
    // Nearest neighbours first.
    std::vector<int> order(neighbours.begin(), neighbours.end());
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return (point(domain.vertices, a) - point(domain.vertices, v)).squaredNorm() <
             (point(domain.vertices, b) - point(domain.vertices, v)).squaredNorm();
    });
    for (int u : order) {
      // Link condition: u and v share exactly the two neighbours across their edge, so the
      // collapse keeps the mesh a disk.
      std::set<int> ofU;
      int opposite = 0;
      for (int f : star[static_cast<std::size_t>(u)]) {
        if (!alive[static_cast<std::size_t>(f)]) continue;
        const std::array<int, 3>& t = triangles[static_cast<std::size_t>(f)];
        if (std::find(t.begin(), t.end(), v) != t.end()) ++opposite;
        for (int w : t) ofU.insert(w);
      }
      int shared = 0;
      for (int w : neighbours) shared += w != u && ofU.count(w) > 0;
      bool ok = opposite == 2 && shared == 2;
      double after = std::numeric_limits<double>::infinity();
      for (int f : around) {
        if (!ok) break;
        std::array<int, 3> t = triangles[static_cast<std::size_t>(f)];
        if (std::find(t.begin(), t.end(), u) != t.end()) continue;  // disappears
        for (int& w : t) {
          if (w == v) w = u;
        }
        const Point a = point(domain.vertices, t[0]), b = point(domain.vertices, t[1]),
                    c = point(domain.vertices, t[2]);
        // Clearly positive (not a rounding-noise sliver) in both.
        if (!(shapeOf(a, b, c) > kMinCollapsedShape) ||
            !(shapeOf(point(target, t[0]), point(target, t[1]), point(target, t[2])) > kMinCollapsedShape)) {
          ok = false;
          break;
        }
        after = std::min(after, shapeOf(a, b, c));
      }
      if (!ok || after < before) continue;
      for (int f : around) {
        std::array<int, 3>& t = triangles[static_cast<std::size_t>(f)];
        if (std::find(t.begin(), t.end(), u) != t.end()) {
          alive[static_cast<std::size_t>(f)] = false;
          continue;
        }
        for (int& w : t) {
          if (w == v) w = u;
        }
        star[static_cast<std::size_t>(u)].push_back(f);
      }
      removed[static_cast<std::size_t>(v)] = true;
      ++count;
      break;
    }
  }
  if (count == 0) return 0;
  std::vector<int> index(static_cast<std::size_t>(nv), -1);
  int next = 0;
  for (int v = 0; v < nv; ++v) {
    if (!removed[static_cast<std::size_t>(v)]) index[static_cast<std::size_t>(v)] = next++;
  }
  TriMesh2 out;
  Eigen::MatrixX2d outTarget(next, 2);
  out.vertices.resize(next, 2);
  for (int v = 0; v < nv; ++v) {
    if (index[static_cast<std::size_t>(v)] < 0) continue;
    out.vertices.row(index[static_cast<std::size_t>(v)]) = domain.vertices.row(v);
    outTarget.row(index[static_cast<std::size_t>(v)]) = target.row(v);
  }
  std::vector<std::array<int, 3>> kept;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    if (alive[f]) kept.push_back(triangles[f]);
  }
  out.triangles.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t f = 0; f < kept.size(); ++f) {
    for (int k = 0; k < 3; ++k)
      out.triangles(static_cast<Eigen::Index>(f), k) = index[static_cast<std::size_t>(kept[f][k])];
  }
  domain = std::move(out);
  target = std::move(outTarget);
  return count;
}

// [SECTION] Chords ------------------------------------------------------------------------------

// Splits each of `edges` (vertex pairs, each once) at its midpoint, in both triangles on it.
// New vertices are appended to the domain (rest: the midpoint) and, when given, to `target` (the
// midpoint of the edge's current image, where a PL map puts it).
void splitEdges(TriMesh2& domain, const std::vector<std::pair<int, int>>& edges, Eigen::MatrixX2d* target) {
  std::vector<Triangle> triangles(static_cast<std::size_t>(domain.triangleCount()));
  for (int f = 0; f < domain.triangleCount(); ++f) {
    triangles[static_cast<std::size_t>(f)] = {domain.triangles(f, 0), domain.triangles(f, 1), domain.triangles(f, 2)};
  }
  const int base = domain.vertexCount();
  const auto added = static_cast<Eigen::Index>(edges.size());
  domain.vertices.conservativeResize(base + added, 2);
  if (target) target->conservativeResize(base + added, 2);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto [a, b] = edges[e];
    const int m = base + static_cast<int>(e);
    domain.vertices.row(m) = 0.5 * (domain.vertices.row(a) + domain.vertices.row(b));
    if (target) target->row(m) = 0.5 * (target->row(a) + target->row(b));
    // The triangles on the edge now (earlier splits may have replaced the originals).
    for (std::size_t f = 0, count = triangles.size(); f < count; ++f) {
      Triangle& t = triangles[f];
      for (int k = 0; k < 3; ++k) {
        const int p = t[static_cast<std::size_t>(k)], q = t[static_cast<std::size_t>((k + 1) % 3)],
                  o = t[static_cast<std::size_t>((k + 2) % 3)];
        if ((p == a && q == b) || (p == b && q == a)) {
          t = {p, m, o};
          triangles.push_back({m, q, o});
          break;
        }
      }
    }
  }
  domain.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k)
      domain.triangles(static_cast<Eigen::Index>(f), k) = triangles[f][static_cast<std::size_t>(k)];
  }
}

// Splits every chord (interior edge with both ends on the outline; ears' inner edges are chords)
// at its midpoint: the segment between two fixed outline points may leave a concave target, and
// no interior motion can repair that. New vertices are appended; returns how many.
int splitChords(TriMesh2& domain, const std::vector<bool>& onOutline) {
  std::set<std::pair<int, int>> directed;
  for (int f = 0; f < domain.triangleCount(); ++f) {
    for (int k = 0; k < 3; ++k) directed.insert({domain.triangles(f, k), domain.triangles(f, (k + 1) % 3)});
  }
  std::vector<std::pair<int, int>> chords;
  for (const auto& [a, b] : directed) {
    if (a < b && onOutline[static_cast<std::size_t>(a)] && onOutline[static_cast<std::size_t>(b)] &&
        directed.count({b, a})) {
      chords.emplace_back(a, b);
    }
  }
  splitEdges(domain, chords, nullptr);
  return static_cast<int>(chords.size());
}

// Where the untangler stalls, the connectivity around the folds may admit no fold-free map (a
// fan of too few triangles at an outline vertex whose target angle is wide): splits every
// interior edge (not both ends on the outline) of the folded triangles, the new vertices at the
// midpoints of the current map. Returns how many edges were split.
int splitAroundFolds(TriMesh2& domain, const std::vector<bool>& onOutline, Eigen::MatrixX2d& target) {
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f < domain.triangleCount(); ++f) {
    if (signedTriangleArea(target, domain.triangles, f) > 0) continue;
    for (int k = 0; k < 3; ++k) {
      const int a = domain.triangles(f, k), b = domain.triangles(f, (k + 1) % 3);
      if (onOutline[static_cast<std::size_t>(a)] && onOutline[static_cast<std::size_t>(b)]) continue;
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  splitEdges(domain, {edges.begin(), edges.end()}, &target);
  return static_cast<int>(edges.size());
}

// [SECTION] Foldover-free untangling (Garanzha et al. 2021) --------------------------------------

// chi(D, eps) = (D + sqrt(eps² + D²)) / 2, in the form without cancellation for D <= 0.
double chi(double d, double eps) {
  const double root = std::sqrt(eps * eps + d * d);
  return d > 0 ? 0.5 * (d + root) : eps * eps / (2.0 * (root - d));
}

// E = sum_T A_T [(1 - theta)|J|² + theta (1 + det² J)] / chi(det J, eps), J relative to a reference
// triangle. Unknowns: the free vertices' positions.
class UntangleEnergy {
 public:
  // `reference[f]`: the edge vectors (columns) of triangle f's reference shape; `weight[f]` its
  // share of the integral.
  UntangleEnergy(const Eigen::MatrixX3i& triangles, const std::vector<Eigen::Matrix2d>& reference,
                 std::vector<double> weight, double theta)
      : triangles_(triangles), theta_(theta), area_(std::move(weight)) {
    for (const Eigen::Matrix2d& r : reference) inverse_.push_back(r.inverse());
  }

  // The unknowns: the vertices where `isFree` is set; only triangles touching one change.
  void setFree(const std::vector<bool>& isFree) {
    freeIndex_.assign(isFree.size(), -1);
    freeCount_ = 0;
    for (std::size_t v = 0; v < isFree.size(); ++v) {
      if (isFree[v]) freeIndex_[v] = freeCount_++;
    }
    active_.clear();
    for (Eigen::Index f = 0; f < triangles_.rows(); ++f) {
      if (freeIndex_[static_cast<std::size_t>(triangles_(f, 0))] >= 0 ||
          freeIndex_[static_cast<std::size_t>(triangles_(f, 1))] >= 0 ||
          freeIndex_[static_cast<std::size_t>(triangles_(f, 2))] >= 0) {
        active_.push_back(f);
      }
    }
  }
  [[nodiscard]] int freeCount() const { return freeCount_; }

  // Writes the free unknowns of y into x and back.
  void gather(const Eigen::MatrixX2d& y, Eigen::VectorXd& x) const {
    x.resize(2 * freeCount_);
    for (std::size_t v = 0; v < freeIndex_.size(); ++v) {
      if (freeIndex_[v] < 0) continue;
      x[2 * freeIndex_[v]] = y(static_cast<Eigen::Index>(v), 0);
      x[2 * freeIndex_[v] + 1] = y(static_cast<Eigen::Index>(v), 1);
    }
  }
  void scatter(const Eigen::VectorXd& x, Eigen::MatrixX2d& y) const {
    for (std::size_t v = 0; v < freeIndex_.size(); ++v) {
      if (freeIndex_[v] < 0) continue;
      y(static_cast<Eigen::Index>(v), 0) = x[2 * freeIndex_[v]];
      y(static_cast<Eigen::Index>(v), 1) = x[2 * freeIndex_[v] + 1];
    }
  }

  Eigen::Matrix2d jacobian(const Eigen::MatrixX2d& y, Eigen::Index f) const {
    Eigen::Matrix2d x;
    const Point y0 = y.row(triangles_(f, 0)).transpose();
    x << y.row(triangles_(f, 1)).transpose() - y0, y.row(triangles_(f, 2)).transpose() - y0;
    return x * inverse_[static_cast<std::size_t>(f)];
  }

  // Smallest det J and the number of triangles with det J <= 0, over the active triangles or all.
  std::pair<double, int> detStats(const Eigen::MatrixX2d& y, bool all = false) const {
    double smallest = std::numeric_limits<double>::infinity();
    int inverted = 0;
    const Eigen::Index count = all ? triangles_.rows() : static_cast<Eigen::Index>(active_.size());
    for (Eigen::Index k = 0; k < count; ++k) {
      const Eigen::Index f = all ? k : active_[static_cast<std::size_t>(k)];
      const double d = jacobian(y, f).determinant();
      smallest = std::min(smallest, d);
      inverted += d <= 0;
    }
    return {smallest, inverted};
  }

  // Energy at y (all positions); adds its gradient with respect to the free unknowns to `gradient`
  // when given (sized 2 * freeCount, zeroed by the caller).
  double value(const Eigen::MatrixX2d& y, double eps, Eigen::VectorXd* gradient, int* inverted = nullptr) const {
    // Scalar 2x2 algebra (the hot loop of the untangler): J = [y1 - y0, y2 - y0] R^-1.
    double energy = 0;
    if (inverted) *inverted = 0;
    const double eps2 = eps * eps;
    for (const Eigen::Index f : active_) {
      const int i0 = triangles_(f, 0), i1 = triangles_(f, 1), i2 = triangles_(f, 2);
      const double ax = y(i1, 0) - y(i0, 0), ay = y(i1, 1) - y(i0, 1);
      const double bx = y(i2, 0) - y(i0, 0), by = y(i2, 1) - y(i0, 1);
      const Eigen::Matrix2d& r = inverse_[static_cast<std::size_t>(f)];
      const double j00 = ax * r(0, 0) + bx * r(1, 0), j01 = ax * r(0, 1) + bx * r(1, 1);
      const double j10 = ay * r(0, 0) + by * r(1, 0), j11 = ay * r(0, 1) + by * r(1, 1);
      const double d = j00 * j11 - j01 * j10;
      if (inverted && d <= 0) ++*inverted;
      const double root = std::sqrt(eps2 + d * d);
      const double c = d > 0 ? 0.5 * (d + root) : eps2 / (2.0 * (root - d));  // chi(d, eps)
      const double frobenius = j00 * j00 + j01 * j01 + j10 * j10 + j11 * j11;
      const double numerator = (1.0 - theta_) * frobenius + theta_ * (1.0 + d * d);
      const double a = area_[static_cast<std::size_t>(f)];
      energy += a * numerator / c;
      if (!gradient) continue;
      // dE/dJ = a [(2 (1 - theta) J + 2 theta d cof J) / c - numerator chi' / c² cof J], with
      // chi' = c / root and cof J = d det / dJ.
      const double shape = a * 2.0 * (1.0 - theta_) / c;
      const double volume = a * (2.0 * theta_ * d / c - numerator / (c * root));
      const double g00 = shape * j00 + volume * j11, g01 = shape * j01 - volume * j10;
      const double g10 = shape * j10 - volume * j01, g11 = shape * j11 + volume * j00;
      // dE/d(y1 - y0) and dE/d(y2 - y0): the columns of dE/dJ R^-T.
      const double d1x = g00 * r(0, 0) + g01 * r(0, 1), d1y = g10 * r(0, 0) + g11 * r(0, 1);
      const double d2x = g00 * r(1, 0) + g01 * r(1, 1), d2y = g10 * r(1, 0) + g11 * r(1, 1);
      const std::array<std::array<double, 2>, 3> perVertex{{{-d1x - d2x, -d1y - d2y}, {d1x, d1y}, {d2x, d2y}}};
      const std::array<int, 3> corner{i0, i1, i2};
      for (std::size_t k = 0; k < 3; ++k) {
        const int i = freeIndex_[static_cast<std::size_t>(corner[k])];
        if (i < 0) continue;
        (*gradient)[2 * i] += perVertex[k][0];
        (*gradient)[2 * i + 1] += perVertex[k][1];
      }
    }
    return energy;
  }

 private:
  const Eigen::MatrixX3i& triangles_;
  double theta_;
  std::vector<int> freeIndex_;
  int freeCount_ = 0;
  std::vector<Eigen::Index> active_;
  std::vector<Eigen::Matrix2d> inverse_;
  std::vector<double> area_;
};

// Limited-memory BFGS (Nocedal & Wright, alg. 7.4 and 7.5) with a backtracking Armijo line search,
// on a fixed epsilon. Returns the iterations made; stops at the deadline.
// `stopWhenValid`: return as soon as no active triangle is inverted.
int minimizeLbfgs(const UntangleEnergy& energy, Eigen::MatrixX2d& y, double eps, int maxIterations, bool stopWhenValid,
                  Clock::time_point deadline) {
  constexpr int kMemory = 8;
  Eigen::VectorXd x, g = Eigen::VectorXd::Zero(2 * energy.freeCount());
  energy.gather(y, x);
  double e = energy.value(y, eps, &g);
  std::deque<std::pair<Eigen::VectorXd, Eigen::VectorXd>> history;  // (s, y) pairs
  Eigen::MatrixX2d trial = y;
  std::deque<double> recent{e};
  int iteration = 0, inverted = 1;
  for (; iteration < maxIterations && Clock::now() < deadline; ++iteration) {
    // Two-loop recursion: direction = -H g.
    Eigen::VectorXd q = g;
    std::vector<double> alpha(history.size());
    for (std::size_t k = history.size(); k-- > 0;) {
      const auto& [s, dy] = history[k];
      alpha[k] = s.dot(q) / dy.dot(s);
      q -= alpha[k] * dy;
    }
    if (!history.empty()) {
      const auto& [s, dy] = history.back();
      q *= s.dot(dy) / dy.squaredNorm();
    } else {
      q *= 1.0 / std::max(g.norm(), 1e-300);  // first step: unit length
    }
    for (std::size_t k = 0; k < history.size(); ++k) {
      const auto& [s, dy] = history[k];
      q += (alpha[k] - dy.dot(q) / dy.dot(s)) * s;
    }
    Eigen::VectorXd direction = -q;
    double slope = g.dot(direction);
    if (slope >= 0) {  // not a descent direction: restart from steepest descent
      history.clear();
      direction = -g / std::max(g.norm(), 1e-300);
      slope = g.dot(direction);
    }
    double step = 1.0, trialEnergy = 0;
    Eigen::VectorXd xTrial, gTrial = Eigen::VectorXd::Zero(g.size());
    bool accepted = false;
    for (int halving = 0; halving < 40; ++halving, step *= 0.5) {
      xTrial = x + step * direction;
      energy.scatter(xTrial, trial);
      gTrial.setZero();
      trialEnergy = energy.value(trial, eps, &gTrial, &inverted);
      if (std::isfinite(trialEnergy) && trialEnergy <= e + 1e-4 * step * slope) {
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    Eigen::VectorXd s = xTrial - x, dy = gTrial - g;
    if (s.dot(dy) > 1e-12 * s.norm() * dy.norm()) {
      history.emplace_back(std::move(s), std::move(dy));
      if (static_cast<int>(history.size()) > kMemory) history.pop_front();
    }
    x = std::move(xTrial);
    g = gTrial;
    e = trialEnergy;
    // Converged when five iterations together gain less than a relative 1e-7.
    recent.push_back(e);
    if (recent.size() > 6) recent.pop_front();
    if ((stopWhenValid && inverted == 0) || (recent.size() == 6 && recent.front() - e <= 1e-7 * std::abs(e))) {
      ++iteration;
      break;
    }
  }
  energy.scatter(x, y);
  return iteration;
}

constexpr const char* kNotHalved = "the first solve did not halve the folds";

struct UntangleOutcome {
  bool success = false;
  Clock::time_point foldFree;
  bool smoothingConverged = false;
  std::string why;
  int outer = 0;
  int inner = 0;
};

// One run of the epsilon schedule of Garanzha et al. on the energy's current unknowns. After
// each solve: sigma = max(1 - E/E_prev, minSigma) (0.1 in the reference code),
// mu = (1 - sigma) chi(detmin, eps), eps <- 2 sqrt(mu (mu - detmin)) if detmin < mu, else 1e-9;
// stop when detmin > 0 and |dE|/E < 1e-5 (or, with `stopWhenValid`, at the first detmin > 0: the
// untangling; the smoothing runs to convergence). Fails fast (real-art.md §4.3): the inverted
// count not halved by the first solve (with `requireHalving`: on a region, which then grows; the
// whole mesh, the last resort, keeps going), or still > 0 after five solves with detmin flat for
// two, or the deadline. Returns the inverted count left (active triangles).
int runSchedule(const UntangleEnergy& energy, Eigen::MatrixX2d& z, const FoldFreeMapParams& params,
                Clock::time_point deadline, bool stopWhenValid, bool requireHalving, UntangleOutcome& outcome) {
  auto [detMin, inverted] = energy.detStats(z);
  const int initialInverted = inverted;
  double eps = std::sqrt(1e-12 + 0.04 * std::pow(std::min(detMin, 0.0), 2));
  std::vector<double> detHistory;
  double e = energy.value(z, eps, nullptr);
  for (int outer = 0; outer < params.maxOuterIterations; ++outer) {
    if (Clock::now() >= deadline) {
      outcome.why = "the deadline passed";
      break;
    }
    const double ePrevious = e;
    outcome.inner += minimizeLbfgs(energy, z, eps, params.maxInnerIterations, stopWhenValid, deadline);
    ++outcome.outer;
    e = energy.value(z, eps, nullptr);
    std::tie(detMin, inverted) = energy.detStats(z);
    detHistory.push_back(detMin);
    if (detMin > 0 && (stopWhenValid || std::abs(ePrevious - e) / e < 1e-5)) return inverted;
    const double sigma = std::max(1.0 - e / ePrevious, params.minSigma);
    const double mu = (1.0 - sigma) * chi(detMin, eps);
    eps = detMin < mu ? 2.0 * std::sqrt(mu * (mu - detMin)) : 1e-9;
    e = energy.value(z, eps, nullptr);  // the next solve's reference, on the new epsilon
    if (requireHalving && outer == 0 && inverted > 2 && 2 * inverted > initialInverted) {
      outcome.why = kNotHalved;
      break;
    }
    const std::size_t h = detHistory.size();
    if (outer >= 4 && inverted > 0 && detHistory[h - 1] - detHistory[h - 3] <= 0.01 * std::abs(detHistory[h - 3])) {
      outcome.why = "the smallest determinant stalled";
      break;
    }
  }
  if (outcome.why.empty()) outcome.why = "the iterations ran out";
  return inverted;
}

// Untangles y (fixed vertices stay), first on the vertices within a few rings of the folded
// triangles (most of the map is fine; a small problem converges in a few milliseconds), widening
// the region when that is not enough, then, with the time left, smooths the whole map with the same
// energy (its barrier keeps the map fold-free; lower distortion suits the BDH fit).
UntangleOutcome untangle(const TriMesh2& domain, const std::vector<bool>& fixed, Eigen::MatrixX2d& y,
                         const FoldFreeMapParams& params, Clock::time_point deadline) {
  UntangleOutcome outcome;
  const int nv = domain.vertexCount();
  // A folded triangle with every corner on the outline cannot be repaired by moving the interior.
  for (int f = 0; f < domain.triangleCount(); ++f) {
    if (fixed[static_cast<std::size_t>(domain.triangles(f, 0))] &&
        fixed[static_cast<std::size_t>(domain.triangles(f, 1))] &&
        fixed[static_cast<std::size_t>(domain.triangles(f, 2))] && signedTriangleArea(y, domain.triangles, f) <= 0) {
      outcome.why = "triangle " + std::to_string(f) + " has its three corners on the outline and folds";
      return outcome;
    }
  }
  // Work on the target scaled into a box of about 10 units.
  const Eigen::RowVector2d low = y.colwise().minCoeff(), high = y.colwise().maxCoeff();
  const Eigen::RowVector2d centre = 0.5 * (low + high);
  const double scale = 10.0 / std::max((high - low).maxCoeff(), 1e-300);
  Eigen::MatrixX2d z = (y.rowwise() - centre) * scale;
  double targetArea = 0;
  for (int f = 0; f < domain.triangleCount(); ++f) targetArea += signedTriangleArea(z, domain.triangles, f);
  if (!(targetArea > 0)) {
    outcome.why = "the target outline encloses no area";
    return outcome;
  }
  // Reference shapes for the smoothing: the source triangles at the sampled map's local area
  // scale (mean of its vertices' ratios of incident |target| to source areas); one global scale
  // would leave the parts of a concave target that the map compresses a hundredfold with dets far
  // below epsilon. Slivers (aspect ratio > 10) become equilateral triangles of their area.
  const int nf = domain.triangleCount();
  double sourceArea = 0;
  for (int f = 0; f < nf; ++f) sourceArea += signedTriangleArea(domain.vertices, domain.triangles, f);
  const double meanAreaScale = targetArea / sourceArea;
  Eigen::VectorXd mapped = Eigen::VectorXd::Zero(nv), rest = Eigen::VectorXd::Zero(nv);
  for (int f = 0; f < nf; ++f) {
    const double a = std::abs(signedTriangleArea(z, domain.triangles, f)),
                 b = signedTriangleArea(domain.vertices, domain.triangles, f);
    for (int k = 0; k < 3; ++k) {
      mapped[domain.triangles(f, k)] += a;
      rest[domain.triangles(f, k)] += b;
    }
  }
  auto edges = [&](const Eigen::MatrixX2d& p, int f) {
    Eigen::Matrix2d e;
    const Eigen::RowVector2d p0 = p.row(domain.triangles(f, 0));
    e << (p.row(domain.triangles(f, 1)) - p0).transpose(), (p.row(domain.triangles(f, 2)) - p0).transpose();
    return e;
  };
  std::vector<Eigen::Matrix2d> sourceReference(static_cast<std::size_t>(nf)), mapReference;
  std::vector<double> weight(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    double areaScale = meanAreaScale;
    if (params.localAreaScale) {
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += mapped[domain.triangles(f, k)] / rest[domain.triangles(f, k)];
      areaScale = std::max(sum / 3.0, 1e-6 * meanAreaScale);
    }
    Eigen::Matrix2d e = edges(domain.vertices, f) * std::sqrt(areaScale);
    const double area = 0.5 * e.determinant();
    const double longest =
        std::max({e.col(0).squaredNorm(), e.col(1).squaredNorm(), (e.col(1) - e.col(0)).squaredNorm()});
    if (longest / (2.0 * area) > 10.0) {
      const double side = std::sqrt(4.0 * area / std::sqrt(3.0));
      e << side, 0.5 * side, 0, 0.5 * std::sqrt(3.0) * side;
    }
    sourceReference[static_cast<std::size_t>(f)] = e;
    weight[static_cast<std::size_t>(f)] = 0.5 * edges(domain.vertices, f).determinant() * meanAreaScale;
  }
  // Reference shapes for the untangling: first the sampled map's own triangles where they are not
  // folded (J = I there: a well-conditioned problem that only repairs the folds; the source shapes
  // on the folded ones), then, where that stalls (a repair that must move vertices far), the
  // source shapes.
  std::vector<UntangleEnergy> energies;
  if (params.mapReference) {
    mapReference = sourceReference;
    for (int f = 0; f < nf; ++f) {
      if (signedTriangleArea(z, domain.triangles, f) <= 0) continue;
      mapReference[static_cast<std::size_t>(f)] = edges(z, f);
    }
    energies.emplace_back(domain.triangles, mapReference, weight, params.theta);
  }
  energies.emplace_back(domain.triangles, sourceReference, weight, params.theta);
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(nv));
  for (int f = 0; f < domain.triangleCount(); ++f) {
    for (int k = 0; k < 3; ++k) {
      neighbours[static_cast<std::size_t>(domain.triangles(f, k))].push_back(domain.triangles(f, (k + 1) % 3));
      neighbours[static_cast<std::size_t>(domain.triangles(f, (k + 1) % 3))].push_back(domain.triangles(f, k));
    }
  }
  std::vector<bool> everyFree(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v) everyFree[static_cast<std::size_t>(v)] = !fixed[static_cast<std::size_t>(v)];
  for (int rings = params.untangleRings;; rings *= 2) {
    // The region: vertices within `rings` edges of a folded triangle (a breadth-first search).
    std::vector<int> depth(static_cast<std::size_t>(nv), -1);
    std::vector<int> frontier;
    for (int f = 0; f < domain.triangleCount(); ++f) {
      if (signedTriangleArea(z, domain.triangles, f) > 0) continue;
      for (int k = 0; k < 3; ++k) {
        const int v = domain.triangles(f, k);
        if (depth[static_cast<std::size_t>(v)] < 0) frontier.push_back(v);
        depth[static_cast<std::size_t>(v)] = 0;
      }
    }
    if (frontier.empty()) break;
    for (int d = 1; d <= rings && !frontier.empty(); ++d) {
      std::vector<int> next;
      for (int v : frontier) {
        for (int u : neighbours[static_cast<std::size_t>(v)]) {
          if (depth[static_cast<std::size_t>(u)] >= 0) continue;
          depth[static_cast<std::size_t>(u)] = d;
          next.push_back(u);
        }
      }
      frontier = std::move(next);
    }
    // A region holding most of the free vertices costs nearly what the whole mesh costs and
    // constrains more: take the whole mesh then.
    std::vector<bool> isFree(static_cast<std::size_t>(nv));
    int inRegion = 0, freeTotal = 0;
    for (int v = 0; v < nv; ++v) {
      isFree[static_cast<std::size_t>(v)] =
          everyFree[static_cast<std::size_t>(v)] && depth[static_cast<std::size_t>(v)] >= 0;
      inRegion += isFree[static_cast<std::size_t>(v)];
      freeTotal += everyFree[static_cast<std::size_t>(v)];
    }
    const bool whole = 2 * inRegion > freeTotal;
    if (whole) isFree = everyFree;
    bool untangled = false;
    for (UntangleEnergy& energy : energies) {
      energy.setFree(isFree);
      const Eigen::MatrixX2d before = z;
      const int invertedBefore = energy.detStats(z, true).second;
      outcome.why.clear();
      runSchedule(energy, z, params, deadline, true, !whole, outcome);
      const int invertedAfter = energy.detStats(z, true).second;
      if (invertedAfter == 0) {
        untangled = true;
        break;
      }
      if (invertedAfter > invertedBefore) z = before;
      // Folds that one solve could not halve call for a wider region rather than another energy.
      if (Clock::now() >= deadline || outcome.why == kNotHalved) break;
    }
    if (untangled) break;
    if (whole || Clock::now() >= deadline) {
      if (outcome.why.empty()) outcome.why = "the untangler stopped with folds left";
      y = (z / scale).rowwise() + centre;
      return outcome;
    }
  }
  outcome.success = true;
  outcome.foldFree = Clock::now();
  outcome.why.clear();
  if (params.smoothingOuterIterations > 0 && params.smoothingInnerIterations > 0 && Clock::now() < deadline) {
    const Eigen::MatrixX2d valid = z;
    UntangleEnergy& smoothEnergy = energies.back();
    smoothEnergy.setFree(everyFree);
    UntangleOutcome smoothing;
    FoldFreeMapParams budget = params;
    budget.maxOuterIterations = params.smoothingOuterIterations;
    budget.maxInnerIterations = params.smoothingInnerIterations;
    runSchedule(smoothEnergy, z, budget, deadline, false, false, smoothing);
    outcome.outer += smoothing.outer;
    outcome.inner += smoothing.inner;
    outcome.smoothingConverged = smoothing.why.empty();
    if (smoothEnergy.detStats(z, true).second > 0) z = valid;  // never trade validity for smoothness
  }
  y = (z / scale).rowwise() + centre;  // the caller restores the fixed rows exactly
  return outcome;
}

double minDetOf(const TriMesh2& domain, const Eigen::MatrixX2d& target) {
  double smallest = std::numeric_limits<double>::infinity();
  for (int f = 0; f < domain.triangleCount(); ++f) {
    smallest = std::min(smallest, signedTriangleArea(target, domain.triangles, f) /
                                      signedTriangleArea(domain.vertices, domain.triangles, f));
  }
  return smallest;
}

}  // namespace

const char* foldFreeMethodName(FoldFreeMethod method) {
  switch (method) {
    case FoldFreeMethod::kHarmonic:
      return "harmonic";
    case FoldFreeMethod::kConvexPolygon:
      return "convex-polygon";
    case FoldFreeMethod::kUntangled:
      return "untangled";
    case FoldFreeMethod::kCommonRefinement:
      return "common-refinement";
  }
  return "?";
}

bool triangulatePolygon(const std::vector<Eigen::Vector2d>& points, const std::vector<int>& polygon,
                        std::vector<std::array<int, 3>>& out) {
  return clipEars(points, polygon, out);
}

Eigen::MatrixX2d harmonicExtension(const TriMesh2& domain, const Eigen::MatrixX2d& values,
                                   const std::vector<bool>& fixed) {
  const int n = domain.vertexCount();
  STANDEE_ASSERT(values.rows() == n && static_cast<int>(fixed.size()) == n,
                 "standee::authoring::harmonicExtension(): sizes differ from the domain's vertex count");
  std::vector<int> rank(static_cast<std::size_t>(n), -1);
  int free = 0;
  for (int v = 0; v < n; ++v) {
    if (!fixed[static_cast<std::size_t>(v)]) rank[static_cast<std::size_t>(v)] = free++;
  }
  Eigen::MatrixX2d out = values;
  if (free == 0) return out;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(free, 2);
  auto add = [&](int i, int j, double w) {  // w (e_i - e_j)(e_i - e_j)^T
    const int ri = rank[static_cast<std::size_t>(i)], rj = rank[static_cast<std::size_t>(j)];
    if (ri < 0) return;
    entries.emplace_back(ri, ri, w);
    if (rj >= 0) {
      entries.emplace_back(ri, rj, -w);
    } else {
      rhs.row(ri) += w * values.row(j);
    }
  };
  for (int f = 0; f < domain.triangleCount(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = domain.triangles(f, k), j = domain.triangles(f, (k + 1) % 3), o = domain.triangles(f, (k + 2) % 3);
      const Point a = (domain.vertices.row(i) - domain.vertices.row(o)).transpose();
      const Point b = (domain.vertices.row(j) - domain.vertices.row(o)).transpose();
      // Clamped at a small positive value so obtuse slivers keep the maximum principle.
      const double w = 0.5 * std::max(a.dot(b) / std::max(std::abs(cross(a, b)), 1e-12), 1e-3);
      add(i, j, w);
      add(j, i, w);
    }
  }
  Eigen::SparseMatrix<double> m(free, free);
  m.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(m);
  if (solver.info() != Eigen::Success) return out;
  const Eigen::MatrixX2d solved = solver.solve(rhs);
  for (int v = 0; v < n; ++v) {
    const int r = rank[static_cast<std::size_t>(v)];
    if (r >= 0) out.row(v) = solved.row(r);
  }
  return out;
}

Expected<FoldFreeMap> foldFreeMap(const TriMesh2& domain, const std::vector<int>& loop,
                                  const Eigen::MatrixX2d& loopTargets, const FoldFreeMapParams& params,
                                  const std::string& file) {
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::microseconds(static_cast<long long>(params.deadlineMs * 1000.0));
  auto fail = [&](std::string what) { return Error{file, "joint", std::move(what)}; };
  const int nv = domain.vertexCount();
  const std::size_t n = loop.size();
  if (n < 3) return fail("the outline loop has fewer than 3 points");
  if (loopTargets.rows() != static_cast<Eigen::Index>(n)) {
    return fail("the outline has " + std::to_string(n) + " points but " + std::to_string(loopTargets.rows()) +
                " targets");
  }
  std::vector<bool> onOutline(static_cast<std::size_t>(nv), false);
  for (int v : loop) {
    if (v < 0 || v >= nv) return fail("an outline point is not a vertex of the mesh");
    if (onOutline[static_cast<std::size_t>(v)]) return fail("the outline loop visits a vertex twice");
    onOutline[static_cast<std::size_t>(v)] = true;
  }
  for (int f = 0; f < domain.triangleCount(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (domain.triangles(f, k) < 0 || domain.triangles(f, k) >= nv) return fail("a triangle names no vertex");
    }
    if (!(signedTriangleArea(domain.vertices, domain.triangles, f) > 0)) {
      return fail("mesh triangle " + std::to_string(f) + " is not positively oriented");
    }
  }
  {
    // The loop must be the mesh's whole boundary, in order, interior on the left: its edges are
    // exactly the directed edges without a twin.
    std::set<std::pair<int, int>> directed;
    for (int f = 0; f < domain.triangleCount(); ++f) {
      for (int k = 0; k < 3; ++k) directed.insert({domain.triangles(f, k), domain.triangles(f, (k + 1) % 3)});
    }
    std::size_t boundaryEdges = 0;
    for (const auto& [a, b] : directed) boundaryEdges += directed.count({b, a}) == 0;
    for (std::size_t k = 0; k < n; ++k) {
      const int a = loop[k], b = loop[(k + 1) % n];
      if (!directed.count({a, b}) || directed.count({b, a})) {
        return fail("the outline loop is not the mesh's boundary in order (at loop point " + std::to_string(k) + ")");
      }
    }
    if (boundaryEdges != n) return fail("the mesh's boundary is not one loop (it has holes or several pieces)");
  }
  std::vector<Point> source(n), target(n);
  for (std::size_t k = 0; k < n; ++k) {
    source[k] = domain.vertices.row(loop[k]).transpose();
    target[k] = loopTargets.row(static_cast<Eigen::Index>(k)).transpose();
    if (!target[k].allFinite()) return fail("outline target " + std::to_string(k) + " is not a finite point");
  }
  if (std::string problem = polygonProblem(source); !problem.empty()) return fail("the source outline " + problem);
  if (std::string problem = polygonProblem(target); !problem.empty()) return fail("the target outline " + problem);

  FoldFreeMap result;
  result.domain = domain;
  FoldFreeMapReport& report = result.report;
  auto finish = [&]() -> Expected<FoldFreeMap> {
    report.distortion = triangleDistortion(result.domain, result.target);
    report.flipped = report.distortion.flipped;
    if (report.foldFreeMs == 0.0 && report.flipped == 0) report.foldFreeMs = elapsedMs(start);
    report.minDet = minDetOf(result.domain, result.target);
    report.milliseconds = elapsedMs(start);
    if (report.flipped > 0) {
      return fail("no fold-free map onto the target outline was found (" + std::to_string(report.flipped) +
                  " triangles fold after the " + foldFreeMethodName(report.method) + " map)");
    }
    return std::move(result);
  };
  Eigen::MatrixX2d fixedValues = domain.vertices;
  for (std::size_t k = 0; k < n; ++k) fixedValues.row(loop[k]) = target[k].transpose();

  // (1) The harmonic extension, kept when it does not fold.
  if (params.tryHarmonic) {
    result.target = harmonicExtension(domain, fixedValues, onOutline);
    report.harmonicFlips = triangleDistortion(domain, result.target).flipped;
    if (report.harmonicFlips == 0) {
      report.method = FoldFreeMethod::kHarmonic;
      return finish();
    }
  }

  // (2) The PL homeomorphism through the common convex polygon, sampled at the vertices.
  auto g = ConvexPolygonMap::make(source, target, file);
  if (!g) return g.error();
  auto sample = [&](const TriMesh2& mesh, const std::vector<bool>& outline) {
    std::vector<Point> interior;
    for (int v = 0; v < mesh.vertexCount(); ++v) {
      if (!outline[static_cast<std::size_t>(v)]) interior.push_back(mesh.vertices.row(v).transpose());
    }
    const std::vector<Point> mapped = g->map(interior);
    Eigen::MatrixX2d y(mesh.vertexCount(), 2);
    for (int v = 0, next = 0; v < mesh.vertexCount(); ++v) {
      if (outline[static_cast<std::size_t>(v)]) {
        y.row(v) = fixedValues.row(v);
      } else {
        y.row(v) = mapped[static_cast<std::size_t>(next++)].transpose();
      }
    }
    return y;
  };
  result.target = sample(domain, onOutline);
  report.method = FoldFreeMethod::kConvexPolygon;
  report.flipsBeforeUntangle = triangleDistortion(domain, result.target).flipped;
  if (!params.untangle) return finish();

  // (3) Untangle, on a connectivity without chords (a map without folds only gets smoothed).
  if (report.flipsBeforeUntangle > 0) {
    report.splitChords = params.splitChords ? splitChords(result.domain, onOutline) : 0;
    if (report.splitChords > 0) {
      result.refined = true;
      onOutline.resize(static_cast<std::size_t>(result.domain.vertexCount()), false);
      fixedValues.conservativeResize(result.domain.vertexCount(), 2);
      result.target = sample(result.domain, onOutline);
      report.flipsBeforeUntangle = triangleDistortion(result.domain, result.target).flipped;
    }
  }
  if (report.flipsBeforeUntangle > 0) report.method = FoldFreeMethod::kUntangled;
  UntangleOutcome outcome = untangle(result.domain, onOutline, result.target, params, deadline);
  report.outerIterations = outcome.outer;
  report.lbfgsIterations = outcome.inner;
  // Stalled with folds left: more freedom where they are, then untangle again from there.
  for (int round = 0; round < params.refinementRounds && !outcome.success && Clock::now() < deadline; ++round) {
    const int split = splitAroundFolds(result.domain, onOutline, result.target);
    if (split == 0) break;
    report.splitAroundFolds += split;
    result.refined = true;
    onOutline.resize(static_cast<std::size_t>(result.domain.vertexCount()), false);
    fixedValues.conservativeResize(result.domain.vertexCount(), 2);
    outcome = untangle(result.domain, onOutline, result.target, params, deadline);
    report.outerIterations += outcome.outer;
    report.lbfgsIterations += outcome.inner;
  }
  // Still folding: the common refinement, on which the homeomorphism is exact (up to rounding in
  // its slivers, which the untangler mends), then smoothed. The smoothed map at the domain's own
  // vertices is a far better start than the convex-polygon sampling: untangled from there on the
  // input connectivity, it keeps the mesh as it was; else the refinement is the domain.
  if (!outcome.success && params.commonRefinement) {
    const std::vector<bool> inputOutline(onOutline.begin(), onOutline.begin() + nv);
    auto refined = commonRefinement(domain, loop, inputOutline, fixedValues.topRows(nv), *g, file);
    bool valid = refined.ok();
    for (int f = 0; valid && f < refined->domain.triangleCount(); ++f) {
      valid = signedTriangleArea(refined->domain.vertices, refined->domain.triangles, f) > 0;
    }
    if (valid) {
      std::vector<bool> refinedOutline(static_cast<std::size_t>(refined->domain.vertexCount()), false);
      for (int v : loop) refinedOutline[static_cast<std::size_t>(v)] = true;
      UntangleOutcome exact = untangle(refined->domain, refinedOutline, refined->target, params, deadline);
      report.outerIterations += exact.outer;
      report.lbfgsIterations += exact.inner;
      if (exact.success) {
        report.method = FoldFreeMethod::kCommonRefinement;
        Eigen::MatrixX2d transferred = refined->target.topRows(nv);
        UntangleOutcome kept = untangle(domain, inputOutline, transferred, params, deadline);
        report.outerIterations += kept.outer;
        report.lbfgsIterations += kept.inner;
        if (kept.success) {
          result.domain = domain;
          result.refined = false;
          result.target = std::move(transferred);
          onOutline = inputOutline;
          outcome = kept;
        } else {
          for (std::size_t k = 0; k < n; ++k) refined->target.row(loop[k]) = target[k].transpose();
          result.domain = refined->domain;
          result.target = refined->target;
          result.refined = true;
          onOutline = refinedOutline;
          outcome = exact;
          int collapsed = 0;
          for (int pass = 0; pass < 4; ++pass) {
            const int now = collapseAddedVertices(result.domain, result.target, onOutline, nv);
            onOutline.resize(static_cast<std::size_t>(result.domain.vertexCount()));
            collapsed += now;
            if (now == 0) break;
          }
          if (collapsed > 0) {
            Eigen::MatrixX2d smoothedTarget = result.target;
            UntangleOutcome smoothed = untangle(result.domain, onOutline, smoothedTarget, params, deadline);
            report.outerIterations += smoothed.outer;
            report.lbfgsIterations += smoothed.inner;
            if (smoothed.success) {
              outcome = smoothed;
              result.target = std::move(smoothedTarget);
            }
          }
          // Kept only when still fold-free with the outline exactly on its targets.
          for (std::size_t k = 0; k < n; ++k) result.target.row(loop[k]) = target[k].transpose();
          if (triangleDistortion(result.domain, result.target).flipped > 0) {
            result.domain = std::move(refined->domain);
            result.target = std::move(refined->target);
            onOutline = std::move(refinedOutline);
            outcome = exact;
          }
        }
      }
    }
  }
  report.smoothingConverged = outcome.smoothingConverged;
  if (outcome.success) report.foldFreeMs = std::chrono::duration<double, std::milli>(outcome.foldFree - start).count();
  for (std::size_t k = 0; k < n; ++k) result.target.row(loop[k]) = target[k].transpose();  // exact, not rescaled
  auto done = finish();
  if (!done && !outcome.why.empty()) {
    return fail(done.error().what + ": " + outcome.why);
  }
  return done;
}

VertexDifferentials vertexDifferentials(const TriMesh2& domain, const Eigen::MatrixX2d& target) {
  VertexDifferentials out;
  vertexDerivatives(toComplex(domain.vertices), toComplex(target), domain.triangles, out.a, out.b);
  return out;
}

}  // namespace standee::authoring
