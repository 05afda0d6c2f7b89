#include "standee/authoring/fit/outline_correspondence.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

namespace standee::authoring {

namespace {

using Complex = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kCoarseFactor = 4;  // coarse-to-fine: the all-shift search runs at samples / 4

double wrap01(double u) {
  u -= std::floor(u);
  return u >= 1.0 ? 0.0 : u;
}

Complex toComplex(Vec2 p) { return {p.x, p.y}; }
Vec2 toVec2(Complex z) { return {z.real(), z.imag()}; }

// [SECTION] Outlines ----------------------------------------------------------------------------

// A closed polyline with its arc-length table and area moments.
struct Outline {
  std::vector<Complex> points;
  std::vector<double> cumulative;  // length from point 0 to point k (size + 1 entries)
  double length = 0;
  double area = 0;  // signed shoelace area
  Complex centroid;
  double mu20 = 0, mu02 = 0, mu11 = 0;  // central second moments per unit area

  [[nodiscard]] int orientation() const { return area > 0 ? 1 : -1; }

  [[nodiscard]] Complex at(double u) const {
    const double s = wrap01(u) * length;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), s);
    const std::size_t k = std::min<std::size_t>(
        points.size() - 1, static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - cumulative.begin()) - 1));
    const double edge = cumulative[k + 1] - cumulative[k];
    const double f = edge > 0 ? std::clamp((s - cumulative[k]) / edge, 0.0, 1.0) : 0.0;
    return points[k] + f * (points[(k + 1) % points.size()] - points[k]);
  }
};

Expected<Outline> makeOutline(std::span<const Vec2> input, const char* which) {
  const std::string where = std::string(which) + " outline";
  if (input.size() < 3) return Error{"", where, "an outline needs at least 3 points"};
  Outline o;
  for (const Vec2& p : input) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return Error{"", where, "a point is not a finite number"};
    o.points.push_back(toComplex(p));
  }
  const std::size_t n = o.points.size();
  o.cumulative.assign(n + 1, 0.0);
  double a = 0, cx = 0, cy = 0, ixx = 0, iyy = 0, ixy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Complex p = o.points[k], q = o.points[(k + 1) % n];
    o.cumulative[k + 1] = o.cumulative[k] + std::abs(q - p);
    const double x0 = p.real(), y0 = p.imag(), x1 = q.real(), y1 = q.imag();
    const double c = x0 * y1 - x1 * y0;
    a += c;
    cx += (x0 + x1) * c;
    cy += (y0 + y1) * c;
    ixx += (x0 * x0 + x0 * x1 + x1 * x1) * c;
    iyy += (y0 * y0 + y0 * y1 + y1 * y1) * c;
    ixy += (x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) * c;
  }
  o.length = o.cumulative.back();
  if (!(o.length > 0)) return Error{"", where, "the outline has no length"};
  o.area = a / 2;
  if (!(std::abs(o.area) > 1e-9 * o.length * o.length)) return Error{"", where, "the outline encloses no area"};
  o.centroid = {cx / (6 * o.area), cy / (6 * o.area)};
  o.mu20 = ixx / (12 * o.area) - o.centroid.real() * o.centroid.real();
  o.mu02 = iyy / (12 * o.area) - o.centroid.imag() * o.centroid.imag();
  o.mu11 = ixy / (24 * o.area) - o.centroid.real() * o.centroid.imag();
  return o;
}

