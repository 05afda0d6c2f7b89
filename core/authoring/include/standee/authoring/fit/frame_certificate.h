// A certificate that every frame of a morph piece, at every t in [0, 1] and not only at the sampled
// ones, is locally injective with bounded distortion (docs/transitions.md, "Certified frames").
//
// BDH certifies its harmonic fit by bounds over the domain (bdh.md); a piece that interpolates its
// fold-free keyframe's own differentials or by ARAP has no such bound. Its positions p(t) are a
// fixed linear solve of smooth per-element functions of t, so |p''| has a per-vertex bound A_v
// (positionAccelerationBound() of the runtime models). Between two evaluated frames t_a, t_b
// (h = t_b - t_a) every position lies within h^2/8 A_v of the linear interpolation of the two, and
// every triangle's Jacobian (linear in the positions) within h^2/8 of the linear interpolation of
// its two Jacobians in the norm below. In complex form J dz = f dz + g conj(dz), sigma2 = |f| - |g|
// and k = |g| / |f|; on the interval |f| is at least the distance from 0 to the segment f_a f_b and
// |g| at most max(|g_a|, |g_b|), and Weyl's inequality subtracts the interpolation error. Intervals
// whose bound does not show sigma2 > 0 are halved until it does, a frame folds, or the budget ends.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

#include "standee/runtime/mesh2.h"
#include "standee/runtime/transition.h"

namespace standee::authoring {

struct FrameCertificateParams {
  int initialIntervals = 32;  ///< Uniform intervals over [0, 1] before any halving.
  int maxEvaluations = 4096;  ///< Frames evaluated in all, then the certificate gives up.
  int maxHalvings = 16;       ///< Shortest interval 1 / (initialIntervals 2^maxHalvings).
};

struct FrameCertificate {
  bool certified = false;
  /// Bounds over every triangle and every t in [0, 1] (when certified): sigma2 >= minSigma2 > 0 and
  /// k <= maxK < 1.
  double minSigma2 = 0;
  double maxK = 0;
  int evaluations = 0;  ///< Frames evaluated.
  std::string why;      ///< When not certified: a frame that folds, or the budget that ran out.
};

/// Writes the #V x 2 positions of the piece at t.
using PiecePositions = std::function<void(double t, Eigen::Ref<Eigen::MatrixX2d> positions)>;

/// Certifies the frames `positionsAt` of the mesh `rest` (its triangles and rest positions, the
/// domain of the Jacobians) for every t in [0, 1], given `acceleration`, a per-vertex bound on
/// |d^2 p / dt^2| up to a common translation.
FrameCertificate certifyFrames(const TriMesh2& rest, const PiecePositions& positionsAt,
                               const Eigen::VectorXd& acceleration, const FrameCertificateParams& params = {});

/// certifyFrames() for morph piece `piece` of `data` as the runtime evaluates it (TransitionModel:
/// ARAP, or BDH integrated by least squares without rho). Not certified, with the reason, for a
/// piece whose model has no acceleration bound (BDH's own certificate covers those).
FrameCertificate certifyMorphPiece(const TransitionData& data, std::size_t piece,
                                   const FrameCertificateParams& params = {});

}  // namespace standee::authoring
