// The procedural mannequin and its CPU ray caster (orthographic, supersampled).
#include "standee/authoring/sample/mannequin.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/authoring/import/layers.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/project_json.h"
#include "standee/runtime/views.h"

namespace standee::authoring {
namespace {

// ---- small vector algebra ----------------------------------------------------------------
Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
Vec3 normalized(Vec3 a) { return a * (1.0 / std::sqrt(dot(a, a))); }

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- camera ------------------------------------------------------------------------------
// Orthographic camera of product.md §1: the viewer sits at azimuth a (from the facing direction,
// turning toward the character's right, which is -x) and elevation e.
struct Camera {
  Vec3 toViewer;  // unit vector from the character toward the viewer
  Vec3 right;     // screen right
  Vec3 up;        // screen up
  double anchorX, anchorY, pixelsPerUnit;

  Camera(double azimuthDeg, double elevationDeg, const MannequinParams& params) {
    const double a = azimuthDeg * kRadiansPerDegree, e = elevationDeg * kRadiansPerDegree;
    toViewer = {-std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e)};
    right = {std::cos(a), 0, std::sin(a)};
    up = cross(toViewer, right);
    const auto anchor = mannequinAnchor(params);
    anchorX = anchor[0];
    anchorY = anchor[1];
    pixelsPerUnit = params.pixelsPerUnit;
  }
  // Ray origin for canvas position (px, py) (pixel units, continuous); direction is -toViewer.
  [[nodiscard]] Vec3 origin(double px, double py) const {
    return right * ((px - anchorX) / pixelsPerUnit) + up * ((anchorY - py) / pixelsPerUnit) + toViewer * 10.0;
  }
  [[nodiscard]] std::array<double, 2> project(Vec3 p) const {
    return {anchorX + dot(p, right) * pixelsPerUnit, anchorY - dot(p, up) * pixelsPerUnit};
  }
};

// ---- ray / solid intersection --------------------------------------------------------------
struct Interval {
  double enter = kInf;
  double exit = -kInf;
  [[nodiscard]] bool hit() const { return enter <= exit; }
};

// Roots of |o + t d|^2 = 1 in the unit-sphere space of an ellipsoid or sphere.
Interval unitSphere(Vec3 o, Vec3 d) {
  const double a = dot(d, d), b = dot(o, d), c = dot(o, o) - 1.0;
  const double disc = b * b - a * c;
  if (disc < 0) return {};
  const double s = std::sqrt(disc);
  return {(-b - s) / a, (-b + s) / a};
}

Interval sphere(Vec3 o, Vec3 d, Vec3 centre, double radius) {
  return unitSphere((o - centre) * (1.0 / radius), d * (1.0 / radius));
}

Interval intersect(const Solid& solid, Vec3 o, Vec3 d) {
  if (solid.kind == Solid::Kind::Ellipsoid) {
    const Vec3 r = solid.radii;
    const Vec3 oc = o - solid.a;
    return unitSphere({oc.x / r.x, oc.y / r.y, oc.z / r.z}, {d.x / r.x, d.y / r.y, d.z / r.z});
  }
  // Capsule = finite cylinder U two end spheres; the union's interval is the hull of the parts'
  // intervals (they overlap, the capsule being convex).
  const double radius = solid.radii.x;
  const Vec3 axis = solid.b - solid.a;
  const double length2 = dot(axis, axis);
  Interval result = sphere(o, d, solid.a, radius);
  const Interval end = sphere(o, d, solid.b, radius);
  if (end.hit()) result = {std::min(result.enter, end.enter), std::max(result.exit, end.exit)};
  // Infinite cylinder: |(o + t d - a) x axis|^2 = r^2 |axis|^2, as a quadratic in t.
  const Vec3 oa = o - solid.a;
  const double dAxis = dot(d, axis), oAxis = dot(oa, axis);
  const double qa = length2 * dot(d, d) - dAxis * dAxis;
  const double qb = length2 * dot(oa, d) - oAxis * dAxis;
  const double qc = length2 * dot(oa, oa) - oAxis * oAxis - radius * radius * length2;
  if (qa > 1e-12 * length2) {
    const double disc = qb * qb - qa * qc;
    if (disc >= 0) {
      const double s = std::sqrt(disc);
      double t0 = (-qb - s) / qa, t1 = (-qb + s) / qa;
      // Clip to the slab 0 <= (p - a).axis <= |axis|^2.
      if (std::abs(dAxis) > 1e-15) {
        double s0 = -oAxis / dAxis, s1 = (length2 - oAxis) / dAxis;
        if (s0 > s1) std::swap(s0, s1);
        t0 = std::max(t0, s0);
        t1 = std::min(t1, s1);
      } else if (oAxis < 0 || oAxis > length2) {
        t1 = -kInf;
      }
      if (t0 <= t1) result = {std::min(result.enter, t0), std::max(result.exit, t1)};
    }
  }
  return result;
}

Vec3 surfaceNormal(const Solid& solid, Vec3 p) {
  if (solid.kind == Solid::Kind::Ellipsoid) {
    const Vec3 r = solid.radii, q = p - solid.a;
    return normalized({q.x / (r.x * r.x), q.y / (r.y * r.y), q.z / (r.z * r.z)});
  }
  const Vec3 axis = solid.b - solid.a;
  const double s = std::clamp(dot(p - solid.a, axis) / dot(axis, axis), 0.0, 1.0);
  return normalized(p - (solid.a + axis * s));
}

double boundingRadius(const Solid& solid) {
  return solid.kind == Solid::Kind::Ellipsoid ? std::max({solid.radii.x, solid.radii.y, solid.radii.z}) : solid.radii.x;
}

struct Hit {
  double t = kInf;
  Vec3 point;
  Vec3 normal;
};

// First surface hit of a part along o + t d, t > 0.
Hit castPart(const MannequinPart& part, Vec3 o, Vec3 d) {
  Hit best;
  const Solid* bestSolid = nullptr;
  for (const Solid& solid : part.solids) {
    const Interval i = intersect(solid, o, d);
    if (i.hit() && i.enter > 0 && i.enter < best.t) {
      best.t = i.enter;
      bestSolid = &solid;
    }
  }
  if (bestSolid) {
    best.point = o + d * best.t;
    best.normal = surfaceNormal(*bestSolid, best.point);
  }
  return best;
}

// True when a ray leaving p toward `direction` passes through a solid of the part.
bool selfOccluded(const MannequinPart& part, Vec3 p, Vec3 direction) {
  constexpr double kEpsilon = 1e-6;
  for (const Solid& solid : part.solids) {
    const Interval i = intersect(solid, p, direction);
    if (i.hit() && i.exit > kEpsilon && i.enter < kInf) return true;
  }
  return false;
}

// ---- shading -------------------------------------------------------------------------------
std::array<double, 3> surfaceColour(const MannequinPart& part, Vec3 p, Vec3 n, const Camera& camera) {
  const Vec3 q = p - part.centre;
  bool patterned = false;
  switch (part.pattern) {
    case Pattern::Plain:
      break;
    case Pattern::Stripes:
    case Pattern::Rings: {
      const double s = dot(q, part.axis) / part.patternScale;
      patterned = s - std::floor(s) < 0.5;
      break;
    }
    case Pattern::Dots: {
      const Vec3 g = q * (1.0 / part.patternScale);
      const Vec3 f{g.x - std::round(g.x), g.y - std::round(g.y), g.z - std::round(g.z)};
      patterned = dot(f, f) < 0.3 * 0.3;
      break;
    }
    case Pattern::Pupil:
      patterned = n.z > 0.86;
      break;
  }
  const auto& base = patterned ? part.patternColour : part.colour;
  // Light from the viewer's upper left, fixed to the camera as an artist lights each view.
  const Vec3 light = normalized(camera.right * -0.35 + camera.up * 0.55 + camera.toViewer * 0.75);
  const double shade = 0.38 + 0.62 * std::max(0.0, dot(n, light));
  return {base[0] * shade, base[1] * shade, base[2] * shade};
}

void storePixel(Image& image, int x, int y, const std::array<double, 3>& premultipliedSum, int hits, int samples) {
  std::uint8_t* px = image.pixel(x, y);
  if (hits == 0) return;
  for (int c = 0; c < 3; ++c) {
    px[c] = static_cast<std::uint8_t>(
        std::clamp(std::lround(premultipliedSum[static_cast<std::size_t>(c)] / hits), 0L, 255L));
  }
  px[3] = static_cast<std::uint8_t>(std::lround(255.0 * hits / samples));
}

// Pixel rectangle covering the projection of a set of parts (with a safety margin).
PixelRect screenBounds(const Mannequin& mannequin, const std::vector<std::size_t>& parts, const Camera& camera,
                       const MannequinParams& params) {
  double minX = kInf, minY = kInf, maxX = -kInf, maxY = -kInf;
  for (std::size_t index : parts) {
    for (const Solid& solid : mannequin.parts[index].solids) {
      const double r = boundingRadius(solid) * camera.pixelsPerUnit + 2;
      for (Vec3 c : {solid.a, solid.kind == Solid::Kind::Capsule ? solid.b : solid.a}) {
        const auto s = camera.project(c);
        minX = std::min(minX, s[0] - r);
        maxX = std::max(maxX, s[0] + r);
        minY = std::min(minY, s[1] - r);
        maxY = std::max(maxY, s[1] + r);
      }
    }
  }
  const int x0 = std::clamp(static_cast<int>(std::floor(minX)), 0, params.canvasWidth);
  const int y0 = std::clamp(static_cast<int>(std::floor(minY)), 0, params.canvasHeight);
  const int x1 = std::clamp(static_cast<int>(std::ceil(maxX)), 0, params.canvasWidth);
  const int y1 = std::clamp(static_cast<int>(std::ceil(maxY)), 0, params.canvasHeight);
  return {x0, y0, x1 - x0, y1 - y0};
}

// Ray distance to the part at every pixel centre (kInf where the part is not hit).
std::vector<double> partDepthMap(const MannequinPart& part, const Camera& camera, const MannequinParams& params) {
  std::vector<double> depth(
      static_cast<std::size_t>(params.canvasWidth) * static_cast<std::size_t>(params.canvasHeight), kInf);
  const Vec3 direction = camera.toViewer * -1.0;
  for (int y = 0; y < params.canvasHeight; ++y) {
    for (int x = 0; x < params.canvasWidth; ++x) {
      depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(params.canvasWidth) + static_cast<std::size_t>(x)] =
          castPart(part, camera.origin(x + 0.5, y + 0.5), direction).t;
    }
  }
  return depth;
}

