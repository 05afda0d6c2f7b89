// Marching squares, ring cleaning and intersection-free simplification.
#include "standee/authoring/mesh/contours.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <unordered_map>

namespace standee::authoring {
namespace {

Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }

double pointSegmentDistance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a, ap = p - a;
  const double length2 = dot(ab, ab);
  const double t = length2 > 0 ? std::clamp(dot(ap, ab) / length2, 0.0, 1.0) : 0.0;
  const Vec2 closest{a.x + ab.x * t, a.y + ab.y * t};
  return std::hypot(p.x - closest.x, p.y - closest.y);
}

int orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double value = cross(b - a, c - a);
  return value > 0 ? 1 : (value < 0 ? -1 : 0);
}

bool onSegment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

bool segmentsIntersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) || (o3 == 0 && onSegment(c, d, a)) ||
         (o4 == 0 && onSegment(c, d, b));
}

// Uniform grid over segments, for intersection and distance queries on large contours.
class SegmentGrid {
 public:
  struct Segment {
    Vec2 a, b;
    int ring;
    int index;  // segment index within its ring (segment i joins point i and i+1)
  };

  SegmentGrid(std::vector<Segment> segments, double cell) : segments_(std::move(segments)), cell_(cell) {
    for (const Segment& s : segments_) {
      minX_ = std::min({minX_, s.a.x, s.b.x});
      minY_ = std::min({minY_, s.a.y, s.b.y});
    }
    for (std::size_t i = 0; i < segments_.size(); ++i) {
      const Segment& s = segments_[i];
      forCells(std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y), std::max(s.a.x, s.b.x), std::max(s.a.y, s.b.y),
               [&](long long key) { cells_[key].push_back(static_cast<int>(i)); });
    }
  }

  [[nodiscard]] const std::vector<Segment>& segments() const { return segments_; }

  // Calls f(j) for every segment j sharing a cell with the box (may repeat j).
  template <class F>
  void near(double x0, double y0, double x1, double y1, F&& f) const {
    forCells(x0, y0, x1, y1, [&](long long key) {
      auto it = cells_.find(key);
      if (it == cells_.end()) return;
      for (int j : it->second) f(j);
    });
  }

  [[nodiscard]] double distance(Vec2 p, double searchRadius) const {
    double best = std::numeric_limits<double>::infinity();
    for (double r = searchRadius;; r *= 2) {
      near(p.x - r, p.y - r, p.x + r, p.y + r,
           [&](int j) { best = std::min(best, pointSegmentDistance(p, segments_[j].a, segments_[j].b)); });
      if (best <= r || r > 1e7) return best;
    }
  }

 private:
  template <class F>
  void forCells(double x0, double y0, double x1, double y1, F&& f) const {
    const auto cx0 = static_cast<long long>(std::floor((x0 - minX_) / cell_));
    const auto cy0 = static_cast<long long>(std::floor((y0 - minY_) / cell_));
    const auto cx1 = static_cast<long long>(std::floor((x1 - minX_) / cell_));
    const auto cy1 = static_cast<long long>(std::floor((y1 - minY_) / cell_));
    for (long long cy = cy0; cy <= cy1; ++cy) {
      for (long long cx = cx0; cx <= cx1; ++cx) f(cy * 1000003LL + cx);
    }
  }

  std::vector<Segment> segments_;
  double cell_;
  double minX_ = std::numeric_limits<double>::infinity();
  double minY_ = std::numeric_limits<double>::infinity();
  std::unordered_map<long long, std::vector<int>> cells_;
};

std::vector<SegmentGrid::Segment> segmentsOf(const std::vector<const Ring*>& rings) {
  std::vector<SegmentGrid::Segment> segments;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const auto& pts = rings[r]->points;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      segments.push_back({pts[i], pts[(i + 1) % pts.size()], static_cast<int>(r), static_cast<int>(i)});
    }
  }
  return segments;
}

// Pairs of intersecting segments (as indices into grid.segments()), adjacent ring edges excepted;
// with a clearance, segments closer than it count too.
std::vector<std::pair<int, int>> intersections(const SegmentGrid& grid, const std::vector<const Ring*>& rings,
                                               double clearance = 0) {
  std::vector<std::pair<int, int>> found;
  const auto& segments = grid.segments();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    grid.near(std::min(s.a.x, s.b.x) - clearance, std::min(s.a.y, s.b.y) - clearance,
              std::max(s.a.x, s.b.x) + clearance, std::max(s.a.y, s.b.y) + clearance, [&](int j) {
                if (j <= static_cast<int>(i)) return;
                const auto& t = segments[static_cast<std::size_t>(j)];
                if (s.ring == t.ring) {
                  const int n = static_cast<int>(rings[static_cast<std::size_t>(s.ring)]->points.size());
                  const int gap = std::abs(s.index - t.index);
                  if (gap == 1 || gap == n - 1) return;  // neighbours share an endpoint
                }
                const bool close =
                    clearance > 0 &&
                    std::min({pointSegmentDistance(s.a, t.a, t.b), pointSegmentDistance(s.b, t.a, t.b),
                              pointSegmentDistance(t.a, s.a, s.b), pointSegmentDistance(t.b, s.a, s.b)}) < clearance;
                if (close || segmentsIntersect(s.a, s.b, t.a, t.b)) found.emplace_back(static_cast<int>(i), j);
              });
  }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  return found;
}

bool pointInRing(Vec2 p, const Ring& ring) {
  bool inside = false;
  const auto& pts = ring.points;
  for (std::size_t i = 0, j = pts.size() - 1; i < pts.size(); j = i++) {
    if ((pts[i].y > p.y) != (pts[j].y > p.y) &&
        p.x < (pts[j].x - pts[i].x) * (p.y - pts[i].y) / (pts[j].y - pts[i].y) + pts[i].x) {
      inside = !inside;
    }
  }
  return inside;
}

