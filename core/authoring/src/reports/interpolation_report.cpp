#include "standee/authoring/reports/interpolation_report.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>

#include "standee/authoring/fit/bdh_build.h"
#include "standee/authoring/mesh/alpha_mesh.h"
#include "standee/runtime/file_io.h"

namespace standee::authoring {

using Complex = std::complex<double>;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr std::uint64_t kMaxObjBytes = 256ull << 20;
}  // namespace

// [SECTION] OBJ ---------------------------------------------------------------------------------

Expected<TriMesh2> readObj(const std::filesystem::path& path) {
  const std::string name = displayPath(path);
  auto text = readFileText(path, kMaxObjBytes);
  if (!text) return text.error();
  std::vector<double> xy;
  std::vector<int> faces;
  std::istringstream in(*text);
  std::string line;
  int lineNumber = 0;
  while (std::getline(in, line)) {
    ++lineNumber;
    const std::string where = "line " + std::to_string(lineNumber);
    std::istringstream words(line);
    std::string kind;
    if (!(words >> kind)) continue;
    if (kind == "v") {
      double x = 0.0, y = 0.0;
      if (!(words >> x >> y) || !std::isfinite(x) || !std::isfinite(y)) {
        return Error{name, where, "expected 'v x y [z]' with finite numbers"};
      }
      xy.push_back(x);
      xy.push_back(y);
    } else if (kind == "f") {
      std::vector<int> polygon;
      std::string token;
      const int vertexCount = static_cast<int>(xy.size() / 2);
      while (words >> token) {
        const std::string first = token.substr(0, token.find('/'));
        int index = 0;
        const auto [end, ec] = std::from_chars(first.data(), first.data() + first.size(), index);
        if (ec != std::errc() || end != first.data() + first.size() || index == 0) {
          return Error{name, where, "bad face index '" + token + "'"};
        }
        const int zeroBased = index > 0 ? index - 1 : vertexCount + index;
        if (zeroBased < 0 || zeroBased >= vertexCount) {
          return Error{name, where, "face index " + first + " refers to a vertex not defined before this line"};
        }
        polygon.push_back(zeroBased);
      }
      if (polygon.size() < 3) return Error{name, where, "a face needs at least 3 vertices"};
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
        faces.push_back(polygon[0]);
        faces.push_back(polygon[k]);
        faces.push_back(polygon[k + 1]);
      }
    }
  }
  if (xy.empty() || faces.empty()) return Error{name, "", "no vertices or no faces ('v' and 'f' lines)"};
  TriMesh2 mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(xy.size() / 2), 2);
  for (std::size_t i = 0; i < xy.size() / 2; ++i) {
    mesh.vertices(static_cast<Eigen::Index>(i), 0) = xy[2 * i];
    mesh.vertices(static_cast<Eigen::Index>(i), 1) = xy[2 * i + 1];
  }
  mesh.triangles.resize(static_cast<Eigen::Index>(faces.size() / 3), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) {
    mesh.triangles(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = faces[i];
  }
  return mesh;
}

std::string objText(const TriMesh2& mesh, std::string_view comment) {
  std::string out;
  out.reserve(static_cast<std::size_t>(mesh.vertexCount()) * 40 + static_cast<std::size_t>(mesh.triangleCount()) * 24);
  if (!comment.empty()) {
    out += "# ";
    out += comment;
    out += '\n';
  }
  char buffer[96];
  for (int v = 0; v < mesh.vertexCount(); ++v) {
    std::snprintf(buffer, sizeof buffer, "v %.17g %.17g 0\n", mesh.vertices(v, 0), mesh.vertices(v, 1));
    out += buffer;
  }
  for (int f = 0; f < mesh.triangleCount(); ++f) {
    std::snprintf(buffer, sizeof buffer, "f %d %d %d\n", mesh.triangles(f, 0) + 1, mesh.triangles(f, 1) + 1,
                  mesh.triangles(f, 2) + 1);
    out += buffer;
  }
  return out;
}

// [SECTION] Sequences ---------------------------------------------------------------------------