// Layer order for a view as an artist would stack the layers: where two parts overlap, the one in
// front in most of the overlapping pixels must be drawn later. Topological order of those
// constraints (far parts first, ties by centroid depth); a cycle is broken at its weakest link.
// Returns the rank of each part.
std::vector<int> layerOrder(const Mannequin& mannequin, View view, double elevationDeg, const MannequinParams& params) {
  const Camera camera(viewCentreDegrees(view), elevationDeg, params);
  const std::size_t n = mannequin.parts.size();
  std::vector<std::vector<double>> depths;
  for (const MannequinPart& part : mannequin.parts) depths.push_back(partDepthMap(part, camera, params));
  std::vector<std::vector<long long>> inFront(n, std::vector<long long>(n, 0));
  for (std::size_t px = 0; px < depths[0].size(); ++px) {
    for (std::size_t i = 0; i < n; ++i) {
      if (depths[i][px] == kInf) continue;
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i && depths[j][px] != kInf && depths[i][px] < depths[j][px]) ++inFront[i][j];
      }
    }
  }
  // mustFollow[i][j]: i is in front of j more often than behind it, so j is drawn first.
  auto mustFollow = [&](std::size_t i, std::size_t j) { return inFront[i][j] > inFront[j][i]; };
  std::vector<int> rank(n, -1);
  for (int next = 0; next < static_cast<int>(n); ++next) {
    std::size_t best = n;
    long long bestBlocking = 0;
    double bestDepth = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (rank[i] >= 0) continue;
      // Weight of the constraints emitting i now would break: remaining parts that i must follow.
      long long blocking = 0;
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i && rank[j] < 0 && mustFollow(i, j)) blocking += inFront[i][j] - inFront[j][i];
      }
      const double depth = dot(mannequin.parts[i].centre, camera.toViewer);
      if (best == n || blocking < bestBlocking || (blocking == bestBlocking && depth < bestDepth)) {
        best = i;
        bestBlocking = blocking;
        bestDepth = depth;
      }
    }
    rank[best] = next;
  }
  return rank;
}