// n samples uniform in arc length from parameter `offset`, smoothed by a periodic Gaussian.
std::vector<Complex> resample(const Outline& o, int n, double offset, const OutlineCorrespondenceParams& params) {
  std::vector<Complex> raw(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) raw[static_cast<std::size_t>(i)] = o.at(offset + static_cast<double>(i) / n);
  const double sigma = std::max(params.smoothingMinPx, params.smoothingFraction * o.length) * n / o.length;
  if (!(sigma > 0.3)) return raw;
  const int radius = std::min(n / 2 - 1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  double total = 0;
  for (int d = -radius; d <= radius; ++d)
    total += kernel[static_cast<std::size_t>(d + radius)] = std::exp(-0.5 * d * d / (sigma * sigma));
  std::vector<Complex> smooth(raw.size());
  for (int i = 0; i < n; ++i) {
    Complex sum;
    for (int d = -radius; d <= radius; ++d)
      sum += kernel[static_cast<std::size_t>(d + radius)] * raw[static_cast<std::size_t>(((i + d) % n + n) % n)];
    smooth[static_cast<std::size_t>(i)] = sum / total;
  }
  return smooth;
}

Status checkParams(const OutlineCorrespondenceParams& p) {
  const auto bad = [](const std::string& what) { return Error{"", "outline correspondence parameters", what}; };
  if (p.samples < 32 || p.samples > 1024 || p.samples % kCoarseFactor != 0) {
    return bad("the sample count must be a multiple of 4 between 32 and 1024");
  }
  for (double h : p.scales) {
    if (!(h > 0 && h < 0.25)) return bad("the turning scales must lie between 0 and 0.25 of the outline");
  }
  if (p.landmarkMinScales < 1 || p.landmarkMinScales > 3) return bad("landmarkMinScales must be 1, 2 or 3");
  if (p.maxStallRun < 0 || p.maxStallRun > 16) return bad("maxStallRun must be between 0 and 16");
  if (p.maxSlope > 0 && !(p.minSlope > 0 && p.minSlope <= 1 && p.maxSlope >= 1)) {
    return bad("the slope bounds must satisfy 0 < minSlope <= 1 <= maxSlope");
  }
  if (!(p.minAspect > 0 && p.minAspect <= p.maxAspect))
    return bad("the aspect bounds must satisfy 0 < minAspect <= maxAspect");
  if (!(p.trimFraction > 0 && p.trimFraction <= 1)) return bad("trimFraction must lie in (0, 1]");
  if (p.registrationRounds < 0 || p.registrationRounds > 20) return bad("registrationRounds must be between 0 and 20");
  for (double w : {p.weightTangent, p.weightTurning, p.landmarkBonus, p.landmarkPenalty, p.stallPenalty,
                   p.smoothingFraction, p.smoothingMinPx, p.refitDamping}) {
    if (!(w >= 0 && std::isfinite(w))) return bad("weights, penalties and smoothing must be finite and not negative");
  }
  return Done{};
}

// [SECTION] Descriptors and landmarks -----------------------------------------------------------

// Per sample: position, tangent direction, windowed turning at the three scales (signed so that
// tips are positive whatever the orientation), landmark sign.
struct Features {
  std::vector<Complex> position;
  std::vector<Complex> tangent;  // unit
  std::vector<std::array<double, 3>> turning;
  std::vector<int> landmark;
  std::vector<double> landmarkTurning;
  std::vector<int> landmarkScales;
};

Features describe(std::vector<Complex> position, int orientation, const OutlineCorrespondenceParams& params) {
  const int n = static_cast<int>(position.size());
  Features f;
  f.position = std::move(position);
  const auto at = [&](int i) { return f.position[static_cast<std::size_t>((i % n + n) % n)]; };
  // The turning function: tangent angle, unwrapped; theta(x + n) = theta(x) + total turning.
  std::vector<double> theta(static_cast<std::size_t>(n));
  f.tangent.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Complex d = at(i + 1) - at(i - 1);
    f.tangent[static_cast<std::size_t>(i)] = std::abs(d) > 0 ? d / std::abs(d) : Complex(1, 0);
    const double a = std::arg(d);
    if (i == 0) {
      theta[0] = a;
    } else {
      theta[static_cast<std::size_t>(i)] =
          theta[static_cast<std::size_t>(i - 1)] +
          std::remainder(a - theta[static_cast<std::size_t>(i - 1)], 2 * std::numbers::pi);
    }
  }
  const double total =
      theta[static_cast<std::size_t>(n - 1)] +
      std::remainder(std::arg(at(1) - at(-1)) - theta[static_cast<std::size_t>(n - 1)], 2 * std::numbers::pi) -
      theta[0];
  const auto thetaAt = [&](double x) {
    const double k = std::floor(x / n);
    const double r = x - k * n;  // [0, n)
    const int i0 = std::min(n - 1, static_cast<int>(r));
    const double frac = r - i0;
    const double t0 = theta[static_cast<std::size_t>(i0)];
    const double t1 = i0 + 1 < n ? theta[static_cast<std::size_t>(i0 + 1)] : theta[0] + total;
    return t0 + frac * (t1 - t0) + k * total;
  };
  f.turning.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int s = 0; s < 3; ++s) {
      const double h = params.scales[static_cast<std::size_t>(s)] * n;
      f.turning[static_cast<std::size_t>(i)][static_cast<std::size_t>(s)] =
          orientation * (thetaAt(i + h) - thetaAt(i - h));
    }
  }

  // Landmarks: extrema of the windowed turning above the threshold, non-maximum suppressed within
  // 2h, kept when a same-signed extremum lies near at enough other scales (curvature scale space).
  struct Candidate {
    int index, scale, sign;
    double value;
  };
  const double threshold = params.landmarkMinTurningDeg * std::numbers::pi / 180;
  const auto cyclicDistance = [n](int a, int b) {
    const int d = std::abs(a - b) % n;
    return std::min(d, n - d);
  };
  std::array<std::vector<Candidate>, 3> candidates;
  for (int s = 0; s < 3; ++s) {
    const int window = std::max(1, static_cast<int>(std::lround(2 * params.scales[static_cast<std::size_t>(s)] * n)));
    for (int i = 0; i < n; ++i) {
      const double v = f.turning[static_cast<std::size_t>(i)][static_cast<std::size_t>(s)];
      if (std::abs(v) < threshold) continue;
      bool peak = true;
      for (int d = -window; d <= window && peak; ++d) {
        if (d == 0) continue;
        const double w = f.turning[static_cast<std::size_t>(((i + d) % n + n) % n)][static_cast<std::size_t>(s)];
        if ((v > 0 ? w > v : w < v) || (w == v && d < 0)) peak = false;
      }
      if (!peak) continue;
      // A round tip wider than the window has a plateau of turning: take its middle.
      const auto near = [&](int k) {
        return std::abs(f.turning[static_cast<std::size_t>(((k % n) + n) % n)][static_cast<std::size_t>(s)]) >=
               0.97 * std::abs(v);
      };
      int left = 0, right = 0;
      while (left < window && near(i - left - 1)) ++left;
      while (right < window && near(i + right + 1)) ++right;
      candidates[static_cast<std::size_t>(s)].push_back({((i + (right - left) / 2) % n + n) % n, s, v > 0 ? 1 : -1, v});
    }
  }
  f.landmark.assign(static_cast<std::size_t>(n), 0);
  f.landmarkTurning.assign(static_cast<std::size_t>(n), 0.0);
  f.landmarkScales.assign(static_cast<std::size_t>(n), 0);
  std::vector<std::pair<int, int>> accepted;  // index, sign
  for (int s = 0; s < 3; ++s) {               // finest scale first: it locates best
    for (const Candidate& c : candidates[static_cast<std::size_t>(s)]) {
      int scaleCount = 1;
      for (int other = 0; other < 3; ++other) {
        if (other == s) continue;
        const int reach = std::max(
            1, static_cast<int>(std::lround(2 * params.scales[static_cast<std::size_t>(std::max(s, other))] * n)));
        for (const Candidate& o : candidates[static_cast<std::size_t>(other)]) {
          if (o.sign == c.sign && cyclicDistance(o.index, c.index) <= reach) {
            ++scaleCount;
            break;
          }
        }
      }
      if (scaleCount < params.landmarkMinScales) continue;
      const int suppress =
          std::max(1, static_cast<int>(std::lround(2 * params.scales[static_cast<std::size_t>(s)] * n)));
      bool duplicate = false;
      for (const auto& [index, sign] : accepted)
        duplicate = duplicate || (sign == c.sign && cyclicDistance(index, c.index) <= suppress);
      if (duplicate) continue;
      accepted.emplace_back(c.index, c.sign);
      f.landmark[static_cast<std::size_t>(c.index)] = c.sign;
      f.landmarkTurning[static_cast<std::size_t>(c.index)] = c.value;
      f.landmarkScales[static_cast<std::size_t>(c.index)] = scaleCount;
    }
  }
  return f;
}