Expected<SequenceReport> runInterpolationSequence(const TriMesh2& a, const Eigen::MatrixX2d& b,
                                                  InterpolationMethod method, const InterpolationParams& params,
                                                  int steps, std::vector<Eigen::MatrixX2d>* frames,
                                                  const std::string& fileA, const std::string& fileB) {
  STANDEE_ASSERT(steps >= 1, "standee::authoring::runInterpolationSequence(): steps must be >= 1");
  auto built = makeInterpolator(a, b, method, params, fileA, fileB);
  if (!built) return built.error();
  SequenceReport report;
  report.method = method;
  report.vertices = a.vertexCount();
  report.triangles = a.triangleCount();
  report.buildMilliseconds = built->buildMilliseconds;
  report.shapeSize = boundingBoxDiagonal(a.vertices);
  report.bdh = built->bdh;
  report.inputEnvelope = triangleDistortion(a, a.vertices);
  report.inputEnvelope.merge(triangleDistortion(a, b));
  MeshInterpolator& interpolator = *built->interpolator;
  const auto* bdh = dynamic_cast<const BdhInterpolator*>(&interpolator);
  if (bdh) report.bdhRawEndpointError = bdh->rawEndpointError() / report.shapeSize;
  Eigen::MatrixX2d positions(a.vertexCount(), 2);
  if (frames) frames->clear();
  for (int i = 0; i <= steps; ++i) {
    StepReport step;
    step.t = static_cast<double>(i) / steps;
    const auto start = std::chrono::steady_clock::now();
    interpolator.evaluate(step.t, positions);
    step.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    step.triangles = triangleDistortion(a, positions);
    if (bdh) step.fields = bdh->lastFieldStats();
    report.overall.merge(step.triangles);
    if (i > 0 && i < steps) report.overallInterior.merge(step.triangles);
    if (i == 0) report.endpointError0 = maxVertexDistance(positions, a.vertices) / report.shapeSize;
    if (i == steps) report.endpointError1 = maxVertexDistance(positions, b) / report.shapeSize;
    if (frames) frames->push_back(positions);
    report.steps.push_back(step);
  }
  return report;
}

namespace {

nlohmann::json statsJson(const DistortionStats& s) {
  return {{"count", s.count},
          {"flipped", s.flipped},
          {"max_k", s.maxK},
          {"max_sigma1", s.maxSigma1},
          {"min_sigma2", std::isfinite(s.minSigma2) ? s.minSigma2 : 0.0}};
}

}  // namespace

std::string sequenceReportJson(const SequenceReport& r) {
  nlohmann::json j;
  j["method"] = std::string(methodName(r.method));
  j["vertices"] = r.vertices;
  j["triangles"] = r.triangles;
  j["build_ms"] = r.buildMilliseconds;
  j["shape_size"] = r.shapeSize;
  j["input_envelope"] = statsJson(r.inputEnvelope);
  j["overall"] = statsJson(r.overall);
  j["endpoint_error"] = {{"t0", r.endpointError0}, {"t1", r.endpointError1}, {"relative_to", "shape size"}};
  if (r.bdh) {
    const BdhBuildReport& b = *r.bdh;
    nlohmann::json keyframes = nlohmann::json::array();
    for (const KeyframeReport& k : b.keyframes) {
      keyframes.push_back({{"bounds", statsJson(k.certificate.boundary)},
                           {"interior", statsJson(k.certificate.interior)},
                           {"winding", k.certificate.winding},
                           {"mesh", statsJson(k.certificate.mesh)},
                           {"envelope_excess", k.envelopeExcess},
                           {"repaired", k.repaired},
                           {"repair_blend", k.repairBlend},
                           {"fit_residual", {{"max", k.residual.max}, {"rms", k.residual.rms}}}});
    }
    j["bdh"] = {{"cage_vertices", b.cageVertices},
                {"cage_offset", b.cageOffsetFraction},
                {"cage_refinement", b.cageRefinement},
                {"input_envelope", statsJson(b.inputEnvelope)},
                {"regularization", b.regularization},
                {"attempts", b.attempts},
                {"turns", b.turns},
                {"reproduces_inputs", b.reproducesInputs},
                {"residual_jacobian", b.residualJacobian},
                {"samples", b.samples},
                {"dense_samples", b.denseSamples},
                {"metric_basis", b.metricBasis},
                {"metric_segments", b.metricSegments},
                {"metric_extension_residual", b.metricExtensionResidual},
                {"raw_endpoint_error", r.bdhRawEndpointError},
                {"keyframes", keyframes}};
  }
  nlohmann::json steps = nlohmann::json::array();
  for (const StepReport& s : r.steps) {
    nlohmann::json step = statsJson(s.triangles);
    step["t"] = s.t;
    step["ms"] = s.milliseconds;
    if (s.fields) {
      nlohmann::json fields = statsJson(s.fields->samples);
      fields["rho"] = s.fields->rho;
      fields["vertices"] = statsJson(s.fields->vertices);
      step["analytic"] = fields;
    }
    steps.push_back(step);
  }
  j["steps"] = steps;
  return j.dump(2) + "\n";
}

// [SECTION] Generated test pairs ----------------------------------------------------------------

TriMesh2 rectangleMesh(double x0, double y0, double w, double h, int nx, int ny) {
  STANDEE_ASSERT(nx >= 1 && ny >= 1, "standee::authoring::rectangleMesh(): needs at least one cell");
  TriMesh2 mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(nx + 1) * (ny + 1), 2);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      mesh.vertices(j * (nx + 1) + i, 0) = x0 + w * i / nx;
      mesh.vertices(j * (nx + 1) + i, 1) = y0 + h * j / ny;
    }
  }
  mesh.triangles.resize(static_cast<Eigen::Index>(nx) * ny * 2, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int v00 = j * (nx + 1) + i, v10 = v00 + 1, v01 = v00 + nx + 1, v11 = v01 + 1;
      // Alternate the diagonal so the mesh has no preferred shear direction.
      if ((i + j) % 2 == 0) {
        mesh.triangles.row(f++) << v00, v10, v11;
        mesh.triangles.row(f++) << v00, v11, v01;
      } else {
        mesh.triangles.row(f++) << v00, v10, v01;
        mesh.triangles.row(f++) << v10, v11, v01;
      }
    }
  }
  return mesh;
}