// ---- the figure ------------------------------------------------------------------------------
Solid ellipsoid(Vec3 centre, Vec3 radii) { return {Solid::Kind::Ellipsoid, centre, {}, radii}; }
Solid capsule(Vec3 a, Vec3 b, double radius) { return {Solid::Kind::Capsule, a, b, {radius, radius, radius}}; }

MannequinPart makePart(std::string name, std::vector<Solid> solids, std::array<unsigned char, 3> colour,
                       Pattern pattern = Pattern::Plain, std::array<unsigned char, 3> patternColour = {},
                       double scale = 0.05) {
  MannequinPart part;
  part.name = std::move(name);
  part.solids = std::move(solids);
  part.colour = colour;
  part.pattern = pattern;
  part.patternColour = patternColour;
  part.patternScale = scale;
  // Reference point: mean of the solids' centres; axis: along the first capsule.
  Vec3 sum;
  for (const Solid& s : part.solids) sum = sum + (s.kind == Solid::Kind::Capsule ? (s.a + s.b) * 0.5 : s.a);
  part.centre = sum * (1.0 / static_cast<double>(part.solids.size()));
  // Depth is the volume-weighted centre: the head's nose must not pull the head 5 cm forward.
  constexpr double kPi = 3.14159265358979323846;
  Vec3 weighted;
  double volume = 0;
  for (const Solid& s : part.solids) {
    const bool capsule = s.kind == Solid::Kind::Capsule;
    const double r = s.radii.x;
    const double v = capsule ? kPi * r * r * std::sqrt(dot(s.b - s.a, s.b - s.a)) + 4.0 / 3.0 * kPi * r * r * r
                             : 4.0 / 3.0 * kPi * s.radii.x * s.radii.y * s.radii.z;
    weighted = weighted + (capsule ? (s.a + s.b) * 0.5 : s.a) * v;
    volume += v;
  }
  part.massCentre = weighted * (1.0 / volume);
  for (const Solid& s : part.solids) {
    if (s.kind == Solid::Kind::Capsule) {
      part.axis = normalized(s.b - s.a);
      break;
    }
  }
  return part;
}

}  // namespace

