// View transitions (product.md §2.1 steps 3-4, §2.3, §2.4; paper §3, Algorithm 1): from the
// meshes of two neighbouring drawings of a part to the runtime's TransitionData, with a report.
//
// The morph domain is the source drawing's joint region (toward the target view): one or more
// pieces (connected parts, such as both legs in one drawing; without a painted mask the whole
// drawing is the joint, so its pieces are the drawing's). Pieces are matched to the target's
// across the 45° turn (place, area, height); each matched pair is its own morph, and a piece with
// no partner rides on the morph and fades. Each outline is matched to its partner's by arc length
// with the best cyclic offset (shapes centred and scaled alike), optionally pinned by the artist. Both meshes are then
// refined on the joint outline so that the two outlines have the same vertices one to one: every target outline vertex
// is a morph vertex at t = 1 and every source outline vertex one at t = 0. So t = 0 and t = 1
// reproduce the two drawings, and the margins of both drawings share the morph's seam vertices
// (no crack or overlap for any t). The keyframe map is fitted and certified by the BDH engine;
// what cannot be certified falls back to a cross-fade, reported with the reason.
#pragma once

#include <string>
#include <vector>

#include "standee/authoring/fit/bdh_build.h"
#include "standee/authoring/mesh/alpha_mesh.h"
#include "standee/runtime/transition.h"

namespace standee::authoring {

/// One drawing's side of a transition.
struct TransitionSide {
  const DrawingMesh* mesh = nullptr;  ///< Its mesh (drawing pixels); null = the part is absent there.
  int slot = 0;                       ///< Which RegionSplit (joint mask) faces the other view.
  Vec2 placement;                     ///< Canvas position of the drawing's top-left pixel.
  int width = 0, height = 0;          ///< Drawing size, pixels.
  std::string label;                  ///< "head/front", for messages.
};

/// A correspondence pin oriented for this transition: a point of the source drawing and the point
/// of the target drawing it must meet, both in their drawing pixels.
struct TransitionPin {
  Vec2 source;
  Vec2 target;
};

struct TransitionBuildParams {
  BdhBuildParams bdh = defaultBdhParams();
  int alignmentSamples = 256;  ///< Samples per outline for the cyclic-offset search.
  /// A source and a target outline vertex closer than this fraction of their edges are matched to
  /// each other instead of each getting a new point on the other outline.
  double snapFraction = 0.35;
  int statisticsSteps = 100;     ///< The report samples t = 0, 1/N, ..., 1.
  double characterHeightPx = 0;  ///< Canvas height of the character, for the seam gap at 1024 px (0: unscaled).
  /// 0: the two drawings are neighbouring views of a turn (45° about the vertical axis). > 0: they
  /// are one view from the level and from this many degrees above (the elevation ring), which
  /// the piece matching expects instead.
  double tiltDeg = 0;

  static BdhBuildParams defaultBdhParams() {
    BdhBuildParams p;
    // The eta variant keeps the bounds with rho(t) and needs no harmonic-extension precompute.
    // (The metric variant's rotation path is wrong on some mannequin transitions: it turns a
    // full extra circle; see the issue notes.)
    p.variant = BdhVariant::kEta;
    // One cage refinement: the finer cage certified no transition more on the real art or the
    // mannequin, and a search that fails took twice as long with it (docs/transitions.md).
    p.cageRefinements = {1};
    p.reproduceInputKeyframes = true;
    // No line-search repair: a repaired keyframe only approximates the target joint, and with
    // reproduceInputKeyframes its (larger) residual would be blended in linearly, outside what the
    // certificate covers. A joint that no setting certifies stays a reported cross-fade.
    p.repairByLineSearch = false;
    // No envelope search: the frames end at the input meshes, and the build measures their own
    // envelope excess (TransitionReport::envelopeExcess, with the least-squares fallback). On the
    // mannequin the first certified fit already gives 0.00 % excess and 0 morph flips, the same as
    // with the search, which only made the build slower (2.6 s to 3.1 s wall, slowest transition
    // 49 ms to 520 ms, measured side by side).
    p.envelopeTolerance = -1;
    return p;
  }
};

/// One morph piece of a transition (a matched pair of joint pieces).
struct PieceReport {
  int vertices = 0, triangles = 0;
  std::string keyframe;  ///< How keyframe 1 was made fold-free (foldFreeMethodName).
  /// "bdh" (a certified fit), "own-differentials" (the keyframe's own) or "arap" (ARAP between
  /// the keyframes, when both others fold).
  std::string interpolation;
  bool certified = false;
  /// What certifies it: "bdh" (BDH's own bounds on the harmonic fit) or "frames" (every frame at
  /// every t, by the bound of frame_certificate.h: own differentials and ARAP); empty when nothing does.
  std::string certificate;
  /// With the "frames" certificate: sigma2 >= certifiedMinSigma2 and k <= certifiedMaxK at every t.
  double certifiedMinSigma2 = 0, certifiedMaxK = 0;
  double milliseconds = 0;
};

/// Per transition: what the build did and measured (the `build --report` entry).
struct TransitionReport {
  std::string part;
  View from = View::Front;
  View to = View::FrontRight;
  TransitionKind kind = TransitionKind::Hidden;
  bool certified = false;
  std::string reason;  ///< Why it is not a morph (fallbacks), empty otherwise.
  std::vector<Warning> warnings;
  int morphVertices = 0, morphTriangles = 0, marginVertices = 0;
  int morphPieces = 0;  ///< Matched pairs of joint pieces, each its own morph (listed in `pieces`).
  std::vector<PieceReport> pieces;
  int fadingPieces = 0;           ///< Pieces of either drawing with no partner: they fade (listed in warnings).
  FitResidual residual;           ///< Keyframe 1 fit, relative to the joint size.
  DistortionStats envelope;       ///< Keyframe bounds (both certified maps on the dense boundary samples).
  DistortionStats meshEnvelope;   ///< Per triangle at t = 0 and t = 1 (what the frames are compared with).
  DistortionStats sampled;        ///< Per triangle of the morph over all sampled t.
  int flippedTriangles = 0;       ///< Largest number of flipped morph or margin triangles at any sampled t.
  int flippedMorphTriangles = 0;  ///< The same for the morph's own triangles alone.
  int flippedFrames = 0;          ///< Sampled t with at least one flip.
  double envelopeExcess = 0;      ///< Largest relative excess of the sampled k, sigma1, 1/sigma2 over meshEnvelope.
  double seamGapPx = 0;           ///< Largest gap between a margin's seam edge and the morph outline (canvas px).
  double seamGap1024Px = 0;       ///< The same at 1024 px character height.
  double milliseconds = 0;        ///< Build time (correspondence, refinement, fit, precompute), not the statistics.
};

struct TransitionBuild {
  TransitionData data;
  TransitionReport report;
};

/// Builds the transition source -> target. Never fails: what cannot be morphed is a reported
/// cross-fade; an absent side gives a fade (or nothing).
TransitionBuild buildTransition(const TransitionSide& source, const TransitionSide& target,
                                const std::vector<TransitionPin>& pins, const TransitionBuildParams& params);

}  // namespace standee::authoring
