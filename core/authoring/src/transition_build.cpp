#include "standee/authoring/transition_build.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <queue>
#include <set>
#include <tuple>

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

double cross(Complex a, Complex b) { return a.real() * b.imag() - a.imag() * b.real(); }

// Ear-clipping triangulation of a simple polygon given CCW (positive area); appends triangles of
// vertex indices. Returns false if the polygon is not simple enough to clip.
bool earClip(const std::vector<Complex>& position, std::vector<int> polygon, std::vector<std::array<int, 3>>& out) {
  auto at = [&](int v) { return position[static_cast<std::size_t>(v)]; };
  while (polygon.size() > 3) {
    const std::size_t n = polygon.size();
    bool clipped = false;
    for (std::size_t i = 0; i < n && !clipped; ++i) {
      const int a = polygon[(i + n - 1) % n], b = polygon[i], c = polygon[(i + 1) % n];
      const Complex pa = at(a), pb = at(b), pc = at(c);
      if (cross(pb - pa, pc - pa) <= 1e-12) continue;  // reflex or flat
      bool empty = true;
      for (std::size_t j = 0; j < n && empty; ++j) {
        const int v = polygon[j];
        if (v == a || v == b || v == c) continue;
        const Complex p = at(v);
        empty = !(cross(pb - pa, p - pa) >= 0 && cross(pc - pb, p - pb) >= 0 && cross(pa - pc, p - pc) >= 0);
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) return false;
  }
  if (polygon.size() == 3) out.push_back({polygon[0], polygon[1], polygon[2]});
  return true;
}

// Boundary loops of the triangles selected by `keep` (interior on the left); false if a vertex
// has two outgoing boundary edges (regions touching at a point).
bool boundaryLoops(const WorkMesh& w, const std::vector<bool>& keep, std::vector<std::vector<int>>& loops) {
  std::map<std::pair<int, int>, int> directed;
  for (std::size_t f = 0; f < w.triangles.size(); ++f) {
    if (!keep[f]) continue;
    for (int k = 0; k < 3; ++k) {
      ++directed[{w.triangles[f][static_cast<std::size_t>(k)], w.triangles[f][static_cast<std::size_t>((k + 1) % 3)]}];
    }
  }
  std::map<int, int> next;
  for (const auto& [edge, count] : directed) {
    if (directed.count({edge.second, edge.first})) continue;
    if (next.count(edge.first)) return false;
    next[edge.first] = edge.second;
  }
  std::set<int> seen;
  for (const auto& [start, unused] : next) {
    if (seen.count(start)) continue;
    std::vector<int> loop;
    for (int v = start; !seen.count(v);) {
      seen.insert(v);
      loop.push_back(v);
      const auto it = next.find(v);
      if (it == next.end()) return false;
      v = it->second;
    }
    loops.push_back(std::move(loop));
  }
  return true;
}

double loopArea(const WorkMesh& w, const std::vector<int>& loop) {
  double a = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    a += cross(w.position[static_cast<std::size_t>(loop[i])],
               w.position[static_cast<std::size_t>(loop[(i + 1) % loop.size()])]);
  }
  return 0.5 * a;
}