Mannequin buildMannequin(MannequinPose pose) {
  Mannequin m;
  auto& p = m.parts;
  // Head with a nose, so the facing direction reads in every view.
  p.push_back(makePart(
      "head", {ellipsoid({0, 1.60, 0.0}, {0.105, 0.125, 0.11}), ellipsoid({0, 1.585, 0.105}, {0.018, 0.03, 0.03})},
      {232, 190, 160}, Pattern::Dots, {214, 160, 130}, 0.035));
  p.push_back(makePart("hair", {ellipsoid({0, 1.665, -0.04}, {0.113, 0.1, 0.105})}, {92, 58, 40}, Pattern::Stripes,
                       {120, 80, 52}, 0.03));
  p.back().axis = normalized({1, 0, 0.3});
  // Eyes look forward (+z); eye_r is on the character's right (-x).
  p.push_back(makePart("eye_r", {ellipsoid({-0.038, 1.625, 0.088}, {0.02, 0.016, 0.02})}, {250, 250, 245},
                       Pattern::Pupil, {30, 40, 90}));
  p.push_back(makePart("eye_l", {ellipsoid({0.038, 1.625, 0.088}, {0.02, 0.016, 0.02})}, {250, 250, 245},
                       Pattern::Pupil, {30, 40, 90}));
  p.push_back(makePart("mouth", {ellipsoid({0, 1.54, 0.094}, {0.036, 0.011, 0.018})}, {170, 40, 50}));
  p.push_back(makePart("torso", {ellipsoid({0, 1.26, 0}, {0.19, 0.25, 0.12})}, {40, 150, 130}, Pattern::Stripes,
                       {230, 230, 210}, 0.06));
  p.push_back(makePart("pelvis", {ellipsoid({0, 0.96, 0}, {0.16, 0.1, 0.11})}, {40, 50, 110}, Pattern::Dots,
                       {200, 200, 230}, 0.04));
  // The joints of each side, the right side (-x) first. Walking: right arm forward, left arm
  // back; left leg forward, right leg back (the left side mirrors x and swings the other way).
  // Reaching: the right arm stretched toward the viewer, the left hanging; the left knee raised
  // forward, the right leg standing.
  struct Limbs {
    Vec3 shoulder, elbow, wrist, hand, hip, knee, ankle;
  };
  const Limbs walkingRight{{-0.205, 1.43, 0}, {-0.265, 1.17, 0.07}, {-0.275, 0.94, 0.13}, {-0.28, 0.88, 0.15},
                           {-0.09, 0.93, 0},  {-0.10, 0.52, -0.07}, {-0.10, 0.10, -0.10}};
  auto swung = [](const Limbs& l) {
    auto mirror = [](Vec3 v) { return Vec3{-v.x, v.y, -v.z}; };
    return Limbs{mirror(l.shoulder), mirror(l.elbow), mirror(l.wrist), mirror(l.hand),
                 mirror(l.hip),      mirror(l.knee),  mirror(l.ankle)};
  };
  const std::array<Limbs, 2> limbs = pose == MannequinPose::Walking
                                         ? std::array<Limbs, 2>{walkingRight, swung(walkingRight)}
                                         : std::array<Limbs, 2>{Limbs{{-0.205, 1.43, 0},
                                                                      {-0.235, 1.35, 0.25},
                                                                      {-0.245, 1.32, 0.49},
                                                                      {-0.25, 1.31, 0.55},
                                                                      {-0.09, 0.93, 0},
                                                                      {-0.095, 0.52, 0.0},
                                                                      {-0.10, 0.10, -0.02}},
                                                                Limbs{{0.205, 1.43, 0},
                                                                      {0.27, 1.17, -0.05},
                                                                      {0.29, 0.94, 0.02},
                                                                      {0.295, 0.88, 0.03},
                                                                      {0.09, 0.93, 0},
                                                                      {0.11, 0.66, 0.26},
                                                                      {0.11, 0.30, 0.22}}};
  struct Side {
    const char* suffix;
    std::array<unsigned char, 3> upperArm, lowerArm, hand, upperLeg, lowerLeg, foot;
  };
  const std::array<Side, 2> sides = {{
      {"_r", {220, 70, 50}, {240, 140, 40}, {240, 200, 120}, {150, 30, 40}, {110, 30, 60}, {120, 80, 40}},
      {"_l", {50, 90, 210}, {40, 180, 220}, {180, 200, 240}, {120, 60, 170}, {160, 110, 210}, {70, 70, 80}},
  }};
  for (std::size_t k = 0; k < sides.size(); ++k) {
    const Side& side = sides[k];
    const Limbs& l = limbs[k];
    const std::string s = side.suffix;
    p.push_back(makePart("upper_arm" + s, {capsule(l.shoulder, l.elbow, 0.046)}, side.upperArm, Pattern::Rings,
                         {250, 240, 220}, 0.05));
    p.push_back(makePart("lower_arm" + s, {capsule(l.elbow, l.wrist, 0.038)}, side.lowerArm, Pattern::Dots,
                         {255, 250, 230}, 0.03));
    p.push_back(makePart("hand" + s, {ellipsoid(l.hand, {0.03, 0.05, 0.04})}, side.hand));
    p.push_back(makePart("upper_leg" + s, {capsule(l.hip, l.knee, 0.07)}, side.upperLeg, Pattern::Rings,
                         {240, 220, 200}, 0.07));
    p.push_back(makePart("lower_leg" + s, {capsule(l.knee, l.ankle, 0.055)}, side.lowerLeg, Pattern::Dots,
                         {235, 225, 240}, 0.04));
    p.push_back(makePart("foot" + s, {ellipsoid(l.ankle + Vec3{0, -0.055, 0.05}, {0.045, 0.045, 0.1})}, side.foot));
  }
  return m;
}

