#include "standee/authoring/fit/cauchy.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

namespace standee::authoring {

using Complex = std::complex<double>;

namespace {

double cross(Complex a, Complex b) { return a.real() * b.imag() - a.imag() * b.real(); }

double segmentDistance(Complex p, Complex a, Complex b) {
  const Complex ab = b - a;
  const double len2 = std::norm(ab);
  double s = len2 > 0.0 ? (std::conj(ab) * (p - a)).real() / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return std::abs(p - (a + s * ab));
}

bool segmentsIntersect(Complex a, Complex b, Complex c, Complex d) {
  const double d1 = cross(b - a, c - a);
  const double d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c);
  const double d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

// Chain first..last (indices modulo n, last may exceed n - 1): keeps the vertex farthest from the
// chord relative to its own tolerance while any exceeds it.
void douglasPeucker(const Eigen::VectorXcd& p, int first, int last, const Eigen::VectorXd& tolerance,
                    std::vector<bool>& keep) {
  const int n = static_cast<int>(p.size());
  double worst = -1.0;
  int worstIndex = -1;
  for (int k = first + 1; k < last; ++k) {
    const double d = segmentDistance(p[k % n], p[first % n], p[last % n]) / tolerance[k % n];
    if (d > worst) {
      worst = d;
      worstIndex = k;
    }
  }
  if (worstIndex < 0 || worst <= 1.0) return;
  keep[static_cast<std::size_t>(worstIndex % n)] = true;
  douglasPeucker(p, first, worstIndex, tolerance, keep);
  douglasPeucker(p, worstIndex, last, tolerance, keep);
}

// simplifyClosedPolygon() with a tolerance per vertex (#n, positive).
std::vector<int> simplifyWithTolerances(const Eigen::VectorXcd& polygon, const Eigen::VectorXd& tolerance) {
  const int n = static_cast<int>(polygon.size());
  std::vector<int> kept;
  if (n <= 3) {
    for (int i = 0; i < n; ++i) kept.push_back(i);
    return kept;
  }
  // Split the loop at vertex 0 and the vertex farthest from it, then simplify both chains.
  int far = 1;
  for (int i = 1; i < n; ++i) {
    if (std::abs(polygon[i] - polygon[0]) > std::abs(polygon[far] - polygon[0])) far = i;
  }
  std::vector<bool> keep(static_cast<std::size_t>(n), false);
  keep[0] = true;
  keep[static_cast<std::size_t>(far)] = true;
  douglasPeucker(polygon, 0, far, tolerance, keep);
  douglasPeucker(polygon, far, n, tolerance, keep);
  for (int i = 0; i < n; ++i) {
    if (keep[static_cast<std::size_t>(i)]) kept.push_back(i);
  }
  // A degenerate chain (all within tolerance) may leave only 2 vertices: add the farthest third.
  if (kept.size() < 3) {
    int third = -1;
    double best = -1.0;
    for (int i = 0; i < n; ++i) {
      const double d = segmentDistance(polygon[i], polygon[0], polygon[far]);
      if (d > best && i != 0 && i != far) {
        best = d;
        third = i;
      }
    }
    kept.push_back(third);
    std::sort(kept.begin(), kept.end());
  }
  return kept;
}

}  // namespace

double polygonSignedArea(const Eigen::VectorXcd& polygon) {
  double twice = 0.0;
  const Eigen::Index n = polygon.size();
  for (Eigen::Index i = 0; i < n; ++i) twice += cross(polygon[i], polygon[(i + 1) % n]);
  return 0.5 * twice;
}

bool isSimplePolygon(const Eigen::VectorXcd& polygon) {
  const Eigen::Index n = polygon.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segmentsIntersect(polygon[i], polygon[(i + 1) % n], polygon[j], polygon[(j + 1) % n])) return false;
    }
  }
  return true;
}

double distanceToPolygon(const Eigen::VectorXcd& polygon, Complex z) {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Index n = polygon.size();
  for (Eigen::Index i = 0; i < n; ++i) best = std::min(best, segmentDistance(z, polygon[i], polygon[(i + 1) % n]));
  return best;
}

std::vector<int> simplifyClosedPolygon(const Eigen::VectorXcd& polygon, double tolerance) {
  return simplifyWithTolerances(polygon, Eigen::VectorXd::Constant(polygon.size(), tolerance));
}