// ---- simplification ---------------------------------------------------------------------------
// A simplified ring is a subset of its original points (kept[i]); spans between kept points are
// refined by inserting the farthest original point until within tolerance and intersection-free.

struct Simplified {
  const Ring* original;
  std::vector<bool> kept;
  std::vector<Vec2> shift;  // where set (outward outlines): kept point i sits at original i + shift i
};

// Farthest original point strictly between kept indices a and b (cyclic), and its distance.
std::pair<int, double> farthestInSpan(const Ring& ring, int a, int b) {
  const auto& pts = ring.points;
  const int n = static_cast<int>(pts.size());
  int best = -1;
  double bestDistance = -1;
  for (int i = (a + 1) % n; i != b; i = (i + 1) % n) {
    const double d = pointSegmentDistance(pts[static_cast<std::size_t>(i)], pts[static_cast<std::size_t>(a)],
                                          pts[static_cast<std::size_t>(b)]);
    if (d > bestDistance) {
      bestDistance = d;
      best = i;
    }
  }
  return {best, bestDistance};
}

void douglasPeucker(const Ring& ring, int a, int b, double tolerance, std::vector<bool>& kept) {
  // Iterative: a stack of spans to examine.
  std::vector<std::pair<int, int>> stack{{a, b}};
  while (!stack.empty()) {
    auto [from, to] = stack.back();
    stack.pop_back();
    auto [index, distance] = farthestInSpan(ring, from, to);
    if (index >= 0 && distance > tolerance) {
      kept[static_cast<std::size_t>(index)] = true;
      stack.emplace_back(from, index);
      stack.emplace_back(index, to);
    }
  }
}

Ring keptRing(const Simplified& s) {
  Ring ring;
  for (std::size_t i = 0; i < s.kept.size(); ++i) {
    if (!s.kept[i]) continue;
    const Vec2 p = s.original->points[i];
    ring.points.push_back(s.shift.empty() ? p : Vec2{p.x + s.shift[i].x, p.y + s.shift[i].y});
  }
  return ring;
}

// Repair: while simplified edges cross, `restore(s, a, b, round)` puts back original points of
// each crossing span (kept indices a -> b, cyclic) and says whether it changed anything.
template <class Restore>
std::vector<Ring> repairCrossings(std::vector<Simplified>& simplified, Restore&& restore, double clearance = 0) {
  for (int round = 0; round < 64; ++round) {
    std::vector<Ring> current;
    for (const auto& s : simplified) current.push_back(keptRing(s));
    std::vector<const Ring*> pointers;
    for (const auto& r : current) pointers.push_back(&r);
    const SegmentGrid grid(segmentsOf(pointers), 8.0);
    const auto crossing = intersections(grid, pointers, clearance);
    if (crossing.empty()) return current;
    bool changed = false;
    for (auto [i, j] : crossing) {
      for (int segmentIndex : {i, j}) {
        const auto& segment = grid.segments()[static_cast<std::size_t>(segmentIndex)];
        Simplified& s = simplified[static_cast<std::size_t>(segment.ring)];
        // Map the simplified segment back to its original span.
        std::vector<int> keptIndices;
        for (std::size_t k = 0; k < s.kept.size(); ++k) {
          if (s.kept[k]) keptIndices.push_back(static_cast<int>(k));
        }
        const int a = keptIndices[static_cast<std::size_t>(segment.index)];
        const int b = keptIndices[(static_cast<std::size_t>(segment.index) + 1) % keptIndices.size()];
        if (restore(s, a, b, round)) changed = true;
      }
    }
    if (!changed) return current;  // original rings themselves touch; nothing more to restore
  }
  std::vector<Ring> current;
  for (const auto& s : simplified) current.push_back(keptRing(s));
  return current;
}

std::vector<Ring> simplifyAll(const std::vector<const Ring*>& rings, double maxTolerance) {
  std::vector<Simplified> simplified;
  for (const Ring* ring : rings) {
    // Thin features (a 1 px line) can collapse within the tolerance: halve it for a ring until
    // its area is kept within 2 % (or 1 px²).
    const double exactArea = std::abs(signedArea(*ring));
    for (double tolerance = maxTolerance;; tolerance /= 2) {
      const auto& pts = ring->points;
      const int n = static_cast<int>(pts.size());
      Simplified s{ring, std::vector<bool>(pts.size(), tolerance <= 0), {}};
      if (tolerance > 0) {
        // Anchors: point 0 and the point farthest from it.
        int far = 0;
        double farDistance = -1;
        for (int i = 0; i < n; ++i) {
          const double d =
              std::hypot(pts[static_cast<std::size_t>(i)].x - pts[0].x, pts[static_cast<std::size_t>(i)].y - pts[0].y);
          if (d > farDistance) {
            farDistance = d;
            far = i;
          }
        }
        s.kept[0] = true;
        s.kept[static_cast<std::size_t>(far)] = true;
        douglasPeucker(*ring, 0, far, tolerance, s.kept);
        douglasPeucker(*ring, far, 0, tolerance, s.kept);
        // A ring needs three points; take the farthest from the anchor line.
        if (std::count(s.kept.begin(), s.kept.end(), true) < 3) {
          auto [index, distance] = farthestInSpan(*ring, far, 0);
          if (index < 0 || distance <= 0) std::tie(index, distance) = farthestInSpan(*ring, 0, far);
          if (index >= 0) s.kept[static_cast<std::size_t>(index)] = true;
        }
      }
      const double keptArea = std::abs(signedArea(keptRing(s)));
      if (tolerance > 0.02 && std::abs(keptArea - exactArea) > std::max(1.0, 0.02 * exactArea)) continue;
      simplified.push_back(std::move(s));
      break;
    }
  }
  // Put back the farthest original point of each crossing span.
  return repairCrossings(simplified, [](Simplified& s, int a, int b, int) {
    auto [index, distance] = farthestInSpan(*s.original, a, b);
    (void)distance;
    if (index < 0 || s.kept[static_cast<std::size_t>(index)]) return false;
    s.kept[static_cast<std::size_t>(index)] = true;
    return true;
  });
}

