#include "standee/authoring/fit/frame_certificate.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <vector>

#include "standee/runtime/shape_interpolation.h"

namespace standee::authoring {

namespace {

using Complex = std::complex<double>;

struct Jacobians {
  std::vector<Complex> f, g;
};

// Distance from 0 to the segment a b of the complex plane.
double distanceToOrigin(Complex a, Complex b) {
  const Complex d = b - a;
  const double length2 = std::norm(d);
  const double s = length2 > 0 ? std::clamp(-(std::conj(d) * a).real() / length2, 0.0, 1.0) : 0.0;
  return std::abs(a + s * d);
}

class Certifier {
 public:
  Certifier(const TriMesh2& rest, const PiecePositions& positionsAt, const Eigen::VectorXd& acceleration,
            const FrameCertificateParams& params)
      : rest_(rest), positionsAt_(positionsAt), params_(params), positions_(rest.vertexCount(), 2) {
    // Per triangle, the norm |f| + |g| of the Jacobian of a displacement bounded by A_v at its
    // vertices: (|f| + |g|)(delta) <= 2 sum_k |e_k| |delta_k| / |4 area|.
    const int nf = rest.triangleCount();
    errorScale_.resize(static_cast<std::size_t>(nf));
    for (int t = 0; t < nf; ++t) {
      const int v[3] = {rest.triangles(t, 0), rest.triangles(t, 1), rest.triangles(t, 2)};
      const Complex x[3] = {point(v[0]), point(v[1]), point(v[2])};
      const double fourArea = std::abs(2.0 * (std::conj(x[1] - x[0]) * (x[2] - x[0])).imag());
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += std::abs(x[(k + 2) % 3] - x[(k + 1) % 3]) * acceleration[v[k]];
      errorScale_[static_cast<std::size_t>(t)] = fourArea > 0 ? 2.0 * sum / fourArea : kInfinity;
    }
  }

  FrameCertificate run() {
    const int n = std::max(1, params_.initialIntervals);
    Jacobians left = frame(0.0);
    for (int i = 0; i < n && failure_.empty(); ++i) {
      const double a = static_cast<double>(i) / n, b = static_cast<double>(i + 1) / n;
      Jacobians right = frame(b);
      if (failure_.empty()) interval(a, left, b, right, 0);
      left = std::move(right);
    }
    FrameCertificate c;
    c.evaluations = evaluations_;
    c.certified = failure_.empty();
    c.why = failure_;
    if (c.certified) {
      c.minSigma2 = minSigma2_;
      c.maxK = maxK_;
    }
    return c;
  }

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  [[nodiscard]] Complex point(int v) const { return {rest_.vertices(v, 0), rest_.vertices(v, 1)}; }

  Jacobians frame(double t) {
    ++evaluations_;
    positionsAt_(t, positions_);
    Jacobians j;
    const int nf = rest_.triangleCount();
    j.f.resize(static_cast<std::size_t>(nf));
    j.g.resize(static_cast<std::size_t>(nf));
    for (int f = 0; f < nf; ++f) {
      const int v[3] = {rest_.triangles(f, 0), rest_.triangles(f, 1), rest_.triangles(f, 2)};
      auto at = [&](int k) { return Complex(positions_(v[k], 0), positions_(v[k], 1)); };
      const TriangleJacobian jac = triangleJacobian(point(v[0]), point(v[1]), point(v[2]), at(0), at(1), at(2));
      j.f[static_cast<std::size_t>(f)] = jac.fz;
      j.g[static_cast<std::size_t>(f)] = jac.fzbar;
      if (!(std::abs(jac.fz) > std::abs(jac.fzbar)) && failure_.empty()) {
        failure_ = "triangle " + std::to_string(f) + " folds at t = " + std::to_string(t);
      }
    }
    return j;
  }

  void interval(double a, const Jacobians& left, double b, const Jacobians& right, int halvings) {
    const double h = b - a;
    const double interpolation = h * h / 8.0;
    double minSigma2 = kInfinity, maxK = 0;
    bool proven = true;
    for (std::size_t f = 0; f < left.f.size(); ++f) {
      const double error = interpolation * errorScale_[f];
      const double fz = distanceToOrigin(left.f[f], right.f[f]) - error;
      const double fzbar = std::max(std::abs(left.g[f]), std::abs(right.g[f])) + error;
      // A tiny relative margin for the rounding of the evaluated Jacobians themselves.
      if (!(fz - fzbar > 1e-12 * (std::abs(left.f[f]) + std::abs(right.f[f])))) {
        proven = false;
        break;
      }
      minSigma2 = std::min(minSigma2, fz - fzbar);
      maxK = std::max(maxK, fzbar / fz);
    }
    if (proven) {
      minSigma2_ = std::min(minSigma2_, minSigma2);
      maxK_ = std::max(maxK_, maxK);
      return;
    }
    if (halvings >= params_.maxHalvings || evaluations_ >= params_.maxEvaluations) {
      failure_ = "no bound between t = " + std::to_string(a) + " and " + std::to_string(b) + " after " +
                 std::to_string(evaluations_) + " frames";
      return;
    }
    const double m = 0.5 * (a + b);
    const Jacobians middle = frame(m);
    if (!failure_.empty()) return;
    interval(a, left, m, middle, halvings + 1);
    if (failure_.empty()) interval(m, middle, b, right, halvings + 1);
  }

  const TriMesh2& rest_;
  const PiecePositions& positionsAt_;
  FrameCertificateParams params_;
  Eigen::MatrixX2d positions_;
  std::vector<double> errorScale_;
  int evaluations_ = 0;
  double minSigma2_ = kInfinity, maxK_ = 0;
  std::string failure_;
};

}  // namespace

FrameCertificate certifyFrames(const TriMesh2& rest, const PiecePositions& positionsAt,
                               const Eigen::VectorXd& acceleration, const FrameCertificateParams& params) {
  if (acceleration.size() != rest.vertexCount() || !acceleration.allFinite()) {
    FrameCertificate c;
    c.why = "the interpolation gives no bound on how fast its frames change";
    return c;
  }
  return Certifier(rest, positionsAt, acceleration, params).run();
}

FrameCertificate certifyMorphPiece(const TransitionData& data, std::size_t index,
                                   const FrameCertificateParams& params) {
  const MorphPiece& piece = data.pieces.at(index);
  const TriMesh2 rest = morphPieceMesh(data, piece, 0);
  if (piece.interpolation == PieceInterpolation::kArap) {
    auto model = ArapModel::create(rest, morphPieceMesh(data, piece, 1).vertices, arapParamsOf(piece));
    if (!model) {
      FrameCertificate c;
      c.why = model.error().what;
      return c;
    }
    ArapScratch scratch;
    (*model)->reserve(scratch);
    return certifyFrames(
        rest, [&](double t, Eigen::Ref<Eigen::MatrixX2d> p) { (*model)->evaluate(t, scratch, p); },
        (*model)->positionAccelerationBound(), params);
  }
  const BdhModel model(piece.bdh);
  BdhScratch scratch;
  model.reserve(scratch);
  return certifyFrames(
      rest, [&](double t, Eigen::Ref<Eigen::MatrixX2d> p) { model.evaluate(t, scratch, p); },
      model.positionAccelerationBound(), params);
}

}  // namespace standee::authoring