namespace {

// Star-shaped polar mesh: centre vertex plus `rings` rings of `sectors` vertices at radius
// (r / rings) R(theta). CCW.
TriMesh2 polarMesh(const std::function<double(double)>& radius, int rings, int sectors) {
  TriMesh2 mesh;
  mesh.vertices.resize(1 + static_cast<Eigen::Index>(rings) * sectors, 2);
  mesh.vertices.row(0) << 0.0, 0.0;
  for (int r = 1; r <= rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      const double theta = 2.0 * kPi * s / sectors;
      const double rho = radius(theta) * r / rings;
      mesh.vertices.row(1 + (r - 1) * sectors + s) << rho * std::cos(theta), rho * std::sin(theta);
    }
  }
  mesh.triangles.resize(static_cast<Eigen::Index>(sectors) * (2 * rings - 1), 3);
  int f = 0;
  auto id = [&](int r, int s) { return 1 + (r - 1) * sectors + (s % sectors); };
  for (int s = 0; s < sectors; ++s) mesh.triangles.row(f++) << 0, id(1, s), id(1, s + 1);
  for (int r = 1; r < rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      mesh.triangles.row(f++) << id(r, s), id(r + 1, s), id(r + 1, s + 1);
      mesh.triangles.row(f++) << id(r, s), id(r + 1, s + 1), id(r, s + 1);
    }
  }
  return mesh;
}

Complex simpson(const std::function<Complex(Complex)>& g, Complex from, Complex to, int pieces) {
  const Complex h = (to - from) / static_cast<double>(2 * pieces);
  Complex sum = g(from) + g(to);
  for (int k = 1; k < 2 * pieces; ++k) sum += (k % 2 ? 4.0 : 2.0) * g(from + static_cast<double>(k) * h);
  return sum * h / 3.0;
}

Eigen::MatrixX2d mapVertices(const Eigen::MatrixX2d& v, const std::function<Complex(Complex)>& f) {
  Eigen::MatrixX2d out(v.rows(), 2);
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const Complex w = f(Complex(v(i, 0), v(i, 1)));
    out(i, 0) = w.real();
    out(i, 1) = w.imag();
  }
  return out;
}

// [SECTION] Animal look-alikes (the BDH paper's examples: thin legs, tails, narrow gaps) -------

// Signed distances (world units, y up) of the primitives the animals are drawn with.
double capsuleDistance(Complex z, Complex a, Complex b, double radius) {
  const Complex ab = b - a;
  const double s = std::clamp((std::conj(ab) * (z - a)).real() / std::norm(ab), 0.0, 1.0);
  return std::abs(z - (a + s * ab)) - radius;
}

double roundedBoxDistance(Complex z, Complex lo, Complex hi, double radius) {
  const Complex centre = 0.5 * (lo + hi);
  const double qx = std::abs(z.real() - centre.real()) - 0.5 * (hi.real() - lo.real()) + radius;
  const double qy = std::abs(z.imag() - centre.imag()) - 0.5 * (hi.imag() - lo.imag()) + radius;
  return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0)) + std::min(std::max(qx, qy), 0.0) - radius;
}

// The shape (signed distance < 0 inside) rasterised at `pixelsPerUnit` (anti-aliased alpha) and
// meshed by meshDrawing, as a drawing would be, with edges of about the length that gives
// `vertices` vertices. Returned in world units, y up, CCW.
TriMesh2 meshShape(const std::function<double(Complex)>& distance, Complex lo, Complex hi, double pixelsPerUnit,
                   int vertices) {
  const int width = static_cast<int>(std::ceil((hi.real() - lo.real()) * pixelsPerUnit)) + 8;
  const int height = static_cast<int>(std::ceil((hi.imag() - lo.imag()) * pixelsPerUnit)) + 8;
  Image image(width, height);
  double areaPx = 0.0;
  auto world = [&](double px, double py) {
    return Complex(lo.real() + (px - 4.0) / pixelsPerUnit, hi.imag() - (py - 4.0) / pixelsPerUnit);
  };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double coverage = std::clamp(0.5 - distance(world(x + 0.5, y + 0.5)) * pixelsPerUnit, 0.0, 1.0);
      std::uint8_t* p = image.pixel(x, y);
      p[0] = p[1] = p[2] = 128;
      p[3] = static_cast<std::uint8_t>(std::lround(255.0 * coverage));
      areaPx += coverage;
    }
  }
  AlphaMeshParams params;
  params.contour.maxDeviationPx = 0.25;
  // Equilateral triangles of edge e: about areaPx / (0.866 e^2) vertices; the refinement to 25
  // degrees adds about as many again.
  params.maxEdgePx = std::max(2.0, std::sqrt(areaPx / (0.43 * std::max(vertices, 100))));
  auto meshed = meshDrawing(image, {nullptr, nullptr}, params, "animal");
  STANDEE_ASSERT(static_cast<bool>(meshed), "standee::authoring::makeShapePair(): the animal did not mesh");
  const DrawingMesh& m = meshed->mesh;
  TriMesh2 mesh;
  mesh.vertices.resize(static_cast<Eigen::Index>(m.vertices.size()), 2);
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    const Complex z = world(m.vertices[v].x, m.vertices[v].y);
    mesh.vertices.row(static_cast<Eigen::Index>(v)) << z.real(), z.imag();
  }
  // Positive in the pixel frame (y down) is negative in y up: swap two corners.
  mesh.triangles.resize(static_cast<Eigen::Index>(m.triangles.size()), 3);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    mesh.triangles.row(static_cast<Eigen::Index>(f)) << m.triangles[f][0], m.triangles[f][2], m.triangles[f][1];
  }
  return mesh;
}

