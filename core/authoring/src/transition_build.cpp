#include "standee/authoring/transition_build.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace standee::authoring {

namespace {

using Complex = std::complex<double>;

// [SECTION] Working meshes ----------------------------------------------------------------------

// One drawing's mesh for one transition side, in canvas pixels, refined as the build goes.
struct WorkMesh {
  std::vector<Complex> position;
  std::vector<std::array<int, 3>> triangles;
  std::vector<bool> joint;    // per triangle
  std::vector<double> cut;    // per vertex: margin coordinate
  std::vector<int> loop;      // joint outline, vertex indices, interior on the left
  std::vector<double> param;  // arc-length parameter in [0, 1) of each loop vertex
  double perimeter = 0;
};

WorkMesh workMesh(const TransitionSide& side) {
  WorkMesh w;
  const DrawingMesh& mesh = *side.mesh;
  const RegionSplit& split = mesh.regions[static_cast<std::size_t>(side.slot)];
  for (const Vec2& v : mesh.vertices) w.position.emplace_back(v.x + side.placement.x, v.y + side.placement.y);
  w.triangles = mesh.triangles;
  w.joint.resize(w.triangles.size(), true);
  w.cut.assign(w.position.size(), 0.0);
  if (split.hasMask) {
    for (std::size_t f = 0; f < w.triangles.size(); ++f) w.joint[f] = split.triangleRegion[f] == Region::Joint;
    w.cut = split.marginCoordinate;
  }
  return w;
}

// Compacts the triangles selected by `keep` into a TriMesh2; `toLocal` maps mesh vertices to the
// submesh's (-1 = unused), `toGlobal` the reverse.
TriMesh2 submesh(const WorkMesh& w, bool wantJoint, std::vector<int>& toLocal, std::vector<int>& toGlobal) {
  toLocal.assign(w.position.size(), -1);
  toGlobal.clear();
  std::vector<std::array<int, 3>> kept;
  for (std::size_t f = 0; f < w.triangles.size(); ++f) {
    if (w.joint[f] != wantJoint) continue;
    std::array<int, 3> t = w.triangles[f];
    for (int& v : t) {
      if (toLocal[static_cast<std::size_t>(v)] < 0) {
        toLocal[static_cast<std::size_t>(v)] = static_cast<int>(toGlobal.size());
        toGlobal.push_back(v);
      }
      v = toLocal[static_cast<std::size_t>(v)];
    }
    kept.push_back(t);
  }
  TriMesh2 m;
  m.vertices.resize(static_cast<Eigen::Index>(toGlobal.size()), 2);
  for (std::size_t i = 0; i < toGlobal.size(); ++i) {
    const Complex p = w.position[static_cast<std::size_t>(toGlobal[i])];
    m.vertices(static_cast<Eigen::Index>(i), 0) = p.real();
    m.vertices(static_cast<Eigen::Index>(i), 1) = p.imag();
  }
  m.triangles.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t f = 0; f < kept.size(); ++f) {
    for (int k = 0; k < 3; ++k) m.triangles(static_cast<Eigen::Index>(f), k) = kept[f][static_cast<std::size_t>(k)];
  }
  return m;
}

// Finds the joint outline of `w` (the joint must be a topological disk). Fills loop and param.
Status findJointLoop(WorkMesh& w, const std::string& label) {
  std::vector<int> toLocal, toGlobal;
  const TriMesh2 joint = submesh(w, true, toLocal, toGlobal);
  if (joint.triangleCount() == 0) return Error{label, "joint", "the joint region is empty"};
  auto disk = checkDiskMesh(joint, label);
  if (!disk) {
    return Error{
        label, "joint",
        "the joint region is not one piece without holes (" + disk.error().what + "); paint it as one solid region"};
  }
  if (*disk < 0) return Error{label, "joint", "the joint mesh is inverted"};
  w.loop.clear();
  for (int v : boundaryLoop(joint.triangles, joint.vertexCount()))
    w.loop.push_back(toGlobal[static_cast<std::size_t>(v)]);
  if (w.loop.size() < 3) return Error{label, "joint", "the joint outline has fewer than 3 points"};
  std::vector<double> length(w.loop.size() + 1, 0.0);
  for (std::size_t i = 0; i < w.loop.size(); ++i) {
    length[i + 1] = length[i] + std::abs(w.position[static_cast<std::size_t>(w.loop[(i + 1) % w.loop.size()])] -
                                         w.position[static_cast<std::size_t>(w.loop[i])]);
  }
  w.perimeter = length.back();
  if (!(w.perimeter > 0)) return Error{label, "joint", "the joint outline has no length"};
  w.param.resize(w.loop.size());
  for (std::size_t i = 0; i < w.loop.size(); ++i) w.param[i] = length[i] / w.perimeter;
  return Done{};
}