// ---- outward outlines (OutlineMode::Outward) ----------------------------------------------------

// S after cleaning: the piece (8-connected component) of every pixel, -1 outside S.
struct PixelPieces {
  int width = 0, height = 0;
  std::vector<int> piece;

  [[nodiscard]] int at(int x, int y) const {
    return x < 0 || y < 0 || x >= width || y >= height
               ? -1
               : piece[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
  [[nodiscard]] bool inside(int x, int y) const { return at(x, y) >= 0; }
};

// Labels connected pixels for which `member` holds (8- or 4-connected); returns the label of
// every pixel (-1 where not a member) and the pixel count of every label.
template <class Member>
std::vector<int> labelPixels(int w, int h, bool eightConnected, Member&& member, std::vector<int>& counts) {
  std::vector<int> label(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), -1);
  auto index = [w](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
  };
  std::vector<std::pair<int, int>> stack;
  for (int y0 = 0; y0 < h; ++y0) {
    for (int x0 = 0; x0 < w; ++x0) {
      if (label[index(x0, y0)] >= 0 || !member(x0, y0)) continue;
      const int next = static_cast<int>(counts.size());
      counts.push_back(0);
      label[index(x0, y0)] = next;
      stack.emplace_back(x0, y0);
      while (!stack.empty()) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        ++counts.back();
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || (!eightConnected && dx != 0 && dy != 0)) continue;
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h || label[index(nx, ny)] >= 0 || !member(nx, ny)) continue;
            label[index(nx, ny)] = next;
            stack.emplace_back(nx, ny);
          }
        }
      }
    }
  }
  return label;
}

PixelPieces cleanedPieces(const Image& image, int threshold, double minAreaPx) {
  const int w = image.width, h = image.height;
  PixelPieces out{w, h, {}};
  std::vector<int> counts;
  std::vector<int> label = labelPixels(
      w, h, true, [&](int x, int y) { return image.alpha(x, y) >= threshold; }, counts);
  // Specks out; the remaining pieces numbered densely.
  std::vector<int> renumber(counts.size(), -1);
  int pieces = 0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    if (counts[k] >= minAreaPx) renumber[k] = pieces++;
  }
  for (int& l : label) l = l >= 0 ? renumber[static_cast<std::size_t>(l)] : -1;
  // Pin-holes in: transparent 4-connected regions off the image border smaller than minAreaPx
  // become part of the piece around them.
  std::vector<int> holeCounts;
  const std::vector<int> holes = labelPixels(
      w, h, false,
      [&](int x, int y) {
        return label[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] < 0;
      },
      holeCounts);
  std::vector<bool> open(holeCounts.size(), false);  // touches the border: the outside, not a hole
  for (int x = 0; x < w; ++x) {
    for (int y : {0, h - 1}) {
      const int l = holes[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
      if (l >= 0) open[static_cast<std::size_t>(l)] = true;
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x : {0, w - 1}) {
      const int l = holes[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
      if (l >= 0) open[static_cast<std::size_t>(l)] = true;
    }
  }
  std::vector<int> holePiece(holeCounts.size(), -1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int l = holes[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
      if (l < 0 || open[static_cast<std::size_t>(l)] || holeCounts[static_cast<std::size_t>(l)] >= minAreaPx) continue;
      if (holePiece[static_cast<std::size_t>(l)] < 0) {
        for (auto [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
          const int nx = x + dx, ny = y + dy;
          if (nx >= 0 && ny >= 0 && nx < w && ny < h) {
            const int p =
                label[static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nx)];
            if (p >= 0) holePiece[static_cast<std::size_t>(l)] = p;
          }
        }
      }
    }
  }
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (holes[i] >= 0 && holePiece[static_cast<std::size_t>(holes[i])] >= 0)
      label[i] = holePiece[static_cast<std::size_t>(holes[i])];
  }
  out.piece = std::move(label);
  return out;
}

// One ring of S's outline along the pixel edges: its corners; at each the miter, the sum of the
// outward normals of its two edges (components +-1: diagonally away from S, into the transparent
// pixel beside a reflex corner); and whether two pixels of S touch only diagonally there.
struct PixelRing {
  Ring ring;
  std::vector<Vec2> miter;
  std::vector<bool> pinch;
  int piece = -1;
};