std::array<double, 2> mannequinAnchor(const MannequinParams& params) {
  return {params.canvasWidth * 0.5, params.canvasHeight - 0.04 * params.canvasHeight};
}

Image renderMannequinTruth(const Mannequin& mannequin, double azimuthDeg, double elevationDeg,
                           const MannequinParams& params, std::vector<TruthPartCoverage>* parts) {
  const Camera camera(azimuthDeg, elevationDeg, params);
  Image image(params.canvasWidth, params.canvasHeight);
  const std::size_t n = mannequin.parts.size();
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const PixelRect bounds = screenBounds(mannequin, all, camera, params);
  std::vector<long long> ownSamples(n, 0), frontSamples(n, 0);
  std::vector<int> pixelHits(n, 0);
  if (parts) {
    parts->assign(n, {});
    for (std::size_t i = 0; i < n; ++i) {
      TruthPartCoverage& c = (*parts)[i];
      c.rect = screenBounds(mannequin, {i}, camera, params);
      c.alpha.assign(static_cast<std::size_t>(c.rect.width) * static_cast<std::size_t>(c.rect.height), 0);
    }
  }
  const int ss = params.supersample;
  const Vec3 direction = camera.toViewer * -1.0;
  for (int y = bounds.y; y < bounds.y + bounds.height; ++y) {
    for (int x = bounds.x; x < bounds.x + bounds.width; ++x) {
      std::array<double, 3> sum{};
      int hits = 0;
      std::fill(pixelHits.begin(), pixelHits.end(), 0);
      for (int sy = 0; sy < ss; ++sy) {
        for (int sx = 0; sx < ss; ++sx) {
          const Vec3 o = camera.origin(x + (sx + 0.5) / ss, y + (sy + 0.5) / ss);
          Hit best;
          std::size_t bestPart = n;
          for (std::size_t i = 0; i < n; ++i) {
            const Hit hit = castPart(mannequin.parts[i], o, direction);
            if (hit.t < kInf) ++pixelHits[i];
            if (hit.t < best.t) {
              best = hit;
              bestPart = i;
            }
          }
          if (bestPart == n) continue;
          ++frontSamples[bestPart];
          const auto c = surfaceColour(mannequin.parts[bestPart], best.point, best.normal, camera);
          for (std::size_t k = 0; k < 3; ++k) sum[k] += c[k];
          ++hits;
        }
      }
      storePixel(image, x, y, sum, hits, ss * ss);
      if (!parts) continue;
      for (std::size_t i = 0; i < n; ++i) {
        if (pixelHits[i] == 0) continue;
        ownSamples[i] += pixelHits[i];
        TruthPartCoverage& c = (*parts)[i];
        if (x < c.rect.x || y < c.rect.y || x >= c.rect.x + c.rect.width || y >= c.rect.y + c.rect.height) continue;
        c.alpha[static_cast<std::size_t>(y - c.rect.y) * static_cast<std::size_t>(c.rect.width) +
                static_cast<std::size_t>(x - c.rect.x)] =
            static_cast<std::uint8_t>(std::lround(255.0 * pixelHits[i] / (ss * ss)));
      }
    }
  }
  if (parts) {
    for (std::size_t i = 0; i < n; ++i) {
      (*parts)[i].visibleFraction =
          ownSamples[i] > 0 ? static_cast<double>(frontSamples[i]) / static_cast<double>(ownSamples[i]) : 0.0;
    }
  }
  return image;
}