// Makes the joint region a disk, which the BDH engine needs. Two kinds of holes:
//  * holes of the whole drawing (transparent, as where another part covers it) are filled with
//    joint triangles; they are drawn with the morph but sample transparent texels, so the picture
//    is unchanged;
//  * margin islands enclosed by the joint (seen in this view, hidden in the other, with no outside
//    edge to slide toward) become joint: they morph and cross-dissolve with it.
void fillJointHoles(WorkMesh& w) {
  for (int round = 0; round < 4; ++round) {
    std::vector<std::vector<int>> loops;
    if (!boundaryLoops(w, w.joint, loops) || loops.size() < 2) return;
    std::map<std::pair<int, int>, int> triangleOf;  // directed edge -> triangle
    for (std::size_t f = 0; f < w.triangles.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        triangleOf[{w.triangles[f][static_cast<std::size_t>(k)],
                    w.triangles[f][static_cast<std::size_t>((k + 1) % 3)]}] = static_cast<int>(f);
      }
    }
    std::size_t outer = 0;
    for (std::size_t i = 1; i < loops.size(); ++i) {
      if (loopArea(w, loops[i]) > loopArea(w, loops[outer])) outer = i;
    }
    bool changed = false;
    for (std::size_t i = 0; i < loops.size(); ++i) {
      const std::vector<int>& loop = loops[i];
      if (i == outer || loopArea(w, loop) >= 0) continue;  // holes run clockwise
      std::vector<int> seeds;
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const auto it = triangleOf.find({loop[(k + 1) % loop.size()], loop[k]});
        if (it != triangleOf.end()) seeds.push_back(it->second);
      }
      if (seeds.empty()) {
        std::vector<int> polygon(loop.rbegin(), loop.rend());
        std::vector<std::array<int, 3>> pieces;
        if (!earClip(w.position, polygon, pieces)) continue;
        for (const auto& t : pieces) {
          w.triangles.push_back(t);
          w.joint.push_back(true);
        }
        changed = true;
        continue;
      }
      // Flood the enclosed margin triangles.
      while (!seeds.empty()) {
        const int f = seeds.back();
        seeds.pop_back();
        if (w.joint[static_cast<std::size_t>(f)]) continue;
        w.joint[static_cast<std::size_t>(f)] = true;
        changed = true;
        const auto& t = w.triangles[static_cast<std::size_t>(f)];
        for (int k = 0; k < 3; ++k) {
          const auto it = triangleOf.find({t[static_cast<std::size_t>((k + 1) % 3)], t[static_cast<std::size_t>(k)]});
          if (it != triangleOf.end() && !w.joint[static_cast<std::size_t>(it->second)]) seeds.push_back(it->second);
        }
      }
    }
    if (!changed) return;
  }
}

// Finds the joint outline of `w` (the joint must be a topological disk once the drawing's holes
// are filled). Fills loop and param.
Status findJointLoop(WorkMesh& w, const std::string& label) {
  fillJointHoles(w);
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
  // Directed edge -> its triangle, kept current as triangles are split (a triangle can lie on
  // two loop edges, at a corner).
  std::map<std::pair<int, int>, int> triangleOf;
  auto index = [&](int f, bool add) {
    const auto& t = w.triangles[static_cast<std::size_t>(f)];
    for (int k = 0; k < 3; ++k) {
      const std::pair<int, int> e{t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]};
      if (add) {
        triangleOf[e] = f;
      } else {
        triangleOf.erase(e);
      }
    }
  };
  for (std::size_t f = 0; f < w.triangles.size(); ++f) index(static_cast<int>(f), true);
  for (auto& [edge, list] : points) {
    const int a = w.loop[edge], b = w.loop[(edge + 1) % w.loop.size()];
    std::sort(list.begin(), list.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    // Keep the new points well inside the edge and apart: halfway between where the
    // correspondence puts them and an even spacing (the fan triangles stay fat; the points stay in
    // order, so the correspondence only shifts along the outline).
    const double count = static_cast<double>(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      list[i].first = 0.5 * list[i].first + 0.5 * static_cast<double>(i + 1) / (count + 1.0);
    }
    std::vector<int> chain = {a};
    for (auto& [s, vertex] : list) {
      const Complex pa = w.position[static_cast<std::size_t>(a)], pb = w.position[static_cast<std::size_t>(b)];
      *vertex = static_cast<int>(w.position.size());
      w.position.push_back(pa + s * (pb - pa));
      w.cut.push_back(0.0);
      chain.push_back(*vertex);
    }
    chain.push_back(b);
    // The triangle with directed edge a->b (the joint side), and the one with b->a (a margin, if any).
    for (bool forward : {true, false}) {
      const auto found = triangleOf.find(forward ? std::pair{a, b} : std::pair{b, a});
      if (found == triangleOf.end()) continue;
      const int f = found->second;
      const std::array<int, 3> t = w.triangles[static_cast<std::size_t>(f)];
      int apex = -1;
      for (int v : t) {
        if (v != a && v != b) apex = v;
      }
      const bool joint = w.joint[static_cast<std::size_t>(f)];
      index(f, false);
      std::vector<int> path = chain;
      if (!forward) std::reverse(path.begin(), path.end());
      for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        const std::array<int, 3> piece = {path[i], path[i + 1], apex};
        int g = f;
        if (i == 0) {
          w.triangles[static_cast<std::size_t>(f)] = piece;
        } else {
          g = static_cast<int>(w.triangles.size());
          w.triangles.push_back(piece);
          w.joint.push_back(joint);
        }
        index(g, true);
      }
    }
  }
}