// A limb bent along its axis: from `base` along the unit `axis`, the axis turns by
// angle * smoothstep((s - start) / ramp) at arc length s, and each point keeps its distance n from
// the axis: f = base + axis (c(s) + i n exp(i theta(s))), c' = exp(i theta). The stretch along the
// axis is 1 - n theta'(s), so a thin limb bends with little distortion (a bounded-distortion map,
// fold-free while |n| theta' < 1). Points with s <= start are not moved.
struct Limb {
  Complex base;
  Complex axis;
  double angle = 0.0;
  double ramp = 1.0;
  double start = 0.0;
  std::function<bool(Complex)> contains;  // which points of the shape belong to the limb

  [[nodiscard]] double theta(double s) const {
    const double u = std::clamp((s - start) / ramp, 0.0, 1.0);
    return angle * u * u * (3.0 - 2.0 * u);
  }
  [[nodiscard]] Complex bend(Complex z) const {
    const Complex local = std::conj(axis) * (z - base);
    const double s = local.real(), n = local.imag();
    if (s <= start) return z;
    const Complex i(0.0, 1.0);
    const Complex along = start + simpson([&](Complex u) { return std::exp(i * theta(u.real())); }, start, s, 24);
    return base + axis * (along + i * n * std::exp(i * theta(s)));
  }
};

Eigen::MatrixX2d bendLimbs(const Eigen::MatrixX2d& v, const std::vector<Limb>& limbs) {
  return mapVertices(v, [&](Complex z) {
    for (const Limb& limb : limbs) {
      if (limb.contains(z)) return limb.bend(z);
    }
    return z;
  });
}

// The keyframe as the BDH paper's are: a harmonic map (its deformer authors them on a cage), here
// the certified harmonic map closest to `target` on a fine cage (about 200 vertices at offset 0.003,
// bounded by the local feature size), sampled at the vertices. Interpolating it tests the
// interpolation, not how well a coarser cage fits a non-harmonic bend.
Eigen::MatrixX2d harmonicKeyframe(const TriMesh2& a, const Eigen::MatrixX2d& target) {
  BdhBuildParams params;
  params.offsetFractions = {0.003};
  params.cageRefinements = {1};
  params.cage.targetVertices = 200;
  params.cage.minVertices = 200;
  params.cage.maxVertices = 400;
  params.envelopeTolerance = -1.0;
  params.repairByLineSearch = false;
  auto fit = fitKeyframe(a, target, params, "animal keyframe");
  STANDEE_ASSERT(static_cast<bool>(fit), "standee::authoring::makeShapePair(): the animal keyframe did not fit");
  Eigen::VectorXcd y = evaluateHarmonicMap(fit->cAtVertices, fit->keyframe.map);
  if (fit->mirrored) y = y.conjugate();
  Eigen::MatrixX2d out(y.size(), 2);
  out.col(0) = y.real();
  out.col(1) = y.imag();
  return out;
}