// Crack following with the inside on the left; at a corner where two inside pixels touch only
// diagonally the ring turns right, which joins them (8-connectivity of the inside, 4 of the rest).
// `pieceAt(x, y)` is the piece of a pixel, -1 outside (and off the image).
template <class PieceAt>
std::vector<PixelRing> traceCracks(int w, int h, PieceAt&& pieceAt) {
  // Directions 0: +x, 1: +y, 2: -x, 3: -y. Lattice point (x, y), 0 <= x <= w, 0 <= y <= h.
  static constexpr int kDx[4] = {1, 0, -1, 0}, kDy[4] = {0, 1, 0, -1};
  auto inside = [&](int x, int y) { return pieceAt(x, y) >= 0; };
  const std::size_t stride = static_cast<std::size_t>(w) + 1;
  auto id = [stride](int x, int y) { return static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x); };
  std::vector<std::uint8_t> outgoing(stride * (static_cast<std::size_t>(h) + 1), 0), visited(outgoing.size(), 0);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      if (!inside(i, j)) continue;
      if (!inside(i, j - 1)) outgoing[id(i, j)] |= 1 << 0;          // top edge, +x
      if (!inside(i + 1, j)) outgoing[id(i + 1, j)] |= 1 << 1;      // right edge, +y
      if (!inside(i, j + 1)) outgoing[id(i + 1, j + 1)] |= 1 << 2;  // bottom edge, -x
      if (!inside(i - 1, j)) outgoing[id(i, j + 1)] |= 1 << 3;      // left edge, -y
    }
  }
  std::vector<PixelRing> rings;
  for (int y0 = 0; y0 <= h; ++y0) {
    for (int x0 = 0; x0 <= w; ++x0) {
      for (int d0 = 0; d0 < 4; ++d0) {
        if (!(outgoing[id(x0, y0)] & (1 << d0)) || (visited[id(x0, y0)] & (1 << d0))) continue;
        PixelRing ring;
        // The pixel on the left of the first edge: the ring's piece.
        static constexpr int kLeftX[4] = {0, -1, -1, 0}, kLeftY[4] = {0, 0, -1, -1};
        ring.piece = pieceAt(x0 + kLeftX[d0], y0 + kLeftY[d0]);
        int x = x0, y = y0, d = d0;
        visited[id(x, y)] |= static_cast<std::uint8_t>(1 << d);
        while (true) {
          x += kDx[d];
          y += kDy[d];
          const std::uint8_t out = outgoing[id(x, y)];
          int e = -1;
          bool pinch = false;
          for (int c = 0; c < 4; ++c) {
            if (out == (1 << c)) e = c;
          }
          if (e < 0) {  // two ways on: the right turn (numerically cross(d, e) < 0) joins the pixels
            pinch = true;
            for (int c = 0; c < 4; ++c) {
              if ((out & (1 << c)) && kDx[d] * kDy[c] - kDy[d] * kDx[c] < 0) e = c;
            }
          }
          if (e < 0) break;  // cannot happen on a closed boundary; stop safely
          if (e != d) {
            ring.ring.points.push_back({static_cast<double>(x), static_cast<double>(y)});
            // Right of a direction (dx, dy) is (dy, -dx): away from S.
            ring.miter.push_back({static_cast<double>(kDy[d] + kDy[e]), static_cast<double>(-kDx[d] - kDx[e])});
            ring.pinch.push_back(pinch);
          }
          if (x == x0 && y == y0 && e == d0) break;
          visited[id(x, y)] |= static_cast<std::uint8_t>(1 << e);
          d = e;
        }
        if (ring.ring.points.size() >= 3) rings.push_back(std::move(ring));
      }
    }
  }
  return rings;
}

// Where an outward outline's corners may sit: the lattice corner pushed out along its miter by
// one of these (px along each axis; a convex corner then lies t x sqrt(2) from S, a reflex one t).
// Points off the lattice let an edge pass outside a staircase's outermost corners and run on
// straight across several steps. A corner where pixels touch diagonally is never at 0 (the ring
// would touch itself there): its base is 0.05, a neck 2 x sqrt(2) x 0.05 px wide (wider necks
// cost a one-pixel diagonal line a rim of 2 x the offset per pixel).
constexpr std::array<double, 4> kCornerOffsets = {0.0, 0.05, 0.2, 0.4};

// Edges of outward rings keep at least this far apart (else corners are put back): nearly
// touching constraints are what breaks a floating-point mesher.
constexpr double kRingClearancePx = 0.05;

// The largest share of a piece's outline area over pixels outside S (issue 17: at most 10 %).
constexpr double kMaxSpillShare = 0.08;

int baseOffset(const PixelRing& r, int corner) { return r.pinch[static_cast<std::size_t>(corner)] ? 1 : 0; }

Vec2 cornerShift(const PixelRing& r, int corner, int offset) {
  const Vec2 m = r.miter[static_cast<std::size_t>(corner)];
  const double t = kCornerOffsets[static_cast<std::size_t>(offset)];
  return {m.x * t, m.y * t};
}

// The corridor an outward edge must keep to (OutlineMode::Outward in contours.h).
class OutwardCorridor {
 public:
  OutwardCorridor(const PixelPieces& pieces, double spill)
      : pieces_(pieces), spill_(spill), window_(std::max(1, static_cast<int>(std::ceil(1.25 * spill)))) {}

  // The edge a -> b of a ring of `piece` from near its corner `first` to near `last` (cyclic
  // indices into the lattice ring `ring`), replacing the corners in between.
  [[nodiscard]] bool admits(const Ring& ring, int first, Vec2 a, int last, Vec2 b, int piece) const {
    const auto& pts = ring.points;
    const int n = static_cast<int>(pts.size());
    const Vec2 ab = b - a;
    // S's outline from corner first to corner last (the end corners too: the edge must not cut
    // between a shifted end point and its own corner) lies on S's side, within twice the spill.
    for (int i = first;; i = (i + 1) % n) {
      const Vec2 p = pts[static_cast<std::size_t>(i)];
      if (cross(ab, p - a) < -1e-9 || pointSegmentDistance(p, a, b) > 2 * spill_) return false;
      if (i == last) break;
    }
    return !entersInside(a, b) && withinSpill(a, b, piece);
  }