double wrap01(double u) {
  u -= std::floor(u);
  return u >= 1.0 ? 0.0 : u;
}

// Loop edge containing parameter u, and the fraction along it.
std::pair<std::size_t, double> locate(const WorkMesh& w, double u) {
  u = wrap01(u);
  const auto it = std::upper_bound(w.param.begin(), w.param.end(), u);
  const std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - w.param.begin() - 1));
  const double u0 = w.param[k];
  const double u1 = k + 1 < w.param.size() ? w.param[k + 1] : 1.0;
  return {k, u1 > u0 ? std::clamp((u - u0) / (u1 - u0), 0.0, 1.0) : 0.0};
}

Complex pointAt(const WorkMesh& w, double u) {
  const auto [k, s] = locate(w, u);
  const Complex a = w.position[static_cast<std::size_t>(w.loop[k])];
  const Complex b = w.position[static_cast<std::size_t>(w.loop[(k + 1) % w.loop.size()])];
  return a + s * (b - a);
}

// Parameter of the loop point nearest to p, and its distance.
std::pair<double, double> project(const WorkMesh& w, Complex p) {
  double best = std::numeric_limits<double>::infinity(), bestU = 0;
  for (std::size_t k = 0; k < w.loop.size(); ++k) {
    const Complex a = w.position[static_cast<std::size_t>(w.loop[k])];
    const Complex b = w.position[static_cast<std::size_t>(w.loop[(k + 1) % w.loop.size()])];
    const double len2 = std::norm(b - a);
    const double s = len2 > 0 ? std::clamp(((p - a) * std::conj(b - a)).real() / len2, 0.0, 1.0) : 0.0;
    const double d = std::abs(a + s * (b - a) - p);
    if (d < best) {
      best = d;
      const double u1 = k + 1 < w.param.size() ? w.param[k + 1] : 1.0;
      bestU = w.param[k] + s * (u1 - w.param[k]);
    }
  }
  return {wrap01(bestU), best};
}

// [SECTION] Correspondence ----------------------------------------------------------------------

// A monotone map of the circle [0, 1) onto itself, piecewise linear between knots (u_k, w_k):
// u_k increasing in [0, 1), w_k increasing with w_last < w_0 + 1. One knot is a pure shift.
struct CyclicMap {
  std::vector<double> u, w;

  [[nodiscard]] double apply(double x) const { return evaluate(u, w, x); }
  [[nodiscard]] double invert(double y) const {
    // Swap roles: knots (w_k mod 1) sorted, mapped to u_k.
    std::vector<std::pair<double, double>> k;
    for (std::size_t i = 0; i < u.size(); ++i) k.emplace_back(wrap01(w[i]), u[i]);
    std::sort(k.begin(), k.end());
    std::vector<double> a, b;
    for (const auto& [x, y0] : k) a.push_back(x), b.push_back(y0);
    for (std::size_t i = 1; i < b.size(); ++i) {
      while (b[i] < b[i - 1]) b[i] += 1.0;
    }
    return evaluate(a, b, y);
  }

 private:
  static double evaluate(const std::vector<double>& a, const std::vector<double>& b, double x) {
    x = wrap01(x);
    const std::size_t n = a.size();
    if (n == 1) return wrap01(x - a[0] + b[0]);
    // Segment [a_i, a_{i+1}) cyclically.
    std::size_t i = n - 1;
    for (std::size_t j = 0; j + 1 < n; ++j) {
      if (x >= a[j] && x < a[j + 1]) i = j;
    }
    const double a0 = a[i], b0 = b[i];
    double a1 = i + 1 < n ? a[i + 1] : a[0] + 1.0;
    double b1 = i + 1 < n ? b[i + 1] : b[0] + 1.0;
    double xx = x;
    if (i == n - 1 && xx < a0) xx += 1.0;
    if (a1 <= a0) a1 = a0 + 1e-12;
    if (b1 < b0) b1 = b0;
    return wrap01(b0 + (xx - a0) / (a1 - a0) * (b1 - b0));
  }
};