// Every factor-th sample; a landmark moves to the nearest kept sample.
Features subsample(const Features& f, int factor) {
  const int n = static_cast<int>(f.position.size()), nc = n / factor;
  Features c;
  for (int i = 0; i < nc; ++i) {
    c.position.push_back(f.position[static_cast<std::size_t>(i * factor)]);
    c.tangent.push_back(f.tangent[static_cast<std::size_t>(i * factor)]);
    c.turning.push_back(f.turning[static_cast<std::size_t>(i * factor)]);
  }
  c.landmark.assign(static_cast<std::size_t>(nc), 0);
  for (int i = 0; i < n; ++i) {
    if (f.landmark[static_cast<std::size_t>(i)] != 0) {
      c.landmark[static_cast<std::size_t>(((i + factor / 2) / factor) % nc)] = f.landmark[static_cast<std::size_t>(i)];
    }
  }
  return c;
}

// [SECTION] Cyclic DTW ---------------------------------------------------------------------------

struct CostGrid {
  int n = 0, m = 0;
  std::vector<double> values;  // row-major, target index unshifted
  [[nodiscard]] double at(int i, int j) const {
    return values[static_cast<std::size_t>(i) * static_cast<std::size_t>(m) + static_cast<std::size_t>(j)];
  }
};

// Per row i, the allowed shifted target columns [lo, hi].
struct Band {
  std::vector<int> lo, hi;
};

// The cost of every cell, or (with `band`, in columns shifted by `shift`) of the band's cells and
// one more on each side; the others are infinite.
CostGrid costGrid(const Features& s, const Features& t, double radius, const OutlineCorrespondenceParams& params,
                  const Band* band = nullptr, int shift = 0) {
  CostGrid c;
  c.n = static_cast<int>(s.position.size());
  c.m = static_cast<int>(t.position.size());
  c.values.assign(static_cast<std::size_t>(c.n) * static_cast<std::size_t>(c.m), kInf);
  const double r2 = 1.0 / (radius * radius), pi2 = 1.0 / (std::numbers::pi * std::numbers::pi);
  for (int i = 0; i < c.n; ++i) {
    const Complex p = s.position[static_cast<std::size_t>(i)], a = s.tangent[static_cast<std::size_t>(i)];
    const auto& ta = s.turning[static_cast<std::size_t>(i)];
    const int la = s.landmark[static_cast<std::size_t>(i)];
    const int first = band ? band->lo[static_cast<std::size_t>(i)] - 1 + shift : 0;
    const int count =
        band ? std::min(c.m, band->hi[static_cast<std::size_t>(i)] - band->lo[static_cast<std::size_t>(i)] + 3) : c.m;
    for (int step = 0; step < count; ++step) {
      const int j = ((first + step) % c.m + c.m) % c.m;
      const std::size_t k = static_cast<std::size_t>(i) * static_cast<std::size_t>(c.m) + static_cast<std::size_t>(j);
      const Complex b = t.tangent[static_cast<std::size_t>(j)];
      const auto& tb = t.turning[static_cast<std::size_t>(j)];
      double turning = 0;
      for (int h = 0; h < 3; ++h)
        turning += (ta[static_cast<std::size_t>(h)] - tb[static_cast<std::size_t>(h)]) *
                   (ta[static_cast<std::size_t>(h)] - tb[static_cast<std::size_t>(h)]);
      double cost = std::norm(p - t.position[static_cast<std::size_t>(j)]) * r2 +
                    params.weightTangent * (1.0 - (a.real() * b.real() + a.imag() * b.imag())) +
                    params.weightTurning * turning * pi2 / 3.0;
      const int lb = t.landmark[static_cast<std::size_t>(j)];
      if (la != 0 && lb != 0) cost += la == lb ? -params.landmarkBonus : params.landmarkPenalty;
      c.values[k] = cost;
    }
  }
  return c;
}

Band fullBand(int n, int m) {
  return {std::vector<int>(static_cast<std::size_t>(n), 0), std::vector<int>(static_cast<std::size_t>(n), m - 1)};
}

struct Path {
  int shift = 0;
  std::vector<std::pair<int, int>> cells;  // (i, j), j shifted (target index (j + shift) mod m), from (0, 0)
  std::vector<bool> diagonal;              // the step into the cell was diagonal (the first cell counts)
  double cost = kInf;
};