 private:
  // True when some part of a -> b lies in the interior of S: the edge is cut at every pixel
  // line, and each piece is inside one pixel (or runs along an edge between two).
  [[nodiscard]] bool entersInside(Vec2 a, Vec2 b) const {
    std::vector<double> cuts{0.0, 1.0};
    auto addCuts = [&](double from, double to) {
      if (from == to) return;
      for (double k = std::ceil(std::min(from, to)); k <= std::max(from, to); k += 1.0)
        cuts.push_back((k - from) / (to - from));
    };
    addCuts(a.x, b.x);
    addCuts(a.y, b.y);
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      if (cuts[k + 1] - cuts[k] < 1e-12) continue;
      const double t = (cuts[k] + cuts[k + 1]) / 2;
      const Vec2 m{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
      const bool onColumnLine = m.x == std::round(m.x), onRowLine = m.y == std::round(m.y);
      const int i = static_cast<int>(std::floor(m.x)), j = static_cast<int>(std::floor(m.y));
      if (onColumnLine && onRowLine) continue;
      if (onColumnLine) {
        if (pieces_.inside(i - 1, j) && pieces_.inside(i, j)) return true;
      } else if (onRowLine) {
        if (pieces_.inside(i, j - 1) && pieces_.inside(i, j)) return true;
      } else if (pieces_.inside(i, j)) {
        return true;
      }
    }
    return false;
  }

