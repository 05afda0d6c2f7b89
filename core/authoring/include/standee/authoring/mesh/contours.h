// Contours of an image's alpha, grouped into components with holes, cleaned of specks and
// simplified without self-intersection: either marching squares with sub-pixel edges (centred on
// the threshold) or the outline of the pixel squares themselves, simplified outward only.
//
// Coordinates are drawing pixels: x to the right, y down, pixel (i, j) covering [i, i+1) x [j, j+1)
// with its sample at the centre (i + 0.5, j + 0.5). Orientation is the sign of the shoelace area
// of the (x, y) values as stored: outer rings have positive area ("CCW"), holes negative ("CW").
// (On a y-down screen positive area looks clockwise; what matters is that every stage — contours,
// meshes, BDH — uses the same (x, y) frame.)
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "standee/runtime/image.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

/// A closed polygon, no repeated end point.
struct Ring {
  std::vector<Vec2> points;
};

/// One connected piece of the shape: an outer ring and the holes inside it.
struct ContourComponent {
  Ring outer;
  std::vector<Ring> holes;
};

/// Where an outline runs relative to the pixels at least as opaque as the threshold.
enum class OutlineMode : std::uint8_t {
  /// Marching squares through the pixel centres at the threshold, simplified within maxDeviationPx
  /// on both sides: the outline runs through the edge pixels, so part of each is left out (a
  /// convex staircase corner loses 1/8 px², a one-pixel diagonal line about half its area).
  Centred,
  /// Around S, the union of the closed pixel squares with alpha >= threshold, simplified outward
  /// only (real-art.md §6): every pixel square of S lies inside the outline, which spills at most
  /// outwardSpillPx past S. S is first cleaned: pieces (8-connected: pixels touching at a corner
  /// belong together) smaller than minAreaPx are dropped, holes (4-connected) smaller than it are
  /// filled. A piece's outline is traced along the pixel edges (outer rings CCW, holes CW); its
  /// corners may then sit where they are or pushed out diagonally, away from S, by 0.05, 0.2 or
  /// 0.4 px along each axis (a corner where two pixels touch only diagonally always at least 0.05:
  /// the piece is one ring with a neck there, not a ring touching itself). Of the rings through kept
  /// corners whose every edge
  ///  - stays out of S's interior (it may run along S's edges and touch its corners),
  ///  - has every point within outwardSpillPx of its own piece (sampled every 0.25 px) and, where
  ///    another piece is near, within 0.45 x the distance to that piece, so the outlines of
  ///    neighbouring pieces keep apart,
  ///  - replaces a stretch of S's outline (its end corners included) that lies on S's side of the
  ///    edge and within twice outwardSpillPx of it (a notch deeper than that is followed, not
  ///    bridged),
  /// the one with the fewest edges is taken (then the least total offset). Rings stay simple,
  /// disjoint and 0.05 px apart (corners restored where they would not); holes shrink. A piece
  /// whose outline would spill over more than 8 % of its area (thin diagonal lines) is simplified
  /// again with half the spill, a quarter, then none (the pixel edges).
  Outward,
};

struct ContourParams {
  int alphaThreshold = 128;     ///< A pixel is inside where alpha >= this (1..255).
  double minAreaPx = 4.0;       ///< Components and holes smaller than this (px²) are dropped.
  double maxDeviationPx = 0.5;  ///< Centred: simplification tolerance; 0 keeps every marching-squares point.
  OutlineMode mode = OutlineMode::Centred;
  /// Outward: how far the outline may run past the pixel squares; S's own outline may lie up to
  /// twice that inside it. 0 keeps the pixel edges exactly. The outer line of a staircase of slope
  /// 1:n runs up to n/sqrt(n²+1) px from S (0.71, 0.89, 0.95 for n = 1, 2, 3): 0.95 lets those
  /// and smooth anti-aliased edges become long straight edges (at 0.75, 1:2 and 1:3 steps stay
  /// steps, and a smooth 1x edge keeps twice the vertices).
  double outwardSpillPx = 0.95;
};

/// Signed shoelace area of a ring (positive = CCW in the stored frame).
double signedArea(const Ring& ring);

/// Exact marching-squares rings of alpha >= threshold (no cleaning, no simplification): outer
/// rings CCW, holes CW, ambiguous saddles resolved by the cell's mean.
std::vector<Ring> traceAlphaRings(const Image& image, int alphaThreshold);

/// The outline of S (the union of the closed pixel squares with alpha >= threshold) along the
/// pixel edges, corners only (no simplification): outer rings CCW, holes CW, pixels that touch at
/// a corner joined there (the ring passes that corner twice). Pieces and holes smaller than
/// minAreaPx (px²) are dropped and filled first, as in OutlineMode::Outward.
std::vector<Ring> tracePixelRings(const Image& image, int alphaThreshold, double minAreaPx = 0);

/// The full pipeline: trace (params.mode), drop specks and pin-holes, group holes into their outer
/// rings, simplify (within maxDeviationPx, or outward) while keeping every ring simple and rings
/// disjoint.
std::vector<ContourComponent> traceAlphaContours(const Image& image, const ContourParams& params = {});

/// True when no two edges of the given rings cross or touch (adjacent edges of a ring excepted).
bool ringsAreSimple(const std::vector<const Ring*>& rings);

/// Largest distance from any point of `a`'s edges (sampled every `step` px) to the polyline set
/// `b` (closed rings), and the same from b to a: the symmetric Hausdorff distance, approximated.
double ringsHausdorffDistance(const std::vector<Ring>& a, const std::vector<Ring>& b, double step = 0.25);

/// Nearest-point queries against the edges of a set of rings (a uniform grid inside), for
/// distances from many points to a long outline.
class RingDistanceIndex {
 public:
  explicit RingDistanceIndex(const std::vector<Ring>& rings, double cellPx = 8.0);
  ~RingDistanceIndex();
  RingDistanceIndex(const RingDistanceIndex&) = delete;
  RingDistanceIndex& operator=(const RingDistanceIndex&) = delete;
  /// Distance to the nearest edge and the nearest point on it (infinite if there are no rings).
  [[nodiscard]] std::pair<double, Vec2> nearest(Vec2 p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace standee::authoring
