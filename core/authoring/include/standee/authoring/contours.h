// Contours of an image's alpha: marching squares with sub-pixel edges, grouped into components
// with holes, cleaned of specks and simplified without self-intersection.
//
// Coordinates are drawing pixels: x to the right, y down, pixel (i, j) covering [i, i+1) x [j, j+1)
// with its sample at the centre (i + 0.5, j + 0.5). Orientation is the sign of the shoelace area
// of the (x, y) values as stored: outer rings have positive area ("CCW"), holes negative ("CW").
// (On a y-down screen positive area looks clockwise; what matters is that every stage — contours,
// meshes, BDH — uses the same (x, y) frame.)
#pragma once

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

struct ContourParams {
  int alphaThreshold = 128;     ///< A pixel is inside where alpha >= this (1..255).
  double minAreaPx = 4.0;       ///< Components and holes smaller than this (px²) are dropped.
  double maxDeviationPx = 0.5;  ///< Simplification tolerance; 0 keeps every marching-squares point.
};

/// Signed shoelace area of a ring (positive = CCW in the stored frame).
double signedArea(const Ring& ring);

/// Exact marching-squares rings of alpha >= threshold (no cleaning, no simplification): outer
/// rings CCW, holes CW, ambiguous saddles resolved by the cell's mean.
std::vector<Ring> traceAlphaRings(const Image& image, int alphaThreshold);

/// The full pipeline: trace, drop specks and pin-holes, group holes into their outer rings,
/// simplify within maxDeviationPx while keeping every ring simple and rings disjoint.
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