  [[nodiscard]] bool withinSpill(Vec2 a, Vec2 b, int piece) const {
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    const int samples = std::max(1, static_cast<int>(std::ceil(length / 0.25)));
    for (int s = 0; s <= samples; ++s) {
      const double t = static_cast<double>(s) / samples;
      const Vec2 q{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
      double own = std::numeric_limits<double>::infinity(), other = own;
      const int qi = static_cast<int>(std::floor(q.x)), qj = static_cast<int>(std::floor(q.y));
      for (int j = qj - window_; j <= qj + window_; ++j) {
        for (int i = qi - window_; i <= qi + window_; ++i) {
          const int p = pieces_.at(i, j);
          if (p < 0) continue;
          const double dx = std::max({i - q.x, 0.0, q.x - (i + 1)}), dy = std::max({j - q.y, 0.0, q.y - (j + 1)});
          const double d = std::hypot(dx, dy);
          (p == piece ? own : other) = std::min(p == piece ? own : other, d);
        }
      }
      if (own > spill_) return false;
      if (std::isfinite(other) && own > 0.45 * (own + other)) return false;
    }
    return true;
  }

  const PixelPieces& pieces_;
  double spill_;
  int window_;  // pixels searched around a point: every square within 1.25 x the spill
};

// Keeps points of the span first -> last (kept indices, cyclic) until every edge is admitted,
// splitting at the farthest point like Douglas-Peucker; restored corners sit at their base.
void keepUntilAdmitted(Simplified& s, const PixelRing& r, int first, int last, const OutwardCorridor& corridor) {
  std::vector<std::pair<int, int>> stack{{first, last}};
  auto at = [&](int k) {
    const Vec2 p = s.original->points[static_cast<std::size_t>(k)], d = s.shift[static_cast<std::size_t>(k)];
    return Vec2{p.x + d.x, p.y + d.y};
  };
  while (!stack.empty()) {
    const auto [from, to] = stack.back();
    stack.pop_back();
    if (corridor.admits(*s.original, from, at(from), to, at(to), r.piece)) continue;
    const auto [index, distance] = farthestInSpan(*s.original, from, to);
    (void)distance;
    if (index < 0) continue;
    s.kept[static_cast<std::size_t>(index)] = true;
    s.shift[static_cast<std::size_t>(index)] = cornerShift(r, index, baseOffset(r, index));
    stack.emplace_back(from, index);
    stack.emplace_back(index, to);
  }
}

// Outward simplification of one ring: the fewest admitted edges from corner 0 round to it again
// (ties: the least total offset, i.e. the least spill), over the corners at each of their
// offsets (a shortest path in a DAG, Imai & Iri 1988). Spans are tried up to kMaxSpan corners,
// and stop after a few lengths that no offset admits.
Simplified simplifyOutward(const PixelRing& r, const OutwardCorridor& corridor) {
  const Ring& ring = r.ring;
  const int n = static_cast<int>(ring.points.size());
  constexpr int kOffsets = static_cast<int>(kCornerOffsets.size());
  constexpr int kMaxSpan = 64, kFailuresTolerated = 2;
  struct Best {
    int links = std::numeric_limits<int>::max();
    double offsetSum = 0;
    int from = -1, fromOffset = -1;
  };
  std::vector<Best> best(static_cast<std::size_t>(n + 1) * kOffsets);
  auto state = [](int corner, int offset) {
    return static_cast<std::size_t>(corner) * kOffsets + static_cast<std::size_t>(offset);
  };
  const int start = baseOffset(r, 0);
  auto position = [&](int corner, int offset) {
    const Vec2 p = ring.points[static_cast<std::size_t>(corner % n)], d = cornerShift(r, corner % n, offset);
    return Vec2{p.x + d.x, p.y + d.y};
  };
  best[state(0, start)].links = 0;
  for (int k = 0; k < n; ++k) {
    for (int o = 0; o < kOffsets; ++o) {
      const Best here = best[state(k, o)];
      if (here.links == std::numeric_limits<int>::max()) continue;
      const Vec2 a = position(k, o);
      int failures = 0;
      // (Never all the way round: an edge from a corner back to itself.)
      for (int j = k + 1; j <= std::min({n, k + kMaxSpan, k + n - 1}) && failures <= kFailuresTolerated; ++j) {
        bool any = false;
        const int first = j == n ? start : baseOffset(r, j % n), last = j == n ? start : kOffsets - 1;
        for (int o2 = first; o2 <= last; ++o2) {
          if (!corridor.admits(ring, k, a, j % n, position(j, o2), r.piece)) continue;
          any = true;
          Best& there = best[state(j, o2)];
          // Spill costs; at a diagonal contact a neck 0.57 px wide (offset 0.2) costs least,
          // narrower ones make needle triangles.
          const double t = kCornerOffsets[static_cast<std::size_t>(o2)];
          const double sum = here.offsetSum + (r.pinch[static_cast<std::size_t>(j % n)] ? std::abs(t - 0.2) : t);
          if (here.links + 1 < there.links || (here.links + 1 == there.links && sum < there.offsetSum)) {
            there = {here.links + 1, sum, k, o};
          }
        }
        failures = any ? 0 : failures + 1;
      }
    }
  }
  Simplified s{&ring, std::vector<bool>(ring.points.size(), false), std::vector<Vec2>(ring.points.size())};
  for (int k = 0; k < n; ++k) s.shift[static_cast<std::size_t>(k)] = cornerShift(r, k, baseOffset(r, k));
  if (best[state(n, start)].links < 3 || best[state(n, start)].links == std::numeric_limits<int>::max()) {
    // No admitted path (a spill too small for the corners' offsets; or fewer than three edges,
    // which cannot hold S's area): the outline of S itself.
    std::fill(s.kept.begin(), s.kept.end(), true);
    return s;
  }
  for (int k = n, o = start; k > 0;) {
    const Best& b = best[state(k, o)];
    s.kept[static_cast<std::size_t>(k % n)] = true;
    s.shift[static_cast<std::size_t>(k % n)] = cornerShift(r, k % n, o);
    o = b.fromOffset;
    k = b.from;
  }
  return s;
}

std::vector<ContourComponent> traceOutwardContours(const Image& image, const ContourParams& params) {
  const PixelPieces pieces = cleanedPieces(image, params.alphaThreshold, params.minAreaPx);
  std::vector<PixelRing> traced =
      traceCracks(pieces.width, pieces.height, [&](int x, int y) { return pieces.at(x, y); });
  // Every piece has one outer ring (positive area) and its holes.
  std::vector<int> outerOf;
  std::vector<std::vector<int>> holesOf;
  for (std::size_t k = 0; k < traced.size(); ++k) {
    const auto piece = static_cast<std::size_t>(traced[k].piece);
    if (piece >= outerOf.size()) {
      outerOf.resize(piece + 1, -1);
      holesOf.resize(piece + 1);
    }
    if (signedArea(traced[k].ring) > 0) {
      outerOf[piece] = static_cast<int>(k);
    } else {
      holesOf[piece].push_back(static_cast<int>(k));
    }
  }
  std::vector<const PixelRing*> all;
  for (std::size_t piece = 0; piece < outerOf.size(); ++piece) {
    if (outerOf[piece] < 0) continue;
    all.push_back(&traced[static_cast<std::size_t>(outerOf[piece])]);
    for (int k : holesOf[piece]) all.push_back(&traced[static_cast<std::size_t>(k)]);
  }
  std::vector<int> pieceOfRing;
  for (const PixelRing* r : all) pieceOfRing.push_back(r->piece);
  std::vector<double> piecePixels(outerOf.size(), 0.0);
  for (int p : pieces.piece) {
    if (p >= 0) piecePixels[static_cast<std::size_t>(p)] += 1;
  }
  // The spill, then half of it, a quarter, and none: a piece whose rim would take more than
  // kMaxSpillShare of its area (a one-pixel diagonal line: its covering ribbon is twice its area)
  // is simplified again with the next.
  constexpr int kLevels = 4;
  std::vector<std::unique_ptr<OutwardCorridor>> corridors;
  for (int level = 0; level < kLevels; ++level) {
    corridors.push_back(std::make_unique<OutwardCorridor>(
        pieces, level == kLevels - 1 ? 0.0 : params.outwardSpillPx / static_cast<double>(1 << level)));
  }
  std::vector<int> levelOf(all.size(), params.outwardSpillPx > 0 ? 0 : kLevels - 1);
  auto simplifyRing = [&](std::size_t k) {
    const PixelRing& r = *all[k];
    if (levelOf[k] < kLevels - 1) return simplifyOutward(r, *corridors[static_cast<std::size_t>(levelOf[k])]);
    Simplified exact{&r.ring, std::vector<bool>(r.ring.points.size(), true), std::vector<Vec2>(r.ring.points.size())};
    for (std::size_t i = 0; i < exact.shift.size(); ++i) {
      exact.shift[i] = cornerShift(r, static_cast<int>(i), baseOffset(r, static_cast<int>(i)));
    }
    return exact;
  };
  std::vector<Simplified> simplified;
  for (std::size_t k = 0; k < all.size(); ++k) simplified.push_back(simplifyRing(k));
  std::vector<Ring> rings;
  for (int attempt = 0;; ++attempt) {
    // Rings that would cross get corners back until they do not; late rounds put whole spans
    // back at their base offsets (the rings of S's outline, necks opened, are simple and disjoint).
    rings = repairCrossings(
        simplified,
        [&](Simplified& s, int a, int b, int round) {
          const auto k = static_cast<std::size_t>(&s - simplified.data());
          const PixelRing& r = *all[k];
          const int n = static_cast<int>(s.kept.size());
          if (round >= 16) {
            bool changed = false;
            for (int i = a;; i = (i + 1) % n) {
              const Vec2 base = cornerShift(r, i, baseOffset(r, i));
              Vec2& shift = s.shift[static_cast<std::size_t>(i)];
              changed = changed || !s.kept[static_cast<std::size_t>(i)] || shift.x != base.x || shift.y != base.y;
              s.kept[static_cast<std::size_t>(i)] = true;
              shift = base;
              if (i == b) break;
            }
            return changed;
          }
          const auto [index, distance] = farthestInSpan(*s.original, a, b);
          (void)distance;
          if (index < 0 || s.kept[static_cast<std::size_t>(index)]) return false;
          s.kept[static_cast<std::size_t>(index)] = true;
          s.shift[static_cast<std::size_t>(index)] = cornerShift(r, index, baseOffset(r, index));
          const OutwardCorridor& corridor = *corridors[static_cast<std::size_t>(levelOf[k])];
          keepUntilAdmitted(s, r, a, index, corridor);
          keepUntilAdmitted(s, r, index, b, corridor);
          return true;
        },
        kRingClearancePx);
    std::vector<double> pieceArea(outerOf.size(), 0.0);
    for (std::size_t k = 0; k < rings.size(); ++k) {
      pieceArea[static_cast<std::size_t>(pieceOfRing[k])] += signedArea(rings[k]);
    }
    bool again = false;
    for (std::size_t k = 0; k < rings.size(); ++k) {
      const auto piece = static_cast<std::size_t>(pieceOfRing[k]);
      if (levelOf[k] == kLevels - 1 || pieceArea[piece] - piecePixels[piece] <= kMaxSpillShare * pieceArea[piece]) {
        continue;
      }
      ++levelOf[k];
      simplified[k] = simplifyRing(k);
      again = true;
    }
    if (!again) break;
  }
  std::vector<ContourComponent> components;
  std::size_t next = 0;
  for (std::size_t piece = 0; piece < outerOf.size(); ++piece) {
    if (outerOf[piece] < 0) continue;
    ContourComponent component;
    component.outer = rings[next++];
    for (std::size_t h = 0; h < holesOf[piece].size(); ++h) component.holes.push_back(rings[next++]);
    components.push_back(std::move(component));
  }
  return components;
}

}  // namespace