// The closed warping path from (0, 0) to (n-1, m-1) (then a diagonal step back to the start) over
// the target shifted by `shift`, inside `band`. Steps: diagonal, or vertical/horizontal with the
// stall penalty, at most maxStallRun of those in a row (a state per run length).
Path warp(const CostGrid& c, int shift, const Band& band, int maxStallRun, double stallPenalty) {
  const int n = c.n, m = c.m;
  const int states = maxStallRun > 0 ? maxStallRun + 1 : 1;
  const auto stateCount = static_cast<std::size_t>(states);
  std::vector<std::size_t> rowStart(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i) {
    const auto r = static_cast<std::size_t>(i);
    rowStart[r + 1] = rowStart[r] + static_cast<std::size_t>(std::max(0, band.hi[r] - band.lo[r] + 1));
  }
  const std::size_t cells = rowStart.back();
  std::vector<double> value(cells * stateCount, kInf);
  std::vector<double> best(cells, kInf);  // min over states
  std::vector<std::uint8_t> bestState(cells, 0);
  std::vector<std::uint8_t> move(cells * stateCount, 0);  // 0 diagonal, 1 vertical, 2 horizontal
  const double g = stallPenalty;
  for (int i = 0; i < n; ++i) {
    const auto r = static_cast<std::size_t>(i);
    const int lo = band.lo[r], hi = band.hi[r];
    if (lo > hi) continue;
    const int plo = i > 0 ? band.lo[r - 1] : 0, phi = i > 0 ? band.hi[r - 1] : -1;  // previous row
    const std::size_t row = rowStart[r], prow = i > 0 ? rowStart[r - 1] : 0;
    const double* costRow = &c.values[r * static_cast<std::size_t>(m)];
    int jt = (lo + shift) % m;
    for (int j = lo; j <= hi; ++j, jt = jt + 1 == m ? 0 : jt + 1) {
      const std::size_t here = row + static_cast<std::size_t>(j - lo);
      const double cost = costRow[jt];
      const bool hasDiag = j - 1 >= plo && j - 1 <= phi, hasUp = j >= plo && j <= phi, hasLeft = j > lo;
      const std::size_t diag = prow + static_cast<std::size_t>(j - 1 - plo),
                        up = prow + static_cast<std::size_t>(j - plo);
      double* v = &value[here * stateCount];
      std::uint8_t* mv = &move[here * stateCount];
      if (i == 0 && j == 0) {
        v[0] = cost;
      } else if (states == 1) {
        double b = hasDiag ? best[diag] : kInf;
        if (hasUp && best[up] + g < b) b = best[up] + g, mv[0] = 1;
        if (hasLeft && best[here - 1] + g < b) b = best[here - 1] + g, mv[0] = 2;
        v[0] = cost + b;
      } else {
        if (hasDiag) v[0] = cost + best[diag];
        const double* vu = hasUp ? &value[up * stateCount] : nullptr;
        const double* vl = hasLeft ? &value[(here - 1) * stateCount] : nullptr;
        for (std::size_t k = 1; k < stateCount; ++k) {
          const double fromUp = vu ? vu[k - 1] : kInf, fromLeft = vl ? vl[k - 1] : kInf;
          mv[k] = fromLeft < fromUp ? 2 : 1;
          v[k] = cost + g + std::min(fromUp, fromLeft);
        }
      }
      double b = v[0];
      std::uint8_t bs = 0;
      for (std::size_t k = 1; k < stateCount; ++k) {
        if (v[k] < b) b = v[k], bs = static_cast<std::uint8_t>(k);
      }
      best[here] = b;
      bestState[here] = bs;
    }
  }
  Path path;
  path.shift = shift;
  const auto cellIndex = [&](int i, int j) {
    return rowStart[static_cast<std::size_t>(i)] + static_cast<std::size_t>(j - band.lo[static_cast<std::size_t>(i)]);
  };
  const int endLo = band.lo[static_cast<std::size_t>(n - 1)], endHi = band.hi[static_cast<std::size_t>(n - 1)];
  if (m - 1 < endLo || m - 1 > endHi || !std::isfinite(best[cellIndex(n - 1, m - 1)])) return path;
  path.cost = best[cellIndex(n - 1, m - 1)];
  int i = n - 1, j = m - 1;
  std::size_t k = bestState[cellIndex(i, j)];
  while (true) {
    const std::size_t here = cellIndex(i, j);
    const std::uint8_t mv = move[here * stateCount + k];
    const bool isDiagonal = (i == 0 && j == 0) || (states > 1 ? k == 0 : mv == 0);
    path.cells.emplace_back(i, j);
    path.diagonal.push_back(isDiagonal);
    if (i == 0 && j == 0) break;
    if (isDiagonal) {
      --i, --j;
      k = states > 1 ? bestState[cellIndex(i, j)] : 0;
    } else {
      (mv == 1 ? i : j) -= 1;
      k = states > 1 ? k - 1 : 0;
    }
  }
  std::reverse(path.cells.begin(), path.cells.end());
  std::reverse(path.diagonal.begin(), path.diagonal.end());
  return path;
}

// The band around a coarse path, at full resolution, for the fine shift (coarse shift × factor + delta).
Band bandAround(const Path& coarse, int factor, int delta, int n, int m, int halfWidth) {
  Band b{std::vector<int>(static_cast<std::size_t>(n), std::numeric_limits<int>::max()),
         std::vector<int>(static_cast<std::size_t>(n), std::numeric_limits<int>::min())};
  for (const auto& [ic, jc] : coarse.cells) {
    for (int r = 0; r < factor; ++r) {
      const int i = ic * factor + r;
      if (i >= n) continue;
      b.lo[static_cast<std::size_t>(i)] = std::min(b.lo[static_cast<std::size_t>(i)], jc * factor - delta - halfWidth);
      b.hi[static_cast<std::size_t>(i)] =
          std::max(b.hi[static_cast<std::size_t>(i)], jc * factor + factor - 1 - delta + halfWidth);
    }
  }
  for (int i = 0; i < n; ++i) {
    b.lo[static_cast<std::size_t>(i)] = std::clamp(b.lo[static_cast<std::size_t>(i)], 0, m - 1);
    b.hi[static_cast<std::size_t>(i)] =
        std::clamp(b.hi[static_cast<std::size_t>(i)], b.lo[static_cast<std::size_t>(i)], m - 1);
  }
  b.lo[0] = 0;
  b.hi[static_cast<std::size_t>(n - 1)] = m - 1;
  return b;
}

// Pins as grid cells: source sample i_k meets shifted target sample j_k (pin 0 at (0, 0)).
struct PinCell {
  int i, j;
};

// The band that forces the path through every pin cell: each pin row holds only its pin's column,
// the rows between two pins only the columns between theirs.
Band pinBand(const std::vector<PinCell>& pins, int n, int m) {
  Band b{std::vector<int>(static_cast<std::size_t>(n)), std::vector<int>(static_cast<std::size_t>(n))};
  for (std::size_t k = 0; k < pins.size(); ++k) {
    const int i0 = pins[k].i, j0 = pins[k].j;
    const int i1 = k + 1 < pins.size() ? pins[k + 1].i : n;
    const int j1 = k + 1 < pins.size() ? pins[k + 1].j : m - 1;
    b.lo[static_cast<std::size_t>(i0)] = b.hi[static_cast<std::size_t>(i0)] = j0;
    for (int i = i0 + 1; i < i1; ++i) b.lo[static_cast<std::size_t>(i)] = j0, b.hi[static_cast<std::size_t>(i)] = j1;
  }
  if (pins.back().i < n - 1) b.hi[static_cast<std::size_t>(n - 1)] = m - 1;
  return b;
}

// Everything one solve needs: the resampled outlines and, with pins, their cells.
struct Problem {
  const Outline* source = nullptr;
  const Outline* target = nullptr;
  std::vector<Complex> sourceSamples;  // smoothed, untransformed
  Features targetFeatures;
  double sourceOffset = 0, targetOffset = 0;  // parameters of sample 0
  std::vector<PinCell> pins;                  // empty: shift search
  std::vector<OutlinePin> pinValues;          // exact, in path order (unwrapped w)
  double radius = 1;
};