MannequinLayer renderMannequinLayer(const Mannequin& mannequin, std::size_t partIndex, View view, double elevationDeg,
                                    const MannequinParams& params) {
  const MannequinPart& part = mannequin.parts[partIndex];
  const Camera camera(viewCentreDegrees(view), elevationDeg, params);
  const std::array<Camera, 2> neighbours = {Camera(viewCentreDegrees(previousView(view)), elevationDeg, params),
                                            Camera(viewCentreDegrees(nextView(view)), elevationDeg, params)};
  MannequinLayer layer;
  layer.drawing = Image(params.canvasWidth, params.canvasHeight);
  layer.jointMasks = {Image(params.canvasWidth, params.canvasHeight), Image(params.canvasWidth, params.canvasHeight)};
  const PixelRect bounds = screenBounds(mannequin, {partIndex}, camera, params);
  const int ss = params.supersample;
  const Vec3 direction = camera.toViewer * -1.0;
  long long partSamples = 0, visibleSamples = 0;
  for (int y = bounds.y; y < bounds.y + bounds.height; ++y) {
    for (int x = bounds.x; x < bounds.x + bounds.width; ++x) {
      std::array<double, 3> sum{};
      int hits = 0;
      std::array<int, 2> jointHits{};
      for (int sy = 0; sy < ss; ++sy) {
        for (int sx = 0; sx < ss; ++sx) {
          const Vec3 o = camera.origin(x + (sx + 0.5) / ss, y + (sy + 0.5) / ss);
          const Hit hit = castPart(part, o, direction);
          if (hit.t == kInf) continue;
          const auto c = surfaceColour(part, hit.point, hit.normal, camera);
          for (std::size_t k = 0; k < 3; ++k) sum[k] += c[k];
          ++hits;
          // Joint: this surface point is also seen (front-facing, not hidden by the part itself)
          // from the neighbouring view.
          for (std::size_t side = 0; side < 2; ++side) {
            const Vec3 toNeighbour = neighbours[side].toViewer;
            if (dot(hit.normal, toNeighbour) > 0.02 && !selfOccluded(part, hit.point, toNeighbour)) ++jointHits[side];
          }
          // Visibility among all parts, for deciding whether the part is absent in this view.
          ++partSamples;
          bool hidden = false;
          for (const MannequinPart& other : mannequin.parts) {
            if (&other != &part && castPart(other, o, direction).t < hit.t - 1e-9) {
              hidden = true;
              break;
            }
          }
          if (!hidden) ++visibleSamples;
        }
      }
      storePixel(layer.drawing, x, y, sum, hits, ss * ss);
      for (std::size_t side = 0; side < 2; ++side) {
        if (hits > 0 && 2 * jointHits[side] >= hits) {
          std::uint8_t* m = layer.jointMasks[side].pixel(x, y);
          m[0] = 255;
          m[1] = 0;
          m[2] = 0;
          m[3] = 255;
        }
      }
    }
  }
  layer.visibleFraction =
      partSamples > 0 ? static_cast<double>(visibleSamples) / static_cast<double>(partSamples) : 0.0;
  return layer;
}

