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

/// A vertex on the billboard plane: (x, y) in world units from the character's anchor, y up;
/// (u, v) in the drawing, 0..1, v down.
struct PlaneVertex {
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
  std::array<PlaneVertex, 4> quad;  ///< top-left, top-right, bottom-right, bottom-left
};

inline int drawingTextureIndex(int part, View view) { return static_cast<int>(partViewSlot(part, view)); }

/// Fills `out` (cleared first; capacity is kept, so steady-state calls do not allocate) with the
/// parts of the nearest view, in draw order (back to front). `drawingSizes` gives each drawing's
/// width and height in pixels, indexed like DrawItem::texture.
void buildSnapDrawList(const Project& project, const std::vector<std::array<int, 2>>& drawingSizes, double azimuthDeg,
                       std::vector<DrawItem>& out);

}  // namespace standee
