// A small CPU rasterizer for draw data: what tests, reports and headless tools use to look at a
// transition frame without OpenGL. It follows the renderer's rules (product.md §2.3, §2.4):
// pixel-centre sampling with a consistent edge rule (shared edges are drawn once), nearest
// texel lookup, cross-dissolve of the two textures by the layer's blend, per-fragment margin cut,
// premultiplied "over" compositing.
#pragma once

#include <vector>

#include "standee/runtime/character.h"
#include "standee/runtime/image.h"
#include "standee/runtime/transition.h"

namespace standee::authoring {

/// A float premultiplied RGBA canvas (what the rasterizer composites into).
struct RasterCanvas {
  int width = 0, height = 0;
  std::vector<float> rgba;  ///< Premultiplied, 4 per pixel, row-major, y down.
  RasterCanvas(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0.f) {}
  /// Straight-alpha RGBA8 image of the canvas.
  [[nodiscard]] Image toImage() const;
};

/// Draws the frame's visible layers, in order, over `canvas`. Frame positions are canvas pixels,
/// mapped by x' = scale * x + offset. `source` / `target` are the two drawings (may be null when
/// the frame does not use them).
void rasterizeFrame(const TransitionFrame& frame, const Image* source, const Image* target, RasterCanvas& canvas,
                    double scale = 1.0, Vec2 offset = {});
/// The same with separate x and y scales: x' = scale.x * x + offset.x, y' = scale.y * y + offset.y.
void rasterizeFrame(const TransitionFrame& frame, const Image* source, const Image* target, RasterCanvas& canvas,
                    Vec2 scale, Vec2 offset);

/// Draws a whole drawing at its placement (the static view outside the zones, for comparisons).
void rasterizeDrawing(const Image& drawing, Vec2 placement, RasterCanvas& canvas, double scale = 1.0, Vec2 offset = {});

/// Draws a character frame back to front, each part shifted by its parallax, canvas pixels
/// mapped by x' = scale * x + offset (orthographic, elevation 0: the `render --ortho` picture).
void rasterizeCharacter(const CharacterFrame& frame, RasterCanvas& canvas, double scale = 1.0, Vec2 offset = {});
/// The same with separate x and y scales (the parallax shifts are scaled by scale.x and scale.y). A vertical
/// scale of cos((1 - ξ)·e) about the anchor is the ξ-tilted billboard seen orthographically from
/// elevation e.
void rasterizeCharacter(const CharacterFrame& frame, RasterCanvas& canvas, Vec2 scale, Vec2 offset);
/// The frame as an orthographic camera at its elevation sees it (`render --ortho --elevation`):
/// each part's plane, tilted by its own tiltDeg (its ξ times the elevation), is its drawing,
/// shifted by its parallax, scaled vertically by cos(elevation − tiltDeg) about the anchor's
/// height `anchorY`; the canvas 1:1 otherwise. Then mapped as rasterizeCharacter maps it: x' = scale * x + offset.
void rasterizeCharacterSeenFromElevation(const CharacterFrame& frame, RasterCanvas& canvas, double anchorY,
                                         double scale = 1.0, Vec2 offset = {});

/// One part as rasterizeCharacterSeenFromElevation draws it; returns what rasterizePart returns.
PixelRect rasterizePartSeenFromElevation(const PartState& part, double elevationDeg, RasterCanvas& canvas,
                                         double anchorY, double scale = 1.0, Vec2 offset = {});

/// Draws one part of a character frame alone (its layers, shifted by its parallax), as
/// rasterizeCharacter draws it. Returns the canvas rectangle it may have touched (clipped to the
/// canvas; empty when the part draws nothing).
PixelRect rasterizePart(const PartState& part, RasterCanvas& canvas, Vec2 scale = {1.0, 1.0}, Vec2 offset = {});

}  // namespace standee::authoring