double mannequinPartDepth(const Mannequin& mannequin, std::size_t part, View view) {
  const Camera camera(viewCentreDegrees(view), 0, MannequinParams{});
  return dot(mannequin.parts[part].massCentre, camera.toViewer);
}

Status writeMannequinProject(const std::filesystem::path& folder, const MannequinParams& params) {
  // A part that is less than this visible in a view (behind the body) is marked absent there.
  constexpr double kAbsentBelowVisibleFraction = 0.03;
  // λ spacing: one λ unit is 5 cm of depth.
  constexpr double kDepthPerLambda = 0.05;
  const Mannequin mannequin = buildMannequin(params.pose);
  LayerStack stack{params.canvasWidth, params.canvasHeight, {}};
  for (std::size_t index = 0; index < mannequin.parts.size(); ++index) {
    PartLayers layers{mannequin.parts[index].name, {}, {}, {}};
    for (View view : kAllViews) {
      MannequinLayer layer = renderMannequinLayer(mannequin, index, view, 0, params);
      if (layer.visibleFraction < kAbsentBelowVisibleFraction) continue;
      layers.views[static_cast<std::size_t>(viewIndex(view))] =
          trimLayer(layer.drawing, {std::move(layer.jointMasks[0]), std::move(layer.jointMasks[1])});
    }
    if (params.ringElevationDeg > 0) {
      for (View view : kAllViews) {
        PartLayers::RingLayer& above = layers.ring[static_cast<std::size_t>(viewIndex(view))];
        above.drawn = true;
        MannequinLayer layer = renderMannequinLayer(mannequin, index, view, params.ringElevationDeg, params);
        if (layer.visibleFraction < kAbsentBelowVisibleFraction) continue;
        above.layer = trimLayer(layer.drawing, {std::move(layer.jointMasks[0]), std::move(layer.jointMasks[1])});
      }
    }
    stack.parts.push_back(std::move(layers));
  }
  std::error_code ec;
  std::filesystem::create_directories(folder / "truth", ec);
  if (ec) return Error{displayPath(folder), "", "cannot create folder: " + ec.message()};
  auto written = writeLayerStack(stack, folder, "mannequin");
  if (!written) return written.error();
  Project project = std::move(*written);
  const auto anchor = mannequinAnchor(params);
  project.anchor = {anchor[0], anchor[1]};
  project.pixelsPerUnit = params.pixelsPerUnit;
  project.depthUnitPx = kDepthPerLambda * params.pixelsPerUnit;

  std::array<std::vector<int>, kViewCount> orders, ringOrders;
  for (View view : kAllViews) {
    orders[static_cast<std::size_t>(viewIndex(view))] = layerOrder(mannequin, view, 0, params);
    if (params.ringElevationDeg > 0) {
      ringOrders[static_cast<std::size_t>(viewIndex(view))] =
          layerOrder(mannequin, view, params.ringElevationDeg, params);
    }
  }
  if (params.ringElevationDeg > 0) project.settings.ringElevationDeg = params.ringElevationDeg;
  nlohmann::ordered_json depths;
  depths["about"] =
      "True depth of each part's volume-weighted centre toward the viewer of each view, metres (+ = nearer).";
  for (std::size_t index = 0; index < mannequin.parts.size(); ++index) {
    Part& part = project.parts[index];
    nlohmann::ordered_json perView;
    for (View view : kAllViews) {
      const double depth = mannequinPartDepth(mannequin, index, view);
      perView[std::string(viewName(view))] = std::round(depth * 1e4) / 1e4;
      PartView& pv = part.view(view);
      if (auto& above = part.ring[static_cast<std::size_t>(viewIndex(view))]; above && !above->absent) {
        // λ is the depth toward the view's horizontal direction from above too (the runtime counts
        // the vertical shift from the ring's elevation); the order is the one seen from above.
        above->lambda = std::round(depth / kDepthPerLambda * 100.0) / 100.0;
        above->drawOrder = ringOrders[static_cast<std::size_t>(viewIndex(view))][index];
      }
      if (pv.absent) continue;
      pv.lambda = std::round(depth / kDepthPerLambda * 100.0) / 100.0;
      pv.drawOrder = orders[static_cast<std::size_t>(viewIndex(view))][index];
    }
    depths["parts"][part.name] = std::move(perView);
  }
  if (Status s = writeFileAtomic(folder / "mannequin.json", projectToJson(project)); !s) return s;
  if (Status s = writeFileAtomic(folder / "truth" / "depths.json", depths.dump(2) + "\n"); !s) return s;
  return writeMannequinTruth(folder, 0.0, params);
}

Status writeMannequinTruth(const std::filesystem::path& folder, double elevationDeg, const MannequinParams& params) {
  const Mannequin mannequin = buildMannequin(params.pose);
  std::error_code ec;
  std::filesystem::create_directories(folder / "truth", ec);
  if (ec) return Error{displayPath(folder / "truth"), "", "cannot create the folder: " + ec.message()};
  for (int step = 0; step < 16; ++step) {
    const int azimuth = static_cast<int>(std::lround(step * 22.5 * 10));  // tenths of a degree
    char name[64];
    if (elevationDeg == 0.0) {
      std::snprintf(name, sizeof name, "azimuth_%04d.png", azimuth);
    } else {
      std::snprintf(name, sizeof name, "elevation_%+04d_azimuth_%04d.png",
                    static_cast<int>(std::lround(elevationDeg * 10)), azimuth);
    }
    const Image truth = renderMannequinTruth(mannequin, azimuth / 10.0, elevationDeg, params);
    if (Status s = writeFileAtomic(folder / "truth" / name, encodePng(truth)); !s) return s;
  }
  return Done{};
}

}  // namespace standee::authoring
