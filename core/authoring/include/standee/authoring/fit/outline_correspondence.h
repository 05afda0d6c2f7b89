// Outline correspondence that follows the shapes (real-art.md §2-3): one closed outline is registered
// onto another (upright scales and shifts, a rotation only when the principal axes differ), both are
// described by their turning angle at several scales, tips and notches become signed landmarks, and a
// cyclic dynamic time warping matches the two, then the match becomes a monotone circle map with
// bounded slopes (a PL homeomorphism of the outline parameters).
//
// Outlines are closed point lists (no repeated end point) in one frame, e.g. canvas pixels, both
// running the same way round. An outline parameter is normalised arc length along the polyline as
// given, from point 0: u in [0, 1), as WorkMesh::param in transition_build.cpp. So with the loop
// points of two WorkMeshes (s.position[s.loop[k]] as Vec2, canvas pixels) and the artist's pins
// projected onto both loops ({project(s, p).first, project(t, q).first}), the result's knots.u and
// knots.w are a CyclicMap as they are; its landmark matches are proposed pins in canvas pixels
// (subtract each side's placement for TransitionPin).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

/// An orientation-preserving map of the plane, p' = R(rotation) * (scaleX p.x, scaleY p.y) + translation.
/// Upright (rotation 0, two scales) unless the outlines' principal axes differ by more than the
/// threshold; then a similarity (rotation, scaleX == scaleY). Never a reflection (both scales > 0).
struct OutlineRegistration {
  double scaleX = 1, scaleY = 1;
  double rotation = 0;  ///< Radians, in the stored (x, y) frame.
  Vec2 translation;

  [[nodiscard]] Vec2 apply(Vec2 p) const;
};

struct OutlineCorrespondenceParams {
  int samples = 256;  ///< Resampling of each outline (uniform in arc length); a multiple of 4 in [32, 1024].
  double smoothingFraction = 0.01;  ///< Periodic Gaussian smoothing, sigma = max(smoothingMinPx, this × length).
  double smoothingMinPx = 2.0;
  std::array<double, 3> scales{0.01, 0.02, 0.04};  ///< Half-windows h of the windowed turning, fractions of the length.
  double landmarkMinTurningDeg = 50;               ///< A landmark turns at least this much within ±h ...
  int landmarkMinScales = 2;                       ///< ... at this many of the three scales.

  // DTW cost (real-art.md §3.2): |T(p) - q|²/R² + wθ(1 - cos Δθ) + wτ(Δτ/π)² - bonus or + penalty.
  double weightTangent = 0.5;
  double weightTurning = 0.5;
  double landmarkBonus = 0.3;    ///< Subtracted where two landmarks of the same sign meet.
  double landmarkPenalty = 5.0;  ///< Added where a tip meets a notch.
  double stallPenalty = 0.05;    ///< Per horizontal or vertical DTW step.
  int maxStallRun = 3;           ///< Consecutive non-diagonal steps allowed (0: unlimited).
  int coarseCandidates = 3;      ///< Best shifts of the coarse all-shift search refined at full resolution.

  // Output (real-art.md §3.3).
  bool subsampleKnots = true;  ///< Knots between target samples where the cost is least (parabolic fit).
  int knotSpacing = 4;         ///< Every this many diagonal DTW steps becomes a knot (plus landmarks and pins).
  /// Bounds of dw/du on every knot segment (maxSlope 0: none beyond strictly increasing).
  double minSlope = 1.0 / 3.0, maxSlope = 3.0;
  double lowConfidenceCost = 0.25;  ///< Mean DTW cost per sample above this: lowConfidence.