double signedArea(const Ring& ring) {
  double area = 0;
  const auto& pts = ring.points;
  for (std::size_t i = 0, j = pts.size() - 1; i < pts.size(); j = i++) area += cross(pts[j], pts[i]);
  return area / 2;
}

std::vector<Ring> traceAlphaRings(const Image& image, int alphaThreshold) {
  const int w = image.width, h = image.height;
  const double level = alphaThreshold - 0.5;  // inside: alpha >= threshold, for integer alpha
  auto value = [&](int i, int j) -> double {
    return (i < 0 || j < 0 || i >= w || j >= h) ? 0.0 : static_cast<double>(image.alpha(i, j));
  };
  // Crossing edges are named by the sample they start from and their direction.
  const long long stride = static_cast<long long>(w) + 2;
  auto horizontal = [&](int i, int j) { return ((static_cast<long long>(j) + 1) * stride + (i + 1)) * 2; };
  auto vertical = [&](int i, int j) { return ((static_cast<long long>(j) + 1) * stride + (i + 1)) * 2 + 1; };
  auto crossingPoint = [&](int i0, int j0, int i1, int j1) {
    const double a = value(i0, j0), b = value(i1, j1);
    const double t = (level - a) / (b - a);
    return Vec2{i0 + 0.5 + t * (i1 - i0), j0 + 0.5 + t * (j1 - j0)};
  };
  struct Segment {
    long long end;
    Vec2 start;
  };
  std::unordered_map<long long, Segment> segments;
  for (int j = -1; j < h; ++j) {
    for (int i = -1; i < w; ++i) {
      // Corners in the cyclic order c0 (i,j), c1 (i+1,j), c2 (i+1,j+1), c3 (i,j+1): positive
      // orientation in the (x, y) frame.
      const int ci[4] = {i, i + 1, i + 1, i};
      const int cj[4] = {j, j, j + 1, j + 1};
      bool inside[4];
      int count = 0;
      for (int k = 0; k < 4; ++k) count += (inside[k] = value(ci[k], cj[k]) >= level);
      if (count == 0 || count == 4) continue;
      // Crossings along the cycle: edge k joins corner k and k+1.
      struct Crossing {
        long long id;
        Vec2 point;
        bool leaving;  // inside -> outside along the cycle
      };
      Crossing crossings[4];
      int n = 0;
      for (int k = 0; k < 4; ++k) {
        const int next = (k + 1) % 4;
        if (inside[k] == inside[next]) continue;
        long long id = 0;
        if (k == 0) id = horizontal(i, j);
        if (k == 1) id = vertical(i + 1, j);
        if (k == 2) id = horizontal(i, j + 1);
        if (k == 3) id = vertical(i, j);
        crossings[n++] = {id, crossingPoint(ci[k], cj[k], ci[next], cj[next]), inside[k]};
      }
      // Inside stays on the left: each segment runs from a leaving crossing to an entering one,
      // the next along the cycle (saddle joined through the centre) or the previous (split).
      const double centre = (value(ci[0], cj[0]) + value(ci[1], cj[1]) + value(ci[2], cj[2]) + value(ci[3], cj[3])) / 4;
      const bool joined = centre >= level;
      for (int k = 0; k < n; ++k) {
        if (!crossings[k].leaving) continue;
        const Crossing& to = joined || n == 2 ? crossings[(k + 1) % n] : crossings[(k + n - 1) % n];
        segments[crossings[k].id] = {to.id, crossings[k].point};
      }
    }
  }
  std::vector<Ring> rings;
  while (!segments.empty()) {
    Ring ring;
    const long long first = segments.begin()->first;
    long long at = first;
    while (true) {
      auto it = segments.find(at);
      if (it == segments.end()) break;  // cannot happen for closed level sets; stop safely
      ring.points.push_back(it->second.start);
      const long long next = it->second.end;
      segments.erase(it);
      if (next == first) break;
      at = next;
    }
    if (ring.points.size() >= 3) rings.push_back(std::move(ring));
  }
  // Deterministic order regardless of hash iteration: by first point, rotated to its smallest point.
  for (Ring& ring : rings) {
    auto smallest = std::min_element(ring.points.begin(), ring.points.end(),
                                     [](Vec2 a, Vec2 b) { return a.y < b.y || (a.y == b.y && a.x < b.x); });
    std::rotate(ring.points.begin(), smallest, ring.points.end());
  }
  std::sort(rings.begin(), rings.end(), [](const Ring& a, const Ring& b) {
    return a.points[0].y < b.points[0].y || (a.points[0].y == b.points[0].y && a.points[0].x < b.points[0].x);
  });
  return rings;
}