Eigen::VectorXd featureBoundedOffsets(const Eigen::VectorXcd& ccwOutline, double maxOffset, double minOffset) {
  const Eigen::Index n = ccwOutline.size();
  const Complex minusI(0.0, -1.0);
  // Arc length at each vertex (for the window that excludes the vertex's own neighbourhood).
  Eigen::VectorXd arc(n);
  double perimeter = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    arc[i] = perimeter;
    perimeter += std::abs(ccwOutline[(i + 1) % n] - ccwOutline[i]);
  }
  const double window = 2.0 * maxOffset;
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex v = ccwOutline[i];
    const Complex prev = ccwOutline[(i + n - 1) % n], next = ccwOutline[(i + 1) % n];
    Complex normal = minusI * (next - prev);  // outward vertex normal (interior on the left)
    if (std::abs(normal) > 0.0) normal /= std::abs(normal);
    double h = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j) {
      // Arc distance from vertex i to edge j (j .. j + 1), the shorter way round the loop.
      const double along = std::fabs(arc[j] - arc[i]);
      const double alongNext = std::fabs((j + 1 < n ? arc[j + 1] : perimeter) - arc[i]);
      const double arcDistance = std::min({along, perimeter - along, alongNext, perimeter - alongNext});
      if (arcDistance < window) continue;
      const Complex a = ccwOutline[j], b = ccwOutline[(j + 1) % n];
      const Complex ab = b - a;
      const double len2 = std::norm(ab);
      const double s = len2 > 0.0 ? std::clamp((std::conj(ab) * (v - a)).real() / len2, 0.0, 1.0) : 0.0;
      const Complex q = a + s * ab;
      if ((std::conj(normal) * (q - v)).real() <= 0.0) continue;  // behind the vertex: not across a gap
      h = std::min(h, std::abs(q - v));
    }
    d[i] = std::clamp(0.4 * h, minOffset, maxOffset);
  }
  // Smooth along the outline (two passes each way): the offset changes no faster than half the
  // distance travelled, so neighbouring offset edges stay nearly parallel.
  for (int pass = 0; pass < 2; ++pass) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index j = (i + n - 1) % n;
      d[i] = std::min(d[i], d[j] + 0.5 * std::abs(ccwOutline[i] - ccwOutline[j]));
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      const Eigen::Index j = (i + 1) % n;
      d[i] = std::min(d[i], d[j] + 0.5 * std::abs(ccwOutline[i] - ccwOutline[j]));
    }
  }
  return d;
}

Eigen::VectorXcd offsetPolygon(const Eigen::VectorXcd& ccwPolygon, const Eigen::VectorXd& edgeDistances,
                               std::vector<Eigen::Index>* firstOfVertex) {
  const Eigen::Index n = ccwPolygon.size();
  if (firstOfVertex) firstOfVertex->assign(static_cast<std::size_t>(n), 0);
  std::vector<Complex> out;
  out.reserve(static_cast<std::size_t>(n) * 2);
  const Complex minusI(0.0, -1.0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index ip = (i + n - 1) % n;
    const Complex prev = ccwPolygon[ip];
    const Complex cur = ccwPolygon[i];
    const Complex next = ccwPolygon[(i + 1) % n];
    // Outward normals of the two edges (the interior of a CCW polygon is on the left) and their
    // offsets.
    const Complex n0 = minusI * (cur - prev) / std::abs(cur - prev);
    const Complex n1 = minusI * (next - cur) / std::abs(next - cur);
    const double e0 = edgeDistances[ip];
    const double e1 = edgeDistances[i];
    const double dot = (std::conj(n0) * n1).real();
    const double det = cross(n0, n1);
    const bool convex = cross(cur - prev, next - cur) > 0.0;
    // x with x . n0 = e0 and x . n1 = e1 (Cramer); nearly parallel edges: the mean normal.
    Complex x;
    if (std::fabs(det) < 1e-9) {
      x = 0.5 * (e0 + e1) * (n0 + n1) / std::max(std::abs(n0 + n1), 1e-12);
    } else {
      x = Complex(e0 * n1.imag() - e1 * n0.imag(), n0.real() * e1 - n1.real() * e0) / det;
    }
    if (firstOfVertex) (*firstOfVertex)[static_cast<std::size_t>(i)] = static_cast<Eigen::Index>(out.size());
    if (convex && (std::abs(x) > 2.0 * std::max(e0, e1) || 1.0 + dot < 0.125)) {
      out.push_back(cur + e0 * n0);
      out.push_back(cur + e1 * n1);
    } else {
      out.push_back(cur + x);
    }
  }
  Eigen::VectorXcd result(static_cast<Eigen::Index>(out.size()));
  for (std::size_t i = 0; i < out.size(); ++i) result[static_cast<Eigen::Index>(i)] = out[i];
  return result;
}

