// The procedural mannequin: our ground-truth character (product.md §5).
// A 3D figure of simple solids, rendered by our own CPU ray caster into per-part drawings for
// the eight views, with joint masks, true depths and truth renders at any azimuth/elevation.
// Everything is deterministic: the same parameters give byte-identical files.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"
#include "standee/runtime/views.h"

namespace standee::authoring {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

/// A solid of a part. Ellipsoid: centre + radii along the world axes. Capsule: segment a-b, radius.
struct Solid {
  enum class Kind { Ellipsoid, Capsule } kind = Kind::Ellipsoid;
  Vec3 a;      ///< Ellipsoid centre, or capsule start.
  Vec3 b;      ///< Capsule end (unused for ellipsoids).
  Vec3 radii;  ///< Ellipsoid radii; capsule radius in radii.x.
};

/// Surface pattern, computed from the 3D surface point in the part's own frame, so it moves
/// with the surface from view to view (texture motion stays visible).
enum class Pattern { Plain, Stripes, Rings, Dots, Pupil };

struct MannequinPart {
  std::string name;
  std::vector<Solid> solids;
  std::array<unsigned char, 3> colour{};
  std::array<unsigned char, 3> patternColour{};
  Pattern pattern = Pattern::Plain;
  double patternScale = 0.05;  ///< World units per pattern period.
  Vec3 axis{0, 1, 0};          ///< Stripe/ring axis (limb direction).
  Vec3 centre;                 ///< Origin of the pattern frame (mean of the solids' centres).
  Vec3 massCentre;             ///< Volume-weighted centre of the solids: the part's true depth.
};

/// The character: +y up, facing +z, its right hand on the -x side, standing at the origin (metres).
struct Mannequin {
  std::vector<MannequinPart> parts;
};

/// The figure's pose: the bundled sample walks; the reaching one (an arm stretched toward the
/// viewer, a knee raised) is a second character for the reports, with more depth to show.
enum class MannequinPose { Walking, Reaching };

struct MannequinParams {
  MannequinPose pose = MannequinPose::Walking;
  int canvasWidth = 480;
  int canvasHeight = 720;
  double pixelsPerUnit = 360;  ///< Canvas pixels per metre.
  int supersample = 3;         ///< Rays per pixel per axis (anti-aliasing).
  /// > 0: writeMannequinProject also draws every part in every view from this elevation (the
  /// elevation ring, Part::ring; for the tests and the quality report: the sample has none).
  double ringElevationDeg = 0;
};

/// The 19-part mannequin, walking (right arm and left leg forward) or reaching.
Mannequin buildMannequin(MannequinPose pose = MannequinPose::Walking);

/// Canvas point that the character's origin (between the feet, on the ground) projects to.
std::array<double, 2> mannequinAnchor(const MannequinParams& params);

/// One part's own coverage in a truth render, as if the other parts were not there (what the
/// part's layer would show), for per-part comparisons.
struct TruthPartCoverage {
  PixelRect rect;                   ///< Canvas pixels the part can cover (holds every covered pixel).
  std::vector<std::uint8_t> alpha;  ///< Coverage 0..255, rect.width * rect.height, row-major.
  double visibleFraction = 0;       ///< Share of its covered samples in front of every other part.
  [[nodiscard]] std::uint8_t at(int x, int y) const {
    if (x < rect.x || y < rect.y || x >= rect.x + rect.width || y >= rect.y + rect.height) return 0;
    return alpha[static_cast<std::size_t>(y - rect.y) * static_cast<std::size_t>(rect.width) +
                 static_cast<std::size_t>(x - rect.x)];
  }
};

/// The true 3D mannequin seen from azimuth/elevation (degrees, product.md §1), orthographic,
/// mapping the canvas 1:1 (same scale and anchor as the drawings). Straight-alpha RGBA.
/// With `parts`, also each part's own coverage (same rays: no extra casts), one per part.
Image renderMannequinTruth(const Mannequin& mannequin, double azimuthDeg, double elevationDeg,
                           const MannequinParams& params, std::vector<TruthPartCoverage>* parts = nullptr);

/// One part drawn alone in a view from an elevation (a full-canvas layer), with its two joint
/// masks: pixels whose surface point is also visible in the neighbouring view from the same
/// elevation ([0] toward k-1, [1] toward k+1).
struct MannequinLayer {
  Image drawing;
  std::array<Image, 2> jointMasks;
  double visibleFraction = 0;  ///< Share of the layer's pixels not hidden by other parts.
};
MannequinLayer renderMannequinLayer(const Mannequin& mannequin, std::size_t part, View view, double elevationDeg,
                                    const MannequinParams& params);

/// Signed depth of a part's reference point toward the viewer of `view` (metres; + = nearer).
double mannequinPartDepth(const Mannequin& mannequin, std::size_t part, View view);

/// Writes the sample project into `folder`: mannequin.json, drawings/, truth/ (renders at every
/// view centre and sector boundary, depths.json). Parts hidden in a view are marked absent.
Status writeMannequinProject(const std::filesystem::path& folder, const MannequinParams& params = {});
/// The true renders every 22.5° from `elevationDeg` into folder/truth/: azimuth_AAAA.png at 0
/// (tenths of a degree), elevation_+EEE_azimuth_AAAA.png otherwise (tenths too). They compare
/// pixel by pixel with `standee-cli render --ortho --elevation`.
Status writeMannequinTruth(const std::filesystem::path& folder, double elevationDeg,
                           const MannequinParams& params = {});

/// The animated test character (docs/animation.md). Adds to the mannequin project `projectFile`
/// (written by writeMannequinProject with the same `params`): a closed-eye drawing for both eyes
/// in every view that draws them (their joint masks propagated from the open eye, proposed), and
/// two clips in all eight views: "idle" (3 s loop: breathing, a bob, a blink as a drawing swap)
/// and "walk" (1 s loop: legs and arms swinging about hips and shoulders, a body bob). The
/// left-side views share the right-side views' tracks, mirrored. Rewrites the project file.
Status addMannequinClips(const std::filesystem::path& projectFile, const MannequinParams& params = {});

}  // namespace standee::authoring