// Thin-legged quadruped with a long tail (the giraffe / raptor / cat of the BDH examples): body
// 2 x 0.6, four legs 0.1 wide and 1 long, a 0.9 long tail 0.07 wide, a neck and head.
ShapePair quadrupedPair(int vertices) {
  ShapePair pair;
  const Complex down(0.0, -1.0), left(-1.0, 0.0);
  const double legX[4] = {-0.8, -0.55, 0.55, 0.8};
  auto distance = [&](Complex z) {
    double d = roundedBoxDistance(z, {-1.0, 0.0}, {1.0, 0.6}, 0.12);
    for (double x : legX) d = std::min(d, capsuleDistance(z, {x, 0.05}, {x, -0.95}, 0.05));
    d = std::min(d, capsuleDistance(z, {-0.95, 0.45}, {-1.9, 0.45}, 0.035));
    d = std::min(d, capsuleDistance(z, {0.8, 0.4}, {1.35, 1.3}, 0.09));
    d = std::min(d, capsuleDistance(z, {1.3, 1.35}, {1.75, 1.2}, 0.12));
    return d;
  };
  pair.a = meshShape(distance, {-1.95, -1.01}, {1.9, 1.5}, 160.0, vertices);
  // Front legs swing forward, hind legs back (so neighbours part), the tail curls up by ~115 degrees.
  const double swing[4] = {-0.5, -0.35, 0.35, 0.5};
  std::vector<Limb> limbs;
  for (int k = 0; k < 4; ++k) {
    const double x = legX[k];
    limbs.push_back({{x, 0.0}, down, swing[k], 0.35, 0.0, [x](Complex z) {
                       return z.imag() < 0.0 && std::abs(z.real() - x) < 0.12;
                     }});
  }
  limbs.push_back({{-1.0, 0.45}, left, -2.0, 0.9, 0.0, [](Complex z) { return z.real() < -1.0; }});
  pair.b = harmonicKeyframe(pair.a, bendLimbs(pair.a.vertices, limbs));
  pair.description =
      "quadruped drawn as an image and meshed (meshDrawing): legs 0.1 wide swing by 20-29 degrees, the 0.9 long "
      "tail curls up by 115 degrees (keyframe: the harmonic map closest to that bend, as the BDH examples' "
      "keyframes are harmonic)";
  return pair;
}

// Elephant with narrow gaps (0.02 of a 3.3-wide shape, under twice the default cage offset): two
// pairs of legs whose members nearly touch, a tail hanging close to the rump, a trunk.
ShapePair elephantPair(int vertices) {
  ShapePair pair;
  const double gap = 0.02, legWidth = 0.3;
  const double legX[4] = {-0.95, -0.95 + legWidth + gap, 0.95 - legWidth - gap, 0.95};
  const Complex down(0.0, -1.0);
  auto distance = [&](Complex z) {
    double d = roundedBoxDistance(z, {-1.2, 0.0}, {1.2, 1.0}, 0.2);
    for (double x : legX) {
      d = std::min(d, roundedBoxDistance(z, {x - 0.5 * legWidth, -0.8}, {x + 0.5 * legWidth, 0.1}, 0.04));
    }
    d = std::min(d, capsuleDistance(z, {1.35, 0.8}, {1.36, 0.81}, 0.45));     // head
    d = std::min(d, capsuleDistance(z, {1.55, 0.45}, {1.62, -0.7}, 0.08));    // trunk
    d = std::min(d, capsuleDistance(z, {-1.1, 0.85}, {-1.25, 0.85}, 0.03));   // tail root
    d = std::min(d, capsuleDistance(z, {-1.25, 0.85}, {-1.25, 0.15}, 0.03));  // tail
    return std::max(d, -capsuleDistance(z, {-1.2 - 0.5 * gap, 0.78}, {-1.2 - 0.5 * gap, 0.0}, 0.5 * gap));
  };
  pair.a = meshShape(distance, {-1.32, -0.82}, {1.85, 1.3}, 160.0, vertices);
  std::vector<Limb> limbs;
  for (int k = 0; k < 4; ++k) {
    const double x = legX[k];
    const double angle = k < 2 ? -0.25 : 0.25;  // each pair bends the same way: its gap stays open
    limbs.push_back({{x, 0.0}, down, angle, 0.45, 0.0, [x, legWidth](Complex z) {
                       return z.imag() < 0.0 && z.real() < 1.2 && std::abs(z.real() - x) < 0.5 * legWidth + 0.011;
                     }});
  }
  limbs.push_back({{1.56, 0.3},
                   (Complex(1.62, -0.7) - Complex(1.55, 0.45)) / std::abs(Complex(0.07, -1.15)),
                   1.1,
                   0.8,
                   0.05,
                   [](Complex z) { return z.real() > 1.2 && z.imag() < 0.3; }});
  limbs.push_back({{-1.25, 0.75}, down, -0.6, 0.5, 0.0, [gap](Complex z) {
                     return z.real() < -1.2 - 0.5 * gap && z.imag() < 0.75;
                   }});
  pair.b = harmonicKeyframe(pair.a, bendLimbs(pair.a.vertices, limbs));
  pair.description =
      "elephant drawn as an image and meshed (meshDrawing), with 0.02-wide gaps between the legs of each pair and "
      "between tail and rump: the leg pairs bend by 14 degrees, the trunk curls forward by 63 degrees, the tail "
      "swings out by 34 degrees (keyframe: the harmonic map closest to that bend)";
  return pair;
}

}  // namespace

std::vector<std::string> animalPairNames() { return {"quadruped", "elephant-gaps"}; }

std::vector<std::string> shapePairNames() { return {"bent-bar", "snake-curl", "star-twist", "blob-stretch"}; }