Features registeredSource(const Problem& p, const OutlineRegistration& t, const OutlineCorrespondenceParams& params) {
  std::vector<Complex> moved;
  moved.reserve(p.sourceSamples.size());
  for (Complex z : p.sourceSamples) moved.push_back(toComplex(t.apply(toVec2(z))));
  return describe(std::move(moved), p.source->orientation(), params);
}

// The best closed warping path of the registered source onto the target. Without pins: all shifts
// at a quarter of the resolution (no step limit there), the best few and the registration's own
// refined in a band at full resolution; with `previous` (a refinement round) only a band around it.
struct Warped {
  Path path;
  CostGrid grid;  // the costs it was found with
};

Warped solve(const Problem& p, const Features& source, const OutlineCorrespondenceParams& params,
             const Path* previous = nullptr, bool finalRound = true) {
  const int n = static_cast<int>(source.position.size()), m = static_cast<int>(p.targetFeatures.position.size());
  const int halfWidth = std::max(2, n / 16);
  std::optional<Band> around;
  if (previous != nullptr && !previous->cells.empty() && p.pins.empty()) {
    around = bandAround(*previous, 1, 0, n, m, halfWidth + 2);  // covers the bands of shifts ±1
  }
  Warped out;
  out.grid =
      costGrid(source, p.targetFeatures, p.radius, params, around ? &*around : nullptr, around ? previous->shift : 0);
  const CostGrid& fine = out.grid;
  const auto fineWarp = [&](int shift, const Band& band) {
    return warp(fine, ((shift % m) + m) % m, band, params.maxStallRun, params.stallPenalty);
  };
  Path& best = out.path;
  if (!p.pins.empty()) {
    best = fineWarp(0, pinBand(p.pins, n, m));
    // Pins steeper than the step limits allow: the limits give way.
    if (best.cells.empty() && params.maxStallRun > 0)
      best = warp(fine, 0, pinBand(p.pins, n, m), 0, params.stallPenalty);
    return out;
  }
  const auto keep = [&](Path path) {
    if (path.cost < best.cost) best = std::move(path);
  };
  if (around) {  // a refinement round: the previous shift (and its neighbours in the last round)
    for (int delta = finalRound ? -1 : 0; delta <= (finalRound ? 1 : 0); ++delta) {
      keep(fineWarp(previous->shift + delta, bandAround(*previous, 1, delta, n, m, halfWidth)));
    }
    return out;
  }
  if (n < 32 * kCoarseFactor) {  // small problems: every shift at full resolution
    for (int s = 0; s < m; ++s) keep(fineWarp(s, fullBand(n, m)));
    return out;
  }
  // The shift the registration implies: the target sample nearest to source sample 0.
  int implied = 0;
  double nearest = kInf;
  for (int j = 0; j < m; ++j) {
    const double d = std::norm(source.position[0] - p.targetFeatures.position[static_cast<std::size_t>(j)]);
    if (d < nearest) nearest = d, implied = j;
  }
  const Features cs = subsample(source, kCoarseFactor), ct = subsample(p.targetFeatures, kCoarseFactor);
  const CostGrid coarse = costGrid(cs, ct, p.radius, params);
  std::vector<Path> coarsePaths;
  for (int s = 0; s < coarse.m; ++s)
    coarsePaths.push_back(warp(coarse, s, fullBand(coarse.n, coarse.m), 0, params.stallPenalty));
  std::vector<int> order(coarsePaths.size());
  for (std::size_t s = 0; s < order.size(); ++s) order[s] = static_cast<int>(s);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return coarsePaths[static_cast<std::size_t>(a)].cost < coarsePaths[static_cast<std::size_t>(b)].cost;
  });
  std::vector<int> chosen(order.begin(),
                          order.begin() + std::min<std::ptrdiff_t>(std::max(1, params.coarseCandidates),
                                                                   static_cast<std::ptrdiff_t>(order.size())));
  const int impliedCoarse = ((implied + kCoarseFactor / 2) / kCoarseFactor) % coarse.m;
  if (std::find(chosen.begin(), chosen.end(), impliedCoarse) == chosen.end()) chosen.push_back(impliedCoarse);
  int bestCoarse = -1;
  for (int sc : chosen) {
    const Path& cp = coarsePaths[static_cast<std::size_t>(sc)];
    if (cp.cells.empty()) continue;
    const double before = best.cost;
    keep(fineWarp(sc * kCoarseFactor, bandAround(cp, kCoarseFactor, 0, n, m, halfWidth)));
    if (best.cost < before) bestCoarse = sc;
  }
  // A coarse path steeper than the step limits allow (a poor registration) leaves no limited path in
  // its band: the limits give way (the output's slope bounds still hold).
  if (bestCoarse < 0) {
    for (int sc : chosen) {
      const Band band = bandAround(coarsePaths[static_cast<std::size_t>(sc)], kCoarseFactor, 0, n, m, halfWidth);
      keep(warp(fine, sc * kCoarseFactor % m, band, 0, params.stallPenalty));
    }
    return out;
  }
  // The fine shifts around the winner's.
  const Path& winner = coarsePaths[static_cast<std::size_t>(bestCoarse)];
  for (int delta = -kCoarseFactor / 2; delta < kCoarseFactor / 2; ++delta) {
    if (delta != 0)
      keep(fineWarp(bestCoarse * kCoarseFactor + delta, bandAround(winner, kCoarseFactor, delta, n, m, halfWidth)));
  }
  return out;
}

// [SECTION] Registration -------------------------------------------------------------------------

double principalAngle(const Outline& o) { return 0.5 * std::atan2(2 * o.mu11, o.mu20 - o.mu02); }

double eigenRatio(const Outline& o) {
  const double mean = 0.5 * (o.mu20 + o.mu02), spread = std::hypot(0.5 * (o.mu20 - o.mu02), o.mu11);
  return mean - spread > 0 ? (mean + spread) / (mean - spread) : kInf;
}

// Keeps scaleX / scaleY within the bounds by changing scaleX: heights are what a turn about the
// vertical axis keeps, widths what it changes.
void clampAspect(OutlineRegistration& t, const OutlineCorrespondenceParams& params) {
  t.scaleX = std::clamp(t.scaleX, params.minAspect * t.scaleY, params.maxAspect * t.scaleY);
}