// Best cyclic shift between the outlines, shapes centred and scaled to unit RMS radius.
double bestShift(const WorkMesh& s, const WorkMesh& t, int samples) {
  std::vector<Complex> a(static_cast<std::size_t>(samples)), b(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) {
    a[static_cast<std::size_t>(i)] = pointAt(s, (i + 0.5) / samples);
    b[static_cast<std::size_t>(i)] = pointAt(t, (i + 0.5) / samples);
  }
  for (auto* v : {&a, &b}) {
    Complex mean;
    for (Complex z : *v) mean += z;
    mean /= static_cast<double>(samples);
    double rms = 0;
    for (Complex& z : *v) rms += std::norm(z -= mean);
    rms = std::sqrt(rms / samples);
    if (rms > 0) {
      for (Complex& z : *v) z /= rms;
    }
  }
  int best = 0;
  double bestCost = std::numeric_limits<double>::infinity();
  for (int j = 0; j < samples; ++j) {
    double cost = 0;
    for (int i = 0; i < samples && cost < bestCost; ++i) {
      cost += std::norm(a[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>((i + j) % samples)]);
    }
    if (cost < bestCost) {
      bestCost = cost;
      best = j;
    }
  }
  return static_cast<double>(best) / samples;
}

// The outline correspondence: automatic shift, or the artist's pins (knots) when they are usable.
CyclicMap correspondence(const WorkMesh& s, const WorkMesh& t, const std::vector<TransitionPin>& pins,
                         const TransitionSide& source, const TransitionSide& target, int samples,
                         std::vector<Warning>& warnings) {
  CyclicMap map;
  std::vector<std::pair<double, double>> knots;
  for (const TransitionPin& pin : pins) {
    const auto [u, du] = project(s, Complex(pin.source.x + source.placement.x, pin.source.y + source.placement.y));
    const auto [w, dw] = project(t, Complex(pin.target.x + target.placement.x, pin.target.y + target.placement.y));
    if (du > 0.05 * s.perimeter || dw > 0.05 * t.perimeter) {
      warnings.push_back({source.label, "pins",
                          "a pin lies far from the joint outline (" +
                              std::to_string(static_cast<int>(std::max(du, dw))) +
                              " px); it is snapped to the nearest outline point"});
    }
    knots.emplace_back(u, w);
  }
  std::sort(knots.begin(), knots.end());
  bool usable = !knots.empty();
  for (std::size_t i = 1; i < knots.size() && usable; ++i) usable = knots[i].first - knots[i - 1].first > 1e-6;
  if (usable) {
    // The targets must go round once in the same order.
    double turn = 0;
    for (std::size_t i = 0; i < knots.size(); ++i) {
      const double gap = wrap01(knots[(i + 1) % knots.size()].second - knots[i].second);
      turn += knots.size() == 1 ? 1.0 : gap;
      if (knots.size() > 1 && gap < 1e-6) usable = false;
    }
    if (std::abs(turn - 1.0) > 1e-6) usable = false;
    if (!usable) {
      warnings.push_back({source.label, "pins",
                          "the pins cross each other (their order differs between the two drawings); they are "
                          "ignored and the automatic correspondence is used"});
    }
  }
  if (usable) {
    for (const auto& [u, w] : knots) {
      map.u.push_back(u);
      map.w.push_back(map.w.empty() ? w : map.w.back() + wrap01(w - wrap01(map.w.back())));
    }
    return map;
  }
  map.u = {0.0};
  map.w = {bestShift(s, t, samples)};
  return map;
}

// [SECTION] Refinement --------------------------------------------------------------------------