ShapePair makeShapePair(std::string_view name, int vertices) {
  ShapePair pair;
  pair.name = std::string(name);
  const Complex i(0.0, 1.0);
  if (name == "bent-bar") {
    // A 10 x 1 bar bent into a 270-degree arc by the conformal g(z) = -i R (exp(i z / R) - 1), then
    // stretched in the target frame (f = g + 0.15 conj(g), harmonic, k = 0.15), turned and moved.
    const int ny = std::max(2, static_cast<int>(std::lround(std::sqrt(vertices / 10.0))));
    pair.a = rectangleMesh(-5.0, -0.5, 10.0, 1.0, 10 * ny, ny);
    const double radius = 10.0 / (1.5 * kPi);
    pair.b = mapVertices(pair.a.vertices, [&](Complex z) {
      const Complex g = -i * radius * (std::exp(i * z / radius) - 1.0);
      return std::exp(i * 0.3) * (g + 0.15 * std::conj(g)) + Complex(3.0, 1.0);
    });
    pair.description = "10 x 1 bar bent into a 270 degree arc, then stretched (k = 0.15)";
  } else if (name == "snake-curl") {
    // A 20 x 1.2 bar whose tail curls up: holomorphic g with g' = exp(i phi (z / L)^2), phi = 2.5 pi
    // (the tail turns by 1.25 turns, the inner side is compressed to 0.57), plus 0.1 conj(g).
    const int ny = std::max(2, static_cast<int>(std::lround(std::sqrt(vertices / 16.7))));
    const int nx = static_cast<int>(std::lround(16.7 * ny));
    pair.a = rectangleMesh(0.0, -0.6, 20.0, 1.2, nx, ny);
    const double phi = 2.5 * kPi, length = 20.0;
    auto gPrime = [&](Complex z) { return std::exp(i * phi * (z / length) * (z / length)); };
    // Integrate g' along each grid row (short pieces: accurate), from the row start reached from 0.
    pair.b.resize(pair.a.vertices.rows(), 2);
    for (int j = 0; j <= ny; ++j) {
      Complex previous(0.0, 0.0);
      Complex g(0.0, 0.0);
      for (int k = 0; k <= nx; ++k) {
        const int v = j * (nx + 1) + k;
        const Complex z(pair.a.vertices(v, 0), pair.a.vertices(v, 1));
        g += k == 0 ? simpson(gPrime, Complex(0.0, 0.0), z, 16) : simpson(gPrime, previous, z, 4);
        previous = z;
        const Complex w = g + 0.1 * std::conj(g);
        pair.b(v, 0) = w.real();
        pair.b(v, 1) = w.imag();
      }
    }
    pair.description = "20 x 1.2 bar whose tail curls up by 1.25 turns, then sheared (k = 0.1)";
  } else if (name == "star-twist") {
    // Five-armed star; one arm curls about its base by up to 0.3 pi at the tip (not a harmonic map),
    // and the whole star turns by 0.8 pi, so the tip turns by 1.1 pi (more than half a turn).
    // Three times more sectors than rings: the arms' flanks need angular resolution.
    const int rings = std::max(3, static_cast<int>(std::lround(std::sqrt(vertices / (6.0 * kPi)))));
    const int sectors = std::max(20, static_cast<int>(std::lround(6.0 * kPi * rings)));
    pair.a = polarMesh([](double theta) { return 1.0 + 0.5 * std::cos(5.0 * theta); }, rings, sectors);
    const double tau = 0.3 * kPi;
    pair.b = mapVertices(pair.a.vertices, [&](Complex z) {
      const double u = std::clamp(z.real() - 0.5, 0.0, 1.0);
      const Complex base(0.5, 0.0);
      const Complex twisted = base + (z - base) * std::exp(i * tau * u * u);
      return std::exp(i * 0.8 * kPi) * twisted;
    });
    pair.description =
        "five-armed star, one arm curled by 0.3 pi at the tip (not harmonic), whole star turned by 0.8 pi";
  } else if (name == "blob-stretch") {
    // A blob stretched 3x along x with a harmonic bend (w = 3x + i (y + (x^2 - y^2) / 4)), turned by
    // 126 degrees.
    const int rings = std::max(3, static_cast<int>(std::lround(std::sqrt(vertices / (2.0 * kPi)))));
    const int sectors = std::max(20, static_cast<int>(std::lround(2.0 * kPi * rings)));
    pair.a = polarMesh([](double theta) { return 1.0 + 0.25 * std::sin(3.0 * theta) + 0.1 * std::cos(2.0 * theta); },
                       rings, sectors);
    pair.b = mapVertices(pair.a.vertices, [&](Complex z) {
      const Complex w(3.0 * z.real(), z.imag() + 0.25 * (z.real() * z.real() - z.imag() * z.imag()));
      return std::exp(i * 2.2) * w;
    });
    pair.description = "blob stretched 3x along x with a bend, turned by 126 degrees";
  } else if (name == "quadruped") {
    pair = quadrupedPair(vertices);
    pair.name = std::string(name);
  } else if (name == "elephant-gaps") {
    pair = elephantPair(vertices);
    pair.name = std::string(name);
  } else {
    STANDEE_ASSERT(false, "standee::authoring::makeShapePair(): unknown pair name");
  }
  return pair;
}