Eigen::VectorXcd offsetPolygon(const Eigen::VectorXcd& ccwPolygon, double distance) {
  const Eigen::Index n = ccwPolygon.size();
  std::vector<Complex> out;
  out.reserve(static_cast<std::size_t>(n) * 2);
  const Complex minusI(0.0, -1.0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex prev = ccwPolygon[(i + n - 1) % n];
    const Complex cur = ccwPolygon[i];
    const Complex next = ccwPolygon[(i + 1) % n];
    // Outward normals of the two edges (the interior of a CCW polygon is on the left).
    const Complex n0 = minusI * (cur - prev) / std::abs(cur - prev);
    const Complex n1 = minusI * (next - cur) / std::abs(next - cur);
    const double dot = (std::conj(n0) * n1).real();
    const bool convex = cross(cur - prev, next - cur) > 0.0;
    if (convex && 1.0 + dot < 0.125) {
      out.push_back(cur + distance * n0);
      out.push_back(cur + distance * n1);
    } else {
      out.push_back(cur + distance * (n0 + n1) / (1.0 + dot));
    }
  }
  Eigen::VectorXcd result(static_cast<Eigen::Index>(out.size()));
  for (std::size_t i = 0; i < out.size(); ++i) result[static_cast<Eigen::Index>(i)] = out[i];
  return result;
}

Eigen::VectorXcd subdividePolygon(const Eigen::VectorXcd& polygon, int factor) {
  STANDEE_ASSERT(factor >= 1, "standee::authoring::subdividePolygon(): factor must be >= 1");
  const Eigen::Index n = polygon.size();
  Eigen::VectorXcd out(n * factor);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex a = polygon[i];
    const Complex b = polygon[(i + 1) % n];
    for (int k = 0; k < factor; ++k) out[i * factor + k] = a + (b - a) * (static_cast<double>(k) / factor);
  }
  return out;
}

