// The quality report (product.md §5, issue 6 deliverable 6): the built mannequin against its true
// 3D renders, around the full circle, per method, with and without parallax. Regenerates
// docs/quality.md and its plots (`standee-cli quality`).
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "standee/authoring/sample/mannequin.h"
#include "standee/runtime/expected.h"

namespace standee::authoring {

/// One build of the character the report scores: the project as it is, or a copy changed as data.
/// Every build is made in a scratch folder with the build's own code (buildProject), loaded as
/// the runtime loads it, and scored against the same truth at the same azimuths; the project's
/// own files are left alone.
struct QualityVariant {
  std::string name;         ///< Shown after its curves' method ("bdh+parallax, automatic joints"); "" = as is.
  std::string description;  ///< What it is, for the report's text.
  /// Every joint mask removed (painted and proposed): the build derives each joint itself (the
  /// automatic path, docs/transitions.md "Build").
  bool clearJointMasks = false;
  std::optional<double> xi;          ///< The character's ξ replaced by this (the tilt toward a camera above).
  std::vector<std::string> methods;  ///< Methods scored on it ("bdh+parallax", ...); empty = every method.
  /// > 0: not the project but the mannequin drawn again (its pose) with an elevation ring from
  /// this elevation (`standee-cli mannequin --ring`).
  double ringElevationDeg = 0;
};

/// The variants of docs/quality.md: the mannequin as painted, with its joint masks deleted, with
/// ξ = 0.3, and drawn again with an elevation ring from 30°.
std::vector<QualityVariant> defaultQualityVariants();

struct QualityParams {
  /// The mannequin the project was made from (`standee-cli mannequin --pose`): its 3D truth.
  MannequinPose pose = MannequinPose::Walking;
  double stepDeg = 1.0;      ///< Azimuth step.
  int threads = 2;           ///< Truth renders and methods run in parallel (the ray caster is the slow part).
  int truthSupersample = 3;  ///< Rays per pixel per axis of the truth (3 = as the drawings were made).
  /// Elevations (degrees) of the whole-character IoU table, besides the azimuth curves at 0.
  std::vector<double> elevations = {0.0, 15.0, 30.0, 45.0};
  /// The elevation sweep's fixed azimuth and its elevations (every 1° from 0 to the largest):
  /// the smoothness while the camera rises. sweepToDeg 0: no sweep.
  double sweepAzimuthDeg = 20.0;
  double sweepToDeg = 45.0;
  /// Azimuth step at those elevations: rounded to a multiple of stepDeg (their azimuths are a
  /// subset of the curves', so elevation 0 reuses the curves' truth renders).
  double elevationStepDeg = 5.0;
  /// Parts compared one by one (names; empty = every part).
  std::vector<std::string> parts;
  /// The builds scored; the first one's methods are the reference of the comparisons and plots.
  std::vector<QualityVariant> variants = defaultQualityVariants();
  /// Called as the work advances: the stage ("builds", "truth renders", "methods"), how much of
  /// it is done and its total. From the measuring threads, one call at a time.
  std::function<void(std::string_view stage, int done, int total)> progress;
};

/// One way of drawing at the elevations of the table and along the elevation sweep.
struct ElevationScores {
  /// Per QualityParams::elevations entry: whole-character IoU, mean and min over the azimuth
  /// grid, and the mean part IoU (each part alone, as at elevation 0).
  std::vector<double> meanIoU, minIoU, meanPartIoU;
  /// Largest change per degree of elevation along the sweep, divided by the truth's median.
  double sweepSmoothness = 0;
};

/// One method's curves over the azimuths.
struct QualityCurve {
  std::string method;   ///< "snap", "cross-fade", "linear", "arap", "bdh", each with "+parallax" or not.
  std::string variant;  ///< QualityVariant::name of the build it scores ("" = the project as it is).
  /// The method, then the variant after a comma when there is one.
  [[nodiscard]] std::string label() const { return variant.empty() ? method : method + ", " + variant; }
  std::vector<double> azimuth;
  std::vector<double> iou;          ///< Silhouette IoU against the truth (alpha >= 128).
  std::vector<double> colourError;  ///< Mean absolute RGB difference (0..1) over the union of both silhouettes.
  std::vector<double> change;       ///< Mean absolute RGBA change from the previous azimuth, per degree.
  double meanIoU = 0, minIoU = 0, meanColourError = 0;
  /// Largest change per degree divided by the truth's median change per degree.
  double smoothness = 0;
  int fallbacks = 0;  ///< Transitions this method could not build (shown with BDH instead).