// Inserts points on loop edges of `w`: `points[k]` holds the fractions along loop edge k (from
// loop[k] to loop[k+1]) and receives the new vertex index of each. The triangles on both sides of
// the edge are split into fans, keeping their region.
void splitLoopEdges(WorkMesh& w, std::map<std::size_t, std::vector<std::pair<double, int*>>>& points) {
  std::map<std::pair<int, int>, std::vector<int>> edgeTriangles;
  for (std::size_t f = 0; f < w.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      edgeTriangles[{w.triangles[f][static_cast<std::size_t>(k)],
                     w.triangles[f][static_cast<std::size_t>((k + 1) % 3)]}]
          .push_back(static_cast<int>(f));
    }
  }
  for (auto& [edge, list] : points) {
    const int a = w.loop[edge], b = w.loop[(edge + 1) % w.loop.size()];
    std::sort(list.begin(), list.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    // Keep the new points strictly inside the edge and apart (no zero-area fan triangle).
    const double step = 1e-4;
    for (std::size_t i = 0; i < list.size(); ++i) {
      list[i].first = std::clamp(list[i].first, step * static_cast<double>(i + 1),
                                 1.0 - step * static_cast<double>(list.size() - i));
      if (i > 0) list[i].first = std::max(list[i].first, list[i - 1].first + step);
    }
    std::vector<int> chain = {a};
    for (auto& [s, index] : list) {
      const Complex pa = w.position[static_cast<std::size_t>(a)], pb = w.position[static_cast<std::size_t>(b)];
      *index = static_cast<int>(w.position.size());
      w.position.push_back(pa + s * (pb - pa));
      w.cut.push_back(0.0);
      chain.push_back(*index);
    }
    chain.push_back(b);
    // Triangle with directed edge a->b (the joint side), and the one with b->a (a margin, if any).
    for (bool forward : {true, false}) {
      const auto found = edgeTriangles.find(forward ? std::pair{a, b} : std::pair{b, a});
      if (found == edgeTriangles.end()) continue;
      for (int f : found->second) {
        const std::array<int, 3> t = w.triangles[static_cast<std::size_t>(f)];
        int apex = -1;
        for (int v : t) {
          if (v != a && v != b) apex = v;
        }
        const bool joint = w.joint[static_cast<std::size_t>(f)];
        std::vector<int> path = chain;
        if (!forward) std::reverse(path.begin(), path.end());
        for (std::size_t i = 0; i + 1 < path.size(); ++i) {
          const std::array<int, 3> piece = {path[i], path[i + 1], apex};
          if (i == 0) {
            w.triangles[static_cast<std::size_t>(f)] = piece;
          } else {
            w.triangles.push_back(piece);
            w.joint.push_back(joint);
          }
        }
      }
    }
  }
}

// One matched outline point: its vertex in the source mesh and in the target mesh.
struct Match {
  double u = 0;  // source parameter
  int source = -1, target = -1;
};

// Makes the two joint outlines share their vertices one to one under `map`.
std::vector<Match> matchOutlines(WorkMesh& s, WorkMesh& t, const CyclicMap& map, double snapPx) {
  struct Event {
    double u;
    int source, target;
  };
  std::vector<Event> events;
  for (std::size_t i = 0; i < s.loop.size(); ++i) events.push_back({s.param[i], s.loop[i], -1});
  for (std::size_t j = 0; j < t.loop.size(); ++j) events.push_back({map.invert(t.param[j]), -1, t.loop[j]});
  std::sort(events.begin(), events.end(), [](const Event& x, const Event& y) { return x.u < y.u; });
  // Merge a source and a target event closer than snapPx (on both outlines) into one.
  std::vector<Match> matches;
  for (std::size_t i = 0; i < events.size(); ++i) {
    Match m{events[i].u, events[i].source, events[i].target};
    if (i + 1 < events.size()) {
      const Event& next = events[i + 1];
      const bool complementary = (m.source < 0) != (next.source < 0);
      const double du = (next.u - m.u) * s.perimeter;
      const double dw = wrap01(map.apply(next.u) - map.apply(m.u)) * t.perimeter;
      if (complementary && du < snapPx && dw < snapPx) {
        if (m.source < 0) {
          m.source = next.source;
          m.u = next.u;
        }
        if (m.target < 0) m.target = next.target;
        ++i;
      }
    }
    matches.push_back(m);
  }
  // Insert the missing points.
  std::map<std::size_t, std::vector<std::pair<double, int*>>> sourcePoints, targetPoints;
  for (Match& m : matches) {
    if (m.source < 0) {
      const auto [k, f] = locate(s, m.u);
      sourcePoints[k].emplace_back(f, &m.source);
    }
    if (m.target < 0) {
      const auto [k, f] = locate(t, map.apply(m.u));
      targetPoints[k].emplace_back(f, &m.target);
    }
  }
  splitLoopEdges(s, sourcePoints);
  splitLoopEdges(t, targetPoints);
  return matches;
}