namespace {

// A short edge between reflex corners (the bottom of a V notch) whose offset turns backwards makes
// a swallowtail loop in the offset. Drops its reflex end vertex (the chord bridges the notch, so
// the polygon only grows) and gives the merged edge the smaller offset, until no edge turns back.
void removeSwallowtails(Eigen::VectorXcd& polygon, Eigen::VectorXd& edgeOffsets) {
  auto reflex = [&](Eigen::Index i) {
    const Eigen::Index n = polygon.size();
    return cross(polygon[i] - polygon[(i + n - 1) % n], polygon[(i + 1) % n] - polygon[i]) < 0.0;
  };
  for (bool changed = true; changed && polygon.size() > 3;) {
    changed = false;
    const Eigen::Index n = polygon.size();
    std::vector<Eigen::Index> first;
    const Eigen::VectorXcd offset = offsetPolygon(polygon, edgeOffsets, &first);
    auto lastOf = [&](Eigen::Index i) {
      return i + 1 < n ? first[static_cast<std::size_t>(i + 1)] - 1 : offset.size() - 1;
    };
    for (Eigen::Index i = 0; i < n && !changed; ++i) {
      const Eigen::Index j = (i + 1) % n;
      const Complex along = polygon[j] - polygon[i];
      const Complex moved = offset[first[static_cast<std::size_t>(j)]] - offset[lastOf(i)];
      if ((std::conj(along) * moved).real() > 0.0) continue;
      const Eigen::Index drop = reflex(j) ? j : (reflex(i) ? i : -1);
      if (drop < 0) continue;
      // The edges before and after `drop` merge; the merged edge keeps the smaller offset.
      const Eigen::Index before = (drop + n - 1) % n;
      const double merged = std::min(edgeOffsets[before], edgeOffsets[drop]);
      Eigen::VectorXcd p(n - 1);
      Eigen::VectorXd e(n - 1);
      for (Eigen::Index a = 0, b = 0; a < n; ++a) {
        if (a == drop) continue;
        p[b] = polygon[a];
        e[b] = a == before ? merged : edgeOffsets[a];
        ++b;
      }
      polygon = std::move(p);
      edgeOffsets = std::move(e);
      changed = true;
    }
  }
}

// One attempt of buildVirtualCage() with the offset `offsets` (#P) at the outline vertices.
Expected<Eigen::VectorXcd> cageAtOffsets(const Eigen::VectorXcd& outline, const Eigen::VectorXd& offsets, bool uniform,
                                         const VirtualCageParams& params) {
  // Tolerance: at most half the local offset, so the simplified outline offset by it still clears
  // the true outline by about half of it; lowered (bisection on the scale) to keep up to
  // targetVertices of detail.
  double hi = 0.5;
  std::vector<int> kept = simplifyWithTolerances(outline, hi * offsets);
  if (static_cast<int>(kept.size()) > params.maxVertices) {
    return Error{"", "outline",
                 "outline is too detailed for a virtual cage at offset " + std::to_string(params.offsetFraction) +
                     " of the shape size (" + std::to_string(kept.size()) + " vertices needed, limit " +
                     std::to_string(params.maxVertices) + ")"};
  }
  if (static_cast<int>(kept.size()) < params.targetVertices) {
    double lo = 1.0 / 64.0;
    std::vector<int> fine = simplifyWithTolerances(outline, lo * offsets);
    if (static_cast<int>(fine.size()) <= params.targetVertices) {
      kept = fine;
    } else {
      for (int iteration = 0; iteration < 20; ++iteration) {
        const double mid = 0.5 * (lo + hi);
        std::vector<int> trial = simplifyWithTolerances(outline, mid * offsets);
        if (static_cast<int>(trial.size()) <= params.targetVertices) {
          hi = mid;
          kept = std::move(trial);
        } else {
          lo = mid;
        }
      }
    }
  }
  // Each simplified edge moves out by the smallest offset along the outline chain it replaces (a
  // long edge may pass a narrow gap between its end vertices).
  const Eigen::Index n = outline.size();
  Eigen::VectorXcd simplified(static_cast<Eigen::Index>(kept.size()));
  Eigen::VectorXd edgeOffsets(static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) {
    simplified[static_cast<Eigen::Index>(i)] = outline[kept[i]];
    const Eigen::Index from = kept[i];
    const Eigen::Index to = i + 1 < kept.size() ? kept[i + 1] : kept[0] + n;
    double smallest = offsets[from];
    for (Eigen::Index k = from; k <= to; ++k) smallest = std::min(smallest, offsets[k % n]);
    edgeOffsets[static_cast<Eigen::Index>(i)] = smallest;
  }
  if (!uniform) removeSwallowtails(simplified, edgeOffsets);
  Eigen::VectorXcd cage = uniform ? offsetPolygon(simplified, offsets[0]) : offsetPolygon(simplified, edgeOffsets);
  // Subdivide the longest edges: more coefficients (expressiveness) without moving the cage.
  while (cage.size() < params.minVertices) {
    Eigen::Index longest = 0;
    for (Eigen::Index i = 0; i < cage.size(); ++i) {
      if (std::abs(cage[(i + 1) % cage.size()] - cage[i]) >
          std::abs(cage[(longest + 1) % cage.size()] - cage[longest])) {
        longest = i;
      }
    }
    Eigen::VectorXcd grown(cage.size() + 1);
    grown.head(longest + 1) = cage.head(longest + 1);
    grown[longest + 1] = 0.5 * (cage[longest] + cage[(longest + 1) % cage.size()]);
    grown.tail(cage.size() - longest - 1) = cage.tail(cage.size() - longest - 1);
    cage = std::move(grown);
  }
  if (polygonSignedArea(cage) <= 0.0 || !isSimplePolygon(cage)) {
    return Error{"", "outline",
                 "the outward offset of the outline self-intersects (a narrow gap or notch narrower than the "
                 "offset " +
                     std::to_string(params.offsetFraction) + " of the shape size)"};
  }
  return cage;
}

}  // namespace