// The moments' guesses. Upright first (per-axis second moments); a similarity only when the target's
// principal axis differs from the upright guess's prediction of it (an anisotropic scale turns axes
// too) by more than the threshold. A similarity has two guesses: the axis angle is known up to 180°.
struct Guesses {
  std::vector<OutlineRegistration> starts;
  bool similarity = false;
};

Guesses momentGuesses(const Outline& s, const Outline& t, const OutlineCorrespondenceParams& params) {
  const auto place = [&](OutlineRegistration r) {
    const Vec2 moved = r.apply(toVec2(s.centroid));
    r.translation = {t.centroid.real() - moved.x, t.centroid.imag() - moved.y};
    return r;
  };
  OutlineRegistration upright;
  upright.scaleX = std::sqrt(std::max(t.mu20, 1e-12) / std::max(s.mu20, 1e-12));
  upright.scaleY = params.keepHeight ? 1.0 : std::sqrt(std::max(t.mu02, 1e-12) / std::max(s.mu02, 1e-12));
  clampAspect(upright, params);
  Outline predicted;
  predicted.mu20 = upright.scaleX * upright.scaleX * s.mu20;
  predicted.mu02 = upright.scaleY * upright.scaleY * s.mu02;
  predicted.mu11 = upright.scaleX * upright.scaleY * s.mu11;
  const double trusted = params.principalAxisMinRatio;
  const double axisGap = std::remainder(principalAngle(t) - principalAngle(predicted), std::numbers::pi);
  if (eigenRatio(predicted) > trusted && eigenRatio(t) > trusted &&
      std::abs(axisGap) > params.rotationThresholdDeg * std::numbers::pi / 180) {
    const double turn = std::remainder(principalAngle(t) - principalAngle(s), std::numbers::pi);
    const double scale = std::sqrt(std::abs(t.area / s.area));
    return {{place({scale, scale, turn, {}}), place({scale, scale, turn + (turn > 0 ? -1 : 1) * std::numbers::pi, {}})},
            true};
  }
  return {{place(upright)}, false};
}

// Closed-form refit from the path's diagonal pairs: the trimmed share with the smallest residuals,
// damped toward the current estimate. Keeps the current model (upright or similarity).
OutlineRegistration refit(const Problem& p, const Path& path, const OutlineRegistration& current, bool similarity,
                          const OutlineCorrespondenceParams& params) {
  const int m = static_cast<int>(p.targetFeatures.position.size());
  std::vector<std::pair<Complex, Complex>> pairs;
  for (std::size_t k = 0; k < path.cells.size(); ++k) {
    if (!path.diagonal[k]) continue;
    const auto [i, j] = path.cells[k];
    pairs.emplace_back(p.sourceSamples[static_cast<std::size_t>(i)],
                       p.targetFeatures.position[static_cast<std::size_t>((j + path.shift) % m)]);
  }
  if (pairs.size() < 8) return current;
  std::vector<std::pair<double, std::size_t>> residual;
  for (std::size_t k = 0; k < pairs.size(); ++k)
    residual.emplace_back(std::norm(toComplex(current.apply(toVec2(pairs[k].first))) - pairs[k].second), k);
  std::sort(residual.begin(), residual.end());
  const std::size_t keep =
      std::max<std::size_t>(8, static_cast<std::size_t>(params.trimFraction * static_cast<double>(pairs.size())));
  residual.resize(std::min(keep, residual.size()));
  Complex ms, mt;
  for (const auto& [r, k] : residual) ms += pairs[k].first, mt += pairs[k].second;
  ms /= static_cast<double>(residual.size());
  mt /= static_cast<double>(residual.size());
  OutlineRegistration r = current;
  const double pull = params.refitDamping;
  if (similarity) {
    // Complex Procrustes (Umeyama 1991).
    Complex cross;
    double spread = 0;
    for (const auto& [res, k] : residual) {
      cross += std::conj(pairs[k].first - ms) * (pairs[k].second - mt);
      spread += std::norm(pairs[k].first - ms);
    }
    if (!(spread > 0)) return current;
    const Complex a = (cross + pull * spread * std::polar(current.scaleX, current.rotation)) / ((1 + pull) * spread);
    if (!(std::abs(a) > 0)) return current;
    r.scaleX = r.scaleY = std::abs(a);
    r.rotation = std::arg(a);
  } else {
    double sxx = 0, sxt = 0, syy = 0, syt = 0;
    for (const auto& [res, k] : residual) {
      const Complex a = pairs[k].first - ms, b = pairs[k].second - mt;
      sxx += a.real() * a.real(), sxt += a.real() * b.real();
      syy += a.imag() * a.imag(), syt += a.imag() * b.imag();
    }
    if (!(sxx > 0 && syy > 0)) return current;
    const double sx = (sxt + pull * sxx * current.scaleX) / ((1 + pull) * sxx);
    const double sy = params.keepHeight ? 1.0 : (syt + pull * syy * current.scaleY) / ((1 + pull) * syy);
    if (!(sx > 0 && sy > 0)) return current;  // never a reflection
    r.scaleX = sx, r.scaleY = sy, r.rotation = 0;
    clampAspect(r, params);
  }
  const Vec2 moved = r.apply(toVec2(ms));
  r.translation = {r.translation.x + mt.real() - moved.x, r.translation.y + mt.imag() - moved.y};
  return r;
}

struct Solution {
  OutlineRegistration registration;
  Features source;  // registered
  Path path;
  CostGrid grid;  // the costs the path was found with
};