// [SECTION] Laplacians --------------------------------------------------------------------------

// Cotangent Laplacian entries (i, j, w) with L = sum over edges w (e_i - e_j)(e_i - e_j)^T.
std::vector<Eigen::Triplet<double>> cotanLaplacian(const std::vector<Complex>& p,
                                                   const std::vector<std::array<int, 3>>& triangles) {
  std::vector<Eigen::Triplet<double>> out;
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const int i = t[static_cast<std::size_t>(k)], j = t[static_cast<std::size_t>((k + 1) % 3)],
                o = t[static_cast<std::size_t>((k + 2) % 3)];
      const Complex a = p[static_cast<std::size_t>(i)] - p[static_cast<std::size_t>(o)];
      const Complex b = p[static_cast<std::size_t>(j)] - p[static_cast<std::size_t>(o)];
      const double cross = std::abs(a.real() * b.imag() - a.imag() * b.real());
      // Clamped at a small positive value: obtuse slivers would otherwise make the weights of a
      // refined outline fan negative, and the Dirichlet solves lose their maximum principle.
      const double w = 0.5 * std::max((a * std::conj(b)).real() / std::max(cross, 1e-12), 1e-3);
      out.emplace_back(i, i, w);
      out.emplace_back(j, j, w);
      out.emplace_back(i, j, -w);
      out.emplace_back(j, i, -w);
    }
  }
  return out;
}