  // Registration (real-art.md §2).
  int registrationRounds = 3;               ///< Refinements alternating DTW and the closed-form fit (0: moments only).
  double rotationThresholdDeg = 15;         ///< Rotation only when the principal axes differ by more than this ...
  double principalAxisMinRatio = 1.3;       ///< ... and both are trusted (eigenvalue ratio above this).
  double minAspect = 0.5, maxAspect = 2.0;  ///< Bounds of scaleX / scaleY (upright model).
  /// Upright model with scaleY = 1 (only the shifts and scaleX fitted): a turn about the vertical
  /// axis keeps every height (real-art.md §1.2) when both outlines are in one canvas frame.
  bool keepHeight = false;
  double trimFraction = 0.75;  ///< Share of DTW pairs (smallest residuals) the fit uses.
  double refitDamping = 0.1;   ///< Tikhonov weight pulling each refit's scales toward the previous estimate.
};

/// Registers `source` onto `target`: a guess from area moments, refined by alternating the DTW of
/// correspondOutlines with a closed-form trimmed least-squares fit. Errors name bad outlines.
Expected<OutlineRegistration> registerOutlines(std::span<const Vec2> source, std::span<const Vec2> target,
                                               const OutlineCorrespondenceParams& params = {});

/// A tip (sign +1: the outline turns toward its interior, as at an ear or a toe) or a notch (-1: a
/// crotch, an armpit) that persists across scales.
struct OutlineLandmark {
  double u = 0;        ///< Outline parameter.
  int sign = 0;        ///< +1 tip, -1 notch (independent of the outline's orientation).
  double turning = 0;  ///< Turning within ±h at the finest scale where it was found, radians, signed like `sign`.
  int scaleCount = 0;  ///< Scales (of 3) at which it was found.
};

/// The landmarks of one outline (as used by correspondOutlines), in increasing u.
Expected<std::vector<OutlineLandmark>> findOutlineLandmarks(std::span<const Vec2> outline,
                                                            const OutlineCorrespondenceParams& params = {});

/// An artist's pin: outline parameter u of the source meets w of the target (hard constraint).
struct OutlinePin {
  double u = 0, w = 0;
};

/// A monotone map of the circle [0, 1) onto itself, piecewise linear between knots (u_k, w_k):
/// u_k strictly increasing in [0, 1), w_k strictly increasing with w_0 in [0, 1) and
/// w_last < w_0 + 1. Exactly what transition_build.cpp's CyclicMap takes.
struct OutlineKnots {
  std::vector<double> u, w;

  /// The target parameter of source parameter x, in [0, 1).
  [[nodiscard]] double apply(double x) const;
};

/// A source landmark matched to a target landmark of the same sign: a proposed pin.
struct OutlineLandmarkMatch {
  double u = 0, w = 0;  ///< Its knot (on the map).
  Vec2 source, target;  ///< The outline points at u and w (the input frame).
  int sign = 0;         ///< +1 tips, -1 notches.
};

struct OutlineCorrespondence {
  OutlineKnots knots;
  std::vector<OutlineLandmarkMatch> landmarks;
  OutlineRegistration registration;
  double meanCost = 0;         ///< DTW cost per path cell (lower is a better match; about 0 for congruent shapes).
  bool lowConfidence = false;  ///< meanCost above params.lowConfidenceCost: consider pins or a cross-fade.
};

/// The correspondence source -> target (it registers the outlines itself: its `registration` is
/// registerOutlines' result). Without pins: cyclic DTW with a coarse-to-fine shift search. With pins:
/// each pin is a knot exactly (u_k == pin.u mod 1, w_k == pin.w mod 1) and the DTW runs between them,
/// no shift search; a pin segment steeper than the slope bounds keeps its own slope. Errors (bad
/// outlines or parameters, outlines running opposite ways, pins crossing each other or closer than
/// 2/samples of an outline) name the problem; any two valid outlines without pins give a map.
Expected<OutlineCorrespondence> correspondOutlines(std::span<const Vec2> source, std::span<const Vec2> target,
                                                   const OutlineCorrespondenceParams& params = {},
                                                   std::span<const OutlinePin> pins = {});

}  // namespace standee::authoring