std::string interpolationTableMarkdown(int vertices, int steps, const InterpolationParams& params) {
  std::string md;
  char line[1024];
  md += "# Interpolation quality: BDH against the baselines\n\n";
  md += "Generated by `standee-cli interpolate-table -o docs/interpolation.md` (do not edit by hand).\n\n";
  std::snprintf(line, sizeof line,
                "Each pair is interpolated over %d steps (t = 0, 1/%d, ..., 1). Distortion is measured per triangle "
                "from the final positions (bdh.md §4.3), over all steps. *Envelope* is the same measure on the two "
                "input meshes. *In envelope* means 0 flipped triangles, max k <= envelope + 0.01 (k is "
                "dimensionless), max sigma1 <= 1.01 x envelope and min sigma2 >= 0.99 x envelope. BDH's endpoints "
                "are its certified harmonic fits of the inputs (fit residual below each table), so every method is "
                "also checked against its own endpoints: the frames 0 < t < 1 against the per-triangle envelope of "
                "its own t = 0 and t = 1 frames. The *input endpoints* row is BDH as the view transitions use it "
                "(reproduceInputKeyframes): t = 0 and t = 1 are the input meshes exactly and the fit residual is "
                "blended in linearly. Timings are single runs inside this report; the benchmark "
                "(standee_bench_bdh) gives medians.\n\n",
                steps, steps);
  md += line;
  std::vector<std::string> names = shapePairNames();
  for (const std::string& name : animalPairNames()) names.push_back(name);
  for (const std::string& name : names) {
    const ShapePair pair = makeShapePair(name, vertices);
    std::snprintf(line, sizeof line, "## %s\n\n%s; %d vertices, %d triangles.\n\n", name.c_str(),
                  pair.description.c_str(), pair.a.vertexCount(), pair.a.triangleCount());
    md += line;
    md +=
        "| method | flipped (triangle-frames) | max k | max sigma1 | min sigma2 | in input envelope | in own "
        "endpoints' envelope | build ms | ms/frame |\n";
    md += "|---|---|---|---|---|---|---|---|---|\n";
    const DistortionStats envelope = [&] {
      DistortionStats e = triangleDistortion(pair.a, pair.a.vertices);
      e.merge(triangleDistortion(pair.a, pair.b));
      return e;
    }();
    auto within = [](const DistortionStats& st, const DistortionStats& e) {
      return st.flipped == 0 && st.maxK <= e.maxK + 0.01 && st.maxSigma1 <= 1.01 * e.maxSigma1 &&
             st.minSigma2 >= 0.99 * e.minSigma2;
    };
    std::snprintf(line, sizeof line, "| *envelope (inputs)* | %d | %.3f | %.3f | %.3f | | | | |\n", envelope.flipped,
                  envelope.maxK, envelope.maxSigma1, envelope.minSigma2);
    md += line;
    std::string notes;
    std::string outside;  // BDH rows outside the input envelope, and by how much
    std::optional<KeyframeReport> metricFit;
    int metricAttempts = 0;
    // What leaves the envelope: "max k 0.170 > 0.160 + 0.01" etc.
    auto violations = [](const DistortionStats& st, const DistortionStats& e) {
      std::string v;
      char text[160];
      auto add = [&](const char* what) { v += v.empty() ? what : std::string(", ") + what; };
      if (st.flipped > 0) {
        std::snprintf(text, sizeof text, "%d flipped", st.flipped);
        add(text);
      }
      if (st.maxK > e.maxK + 0.01) {
        std::snprintf(text, sizeof text, "max k %.3f > %.3f + 0.01", st.maxK, e.maxK);
        add(text);
      }
      if (st.maxSigma1 > 1.01 * e.maxSigma1) {
        std::snprintf(text, sizeof text, "max sigma1 %.3f > 1.01 x %.3f", st.maxSigma1, e.maxSigma1);
        add(text);
      }
      if (st.minSigma2 < 0.99 * e.minSigma2) {
        std::snprintf(text, sizeof text, "min sigma2 %.3f < 0.99 x %.3f", st.minSigma2, e.minSigma2);
        add(text);
      }
      return v;
    };
    struct Row {
      const char* label;
      InterpolationMethod method;
      bool naiveAngles;
      bool inputEndpoints;
    };
    const Row rows[] = {{"linear", InterpolationMethod::kLinear, false, false},
                        {"arap (principal angles)", InterpolationMethod::kArap, true, false},
                        {"arap", InterpolationMethod::kArap, false, false},
                        {"bdh-nu", InterpolationMethod::kBdhNu, false, false},
                        {"bdh-eta", InterpolationMethod::kBdhEta, false, false},
                        {"bdh (metric)", InterpolationMethod::kBdhMetric, false, false},
                        {"bdh (metric, input endpoints)", InterpolationMethod::kBdhMetric, false, true}};
    for (const Row& row : rows) {
      const InterpolationMethod method = row.method;
      InterpolationParams rowParams = params;
      rowParams.arap.consistentAngles = !row.naiveAngles;
      rowParams.bdh.reproduceInputKeyframes = row.inputEndpoints;
      if (!row.inputEndpoints) rowParams.bdh.reproduceInputsBelow = 0.0;  // the fits' own endpoints
      auto report = runInterpolationSequence(pair.a, pair.b, method, rowParams, steps);
      if (!report) {
        std::snprintf(line, sizeof line, "| %s | build failed: %s | | | | | | | |\n", row.label,
                      report.error().message().c_str());
        md += line;
        continue;
      }
      const DistortionStats& s = report->overall;
      DistortionStats ends = report->steps.front().triangles;
      ends.merge(report->steps.back().triangles);
      double frameMs = 0.0;
      for (const StepReport& step : report->steps) frameMs += step.milliseconds;
      frameMs /= static_cast<double>(report->steps.size());
      std::snprintf(line, sizeof line, "| %s | %d | %.3f | %.3f | %.3f | %s | %s | %.1f | %.3f |\n", row.label,
                    s.flipped, s.maxK, s.maxSigma1, s.minSigma2, within(s, envelope) ? "yes" : "**no**",
                    within(report->overallInterior, ends) ? "yes" : "**no**", report->buildMilliseconds, frameMs);
      md += line;
      if (report->bdh && !within(s, envelope)) {
        outside += std::string(outside.empty() ? "" : "; ") + row.label + ": " + violations(s, envelope);
      }
      if (report->bdh && method == InterpolationMethod::kBdhMetric && !row.inputEndpoints) {
        const BdhBuildReport& b = *report->bdh;
        const KeyframeReport& k1 = b.keyframes[1];
        std::snprintf(line, sizeof line,
                      "\nBDH keyframe maps: cage n = %d (refinement %d) at offset %.3g of the shape size, %d "
                      "setting(s) tried; keyframe 1 analytic bounds k %.3f, sigma1 %.3f, sigma2 %.3f (winding %d), "
                      "per triangle k %.3f, sigma1 %.3f, sigma2 %.3f (%s %.2g); fit "
                      "residual max %.2e, rms %.2e of the shape size; metric basis n' = %d, %d t-segment(s), "
                      "extension residual %.1e; raw integration error at the endpoints %.1e of the shape size "
                      "(calibrated out).\n",
                      b.cageVertices, b.cageRefinement, b.cageOffsetFraction, b.attempts, k1.certificate.boundary.maxK,
                      k1.certificate.boundary.maxSigma1, k1.certificate.boundary.minSigma2, k1.certificate.winding,
                      k1.certificate.mesh.maxK, k1.certificate.mesh.maxSigma1, k1.certificate.mesh.minSigma2,
                      k1.envelopeExcess <= 0.0 ? "inside the input envelope, excess" : "input envelope exceeded by",
                      k1.envelopeExcess, k1.residual.max, k1.residual.rms, b.metricBasis, b.metricSegments,
                      b.metricExtensionResidual, report->bdhRawEndpointError);
        notes += line;
        if (k1.repaired) {
          std::snprintf(line, sizeof line,
                        "\n**Keyframe 1 is a repaired approximation**: its fit is not locally injective, and the "
                        "certified map is the line-search blend s = %.3f of it with the best similarity, %.2e of the "
                        "shape size from the input.\n",
                        k1.repairBlend, k1.residual.max);
          notes += line;
        }
        metricFit = k1;
        metricAttempts = b.attempts;
      }
    }
    md += notes;
    if (!outside.empty()) {
      md += "\nBDH outside the input envelope: " + outside + ".";
      if (metricFit && metricFit->residual.max > 1e-3) {
        const DistortionStats& m = metricFit->certificate.mesh;
        std::snprintf(line, sizeof line,
                      " Keyframe 1 is not harmonic: the closest certified harmonic map found (%d settings) is "
                      "%.2e of the shape size (max; rms %.2e) from it, with per-triangle k %.3f, sigma1 %.3f, "
                      "sigma2 %.3f against the input envelope's %.3f, %.3f, %.3f. BDH from the fits ends at that "
                      "map, not at the input; with the input endpoints the residual is blended in linearly, which "
                      "is not a harmonic map and not covered by the certificate.",
                      metricAttempts, metricFit->residual.max, metricFit->residual.rms, m.maxK, m.maxSigma1,
                      m.minSigma2, envelope.maxK, envelope.maxSigma1, envelope.minSigma2);
        md += line;
      }
      md += "\n";
    }
    md += "\n";
  }
  return md;
}

}  // namespace standee::authoring