// Harmonic extension: values fixed where `fixed` is set, Laplace elsewhere (cotangent weights).
std::vector<Complex> harmonicFill(const std::vector<Complex>& rest, const std::vector<std::array<int, 3>>& triangles,
                                  std::vector<Complex> values, const std::vector<bool>& fixed) {
  const int n = static_cast<int>(rest.size());
  std::vector<int> rank(static_cast<std::size_t>(n), -1);
  int free = 0;
  for (int v = 0; v < n; ++v) {
    if (!fixed[static_cast<std::size_t>(v)]) rank[static_cast<std::size_t>(v)] = free++;
  }
  if (free == 0) return values;
  std::vector<Eigen::Triplet<double>> ff;
  Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(free);
  for (const auto& e : cotanLaplacian(rest, triangles)) {
    const int r = rank[static_cast<std::size_t>(e.row())], c = rank[static_cast<std::size_t>(e.col())];
    if (r < 0) continue;
    if (c >= 0) {
      ff.emplace_back(r, c, e.value());
    } else {
      rhs[r] -= e.value() * values[static_cast<std::size_t>(e.col())];
    }
  }
  Eigen::SparseMatrix<double> m(free, free);
  m.setFromTriplets(ff.begin(), ff.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(m);
  if (solver.info() != Eigen::Success) return values;
  const Eigen::VectorXd re = solver.solve(rhs.real().eval()), im = solver.solve(rhs.imag().eval());
  for (int v = 0; v < n; ++v) {
    const int r = rank[static_cast<std::size_t>(v)];
    if (r >= 0) values[static_cast<std::size_t>(v)] = Complex(re[r], im[r]);
  }
  return values;
}

// The margin layer of `w` (its non-joint triangles); glue[v] = morph vertex or -1.
MarginLayer marginLayer(const WorkMesh& w, const TransitionSide& side, const std::vector<int>& morphVertexOf) {
  MarginLayer layer;
  std::vector<int> toLocal, toGlobal;
  const TriMesh2 margin = submesh(w, false, toLocal, toGlobal);
  const int n = margin.vertexCount();
  layer.rest = margin.vertices;
  layer.uv = margin.vertices;
  layer.uv.col(0).array() -= side.placement.x;
  layer.uv.col(1).array() -= side.placement.y;
  layer.triangles = margin.triangles;
  layer.cut.resize(n);
  layer.glue.resize(n);
  std::vector<int> rank(static_cast<std::size_t>(n));
  int free = 0, glued = 0;
  for (int v = 0; v < n; ++v) {
    const int g = toGlobal[static_cast<std::size_t>(v)];
    layer.cut[v] = std::clamp(w.cut[static_cast<std::size_t>(g)], 0.0, 1.0);
    layer.glue[v] = morphVertexOf[static_cast<std::size_t>(g)];
    rank[static_cast<std::size_t>(v)] = layer.glue[v] >= 0 ? glued++ : free++;
    if (layer.glue[v] >= 0) layer.cut[v] = 0.0;
  }
  std::vector<Complex> rest(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) rest[static_cast<std::size_t>(v)] = Complex(layer.rest(v, 0), layer.rest(v, 1));
  std::vector<std::array<int, 3>> tris(static_cast<std::size_t>(margin.triangleCount()));
  for (int f = 0; f < margin.triangleCount(); ++f) {
    tris[static_cast<std::size_t>(f)] = {margin.triangles(f, 0), margin.triangles(f, 1), margin.triangles(f, 2)};
  }
  std::vector<double> diagonal(static_cast<std::size_t>(free), 0.0);
  for (const auto& e : cotanLaplacian(rest, tris)) {
    const bool rowFree = layer.glue[e.row()] < 0, colFree = layer.glue[e.col()] < 0;
    if (!rowFree) continue;
    const int r = rank[static_cast<std::size_t>(e.row())], c = rank[static_cast<std::size_t>(e.col())];
    if (colFree) {
      if (r >= c) layer.freeLaplacian.push_back({r, c, e.value()});
      if (r == c) diagonal[static_cast<std::size_t>(r)] += e.value();
    } else {
      layer.coupling.push_back({r, c, e.value()});
    }
  }
  // Regularisation: pieces that touch no seam decay to the similarity instead of being singular.
  double mean = 0;
  for (double d : diagonal) mean += d;
  mean = free > 0 ? mean / free : 0.0;
  for (int r = 0; r < free; ++r) layer.freeLaplacian.push_back({r, r, 1e-6 * std::max(mean, 1e-9)});
  return layer;
}

// [SECTION] Statistics --------------------------------------------------------------------------

// Largest distance from the morph outline between two glued vertices to the margin edge joining
// them (0 when the margin edge is a morph edge, as the refinement makes it).
double seamGap(const MarginLayer& layer, const Eigen::MatrixX2d& marginPositions, const Eigen::MatrixX2d& morph,
               const std::vector<int>& loop, const std::vector<int>& loopIndex) {
  double gap = 0;
  const auto n = static_cast<int>(loop.size());
  for (Eigen::Index f = 0; f < layer.triangles.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = layer.triangles(f, k), b = layer.triangles(f, (k + 1) % 3);
      const int ga = layer.glue[a], gb = layer.glue[b];
      if (ga < 0 || gb < 0) continue;
      const int ia = loopIndex[static_cast<std::size_t>(ga)], ib = loopIndex[static_cast<std::size_t>(gb)];
      if (ia < 0 || ib < 0) continue;
      const int forward = ((ib - ia) % n + n) % n;
      const int steps = std::min(forward, n - forward);
      if (steps <= 1) continue;
      const int dir = forward <= n - forward ? 1 : -1;
      const Complex pa(marginPositions(a, 0), marginPositions(a, 1)), pb(marginPositions(b, 0), marginPositions(b, 1));
      for (int s = 1; s < steps; ++s) {
        const int v = loop[static_cast<std::size_t>(((ia + dir * s) % n + n) % n)];
        const Complex p(morph(v, 0), morph(v, 1));
        const double len2 = std::norm(pb - pa);
        const double u = len2 > 0 ? std::clamp(((p - pa) * std::conj(pb - pa)).real() / len2, 0.0, 1.0) : 0.0;
        gap = std::max(gap, std::abs(pa + u * (pb - pa) - p));
      }
    }
  }
  return gap;
}

