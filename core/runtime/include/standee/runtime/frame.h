// Per-frame evaluation: from a viewer position to a draw list (product.md §2.2).
// This first version snaps to the nearest view; transitions, parallax and tilt come with the
// runtime issue and keep this interface: a pure function of the pose, no allocation per frame.
#pragma once

#include <array>
#include <vector>

#include "standee/runtime/project.h"

namespace standee {

/// Signed azimuth of the viewer around a character, degrees in [0, 360): 0 in front (+z),
/// increasing toward the character's right side (-x). Uses atan2, so left and right differ
/// (the paper's arccos cannot tell them apart). Only the ground-plane components are used.
double signedAzimuthDeg(double viewerX, double viewerZ, double characterX = 0, double characterZ = 0);

/// The billboard plane's axes in the world (paper eq. 1 with the signed azimuth, and the
/// xi-attenuated tilt): `right` is the screen right of a viewer at that azimuth; `up` is world up
/// leaned back by tiltDeg about `right`, toward a camera above. A canvas point lands at
/// origin + right * (x + parallax - anchor.x) / ppu + up * (anchor.y - y) / ppu.
struct BillboardBasis {
  std::array<float, 3> right{1, 0, 0};
  std::array<float, 3> up{0, 1, 0};
};
BillboardBasis billboardBasis(double azimuthDeg, double tiltDeg);

/// Where a layer at depth `depthPx` toward the viewer of its view (λ/ζ·D, canvas pixels) moves
/// on its part's plane (docs/transitions.md, "Parallax"): `x` along the canvas x axis, `y` down
/// the canvas. The viewer is `azimuthFromViewDeg` round from the view's centre (a − a_c) and
/// `elevationDeg` above, the plane leans back by `tiltDeg`. x = d·sin(a − a_c) (eq. 2 with the
/// corrected sign); y = d·cos(a − a_c)·sin(e) / cos(e − tilt): the layer's displacement seen
/// along the camera's ray on the leaning plane, so that on screen it moves down by
/// d·cos(a − a_c)·sin(e), as a point that much nearer the viewer does.
struct LayerShift {
  double x = 0, y = 0;
};
/// A drawing made from above is foreshortened: a drawing of the ring (elevation E) shows a point
/// at height h and depth d at h·cos E − d·sin E above the anchor instead of h. `drawnAbove` is how
/// much of the shown drawing is from above (0 level, 1 the ring, between during a tilt, whose
/// drawing blends the two): its foreshortening is f = 1 − s + s·cos E and its lift s·sin E. The
/// renderers stretch the drawing back by 1 / f (drawingVerticalScale), and y becomes
/// d·cos(a − a_c)·(f·sin e / cos(e − tilt) − s·sin E), in the drawing's canvas pixels
/// (docs/transitions.md, "Elevation ring"); with s = 0 the formula above.
LayerShift layerShift(double depthPx, double azimuthFromViewDeg, double elevationDeg, double tiltDeg,
                      double drawnAbove = 0, double ringElevationDeg = 0);
/// 1 / f: how much longer a drawing is on its plane than on its canvas, vertically.
double drawingVerticalScale(double drawnAbove, double ringElevationDeg);
/// The plane seen from almost edge-on: the vertical shift's divisor cos(e − tilt) stops here.
inline constexpr double kMinPlaneFacing = 0.1;

/// A corner of a drawing on the canvas: (x, y) canvas pixels (y down), (u, v) pixels in the
/// drawing, like a transition vertex's.
struct CanvasVertex {
  float x = 0, y = 0;
  float u = 0, v = 0;
};

/// One textured piece to draw. `texture` indexes the project's drawings: partViewSlot(part, view).
struct DrawItem {
  int part = 0;
  View view = View::Front;
  int texture = 0;
  int drawOrder = 0;
  float opacity = 1;
  std::array<CanvasVertex, 4> quad;  ///< top-left, top-right, bottom-right, bottom-left
};

inline int drawingTextureIndex(int part, View view) { return static_cast<int>(partViewSlot(part, view)); }

/// Fills `out` (cleared first; capacity is kept, so steady-state calls do not allocate) with the
/// parts of the nearest view, in draw order (back to front). `drawingSizes` gives each drawing's
/// width and height in pixels, indexed like DrawItem::texture.
void buildSnapDrawList(const Project& project, const std::vector<std::array<int, 2>>& drawingSizes, double azimuthDeg,
                       std::vector<DrawItem>& out);

}  // namespace standee