std::vector<Ring> tracePixelRings(const Image& image, int alphaThreshold, double minAreaPx) {
  const PixelPieces pieces = cleanedPieces(image, alphaThreshold, minAreaPx);
  std::vector<Ring> rings;
  for (PixelRing& r : traceCracks(pieces.width, pieces.height, [&](int x, int y) { return pieces.at(x, y); })) {
    rings.push_back(std::move(r.ring));
  }
  return rings;
}

std::vector<ContourComponent> traceAlphaContours(const Image& image, const ContourParams& params) {
  if (params.mode == OutlineMode::Outward) return traceOutwardContours(image, params);
  std::vector<Ring> rings = traceAlphaRings(image, params.alphaThreshold);
  std::vector<Ring> outers, holes;
  for (Ring& ring : rings) {
    const double area = signedArea(ring);
    if (std::abs(area) < params.minAreaPx) continue;
    (area > 0 ? outers : holes).push_back(std::move(ring));
  }
  // Each hole belongs to the smallest outer ring around it.
  std::vector<std::vector<Ring>> holesOf(outers.size());
  for (Ring& hole : holes) {
    int owner = -1;
    double ownerArea = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < outers.size(); ++k) {
      const double area = signedArea(outers[k]);
      if (area < ownerArea && pointInRing(hole.points[0], outers[k])) {
        owner = static_cast<int>(k);
        ownerArea = area;
      }
    }
    if (owner >= 0) holesOf[static_cast<std::size_t>(owner)].push_back(std::move(hole));
  }
  // Simplify every ring together, so that no two of them cross afterwards.
  std::vector<const Ring*> all;
  for (std::size_t k = 0; k < outers.size(); ++k) {
    all.push_back(&outers[k]);
    for (const Ring& hole : holesOf[k]) all.push_back(&hole);
  }
  std::vector<Ring> simplified = simplifyAll(all, params.maxDeviationPx);
  std::vector<ContourComponent> components;
  std::size_t next = 0;
  for (std::size_t k = 0; k < outers.size(); ++k) {
    ContourComponent component;
    component.outer = std::move(simplified[next++]);
    for (std::size_t hole = 0; hole < holesOf[k].size(); ++hole)
      component.holes.push_back(std::move(simplified[next++]));
    components.push_back(std::move(component));
  }
  return components;
}

bool ringsAreSimple(const std::vector<const Ring*>& rings) {
  const SegmentGrid grid(segmentsOf(rings), 8.0);
  return intersections(grid, rings).empty();
}

struct RingDistanceIndex::Impl {
  std::vector<SegmentGrid::Segment> segments;
  std::unique_ptr<SegmentGrid> grid;
  double cell;
};

RingDistanceIndex::RingDistanceIndex(const std::vector<Ring>& rings, double cellPx) : impl_(std::make_unique<Impl>()) {
  std::vector<const Ring*> pointers;
  for (const Ring& r : rings) pointers.push_back(&r);
  impl_->cell = cellPx;
  impl_->grid = std::make_unique<SegmentGrid>(segmentsOf(pointers), cellPx);
}

RingDistanceIndex::~RingDistanceIndex() = default;

std::pair<double, Vec2> RingDistanceIndex::nearest(Vec2 p) const {
  const auto& segments = impl_->grid->segments();
  double best = std::numeric_limits<double>::infinity();
  Vec2 at = p;
  if (segments.empty()) return {best, at};
  for (double r = impl_->cell;; r *= 2) {
    impl_->grid->near(p.x - r, p.y - r, p.x + r, p.y + r, [&](int j) {
      const auto& s = segments[static_cast<std::size_t>(j)];
      const Vec2 ab = s.b - s.a, ap = p - s.a;
      const double length2 = dot(ab, ab);
      const double t = length2 > 0 ? std::clamp(dot(ap, ab) / length2, 0.0, 1.0) : 0.0;
      const Vec2 q{s.a.x + ab.x * t, s.a.y + ab.y * t};
      const double d = std::hypot(p.x - q.x, p.y - q.y);
      if (d < best) {
        best = d;
        at = q;
      }
    });
    if (best <= r || r > 1e7) return {best, at};
  }
}

double ringsHausdorffDistance(const std::vector<Ring>& a, const std::vector<Ring>& b, double step) {
  auto oneWay = [step](const std::vector<Ring>& from, const std::vector<Ring>& to) {
    std::vector<const Ring*> pointers;
    for (const Ring& r : to) pointers.push_back(&r);
    const SegmentGrid grid(segmentsOf(pointers), 8.0);
    double worst = 0;
    for (const Ring& ring : from) {
      const auto& pts = ring.points;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Vec2 p = pts[i], q = pts[(i + 1) % pts.size()];
        const double length = std::hypot(q.x - p.x, q.y - p.y);
        const int samples = std::max(1, static_cast<int>(std::ceil(length / step)));
        for (int s = 0; s < samples; ++s) {
          const double t = static_cast<double>(s) / samples;
          worst = std::max(worst, grid.distance({p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t}, 2.0));
        }
      }
    }
    return worst;
  };
  if (a.empty() || b.empty()) return a.empty() && b.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  return std::max(oneWay(a, b), oneWay(b, a));
}

}  // namespace standee::authoring