// One matched outline point: its vertex in the source mesh and in the target mesh.
struct Match {
  double u = 0;  // source parameter
  int source = -1, target = -1;
};

// Shortest loop edge at loop position i (the edges before and after it), in pixels.
double localEdge(const WorkMesh& w, std::size_t i) {
  const std::size_t n = w.loop.size();
  auto length = [&](std::size_t k) {
    return std::abs(w.position[static_cast<std::size_t>(w.loop[(k + 1) % n])] -
                    w.position[static_cast<std::size_t>(w.loop[k])]);
  };
  return std::min(length(i), length((i + n - 1) % n));
}

// Makes the two joint outlines share their vertices one to one under `map`. A source vertex and a
// target vertex that are neighbours along the outline and close relative to their edges are
// matched to each other (a local adjustment of the correspondence) instead of each getting a new
// point on the other outline: new points near existing vertices would make slivers that fold.
std::vector<Match> matchOutlines(WorkMesh& s, WorkMesh& t, const CyclicMap& map, double snapFraction) {
  struct Event {
    double u;
    int source, target;
    double reach;  // how far (source arc length, px) this event may snap
  };
  std::vector<Event> events;
  for (std::size_t i = 0; i < s.loop.size(); ++i) events.push_back({s.param[i], s.loop[i], -1, localEdge(s, i)});
  for (std::size_t j = 0; j < t.loop.size(); ++j) {
    events.push_back({map.invert(t.param[j]), -1, t.loop[j], localEdge(t, j)});
  }
  std::sort(events.begin(), events.end(), [](const Event& x, const Event& y) { return x.u < y.u; });
  const std::size_t n = events.size();
  // Candidate pairs: cyclically adjacent complementary events, cheapest first.
  struct Pair {
    double cost;
    std::size_t first;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < n; ++i) {
    const Event& x = events[i];
    const Event& y = events[(i + 1) % n];
    if ((x.source < 0) == (y.source < 0)) continue;
    const double du = wrap01(y.u - x.u) * s.perimeter;
    const double dw = wrap01(map.apply(y.u) - map.apply(x.u)) * t.perimeter;
    const Event& src = x.source >= 0 ? x : y;
    const Event& tgt = x.source >= 0 ? y : x;
    const double cost = std::max(du / std::max(src.reach, 1e-9), dw / std::max(tgt.reach, 1e-9));
    if (cost < snapFraction) pairs.push_back({cost, i});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.cost < b.cost; });
  std::vector<int> partner(n, -1);
  for (const Pair& p : pairs) {
    const std::size_t j = (p.first + 1) % n;
    if (partner[p.first] >= 0 || partner[j] >= 0) continue;
    partner[p.first] = static_cast<int>(j);
    partner[j] = static_cast<int>(p.first);
  }
  std::vector<Match> matches;
  std::vector<bool> used(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (used[i]) continue;
    used[i] = true;
    Match m{events[i].u, events[i].source, events[i].target};
    if (partner[i] >= 0) {
      const Event& other = events[static_cast<std::size_t>(partner[i])];
      used[static_cast<std::size_t>(partner[i])] = true;
      if (m.source < 0) {
        m.source = other.source;
        m.u = other.u;
      }
      if (m.target < 0) m.target = other.target;
    }
    matches.push_back(m);
  }
  std::sort(matches.begin(), matches.end(), [](const Match& a, const Match& b) { return a.u < b.u; });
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