Expected<Eigen::VectorXcd> buildVirtualCage(const Eigen::VectorXcd& outline, double shapeSize,
                                            const VirtualCageParams& params, Eigen::VectorXd* outlineOffsets) {
  if (outline.size() < 3) return Error{"", "outline", "outline has fewer than 3 vertices"};
  const double offset = params.offsetFraction * shapeSize;
  if (!(offset > 0.0)) return Error{"", "outline", "cage offset must be positive"};
  Eigen::VectorXcd ccw = outline;
  const bool reversed = polygonSignedArea(ccw) <= 0.0;
  if (reversed) ccw.reverseInPlace();
  auto report = [&](const Eigen::VectorXd& offsets) {
    if (!outlineOffsets) return;
    *outlineOffsets = offsets;
    if (reversed) outlineOffsets->reverseInPlace();
  };
  if (!params.boundByFeatureSize) {
    const Eigen::VectorXd offsets = Eigen::VectorXd::Constant(ccw.size(), offset);
    report(offsets);
    return cageAtOffsets(ccw, offsets, true, params);
  }
  // The next strategy when the bounded cage still crosses itself (real-art.md §5): a smaller d0.
  std::optional<Error> first;
  for (const double scale : {1.0, 0.5, 0.25}) {
    const double minOffset = std::min(params.minOffsetFraction * shapeSize, scale * offset);
    const Eigen::VectorXd offsets = featureBoundedOffsets(ccw, scale * offset, minOffset);
    auto cage = cageAtOffsets(ccw, offsets, false, params);
    if (cage) {
      report(offsets);
      return cage;
    }
    if (!first) first = cage.error();
  }
  return *first;
}

CauchyMatrices cauchyCoordinates(const Eigen::VectorXcd& cage, const Eigen::VectorXcd& points, unsigned parts) {
  const Eigen::Index n = cage.size();
  const Eigen::Index np = points.size();
  STANDEE_ASSERT(n >= 3, "standee::authoring::cauchyCoordinates(): cage has fewer than 3 vertices");
  CauchyMatrices out;
  const bool wantC = (parts & kCauchyC) != 0;
  const bool wantD = (parts & kCauchyD) != 0;
  const bool wantE = (parts & kCauchyE) != 0;
  if (wantC) out.c.resize(np, n);
  if (wantD) out.d.resize(np, n);
  if (wantE) out.e.resize(np, n);
  // edge[j] = v_{j+1} - v_j (the bdh.md A_{j+1}); k = 1 / (2 pi i).
  // k / edge[j], once per edge: the loops below multiply (a complex division is several times
  // slower, and its library routine is not inlined).
  const Complex k = 1.0 / Complex(0.0, 2.0 * std::numbers::pi);
  Eigen::VectorXcd kOverEdge(n);
  for (Eigen::Index j = 0; j < n; ++j) kOverEdge[j] = k / (cage[(j + 1) % n] - cage[j]);
  Eigen::VectorXcd b(n), logRatio(n);
  Eigen::VectorXd logAbs(n);
  for (Eigen::Index p = 0; p < np; ++p) {
    const Complex z = points[p];
    for (Eigen::Index j = 0; j < n; ++j) b[j] = cage[j] - z;
    // One log per (point, edge), shared by the two columns of the edge's end vertices. The
    // principal Log(B_{j+1} / B_j) = log|B_{j+1}| - log|B_j| + i arg(B_{j+1} conj(B_j)), from one real
    // log per cage vertex and an atan2: several times cheaper than std::log of the complex ratio,
    // which takes a slow exact path when the ratio's modulus is close to 1 (the common case).
    if (wantC || wantD) {
      for (Eigen::Index j = 0; j < n; ++j) logAbs[j] = 0.5 * std::log(std::norm(b[j]));
      for (Eigen::Index j = 0; j < n; ++j) {
        const Complex u = b[j], w = b[(j + 1) % n];
        const double cross = u.real() * w.imag() - u.imag() * w.real();
        const double dot = u.real() * w.real() + u.imag() * w.imag();
        logRatio[j] = Complex(logAbs[(j + 1) % n] - logAbs[j], std::atan2(cross, dot));
      }
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::Index jm = (j + n - 1) % n;
      const Eigen::Index jp = (j + 1) % n;
      if (wantC) out.c(p, j) = b[jp] * kOverEdge[j] * logRatio[j] - b[jm] * kOverEdge[jm] * logRatio[jm];
      if (wantD) out.d(p, j) = logRatio[jm] * kOverEdge[jm] - logRatio[j] * kOverEdge[j];
      if (wantE) out.e(p, j) = k * (b[jp] - b[jm]) / (b[jm] * b[j] * b[jp]);
    }
  }
  return out;
}

double cauchyPartitionOfUnityError(const Eigen::MatrixXcd& c) {
  if (c.rows() == 0) return 0.0;
  return (c.rowwise().sum().array() - Complex(1.0, 0.0)).abs().maxCoeff();
}

}  // namespace standee::authoring