TriMesh2 layerMesh(const MarginLayer& layer) { return TriMesh2{layer.rest, layer.triangles}; }

void measure(TransitionBuild& build, const TriMesh2& domain, const std::vector<int>& loop,
             const TransitionBuildParams& params) {
  TransitionReport& r = build.report;
  TransitionEvaluator evaluator(build.data);
  TransitionFrame frame = evaluator.makeFrame();
  std::vector<int> loopIndex(static_cast<std::size_t>(domain.vertexCount()), -1);
  for (std::size_t i = 0; i < loop.size(); ++i) loopIndex[static_cast<std::size_t>(loop[i])] = static_cast<int>(i);
  const int steps = std::max(1, params.statisticsSteps);
  const TriMesh2 margins[2] = {layerMesh(build.data.sourceMargin), layerMesh(build.data.targetMargin)};
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    evaluator.evaluate(t, frame);
    const DistortionStats morph = triangleDistortion(domain, evaluator.morphPositions());
    if (i == 0 || i == steps) r.meshEnvelope.merge(morph);
    r.sampled.merge(morph);
    int flipped = morph.flipped;
    for (int layer = 0; layer < 2; ++layer) {
      if (margins[layer].triangleCount() == 0) continue;
      flipped += triangleDistortion(margins[layer], evaluator.marginPositions(layer)).flipped;
      r.seamGapPx =
          std::max(r.seamGapPx, seamGap(layer == 0 ? build.data.sourceMargin : build.data.targetMargin,
                                        evaluator.marginPositions(layer), evaluator.morphPositions(), loop, loopIndex));
    }
    r.flippedTriangles = std::max(r.flippedTriangles, flipped);
    if (flipped > 0) ++r.flippedFrames;
  }
  const DistortionStats& e = r.meshEnvelope;
  const DistortionStats& s = r.sampled;
  r.envelopeExcess = std::max({0.0, s.maxK - e.maxK, e.maxSigma1 > 0 ? s.maxSigma1 / e.maxSigma1 - 1.0 : 0.0,
                               s.minSigma2 > 0 ? e.minSigma2 / s.minSigma2 - 1.0 : 0.0});
  r.seamGap1024Px = params.characterHeightPx > 0 ? r.seamGapPx * 1024.0 / params.characterHeightPx : r.seamGapPx;
}

void fillDrawings(TransitionData& d, const TransitionSide& source, const TransitionSide& target) {
  d.sourcePlacement = source.placement;
  d.targetPlacement = target.placement;
  d.sourceWidth = source.width;
  d.sourceHeight = source.height;
  d.targetWidth = target.width;
  d.targetHeight = target.height;
}

}  // namespace