Expected<Problem> prepare(const Outline& s, const Outline& t, const OutlineCorrespondenceParams& params,
                          std::span<const OutlinePin> pins) {
  if (auto valid = checkParams(params); !valid) return valid.error();
  if (s.orientation() != t.orientation()) {
    return Error{"", "outline correspondence",
                 "the two outlines run opposite ways round (one clockwise, one counter-clockwise)"};
  }
  Problem p;
  p.source = &s;
  p.target = &t;
  p.radius = std::sqrt(std::abs(t.area) / std::numbers::pi);
  const int n = params.samples;
  if (!pins.empty()) {
    std::vector<OutlinePin> sorted;
    for (const OutlinePin& pin : pins) {
      if (!std::isfinite(pin.u) || !std::isfinite(pin.w))
        return Error{"", "pins", "a pin's parameter is not a finite number"};
      sorted.push_back({wrap01(pin.u), wrap01(pin.w)});
    }
    std::sort(sorted.begin(), sorted.end(), [](const OutlinePin& a, const OutlinePin& b) { return a.u < b.u; });
    // The grids start at the first pin; the others, in the order of u, must go round the target once.
    p.sourceOffset = sorted[0].u;
    p.targetOffset = sorted[0].w;
    const std::string tooClose = "two pins are less than 2/" + std::to_string(n) + " of the outline apart";
    for (std::size_t k = 0; k < sorted.size(); ++k) {
      const double du = sorted[k].u - p.sourceOffset, dw = wrap01(sorted[k].w - p.targetOffset);
      if (k > 0 && !(dw > p.pinValues.back().w - p.targetOffset)) {
        return Error{"", "pins", "the pins cross each other (their order differs between the two outlines)"};
      }
      p.pinValues.push_back({sorted[k].u, p.targetOffset + dw});
      p.pins.push_back({static_cast<int>(std::lround(du * n)), static_cast<int>(std::lround(dw * n))});
      if (k > 0 && (p.pins[k].i - p.pins[k - 1].i < 2 || p.pins[k].j - p.pins[k - 1].j < 2)) {
        return Error{"", "pins", tooClose};
      }
    }
    if (p.pins.size() > 1 && (n - p.pins.back().i < 2 || n - p.pins.back().j < 2)) return Error{"", "pins", tooClose};
  }
  p.sourceSamples = resample(s, n, p.sourceOffset, params);
  p.targetFeatures = describe(resample(t, n, p.targetOffset, params), t.orientation(), params);
  return p;
}

Solution solveRegistered(const Problem& p, const OutlineCorrespondenceParams& params) {
  std::optional<Solution> best;
  const auto [starts, similarity] = momentGuesses(*p.source, *p.target, params);
  for (const OutlineRegistration& guess : starts) {
    Solution s;
    s.registration = guess;
    s.source = registeredSource(p, guess, params);
    Warped first = solve(p, s.source, params);
    s.path = std::move(first.path);
    s.grid = std::move(first.grid);
    for (int round = 0; round < params.registrationRounds && !s.path.cells.empty(); ++round) {
      const OutlineRegistration next = refit(p, s.path, s.registration, similarity, params);
      Features moved = registeredSource(p, next, params);
      Warped refined = solve(p, moved, params, &s.path, round + 1 == params.registrationRounds);
      if (refined.path.cells.empty()) break;
      s.registration = next;
      s.source = std::move(moved);
      s.path = std::move(refined.path);
      s.grid = std::move(refined.grid);
    }
    const auto mean = [](const Solution& x) {
      return x.path.cost / static_cast<double>(std::max<std::size_t>(1, x.path.cells.size()));
    };
    if (!best || mean(s) < mean(*best)) best = std::move(s);
  }
  return std::move(*best);
}

// [SECTION] Monotone bijective output ------------------------------------------------------------

// Rescales the increments dw of one run of segments (lengths du) so they sum to `total`, each
// within [lo, hi] × du (clamp, rescale the free ones; the scale found by bisection).
void clampSlopes(std::span<double> dw, std::span<const double> du, double total, double lo, double hi) {
  double duSum = 0;
  for (double d : du) duSum += d;
  if (!(duSum > 0)) return;
  lo = std::min(lo, total / duSum);  // a pin segment steeper than the bounds keeps its own slope
  hi = std::max(hi, total / duSum);
  for (std::size_t k = 0; k < dw.size(); ++k) dw[k] = std::max(dw[k], 0.0) + 1e-9 * du[k];
  const auto sum = [&](double alpha) {
    double s = 0;
    for (std::size_t k = 0; k < dw.size(); ++k) s += std::clamp(alpha * dw[k], lo * du[k], hi * du[k]);
    return s;
  };
  double a = 0, b = 1;
  while (sum(b) < total && b < 1e12) b *= 2;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (a + b);
    (sum(mid) < total ? a : b) = mid;
  }
  for (std::size_t k = 0; k < dw.size(); ++k) dw[k] = std::clamp(b * dw[k], lo * du[k], hi * du[k]);
}

struct Knot {
  enum Kind { kPath, kLandmark, kPin };  // priority order
  double u, w;
  Kind kind;
  int sign;     // of a landmark pair
  int row = 0;  // the path cell: source sample and (shifted) target sample
  int column = 0;
};

}  // namespace

Vec2 OutlineRegistration::apply(Vec2 p) const {
  const Complex scaled(scaleX * p.x, scaleY * p.y);
  return toVec2(std::polar(1.0, rotation) * scaled + toComplex(translation));
}

double OutlineKnots::apply(double x) const {
  const std::size_t n = u.size();
  if (n == 0) return wrap01(x);
  x = wrap01(x);
  if (n == 1) return wrap01(x - u[0] + w[0]);
  std::size_t i = n - 1;
  if (x >= u[0]) i = static_cast<std::size_t>(std::upper_bound(u.begin(), u.end(), x) - u.begin()) - 1;
  const double u0 = i == n - 1 && x < u[0] ? u[i] - 1.0 : u[i];
  const double w0 = i == n - 1 && x < u[0] ? w[i] - 1.0 : w[i];
  const double u1 = i + 1 < n ? u[i + 1] : u[0] + 1.0;
  const double w1 = i + 1 < n ? w[i + 1] : w[0] + 1.0;
  const double f = u1 > u0 ? (x - u0) / (u1 - u0) : 0.0;
  return wrap01(w0 + f * (w1 - w0));
}

Expected<OutlineRegistration> registerOutlines(std::span<const Vec2> source, std::span<const Vec2> target,
                                               const OutlineCorrespondenceParams& params) {
  auto s = makeOutline(source, "source");
  if (!s) return s.error();
  auto t = makeOutline(target, "target");
  if (!t) return t.error();
  auto problem = prepare(*s, *t, params, {});
  if (!problem) return problem.error();
  return solveRegistered(*problem, params).registration;
}