// Harmonic extension: values fixed where `fixed` is set, Laplace elsewhere: cotangent weights
// (close to the continuous harmonic map), or uniform weights (Tutte's embedding, which never folds
// onto a convex outline).
std::vector<Complex> harmonicFill(const std::vector<Complex>& rest, const std::vector<std::array<int, 3>>& triangles,
                                  std::vector<Complex> values, const std::vector<bool>& fixed, bool uniform = false) {
  const int n = static_cast<int>(rest.size());
  std::vector<int> rank(static_cast<std::size_t>(n), -1);
  int free = 0;
  for (int v = 0; v < n; ++v) {
    if (!fixed[static_cast<std::size_t>(v)]) rank[static_cast<std::size_t>(v)] = free++;
  }
  if (free == 0) return values;
  std::vector<Eigen::Triplet<double>> ff;
  Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(free);
  std::vector<Eigen::Triplet<double>> laplacian = cotanLaplacian(rest, triangles);
  if (uniform) {
    for (auto& e : laplacian) e = Eigen::Triplet<double>(e.row(), e.col(), e.row() == e.col() ? 0.5 : -0.5);
  }
  for (const auto& e : laplacian) {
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

// Flips interior edges of folded triangles where both new triangles are positive at rest and at
// t = 1 (an outline "ear" whose corner turns the other way in the target). Returns the flips made.
int flipFolds(TriMesh2& domain, const Eigen::MatrixX2d& y) {
  int flips = 0;
  auto positive = [&](const Eigen::MatrixX2d& p, int a, int b, int c) {
    const double ax = p(b, 0) - p(a, 0), ay = p(b, 1) - p(a, 1), bx = p(c, 0) - p(a, 0), by = p(c, 1) - p(a, 1);
    return ax * by - ay * bx > 0;
  };
  for (int round = 0; round < 8; ++round) {
    std::map<std::pair<int, int>, int> triangleOf;
    for (int f = 0; f < domain.triangleCount(); ++f) {
      for (int k = 0; k < 3; ++k) triangleOf[{domain.triangles(f, k), domain.triangles(f, (k + 1) % 3)}] = f;
    }
    bool changed = false;
    for (int f = 0; f < domain.triangleCount() && !changed; ++f) {
      if (signedTriangleArea(y, domain.triangles, f) > 0) continue;
      for (int k = 0; k < 3 && !changed; ++k) {
        const int a = domain.triangles(f, k), b = domain.triangles(f, (k + 1) % 3),
                  c = domain.triangles(f, (k + 2) % 3);
        const auto it = triangleOf.find({b, a});
        if (it == triangleOf.end()) continue;
        const int g = it->second;
        int d = -1;
        for (int j = 0; j < 3; ++j) {
          if (domain.triangles(g, j) != a && domain.triangles(g, j) != b) d = domain.triangles(g, j);
        }
        if (!positive(domain.vertices, a, d, c) || !positive(domain.vertices, b, c, d) || !positive(y, a, d, c) ||
            !positive(y, b, c, d)) {
          continue;
        }
        domain.triangles.row(f) << a, d, c;
        domain.triangles.row(g) << b, c, d;
        ++flips;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return flips;
}

// Local repair of a few folded triangles (tiny ones where a seam meets the outline, an interior
// vertex a fraction of a pixel from it): the interior vertices of folded triangles move to the
// centroid of their neighbours, a few rounds, keeping the outline fixed.
void untangle(const TriMesh2& domain, Eigen::MatrixX2d& y, const std::vector<bool>& fixed) {
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(domain.vertexCount()));
  for (int f = 0; f < domain.triangleCount(); ++f) {
    for (int k = 0; k < 3; ++k) {
      neighbours[static_cast<std::size_t>(domain.triangles(f, k))].push_back(domain.triangles(f, (k + 1) % 3));
    }
  }
  for (int round = 0; round < 50; ++round) {
    std::vector<int> moving;
    for (int f = 0; f < domain.triangleCount(); ++f) {
      if (signedTriangleArea(domain.vertices, domain.triangles, f) * signedTriangleArea(y, domain.triangles, f) > 0) {
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        if (!fixed[static_cast<std::size_t>(domain.triangles(f, k))]) moving.push_back(domain.triangles(f, k));
      }
    }
    if (moving.empty()) return;
    for (int v : moving) {
      Eigen::RowVector2d mean = Eigen::RowVector2d::Zero();
      for (int u : neighbours[static_cast<std::size_t>(v)]) mean += y.row(u);
      y.row(v) = mean / static_cast<double>(neighbours[static_cast<std::size_t>(v)].size());
    }
  }
}

// The margin layer of `w` (its non-joint triangles); glue[v] = morph vertex or -1. `outline`
// lists the morph outline vertices and `reference` their positions at this layer's keyframe.
MarginLayer marginLayer(const WorkMesh& w, const TransitionSide& side, const std::vector<int>& morphVertexOf,
                        const std::vector<int>& outline, const Eigen::MatrixX2d& reference) {
  MarginLayer layer;
  std::vector<int> toLocal, toGlobal;
  const TriMesh2 margin = submesh(w, false, toLocal, toGlobal);
  int n = margin.vertexCount();
  layer.rest = margin.vertices;
  layer.uv = margin.vertices;
  layer.uv.col(0).array() -= side.placement.x;
  layer.uv.col(1).array() -= side.placement.y;
  layer.triangles = margin.triangles;
  layer.cut.resize(n);
  layer.glue.resize(n);
  layer.anchors = Eigen::MatrixXi::Constant(n, kMarginAnchors, -1);
  layer.anchorWeights = Eigen::MatrixXd::Zero(n, kMarginAnchors);
  for (int v = 0; v < n; ++v) {
    const int g = toGlobal[static_cast<std::size_t>(v)];
    layer.cut[v] = std::clamp(w.cut[static_cast<std::size_t>(g)], 0.0, 1.0);
    layer.glue[v] = morphVertexOf[static_cast<std::size_t>(g)];
    if (layer.glue[v] >= 0) {
      layer.cut[v] = 0.0;
      layer.anchors(v, 0) = layer.glue[v];
      layer.anchorWeights(v, 0) = 1.0;
      continue;
    }
  }
  // A margin triangle whose corners all have m = 0 (an ear between two seam edges) would show in
  // full as soon as its margin starts to appear (or until it has gone): give it a centre vertex
  // with m > 0 so it grows from the seam like the rest of the margin.
  {
    std::vector<std::array<int, 3>> tris(static_cast<std::size_t>(layer.triangles.rows()));
    for (Eigen::Index f = 0; f < layer.triangles.rows(); ++f) {
      tris[static_cast<std::size_t>(f)] = {layer.triangles(f, 0), layer.triangles(f, 1), layer.triangles(f, 2)};
    }
    std::vector<Eigen::RowVector2d> added;
    const std::size_t count = tris.size();
    for (std::size_t f = 0; f < count; ++f) {
      const auto t = tris[f];
      if (layer.cut[t[0]] > 0 || layer.cut[t[1]] > 0 || layer.cut[t[2]] > 0) continue;
      const int c = n + static_cast<int>(added.size());
      added.push_back((layer.rest.row(t[0]) + layer.rest.row(t[1]) + layer.rest.row(t[2])) / 3.0);
      tris[f] = {t[0], t[1], c};
      tris.push_back({t[1], t[2], c});
      tris.push_back({t[2], t[0], c});
    }
    if (!added.empty()) {
      const int total = n + static_cast<int>(added.size());
      layer.rest.conservativeResize(total, 2);
      layer.cut.conservativeResize(total);
      layer.glue.conservativeResize(total);
      layer.anchors.conservativeResize(total, kMarginAnchors);
      layer.anchorWeights.conservativeResize(total, kMarginAnchors);
      for (std::size_t i = 0; i < added.size(); ++i) {
        const auto v = static_cast<Eigen::Index>(n + static_cast<int>(i));
        layer.rest.row(v) = added[i];
        layer.cut[v] = 0.25;
        layer.glue[v] = -1;
        layer.anchors.row(v).setConstant(-1);
        layer.anchorWeights.row(v).setZero();
      }
      layer.uv = layer.rest;
      layer.uv.col(0).array() -= side.placement.x;
      layer.uv.col(1).array() -= side.placement.y;
      layer.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
      for (std::size_t f = 0; f < tris.size(); ++f) {
        for (int k = 0; k < 3; ++k)
          layer.triangles(static_cast<Eigen::Index>(f), k) = tris[f][static_cast<std::size_t>(k)];
      }
      n = total;
    }
  }
  // Anchors of the free vertices: the nearest glued vertices along the margin's own edges (so a
  // vertex follows the part of the seam it hangs from, not one across a gap), K of them by a
  // multi-label Dijkstra; a piece of margin that touches no seam takes the nearest outline
  // vertices in the plane. Weights: inverse squared distance, 1 px² softening.
  std::vector<std::vector<std::pair<int, double>>> edges(static_cast<std::size_t>(n));
  for (Eigen::Index f = 0; f < layer.triangles.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = layer.triangles(f, k), b = layer.triangles(f, (k + 1) % 3);
      const double length = (layer.rest.row(a) - layer.rest.row(b)).norm();
      edges[static_cast<std::size_t>(a)].emplace_back(b, length);
      edges[static_cast<std::size_t>(b)].emplace_back(a, length);
    }
  }
  std::vector<std::vector<std::pair<double, int>>> found(static_cast<std::size_t>(n));  // (distance, morph vertex)
  using Item = std::tuple<double, int, int>;                                            // distance, vertex, source
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int v = 0; v < n; ++v) {
    if (layer.glue[v] >= 0) queue.emplace(0.0, v, layer.glue[v]);
  }
  while (!queue.empty()) {
    const auto [d, v, source] = queue.top();
    queue.pop();
    auto& labels = found[static_cast<std::size_t>(v)];
    if (labels.size() >= static_cast<std::size_t>(kMarginAnchors)) continue;
    if (std::any_of(labels.begin(), labels.end(), [&](const auto& l) { return l.second == source; })) continue;
    labels.emplace_back(d, source);
    for (const auto& [u, length] : edges[static_cast<std::size_t>(v)]) {
      if (found[static_cast<std::size_t>(u)].size() < static_cast<std::size_t>(kMarginAnchors)) {
        queue.emplace(d + length, u, source);
      }
    }
  }
  for (int v = 0; v < n; ++v) {
    if (layer.glue[v] >= 0) continue;
    std::vector<std::pair<double, int>> nearest = found[static_cast<std::size_t>(v)];
    if (nearest.empty()) {
      const Complex x(layer.rest(v, 0), layer.rest(v, 1));
      for (int o : outline) nearest.emplace_back(std::abs(Complex(reference(o, 0), reference(o, 1)) - x), o);
      const auto k = std::min<std::size_t>(kMarginAnchors, nearest.size());
      std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(k), nearest.end());
      nearest.resize(k);
    }
    double total = 0;
    for (const auto& [d, o] : nearest) total += 1.0 / (d * d + 1.0);
    for (std::size_t i = 0; i < nearest.size(); ++i) {
      layer.anchors(v, static_cast<Eigen::Index>(i)) = nearest[i].second;
      layer.anchorWeights(v, static_cast<Eigen::Index>(i)) = 1.0 / (nearest[i].first * nearest[i].first + 1.0) / total;
    }
  }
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

void measure(TransitionBuild& build, const TriMesh2& domain, const std::vector<int>& loop,
             const TransitionBuildParams& params) {
  TransitionReport& r = build.report;
  TransitionEvaluator evaluator(build.data);
  TransitionFrame frame = evaluator.makeFrame();
  std::vector<int> loopIndex(static_cast<std::size_t>(domain.vertexCount()), -1);
  for (std::size_t i = 0; i < loop.size(); ++i) loopIndex[static_cast<std::size_t>(loop[i])] = static_cast<int>(i);
  const int steps = std::max(1, params.statisticsSteps);
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    evaluator.evaluate(t, frame);
    const DistortionStats morph = triangleDistortion(domain, evaluator.morphPositions());
    if (i == 0 || i == steps) r.meshEnvelope.merge(morph);
    r.sampled.merge(morph);
    int flipped = morph.flipped;
    for (int layer = 0; layer < 2; ++layer) {
      const MarginLayer& m = layer == 0 ? build.data.sourceMargin : build.data.targetMargin;
      const float threshold = frame.layers[static_cast<std::size_t>(layer)].cutThreshold;
      if (m.triangles.rows() == 0 || threshold <= 0) continue;
      // Flipped margin triangles count where they can be seen: not entirely cut away at this t.
      const Eigen::MatrixX2d& p = evaluator.marginPositions(layer);
      for (Eigen::Index f = 0; f < m.triangles.rows(); ++f) {
        const int a = m.triangles(f, 0), b = m.triangles(f, 1), c = m.triangles(f, 2);
        if (std::min({m.cut[a], m.cut[b], m.cut[c]}) > threshold) continue;
        const double before = signedTriangleArea(m.rest, m.triangles, static_cast<int>(f));
        const double after = signedTriangleArea(p, m.triangles, static_cast<int>(f));
        if (before * after <= 0) ++flipped;
      }
      r.seamGapPx = std::max(r.seamGapPx, seamGap(m, p, evaluator.morphPositions(), loop, loopIndex));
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
  const std::vector<Match> matches = matchOutlines(s, t, map, params.snapFraction);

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
  auto setInterior = [&](const std::vector<Complex>& values) {
    for (int v = 0; v < nv; ++v) {
      if (onOutline[static_cast<std::size_t>(v)]) continue;
      y1(v, 0) = values[static_cast<std::size_t>(v)].real();
      y1(v, 1) = values[static_cast<std::size_t>(v)].imag();
    }
  };
  if (triangleDistortion(domain, y1).flipped > 0) {
    // The discrete harmonic extension folds (a concave target, or a coarse mesh): take the interior
    // from the certified harmonic fit, which is locally injective, keeping the exact outline; and
    // failing that, Tutte's embedding.
    auto fit = fitKeyframe(domain, y1, params.bdh, fileTarget);
    if (fit) {
      Eigen::VectorXcd fitted = evaluateHarmonicMap(fit->cAtVertices, fit->keyframe.map);
      if (fit->mirrored) fitted = fitted.conjugate();
      setInterior(std::vector<Complex>(fitted.begin(), fitted.end()));
    }
    if (!fit || triangleDistortion(domain, y1).flipped > 0) {
      setInterior(harmonicFill(rest, localTriangles, target1, onOutline, true));
    }
    untangle(domain, y1, onOutline);
    flipFolds(domain, y1);
    if (triangleDistortion(domain, y1).flipped > 0) {
      return fallback(Error{fileTarget, "joint",
                            "no fold-free map onto the target joint was found (" +
                                std::to_string(triangleDistortion(domain, y1).flipped) +
                                " triangles fold; the two joint outlines may correspond badly: add pins)"});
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
  d.morphOutline = Eigen::Map<const Eigen::VectorXi>(loop.data(), static_cast<Eigen::Index>(loop.size()));
  d.sourceMargin = marginLayer(s, source, morphOfSource, loop, domain.vertices);
  d.targetMargin = marginLayer(t, target, morphOfTarget, loop, y1);
  r.morphVertices = nv;
  r.morphTriangles = domain.triangleCount();
  r.marginVertices = d.sourceMargin.vertexCount() + d.targetMargin.vertexCount();
  finish(TransitionKind::Morph, "");
  measure(build, domain, loop, params);
  // The tree integration is fast but, on a coarse mesh with strong distortion, less accurate than
  // edge least squares: if its frames leave the keyframe envelope or fold, keep least squares when
  // that does better.
  if (d.bdh.integration == BdhIntegration::kTree && (r.envelopeExcess > 0.005 || r.flippedTriangles > 0)) {
    TransitionBuild alternative = build;
    alternative.data.bdh.integration = BdhIntegration::kLeastSquares;
    alternative.report = build.report;
    alternative.report.meshEnvelope = {};
    alternative.report.sampled = {};
    alternative.report.flippedTriangles = 0;
    alternative.report.flippedFrames = 0;
    alternative.report.seamGapPx = 0;
    measure(alternative, domain, loop, params);
    const auto score = [](const TransitionReport& x) { return std::pair(x.flippedTriangles, x.envelopeExcess); };
    if (score(alternative.report) < score(build.report)) build = std::move(alternative);
  }
  return build;
}

}  // namespace standee::authoring