  // Per part (QualityReport::partNames order), each part's own layers against that part alone in
  // the truth, occlusion ignored on both sides. A (part, azimuth) pair counts when we draw the
  // part or it is at least 3% visible in the truth (the rule that marks a part absent in a view).
  std::vector<double> partIoU;            ///< Mean IoU per part over the azimuths where it counts.
  std::vector<double> partCentroidError;  ///< Mean centroid distance per part (pixels).
  std::vector<double> partIoUByAzimuth;   ///< Mean over the counted parts, per azimuth.
  double meanPartIoU = 0;                 ///< Mean over every counted (part, azimuth) pair.
  std::string worstPart;                  ///< The part with the lowest mean IoU.
  double worstPartIoU = 0;
  int partPairs = 0;     ///< Counted (part, azimuth) pairs.
  int skippedPairs = 0;  ///< Pairs not counted (hidden in the truth and not drawn).
  /// Distance between the alpha-weighted centroids of the part as drawn and in the truth (canvas
  /// pixels), over the counted pairs where both are non-empty.
  double meanCentroidError = 0, maxCentroidError = 0;
  std::string maxCentroidPart;
  double maxCentroidAzimuth = 0;
  int centroidPairs = 0;
  bool maxCentroidInFade = false;  ///< The largest error is in a fade (the part absent in one view).
  /// The same over the pairs outside fades (a fading part stays at its drawing; the truth moves on).
  double meanCentroidErrorNoFade = 0, maxCentroidErrorNoFade = 0;
  /// At the elevations, drawn with the horizontal shift only (the paper's parallax).
  ElevationScores elevation;
  /// The same with vertical parallax (methods with parallax only; empty otherwise).
  ElevationScores elevationVertical;
  /// The same mean without the vertical scale (the canvas drawn 1:1 at every elevation), as a
  /// check of the tilt's derivation.
  std::vector<double> elevationMeanIoUUnscaled;
};

/// What the build of one variant made of its transitions (TransitionReport per transition).
struct QualityBuildSummary {
  std::string variant, description;
  int jointMasks = 0;  ///< Joint masks the built project refers to (painted or proposed).
  int transitions = 0, morphs = 0, certifiedMorphs = 0, crossFades = 0, fades = 0;
  int maxFlippedTriangles = 0;  ///< Largest TransitionReport::flippedTriangles over its transitions.
  double milliseconds = 0;      ///< Wall time of the build.
};

struct QualityReport {
  std::vector<QualityCurve> curves;         ///< Variant-major (QualityParams::variants order), then the truth.
  std::vector<QualityBuildSummary> builds;  ///< One per QualityParams::variants entry.
  std::vector<std::string> partNames;       ///< The parts compared one by one.
  std::vector<double> elevations;           ///< Of the elevation table.
  double elevationStepDeg = 0;              ///< Azimuth step actually used at the elevations.
  std::size_t elevationAzimuths = 0;        ///< Azimuths per elevation.
  double sweepAzimuthDeg = 0;               ///< The elevation sweep (empty when not run).
  std::vector<double> sweepElevations;
  double xi = 0;  ///< ξ of the project (the tilt of the billboard).
  double milliseconds = 0;
  double truthMilliseconds = 0;  ///< Of which truth renders.
};

/// Runs the comparison on a mannequin project (`standee-cli mannequin`), each variant built afresh.
Expected<QualityReport> measureQuality(const std::filesystem::path& projectFile, const QualityParams& params);

/// Writes `markdown` (the report) and its plots (PNG, beside it: `<stem>_iou.png`,
/// `<stem>_change.png`). Returns the markdown text.
Expected<std::string> writeQualityReport(const QualityReport& report, const std::filesystem::path& markdownFile,
                                         const QualityParams& params);

}  // namespace standee::authoring