TransitionBuild buildTransition(const TransitionSide& source, const TransitionSide& target,
                                const std::vector<TransitionPin>& pins, const TransitionBuildParams& params) {
  const auto start = std::chrono::steady_clock::now();
  TransitionBuild build;
  TransitionData& d = build.data;
  TransitionReport& r = build.report;
  fillDrawings(d, source, target);
  auto finish = [&](TransitionKind kind, std::string reason) -> const TransitionBuild& {
    d.kind = kind;
    d.reason = std::move(reason);
    r.kind = kind;
    r.reason = d.reason;
    r.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return build;
  };
  if (!source.mesh && !target.mesh) return finish(TransitionKind::Hidden, "");
  if (!target.mesh) return finish(TransitionKind::FadeOut, "");
  if (!source.mesh) return finish(TransitionKind::FadeIn, "");
  auto fallback = [&](const Error& why) { return finish(TransitionKind::CrossFade, why.message()); };

  WorkMesh s = workMesh(source), t = workMesh(target);
  if (Status found = findJointLoop(s, source.label); !found) return fallback(found.error());
  if (Status found = findJointLoop(t, target.label); !found) return fallback(found.error());
  const CyclicMap map = correspondence(s, t, pins, source, target, params.alignmentSamples, r.warnings);
  const std::vector<Match> matches = matchOutlines(s, t, map, params.snapPx);

  // The morph domain: the refined source joint. Keyframe 1: outline on the target's outline,
  // interior by the harmonic extension (cotangent weights) of the outline correspondence.
  std::vector<int> toLocal, toGlobal;
  TriMesh2 domain = submesh(s, true, toLocal, toGlobal);
  const int nv = domain.vertexCount();
  std::vector<std::array<int, 3>> localTriangles(static_cast<std::size_t>(domain.triangleCount()));
  for (int f = 0; f < domain.triangleCount(); ++f) {
    localTriangles[static_cast<std::size_t>(f)] = {domain.triangles(f, 0), domain.triangles(f, 1),
                                                   domain.triangles(f, 2)};
  }
  std::vector<Complex> rest(static_cast<std::size_t>(nv)), target1(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v)
    rest[static_cast<std::size_t>(v)] = Complex(domain.vertices(v, 0), domain.vertices(v, 1));
  std::vector<bool> onOutline(static_cast<std::size_t>(nv), false);
  std::vector<int> morphOfTarget(t.position.size(), -1);
  std::vector<int> loop;
  for (const Match& m : matches) {
    const int v = toLocal[static_cast<std::size_t>(m.source)];
    if (v < 0) return fallback(Error{source.label, "joint", "an outline point is not on the joint mesh"});
    target1[static_cast<std::size_t>(v)] = t.position[static_cast<std::size_t>(m.target)];
    onOutline[static_cast<std::size_t>(v)] = true;
    morphOfTarget[static_cast<std::size_t>(m.target)] = v;
    loop.push_back(v);
  }
  target1 = harmonicFill(rest, localTriangles, target1, onOutline);
  Eigen::MatrixX2d y1 = fromComplex(Eigen::Map<const Eigen::VectorXcd>(target1.data(), nv));
  const std::string fileTarget = target.label + " (joint toward " + source.label + ")";
  const std::string fileSource = source.label;
  if (triangleDistortion(domain, y1).flipped > 0) {
    // The discrete harmonic extension folds (a strongly concave target): take the interior from the
    // certified harmonic fit instead, which is locally injective, and keep the exact outline.
    auto fit = fitKeyframe(domain, y1, params.bdh, fileTarget);
    if (!fit) return fallback(fit.error());
    Eigen::VectorXcd fitted = evaluateHarmonicMap(fit->cAtVertices, fit->keyframe.map);
    if (fit->mirrored) fitted = fitted.conjugate();
    for (int v = 0; v < nv; ++v) {
      if (!onOutline[static_cast<std::size_t>(v)]) {
        y1(v, 0) = fitted[v].real();
        y1(v, 1) = fitted[v].imag();
      }
    }
    if (triangleDistortion(domain, y1).flipped > 0) {
      return fallback(Error{fileTarget, "joint", "no fold-free map onto the target joint was found"});
    }
  }
  auto bdh = buildBdhTransition(domain, domain.vertices, y1, params.bdh, fileSource, fileTarget);
  if (!bdh) return fallback(bdh.error());
  r.certified = true;
  r.residual = bdh->report.keyframes[1].residual;
  r.envelope = bdh->report.keyframes[0].certificate.boundary;
  r.envelope.merge(bdh->report.keyframes[1].certificate.boundary);

  d.morphTriangles = domain.triangles;
  d.morphUvSource = domain.vertices;
  d.morphUvSource.col(0).array() -= source.placement.x;
  d.morphUvSource.col(1).array() -= source.placement.y;
  d.morphUvTarget = y1;
  d.morphUvTarget.col(0).array() -= target.placement.x;
  d.morphUvTarget.col(1).array() -= target.placement.y;
  d.bdh = std::move(bdh->transition);
  std::vector<int> morphOfSource(s.position.size(), -1);
  for (std::size_t g = 0; g < toLocal.size(); ++g) morphOfSource[g] = toLocal[g];
  d.sourceMargin = marginLayer(s, source, morphOfSource);
  d.targetMargin = marginLayer(t, target, morphOfTarget);
  r.morphVertices = nv;
  r.morphTriangles = domain.triangleCount();
  r.marginVertices = d.sourceMargin.vertexCount() + d.targetMargin.vertexCount();
  finish(TransitionKind::Morph, "");
  measure(build, domain, loop, params);
  return build;
}

}  // namespace standee::authoring
