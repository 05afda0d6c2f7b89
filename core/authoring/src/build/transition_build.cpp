#include "standee/authoring/build/transition_build.h"

#include "standee/authoring/fit/fold_free_map.h"
#include "standee/authoring/fit/frame_certificate.h"
#include "standee/authoring/fit/outline_correspondence.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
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
// Triangle groups: a joint piece (>= 0), a margin, or a piece that has no partner and fades.
constexpr int kMarginGroup = -1;
constexpr int kFadeGroup = -2;

struct WorkMesh {
  std::vector<Complex> position;
  std::vector<std::array<int, 3>> triangles;
  std::vector<bool> joint;    // per triangle
  std::vector<int> group;     // per triangle: joint piece (labelJointPieces), kMarginGroup or kFadeGroup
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
  w.group.assign(w.triangles.size(), kMarginGroup);
  w.cut.assign(w.position.size(), 0.0);
  if (split.hasMask) {
    for (std::size_t f = 0; f < w.triangles.size(); ++f) w.joint[f] = split.triangleRegion[f] == Region::Joint;
    w.cut = split.marginCoordinate;
  }
  return w;
}

// Compacts the triangles of `group` (or, with kAnyJoint, every joint triangle) into a TriMesh2;
// `toLocal` maps mesh vertices to the submesh's (-1 = unused), `toGlobal` the reverse.
constexpr int kAnyJoint = -100;
TriMesh2 submesh(const WorkMesh& w, int group, std::vector<int>& toLocal, std::vector<int>& toGlobal) {
  toLocal.assign(w.position.size(), -1);
  toGlobal.clear();
  std::vector<std::array<int, 3>> kept;
  for (std::size_t f = 0; f < w.triangles.size(); ++f) {
    if (group == kAnyJoint ? !w.joint[f] : w.group[f] != group) continue;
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
  std::vector<Eigen::Vector2d> points;  // w.position for the ear clipper, made on the first hole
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
        if (points.size() != w.position.size()) {  // the vertices do not change while holes are filled
          points.resize(w.position.size());
          for (std::size_t v = 0; v < points.size(); ++v) points[v] = {w.position[v].real(), w.position[v].imag()};
        }
        std::vector<std::array<int, 3>> pieces;
        if (!triangulatePolygon(points, polygon, pieces)) continue;
        for (const auto& t : pieces) {
          w.triangles.push_back(t);
          w.joint.push_back(true);
          w.group.push_back(kMarginGroup);  // labelled with its piece by labelJointPieces()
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

// Labels the joint's pieces (triangles connected through their vertices, once the drawing's
// holes are filled) 0, 1, ... in the group of every joint triangle; returns how many.
int labelJointPieces(WorkMesh& w) {
  fillJointHoles(w);
  DisjointSets sets(static_cast<int>(w.position.size()));
  for (std::size_t f = 0; f < w.triangles.size(); ++f) {
    if (!w.joint[f]) continue;
    const auto& t = w.triangles[f];
    sets.unite(t[0], t[1]);
    sets.unite(t[1], t[2]);
  }
  std::map<int, int> pieceOfRoot;
  for (std::size_t f = 0; f < w.triangles.size(); ++f) {
    if (!w.joint[f]) {
      w.group[f] = kMarginGroup;
      continue;
    }
    const auto [it, added] =
        pieceOfRoot.try_emplace(sets.find(w.triangles[f][0]), static_cast<int>(pieceOfRoot.size()));
    w.group[f] = it->second;
  }
  return static_cast<int>(pieceOfRoot.size());
}

// Finds the outline of joint piece `piece` of `w`, which must be a topological disk. Fills loop,
// param and perimeter.
Status pieceLoop(WorkMesh& w, int piece, const std::string& label) {
  std::vector<int> toLocal, toGlobal;
  const TriMesh2 joint = submesh(w, piece, toLocal, toGlobal);
  if (joint.triangleCount() == 0) return Error{label, "joint", "the joint region is empty"};
  auto disk = checkDiskMesh(joint, label);
  if (!disk) {
    return Error{label, "joint",
                 "a piece of the joint region is not a disk (" + disk.error().what + "); paint it as one solid region"};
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
  // The outlines' features (tips, notches, turning) matched by cyclic DTW after registering one
  // onto the other (outline_correspondence.h); usable pins are hard knots of that match.
  auto outline = [](const WorkMesh& w) {
    std::vector<Vec2> points;
    for (int v : w.loop)
      points.push_back(
          {w.position[static_cast<std::size_t>(v)].real(), w.position[static_cast<std::size_t>(v)].imag()});
    return points;
  };
  std::vector<OutlinePin> hard;
  if (usable) {
    for (const auto& [u, w] : knots) hard.push_back({u, w});
  }
  OutlineCorrespondenceParams params;
  params.samples = samples;
  auto matched = correspondOutlines(outline(s), outline(t), params, hard);
  if (matched) {
    if (matched->lowConfidence) {
      warnings.push_back(
          {source.label, "correspondence",
           "the outlines toward " + target.label + " match poorly (they differ much in shape); pins may help"});
    }
    map.u = std::move(matched->knots.u);
    map.w = std::move(matched->knots.w);
    return map;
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
      const int group = w.group[static_cast<std::size_t>(f)];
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
          w.group.push_back(group);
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

// The margin layer of `w` (its triangles of `group`: kMarginGroup, or kFadeGroup for the pieces
// with no partner, which are not cut but fade); glue[v] = morph vertex or -1. `outline` lists the
// morph outline vertices and `reference` their positions at this layer's keyframe.
MarginLayer marginLayer(const WorkMesh& w, const TransitionSide& side, int group, const std::vector<int>& morphVertexOf,
                        const std::vector<int>& outline, const Eigen::MatrixX2d& reference) {
  MarginLayer layer;
  std::vector<int> toLocal, toGlobal;
  const bool fade = group == kFadeGroup;
  const TriMesh2 margin = submesh(w, group, toLocal, toGlobal);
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
    layer.cut[v] = fade ? 0.0 : std::clamp(w.cut[static_cast<std::size_t>(g)], 0.0, 1.0);
    layer.glue[v] = fade ? -1 : morphVertexOf[static_cast<std::size_t>(g)];
    if (layer.glue[v] >= 0) {
      layer.cut[v] = 0.0;
      layer.anchors(v, 0) = layer.glue[v];
      layer.anchorWeights(v, 0) = 1.0;
      continue;
    }
  }
  // A margin triangle whose corners all have m = 0 (an ear between two seam edges) would show in
  // full as soon as its margin starts to appear (or until it has gone): give it a centre vertex
  // with m > 0 so it grows from the seam like the rest of the margin. (A fading piece is not cut.)
  if (!fade) {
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
    const auto [d, v, fromSource] = queue.top();
    const int source = fromSource;  // clang 14 cannot capture a structured binding in a lambda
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
  // The kMarginAnchors outline vertices of smallest distance (distance[i]: to outline[i]).
  auto nearestOutline = [&](const std::vector<double>& distance) {
    std::vector<std::pair<double, int>> nearest;
    for (std::size_t i = 0; i < outline.size(); ++i) nearest.emplace_back(distance[i], outline[i]);
    const auto k = std::min<std::size_t>(kMarginAnchors, nearest.size());
    std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(k), nearest.end());
    nearest.resize(k);
    return nearest;
  };
  // A fading piece (touching no seam) moves as one: every vertex of it takes the same anchors and
  // weights, those of the outline vertices nearest the piece, so its motion is one similarity
  // (sum of w_j a_j) and none of its triangles can fold, however the outline turns around it.
  if (fade) {
    DisjointSets pieces(n);
    for (Eigen::Index f = 0; f < layer.triangles.rows(); ++f) {
      pieces.unite(layer.triangles(f, 0), layer.triangles(f, 1));
      pieces.unite(layer.triangles(f, 0), layer.triangles(f, 2));
    }
    std::map<int, std::vector<double>> distance;  // piece -> distance to every outline vertex
    for (int v = 0; v < n; ++v) {
      auto& d = distance[pieces.find(v)];
      if (d.empty()) d.assign(outline.size(), std::numeric_limits<double>::infinity());
      const Complex x(layer.rest(v, 0), layer.rest(v, 1));
      for (std::size_t i = 0; i < outline.size(); ++i) {
        const Complex o(reference(outline[i], 0), reference(outline[i], 1));
        d[i] = std::min(d[i], std::abs(o - x));
      }
    }
    for (int v = 0; v < n; ++v) found[static_cast<std::size_t>(v)] = nearestOutline(distance[pieces.find(v)]);
  }
  for (int v = 0; v < n; ++v) {
    if (layer.glue[v] >= 0) continue;
    std::vector<std::pair<double, int>> nearest = found[static_cast<std::size_t>(v)];
    if (nearest.empty()) {
      const Complex x(layer.rest(v, 0), layer.rest(v, 1));
      std::vector<double> d(outline.size());
      for (std::size_t i = 0; i < outline.size(); ++i) {
        d[i] = std::abs(Complex(reference(outline[i], 0), reference(outline[i], 1)) - x);
      }
      nearest = nearestOutline(d);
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
// them (0 when the margin edge is a morph edge, as the refinement makes it). `pieces` are the
// morph pieces (their outline ranges in `outline`).
double seamGap(const MarginLayer& layer, const Eigen::MatrixX2d& marginPositions, const Eigen::MatrixX2d& morph,
               const TransitionData& d, const std::vector<int>& outlinePosition) {
  double gap = 0;
  for (Eigen::Index f = 0; f < layer.triangles.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = layer.triangles(f, k), b = layer.triangles(f, (k + 1) % 3);
      const int ga = layer.glue[a], gb = layer.glue[b];
      if (ga < 0 || gb < 0) continue;
      const int ia = outlinePosition[static_cast<std::size_t>(ga)], ib = outlinePosition[static_cast<std::size_t>(gb)];
      if (ia < 0 || ib < 0) continue;
      // Both on one piece's loop: walk the shorter way between them.
      const MorphPiece* piece = nullptr;
      for (const MorphPiece& p : d.pieces) {
        if (ia >= p.firstOutline && ia < p.firstOutline + p.outlineCount) piece = &p;
      }
      if (!piece || ib < piece->firstOutline || ib >= piece->firstOutline + piece->outlineCount) continue;
      const int n = piece->outlineCount, first = piece->firstOutline;
      const int forward = ((ib - ia) % n + n) % n;
      const int steps = std::min(forward, n - forward);
      if (steps <= 1) continue;
      const int dir = forward <= n - forward ? 1 : -1;
      const Complex pa(marginPositions(a, 0), marginPositions(a, 1)), pb(marginPositions(b, 0), marginPositions(b, 1));
      for (int s = 1; s < steps; ++s) {
        const int v = d.morphOutline[first + (((ia - first) + dir * s) % n + n) % n];
        const Complex p(morph(v, 0), morph(v, 1));
        const double len2 = std::norm(pb - pa);
        const double u = len2 > 0 ? std::clamp(((p - pa) * std::conj(pb - pa)).real() / len2, 0.0, 1.0) : 0.0;
        gap = std::max(gap, std::abs(pa + u * (pb - pa) - p));
      }
    }
  }
  return gap;
}

void measure(TransitionBuild& build, const TriMesh2& domain, const TransitionBuildParams& params) {
  TransitionReport& r = build.report;
  const TransitionData& d = build.data;
  TransitionEvaluator evaluator(d);
  TransitionFrame frame = evaluator.makeFrame();
  std::vector<int> outlinePosition(static_cast<std::size_t>(domain.vertexCount()), -1);
  for (Eigen::Index i = 0; i < d.morphOutline.size(); ++i) {
    outlinePosition[static_cast<std::size_t>(d.morphOutline[i])] = static_cast<int>(i);
  }
  const MarginLayer* layers[4] = {&d.sourceMargin, &d.targetMargin, &d.sourceFade, &d.targetFade};
  const int steps = std::max(1, params.statisticsSteps);
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    evaluator.evaluate(t, frame);
    const DistortionStats morph = triangleDistortion(domain, evaluator.morphPositions());
    if (i == 0 || i == steps) r.meshEnvelope.merge(morph);
    r.sampled.merge(morph);
    int flipped = morph.flipped;
    for (int layer = 0; layer < 4; ++layer) {
      const MarginLayer& m = *layers[layer];
      if (m.triangles.rows() == 0) continue;
      // Layers 0, 1 are the margins (frame layers 0, 1); 2, 3 the fades (frame layers 3, 4).
      const TransitionLayer& shown = frame.layers[static_cast<std::size_t>(layer < 2 ? layer : layer + 1)];
      const float threshold = shown.cutThreshold;
      if (threshold <= 0 || shown.opacity <= 0) continue;
      // Flipped margin triangles count where they can be seen: not entirely cut away at this t.
      const Eigen::MatrixX2d& p = evaluator.marginPositions(layer);
      for (Eigen::Index f = 0; f < m.triangles.rows(); ++f) {
        const int a = m.triangles(f, 0), b = m.triangles(f, 1), c = m.triangles(f, 2);
        if (std::min({m.cut[a], m.cut[b], m.cut[c]}) > threshold) continue;
        const double before = signedTriangleArea(m.rest, m.triangles, static_cast<int>(f));
        const double after = signedTriangleArea(p, m.triangles, static_cast<int>(f));
        if (before * after <= 0) ++flipped;
      }
      if (layer < 2) r.seamGapPx = std::max(r.seamGapPx, seamGap(m, p, evaluator.morphPositions(), d, outlinePosition));
    }
    r.flippedTriangles = std::max(r.flippedTriangles, flipped);
    r.flippedMorphTriangles = std::max(r.flippedMorphTriangles, morph.flipped);
    if (flipped > 0) ++r.flippedFrames;
  }
  const DistortionStats& e = r.meshEnvelope;
  const DistortionStats& s = r.sampled;
  r.envelopeExcess = std::max({0.0, s.maxK - e.maxK, e.maxSigma1 > 0 ? s.maxSigma1 / e.maxSigma1 - 1.0 : 0.0,
                               s.minSigma2 > 0 ? e.minSigma2 / s.minSigma2 - 1.0 : 0.0});
  r.seamGap1024Px = params.characterHeightPx > 0 ? r.seamGapPx * 1024.0 / params.characterHeightPx : r.seamGapPx;
}

constexpr int kStiffeningRounds = 12;
constexpr double kStiffening = 4.0;

// The morph triangles that fold at some sampled t.
std::vector<int> foldingMorphTriangles(const TransitionData& d, const TriMesh2& domain, int steps) {
  TransitionEvaluator evaluator(d);
  TransitionFrame frame = evaluator.makeFrame();
  std::vector<bool> folds(static_cast<std::size_t>(domain.triangleCount()), false);
  for (int i = 0; i <= steps; ++i) {
    evaluator.evaluate(static_cast<double>(i) / steps, frame);
    const Eigen::MatrixX2d& p = evaluator.morphPositions();
    for (int f = 0; f < domain.triangleCount(); ++f) {
      if (signedTriangleArea(domain.vertices, domain.triangles, f) * signedTriangleArea(p, domain.triangles, f) <= 0) {
        folds[static_cast<std::size_t>(f)] = true;
      }
    }
  }
  std::vector<int> out;
  for (std::size_t f = 0; f < folds.size(); ++f) {
    if (folds[f]) out.push_back(static_cast<int>(f));
  }
  return out;
}

// Stiffens every morph triangle that folds at some sampled t: in a piece integrated by least
// squares its edges' weights (stiffenEdges), in an ARAP piece its own weight in the fit
// (arapWeights, in morphPieceMesh order: the piece's triangles in morph order), by kStiffening.
// False when there is nothing to stiffen.
bool stiffenFolding(TransitionData& d, const TriMesh2& domain, const TransitionBuildParams& params) {
  const std::vector<int> folding = foldingMorphTriangles(d, domain, std::max(1, params.statisticsSteps));
  std::vector<bool> folds(static_cast<std::size_t>(domain.triangleCount()), false);
  for (int f : folding) folds[static_cast<std::size_t>(f)] = true;
  bool changed = false;
  for (MorphPiece& piece : d.pieces) {
    // The piece's folding triangles (a piece's triangles use only its vertices), and their index
    // among the piece's own.
    std::vector<int> own, ownLocal;
    int local = 0;
    for (int f = 0; f < domain.triangleCount(); ++f) {
      const int v = d.morphTriangles(f, 0);
      if (v < piece.firstVertex || v >= piece.firstVertex + piece.vertexCount) continue;
      if (folds[static_cast<std::size_t>(f)]) {
        own.push_back(f);
        ownLocal.push_back(local);
      }
      ++local;
    }
    if (piece.interpolation == PieceInterpolation::kBdh) {
      const Eigen::MatrixX3i vertices = d.morphTriangles.array() - piece.firstVertex;
      changed = stiffenEdges(piece.bdh, vertices, own, kStiffening) > 0 || changed;
    } else if (!ownLocal.empty()) {
      if (piece.arapWeights.size() == 0) piece.arapWeights = Eigen::VectorXd::Ones(local);
      for (int f : ownLocal) piece.arapWeights[f] *= kStiffening;
      changed = true;
    }
  }
  return changed;
}

// Pieces without BDH's certificate (own differentials, ARAP) are certified frame by frame
// (frame_certificate.h): fold-free at every t, not only at the sampled ones. The transition is
// certified when every piece is.
void certifyEveryFrame(TransitionBuild& build, const std::string& label) {
  TransitionReport& r = build.report;
  bool all = true;
  for (std::size_t k = 0; k < build.data.pieces.size() && k < r.pieces.size(); ++k) {
    PieceReport& piece = r.pieces[k];
    if (piece.certified) {
      piece.certificate = "bdh";
      continue;
    }
    const FrameCertificate c = certifyMorphPiece(build.data, k);
    if (c.certified) {
      piece.certified = true;
      piece.certificate = "frames";
      piece.certifiedMinSigma2 = c.minSigma2;
      piece.certifiedMaxK = c.maxK;
    } else {
      all = false;
      r.warnings.push_back({label, "morph",
                            "piece " + std::to_string(k) + " (" + piece.interpolation +
                                ") is fold-free at every sampled t but not certified between them (" + c.why + ")"});
    }
  }
  r.certified = all;
}

void fillDrawings(TransitionData& d, const TransitionSide& source, const TransitionSide& target) {
  d.sourcePlacement = source.placement;
  d.targetPlacement = target.placement;
  d.sourceWidth = source.width;
  d.sourceHeight = source.height;
  d.targetWidth = target.width;
  d.targetHeight = target.height;
}

// [SECTION] Pieces ------------------------------------------------------------------------------

// Where a joint piece sits on the canvas and how big it is (area-weighted over its triangles).
struct PieceShape {
  Complex centroid;
  double area = 0;
  double top = std::numeric_limits<double>::infinity(), bottom = -std::numeric_limits<double>::infinity();
};

std::vector<PieceShape> pieceShapes(const WorkMesh& w, int pieces) {
  std::vector<PieceShape> out(static_cast<std::size_t>(pieces));
  for (std::size_t f = 0; f < w.triangles.size(); ++f) {
    if (w.group[f] < 0) continue;
    PieceShape& p = out[static_cast<std::size_t>(w.group[f])];
    const auto& t = w.triangles[f];
    const Complex a = w.position[static_cast<std::size_t>(t[0])], b = w.position[static_cast<std::size_t>(t[1])],
                  c = w.position[static_cast<std::size_t>(t[2])];
    const double area = std::abs(0.5 * cross(b - a, c - a));
    p.area += area;
    p.centroid += area * (a + b + c) / 3.0;
    for (const Complex& q : {a, b, c}) {
      p.top = std::min(p.top, q.imag());
      p.bottom = std::max(p.bottom, q.imag());
    }
  }
  for (PieceShape& p : out) {
    if (p.area > 0) p.centroid /= p.area;
  }
  return out;
}

// Minimum-cost assignment of an n x n cost matrix (Kuhn 1955, with potentials; O(n^3)): the
// column of each row.
std::vector<int> assignment(const std::vector<std::vector<double>>& cost) {
  const std::size_t n = cost.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(n + 1, 0);
  std::vector<std::size_t> p(n + 1, 0), way(n + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(n + 1, inf);
    std::vector<bool> used(n + 1, false);
    do {
      used[j0] = true;
      const std::size_t i0 = p[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double c = cost[i0 - 1][j - 1] - u[i0] - v[j];
        if (c < minv[j]) {
          minv[j] = c;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> column(n, -1);
  for (std::size_t j = 1; j <= n; ++j) {
    if (p[j] > 0) column[p[j] - 1] = static_cast<int>(j - 1);
  }
  return column;
}

// Matches the joint pieces of the source to those of the target (real-art.md §1.2-1.3): the cost
// of a pair is its residual against where a 45° turn about the vertical axis puts the source
// piece (depth unknown, so x is loose and y tight; a tilt of `tiltDeg` > 0 toward a viewer above,
// the elevation ring: y loose and x tight), its area change beyond what foreshortening explains
// and its change of height; a pair costing more than the gate does not match, and a piece without
// a partner (or too small to match: a speck) fades. One piece on each side always matches.
// Returns the target piece of each source piece (-1: none).
std::vector<int> matchPieces(const std::vector<PieceShape>& a, const std::vector<PieceShape>& b, double heightPx,
                             double tiltDeg) {
  constexpr double kGate = 25.0;
  const double total = [&] {
    double sum = 0;
    for (const auto* side : {&a, &b}) {
      for (const PieceShape& p : *side) sum += p.area;
    }
    return sum;
  }();
  auto speck = [&](const PieceShape& p) { return p.area < std::max(12.0, 0.0025 * total); };
  double top = std::numeric_limits<double>::infinity(), bottom = -top;
  Complex centre;
  for (const auto* side : {&a, &b}) {
    for (const PieceShape& p : *side) {
      top = std::min(top, p.top);
      bottom = std::max(bottom, p.bottom);
      centre += p.area * p.centroid;
    }
  }
  centre /= std::max(total, 1e-12);
  const double h = heightPx > 0 ? heightPx : std::max(bottom - top, 1.0);
  const bool tilt = tiltDeg > 0;
  const double turn = tilt ? tiltDeg * std::numbers::pi / 180 : std::numbers::pi / 4;
  const double depth = 0.25 * h;  // half the character's width in the side view, roughly
  const double sigmaTight = 0.03 * h;
  const double sigmaLoose = std::sqrt(sigmaTight * sigmaTight + depth * depth * std::sin(turn) * std::sin(turn) / 3.0);
  const std::size_t na = a.size(), nb = b.size(), n = na + nb;
  const double forbidden = 1e9;
  // One piece on each side (a one-part sprite, a painted joint): nothing to choose from, so it
  // morphs wherever the artist placed the two drawings.
  if (na == 1 && nb == 1) return {0};
  std::vector<std::vector<double>> cost(n, std::vector<double>(n, forbidden));
  for (std::size_t i = 0; i < na; ++i) {
    for (std::size_t j = 0; j < nb; ++j) {
      if (speck(a[i]) || speck(b[j])) continue;
      // Along the axis the view turns about, pieces stay; across it they foreshorten by cos(turn).
      double dx, dy;
      if (tilt) {
        const double predictedY = centre.imag() + (a[i].centroid.imag() - centre.imag()) * std::cos(turn);
        dx = (b[j].centroid.real() - a[i].centroid.real()) / sigmaTight;
        dy = (b[j].centroid.imag() - predictedY) / sigmaLoose;
      } else {
        const double predictedX = centre.real() + (a[i].centroid.real() - centre.real()) * std::cos(turn);
        dx = (b[j].centroid.real() - predictedX) / sigmaLoose;
        dy = (b[j].centroid.imag() - a[i].centroid.imag()) / sigmaTight;
      }
      const double areaChange = std::max(0.0, std::abs(std::log(b[j].area / a[i].area)) - 0.35) / 0.2;
      const double heightChange =
          std::log(std::max(b[j].bottom - b[j].top, 1.0) / std::max(a[i].bottom - a[i].top, 1.0)) / 0.1;
      const double c = dx * dx + dy * dy + areaChange * areaChange + heightChange * heightChange;
      if (c <= kGate) cost[i][j] = c;
    }
    cost[i][nb + i] = kGate;  // drop source piece i
  }
  for (std::size_t j = 0; j < nb; ++j) cost[na + j][j] = kGate;  // insert target piece j
  for (std::size_t i = na; i < n; ++i) {
    for (std::size_t j = nb; j < n; ++j) cost[i][j] = 0;
  }
  const std::vector<int> column = assignment(cost);
  std::vector<int> partner(na, -1);
  for (std::size_t i = 0; i < na; ++i) {
    const int j = column[i];
    if (j >= 0 && static_cast<std::size_t>(j) < nb && cost[i][static_cast<std::size_t>(j)] < forbidden) partner[i] = j;
  }
  return partner;
}

// An outline loop of one piece (WorkMesh::loop, param, perimeter), kept while other pieces refine.
struct PieceLoop {
  std::vector<int> loop;
  std::vector<double> param;
  double perimeter = 0;
};

void useLoop(WorkMesh& w, const PieceLoop& l) {
  w.loop = l.loop;
  w.param = l.param;
  w.perimeter = l.perimeter;
}

// Keyframe 1 of a morph piece: the outline on its matched target points (row k of `loopTargets`
// for vertex loop[k]), the interior a fold-free map (fold_free_map.h: the harmonic extension of
// the outline correspondence where it does not fold, else a PL homeomorphism through a common
// convex polygon, untangled). The untangler may split chords: `domain` then gains interior vertices.
Expected<FoldFreeMap> keyframeOnto(TriMesh2& domain, const std::vector<int>& loop, const Eigen::MatrixX2d& loopTargets,
                                   const std::string& fileTarget) {
  auto map = foldFreeMap(domain, loop, loopTargets, {}, fileTarget);
  if (!map) {
    Error why = map.error();
    why.what += " (the two joint outlines may correspond badly: add pins)";
    return why;
  }
  if (map->refined) domain = map->domain;
  return map;
}

// One matched pair of pieces, built: its morph domain (the refined source piece), keyframe 1,
// BDH data and the morph vertex of every source and target vertex on it.
struct PieceMorph {
  TriMesh2 domain;
  Eigen::MatrixX2d y1;
  std::vector<int> loop;      // local vertices
  std::vector<int> ofSource;  // source WorkMesh vertex -> local vertex (-1)
  std::vector<int> ofTarget;  // target WorkMesh vertex -> local vertex (-1)
  BdhBuild bdh;               // certified BDH, when the fit certified
  bool certified = false;
  std::string uncertified;  // why not (then bdh.transition interpolates the keyframe's own differentials)
  PieceReport report;
};

// The interpolation of the piece's PL keyframe's own differentials in place of its BDH data.
Status useOwnDifferentials(PieceMorph& piece, const std::string& file) {
  auto own = buildPlDifferentialsTransition(piece.domain, piece.y1, file);
  if (!own) return own.error();
  piece.bdh.transition = std::move(*own);
  piece.certified = piece.report.certified = false;
  piece.report.interpolation = "own-differentials";
  return Done{};
}

Expected<PieceMorph> buildPieceMorph(WorkMesh& s, WorkMesh& t, int sourcePiece, const std::vector<TransitionPin>& pins,
                                     const TransitionSide& source, const TransitionSide& target,
                                     const TransitionBuildParams& params, std::vector<Warning>& warnings) {
  const CyclicMap map = correspondence(s, t, pins, source, target, params.alignmentSamples, warnings);
  const std::vector<Match> matches = matchOutlines(s, t, map, params.snapFraction);
  PieceMorph piece;
  std::vector<int> toGlobal;
  piece.domain = submesh(s, sourcePiece, piece.ofSource, toGlobal);
  Eigen::MatrixX2d loopTargets(static_cast<Eigen::Index>(matches.size()), 2);
  piece.ofTarget.assign(t.position.size(), -1);
  for (const Match& m : matches) {
    const int v = piece.ofSource[static_cast<std::size_t>(m.source)];
    if (v < 0) return Error{source.label, "joint", "an outline point is not on the joint mesh"};
    const Complex q = t.position[static_cast<std::size_t>(m.target)];
    loopTargets.row(static_cast<Eigen::Index>(piece.loop.size())) << q.real(), q.imag();
    piece.ofTarget[static_cast<std::size_t>(m.target)] = v;
    piece.loop.push_back(v);
  }
  const std::string fileTarget = target.label + " (joint toward " + source.label + ")";
  const auto start = std::chrono::steady_clock::now();
  auto keyframe = keyframeOnto(piece.domain, piece.loop, loopTargets, fileTarget);
  if (!keyframe) return keyframe.error();
  piece.y1 = std::move(keyframe->target);
  piece.report.keyframe = foldFreeMethodName(keyframe->report.method);
  piece.report.vertices = piece.domain.vertexCount();
  piece.report.triangles = piece.domain.triangleCount();
  auto finished = [&](bool certified) {
    piece.certified = certified;
    piece.report.certified = certified;
    piece.report.interpolation = certified ? "bdh" : "own-differentials";
    piece.report.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  auto bdh = buildBdhTransition(piece.domain, piece.domain.vertices, piece.y1, params.bdh, source.label, fileTarget);
  if (bdh) {
    piece.bdh = std::move(*bdh);
    finished(true);
    return piece;
  }
  // No certified harmonic fit (real-art.md §4.5): the fold-free keyframe's own differentials
  // interpolate instead; the caller measures the frames and says so.
  piece.uncertified = bdh.error().message();
  if (Status own = useOwnDifferentials(piece, fileTarget); !own) return own.error();
  finished(false);
  return piece;
}

// Squared distance from p to the nearest point of a loop of `w`.
double distanceToLoop(const WorkMesh& w, const PieceLoop& l, Complex p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < l.loop.size(); ++k) {
    const Complex a = w.position[static_cast<std::size_t>(l.loop[k])];
    const Complex b = w.position[static_cast<std::size_t>(l.loop[(k + 1) % l.loop.size()])];
    const double len2 = std::norm(b - a);
    const double u = len2 > 0 ? std::clamp(((p - a) * std::conj(b - a)).real() / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::norm(a + u * (b - a) - p));
  }
  return best;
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
  auto fallback = [&](const Error& why) {
    d.pieces.clear();
    return finish(TransitionKind::CrossFade, why.message());
  };

  // The joint of each side as pieces (a drawing of both legs has two), matched across the turn.
  WorkMesh s = workMesh(source), t = workMesh(target);
  const int sourcePieces = labelJointPieces(s), targetPieces = labelJointPieces(t);
  if (sourcePieces == 0) return fallback(Error{source.label, "joint", "the joint region is empty"});
  if (targetPieces == 0) return fallback(Error{target.label, "joint", "the joint region is empty"});
  const std::vector<int> partner =
      matchPieces(pieceShapes(s, sourcePieces), pieceShapes(t, targetPieces), params.characterHeightPx, params.tiltDeg);
  std::vector<bool> targetMatched(static_cast<std::size_t>(targetPieces), false);
  std::vector<PieceLoop> sourceLoops(static_cast<std::size_t>(sourcePieces)),
      targetLoops(static_cast<std::size_t>(targetPieces));
  std::vector<int> matchedSources;
  for (int i = 0; i < sourcePieces; ++i) {
    const int j = partner[static_cast<std::size_t>(i)];
    if (j < 0) continue;
    if (Status found = pieceLoop(s, i, source.label); !found) return fallback(found.error());
    if (Status found = pieceLoop(t, j, target.label); !found) return fallback(found.error());
    sourceLoops[static_cast<std::size_t>(i)] = {s.loop, s.param, s.perimeter};
    targetLoops[static_cast<std::size_t>(j)] = {t.loop, t.param, t.perimeter};
    targetMatched[static_cast<std::size_t>(j)] = true;
    matchedSources.push_back(i);
  }
  if (matchedSources.empty()) {
    return fallback(Error{source.label, "pieces",
                          "no piece of the drawing matches a piece of " + target.label +
                              " (they differ too much in place, size or height)"});
  }
  // Unpartnered pieces fade; say so (it is a fallback for that piece).
  auto fadePieces = [&](WorkMesh& w, int pieces, const std::vector<bool>& kept, const TransitionSide& side,
                        const char* verb) {
    int faded = 0;
    for (std::size_t f = 0; f < w.triangles.size(); ++f) {
      const int g = w.group[f];
      if (g >= 0 && !kept[static_cast<std::size_t>(g)]) w.group[f] = kFadeGroup;
    }
    for (int k = 0; k < pieces; ++k) faded += kept[static_cast<std::size_t>(k)] ? 0 : 1;
    if (faded > 0) {
      r.warnings.push_back(
          {side.label, "pieces", std::to_string(faded) + " of its " + std::to_string(pieces) + " pieces " + verb});
    }
    return faded;
  };
  std::vector<bool> sourceMatched(static_cast<std::size_t>(sourcePieces), false);
  for (int i : matchedSources) sourceMatched[static_cast<std::size_t>(i)] = true;
  r.fadingPieces = fadePieces(s, sourcePieces, sourceMatched, source, "have no partner and fade out") +
                   fadePieces(t, targetPieces, targetMatched, target, "have no partner and fade in");

  // Pins belong to the matched piece whose source outline is nearest.
  std::vector<std::vector<TransitionPin>> piecePins(static_cast<std::size_t>(sourcePieces));
  for (const TransitionPin& pin : pins) {
    const Complex p(pin.source.x + source.placement.x, pin.source.y + source.placement.y);
    int best = matchedSources.front();
    for (int i : matchedSources) {
      if (distanceToLoop(s, sourceLoops[static_cast<std::size_t>(i)], p) <
          distanceToLoop(s, sourceLoops[static_cast<std::size_t>(best)], p)) {
        best = i;
      }
    }
    piecePins[static_cast<std::size_t>(best)].push_back(pin);
  }

  // Each matched pair morphs on its own.
  std::vector<PieceMorph> morphs;
  for (int i : matchedSources) {
    useLoop(s, sourceLoops[static_cast<std::size_t>(i)]);
    useLoop(t, targetLoops[static_cast<std::size_t>(partner[static_cast<std::size_t>(i)])]);
    auto piece = buildPieceMorph(s, t, i, piecePins[static_cast<std::size_t>(i)], source, target, params, r.warnings);
    if (!piece) {
      if (matchedSources.size() == 1) return fallback(piece.error());
      Error why = piece.error();
      why.what = "piece " + std::to_string(morphs.size() + 1) + " of " + std::to_string(matchedSources.size()) + ": " +
                 why.what;
      return fallback(why);
    }
    morphs.push_back(std::move(*piece));
  }

  // The morph: every piece, one after the other.
  int nv = 0, nf = 0, outline = 0;
  for (const PieceMorph& m : morphs) {
    nv += m.domain.vertexCount();
    nf += m.domain.triangleCount();
    outline += static_cast<int>(m.loop.size());
  }
  TriMesh2 domain;
  domain.vertices.resize(nv, 2);
  domain.triangles.resize(nf, 3);
  Eigen::MatrixX2d y1(nv, 2);
  d.morphOutline.resize(outline);
  std::vector<int> morphOfSource(s.position.size(), -1), morphOfTarget(t.position.size(), -1);
  int vertexBase = 0, triangleBase = 0, outlineBase = 0;
  r.certified = true;
  for (PieceMorph& m : morphs) {
    const int n = m.domain.vertexCount();
    domain.vertices.middleRows(vertexBase, n) = m.domain.vertices;
    domain.triangles.middleRows(triangleBase, m.domain.triangleCount()) = m.domain.triangles.array() + vertexBase;
    y1.middleRows(vertexBase, n) = m.y1;
    for (std::size_t k = 0; k < m.loop.size(); ++k)
      d.morphOutline[outlineBase + static_cast<int>(k)] = m.loop[k] + vertexBase;
    for (std::size_t g = 0; g < m.ofSource.size(); ++g) {
      if (m.ofSource[g] >= 0) morphOfSource[g] = m.ofSource[g] + vertexBase;
    }
    for (std::size_t g = 0; g < m.ofTarget.size(); ++g) {
      if (m.ofTarget[g] >= 0) morphOfTarget[g] = m.ofTarget[g] + vertexBase;
    }
    if (m.certified) {
      const BdhBuildReport& b = m.bdh.report;
      r.residual.max = std::max(r.residual.max, b.keyframes[1].residual.max);
      r.residual.rms = std::max(r.residual.rms, b.keyframes[1].residual.rms);
      r.envelope.merge(b.keyframes[0].certificate.boundary);
      r.envelope.merge(b.keyframes[1].certificate.boundary);
    } else {
      r.certified = false;
      r.warnings.push_back({source.label, "morph",
                            "no certified BDH fit (" + m.uncertified +
                                "); the fold-free keyframe's own differentials interpolate instead"});
    }
    r.pieces.push_back(m.report);
    d.pieces.push_back({vertexBase,
                        n,
                        outlineBase,
                        static_cast<int>(m.loop.size()),
                        PieceInterpolation::kBdh,
                        std::move(m.bdh.transition),
                        {}});
    vertexBase += n;
    triangleBase += m.domain.triangleCount();
    outlineBase += static_cast<int>(m.loop.size());
  }
  d.morphTriangles = domain.triangles;
  d.morphUvSource = domain.vertices;
  d.morphUvSource.col(0).array() -= source.placement.x;
  d.morphUvSource.col(1).array() -= source.placement.y;
  d.morphUvTarget = y1;
  d.morphUvTarget.col(0).array() -= target.placement.x;
  d.morphUvTarget.col(1).array() -= target.placement.y;
  const std::vector<int> outlineVertices(d.morphOutline.data(), d.morphOutline.data() + d.morphOutline.size());
  d.sourceMargin = marginLayer(s, source, kMarginGroup, morphOfSource, outlineVertices, domain.vertices);
  d.targetMargin = marginLayer(t, target, kMarginGroup, morphOfTarget, outlineVertices, y1);
  d.sourceFade = marginLayer(s, source, kFadeGroup, morphOfSource, outlineVertices, domain.vertices);
  d.targetFade = marginLayer(t, target, kFadeGroup, morphOfTarget, outlineVertices, y1);
  r.morphPieces = static_cast<int>(d.pieces.size());
  r.morphVertices = nv;
  r.morphTriangles = domain.triangleCount();
  r.marginVertices = d.sourceMargin.vertexCount() + d.targetMargin.vertexCount();
  finish(TransitionKind::Morph, "");
  measure(build, domain, params);
  auto remeasured = [&](TransitionBuild alternative) {
    alternative.report.meshEnvelope = {};
    alternative.report.sampled = {};
    alternative.report.flippedTriangles = 0;
    alternative.report.flippedMorphTriangles = 0;
    alternative.report.flippedFrames = 0;
    alternative.report.seamGapPx = 0;
    measure(alternative, domain, params);
    return alternative;
  };
  const auto score = [](const TransitionReport& x) { return std::pair(x.flippedTriangles, x.envelopeExcess); };
  // Rounds of stiffenFolding while the frames fold, each from
  // the last (a round may fold more before the next mends it); the best kept.
  const auto stiffenWhileFolding = [&](TransitionBuild& best) {
    TransitionBuild current = best;
    for (int round = 0; round < kStiffeningRounds && best.report.flippedTriangles > 0; ++round) {
      if (!stiffenFolding(current.data, domain, params)) break;
      current = remeasured(std::move(current));
      if (score(current.report) < score(best.report)) best = current;
    }
  };
  // The tree integration is fast but, on a coarse mesh with strong distortion, less accurate than
  // edge least squares: if its frames leave the keyframe envelope or fold, keep least squares when
  // that does better.
  if (d.pieces.front().bdh.integration == BdhIntegration::kTree &&
      (r.envelopeExcess > 0.005 || r.flippedTriangles > 0)) {
    TransitionBuild alternative = build;
    for (MorphPiece& piece : alternative.data.pieces) piece.bdh.integration = BdhIntegration::kLeastSquares;
    alternative = remeasured(std::move(alternative));
    if (score(alternative.report) < score(build.report)) build = std::move(alternative);
  }
  // Certified keyframes can still fold in between: the fit's residual toward the exact keyframe is
  // blended in outside the certificate (real-art.md §4.5). Then the fold-free keyframes' own
  // differentials, when their frames fold less.
  if (build.report.flippedTriangles > 0 && build.report.certified) {
    TransitionBuild alternative = build;
    bool rebuilt = true;
    for (std::size_t k = 0; k < morphs.size() && rebuilt; ++k) {
      rebuilt = useOwnDifferentials(morphs[k], source.label).ok();
      if (rebuilt) alternative.data.pieces[k].bdh = std::move(morphs[k].bdh.transition);
    }
    if (rebuilt) {
      alternative.report.certified = false;
      for (std::size_t k = 0; k < morphs.size(); ++k) alternative.report.pieces[k] = morphs[k].report;
      alternative = remeasured(std::move(alternative));
      if (score(alternative.report) < score(build.report)) {
        alternative.report.warnings.push_back(
            {source.label, "morph",
             "the certified BDH frames fold; the fold-free keyframe's own differentials interpolate instead"});
        build = std::move(alternative);
      }
    }
  }
  // Own differentials that fold a few triangles: their edge least squares puts the blend's
  // incompatibility where the weights are small. Stiffening the folding triangles' edges moves it
  // to neighbours with more slack (iteratively reweighted; the data format already has the weights).
  if (build.report.flippedTriangles > 0 && !build.report.certified) {
    stiffenWhileFolding(build);
  }
  // Still folding: ARAP between the fold-free keyframes (per-triangle rotations and stretches, one
  // solve per frame) follows a sharply creased keyframe where blending differentials per vertex
  // smears the crease; on real art it is fold-free on most pairs where the others fold.
  if (build.report.flippedTriangles > 0) {
    TransitionBuild alternative = build;
    alternative.report.certified = false;
    for (std::size_t k = 0; k < morphs.size(); ++k) {
      MorphPiece& piece = alternative.data.pieces[k];
      piece.interpolation = PieceInterpolation::kArap;
      piece.bdh = {};  // its keyframes are the morph UVs: the rest positions and the fold-free map
      alternative.report.pieces[k].interpolation = "arap";
      alternative.report.pieces[k].certified = false;
    }
    alternative = remeasured(std::move(alternative));
    // ARAP that folds a few triangles: stiffened as the own differentials are (their weight in
    // the fit).
    stiffenWhileFolding(alternative);
    if (score(alternative.report) < score(build.report)) {
      alternative.report.warnings.push_back(
          {source.label, "morph",
           "neither certified BDH frames nor the fold-free keyframe's own differentials stay fold-free; ARAP "
           "interpolates the fold-free keyframe instead"});
      build = std::move(alternative);
    }
  }
  // A morph whose sampled frames fold is not kept: the picture would tear where the user looks.
  if (build.report.flippedTriangles > 0) {
    const TransitionReport measured = build.report;
    TransitionBuild folded;
    fillDrawings(folded.data, source, target);
    folded.report = measured;
    folded.report.certified = false;
    folded.data.kind = folded.report.kind = TransitionKind::CrossFade;
    folded.data.reason = folded.report.reason =
        source.label + ": morph: the morph still folds " + std::to_string(measured.flippedTriangles) + " triangles (" +
        std::to_string(measured.flippedMorphTriangles) + " of the morph, the others of margins or " +
        "fading pieces) at " + std::to_string(measured.flippedFrames) + " of the sampled frames";
    return folded;
  }
  certifyEveryFrame(build, source.label);
  return build;
}

}  // namespace standee::authoring