Expected<std::vector<OutlineLandmark>> findOutlineLandmarks(std::span<const Vec2> outline,
                                                            const OutlineCorrespondenceParams& params) {
  auto o = makeOutline(outline, "the");
  if (!o) return o.error();
  if (auto valid = checkParams(params); !valid) return valid.error();
  const Features f = describe(resample(*o, params.samples, 0.0, params), o->orientation(), params);
  std::vector<OutlineLandmark> out;
  for (int i = 0; i < params.samples; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (f.landmark[k] != 0)
      out.push_back(
          {static_cast<double>(i) / params.samples, f.landmark[k], f.landmarkTurning[k], f.landmarkScales[k]});
  }
  return out;
}

Expected<OutlineCorrespondence> correspondOutlines(std::span<const Vec2> source, std::span<const Vec2> target,
                                                   const OutlineCorrespondenceParams& params,
                                                   std::span<const OutlinePin> pins) {
  auto s = makeOutline(source, "source");
  if (!s) return s.error();
  auto t = makeOutline(target, "target");
  if (!t) return t.error();
  auto prepared = prepare(*s, *t, params, pins);
  if (!prepared) return prepared.error();
  const Problem& p = *prepared;
  const Solution solution = solveRegistered(p, params);
  const Path& path = solution.path;
  if (path.cells.empty()) {
    return Error{"", "outline correspondence", "no warping path satisfies the pins and the step limits"};
  }
  const int n = params.samples, m = params.samples;

  // Knots: every knotSpacing-th diagonal cell, the landmark pairs, the pins; at most one per source
  // sample (pin over landmark over path). Knot 0 is the path's start (pin 0 with pins).
  std::vector<Knot> knots;
  int diagonalCount = 0, lastRow = -1;
  std::size_t nextPin = 0;
  for (std::size_t k = 0; k < path.cells.size(); ++k) {
    const auto [i, j] = path.cells[k];
    const int ls = solution.source.landmark[static_cast<std::size_t>(i)];
    const int lt = p.targetFeatures.landmark[static_cast<std::size_t>((j + path.shift) % m)];
    Knot knot{p.sourceOffset + static_cast<double>(i) / n,
              p.targetOffset + static_cast<double>(j + path.shift) / m,
              Knot::kPath,
              0,
              i,
              j};
    if (nextPin < p.pins.size() && p.pins[nextPin].i == i && p.pins[nextPin].j == j) {
      knot = {p.pinValues[nextPin].u, p.pinValues[nextPin].w, Knot::kPin, 0, i, j};
      ++nextPin;
    } else if (ls != 0 && ls == lt) {
      knot.kind = Knot::kLandmark;
      knot.sign = ls;
    } else if (!(path.diagonal[k] && diagonalCount++ % std::max(1, params.knotSpacing) == 0)) {
      continue;
    }
    if (i == lastRow) {
      if (knot.kind > knots.back().kind) knots.back() = knot;
      continue;
    }
    knots.push_back(knot);
    lastRow = i;
  }

  // Path knots to sub-sample precision: the vertex of the parabola through the costs of the cell and
  // its two neighbours in the target direction.
  if (params.subsampleKnots) {
    const CostGrid& grid = solution.grid;
    for (Knot& knot : knots) {
      if (knot.kind != Knot::kPath) continue;
      const int jt = (knot.column + path.shift) % m;
      const double before = grid.at(knot.row, (jt + m - 1) % m), here = grid.at(knot.row, jt),
                   after = grid.at(knot.row, (jt + 1) % m);
      const double curvature = before - 2 * here + after;
      if (std::isfinite(curvature) && curvature > 0)
        knot.w += std::clamp(0.5 * (before - after) / curvature, -0.5, 0.5) / m;
    }
  }

  // Bounded slopes (strictly increasing at least), one turn in all; pins stay where they are. Runs
  // between fixed knots (knot 0 and the pins) keep their total.
  {
    const bool bounded = params.maxSlope > 0;
    const double lo = bounded ? params.minSlope : 1e-6, hi = bounded ? params.maxSlope : 1e6;
    const std::size_t count = knots.size();
    const auto uAt = [&](std::size_t k) { return k < count ? knots[k].u : knots[0].u + 1.0; };
    const auto wAt = [&](std::size_t k) { return k < count ? knots[k].w : knots[0].w + 1.0; };
    std::vector<std::size_t> fixed{0};
    for (std::size_t k = 1; k < count; ++k) {
      if (knots[k].kind == Knot::kPin) fixed.push_back(k);
    }
    fixed.push_back(count);
    for (std::size_t r = 0; r + 1 < fixed.size(); ++r) {
      const std::size_t begin = fixed[r], end = fixed[r + 1];
      std::vector<double> du, dw;
      for (std::size_t k = begin; k < end; ++k) du.push_back(uAt(k + 1) - uAt(k)), dw.push_back(wAt(k + 1) - wAt(k));
      clampSlopes(dw, du, wAt(end) - wAt(begin), lo, hi);
      for (std::size_t k = begin; k + 1 < end; ++k) knots[k + 1].w = knots[k].w + dw[k - begin];
    }
  }

  // Normalise: u in [0, 1) increasing from the smallest, w increasing with w_0 in [0, 1).
  std::vector<Knot> ordered;
  for (const Knot& k : knots) {
    if (k.u >= 1.0) ordered.push_back({k.u - 1.0, k.w - 1.0, k.kind, k.sign});
  }
  for (const Knot& k : knots) {
    if (k.u < 1.0) ordered.push_back(k);
  }
  OutlineCorrespondence out;
  const double lift = std::floor(ordered.front().w);
  for (const Knot& k : ordered) {
    out.knots.u.push_back(k.u);
    out.knots.w.push_back(k.w - lift);
    if (k.kind == Knot::kLandmark)
      out.landmarks.push_back({k.u, wrap01(k.w), toVec2(s->at(k.u)), toVec2(t->at(k.w)), k.sign});
  }
  out.registration = solution.registration;
  out.meanCost = path.cost / static_cast<double>(path.cells.size());
  out.lowConfidence = out.meanCost > params.lowConfidenceCost;
  return out;
}

}  // namespace standee::authoring
