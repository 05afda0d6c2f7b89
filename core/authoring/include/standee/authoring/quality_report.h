// The quality report (product.md §5, issue 6 deliverable 6): the built mannequin against its true
// 3D renders, around the full circle, per method, with and without parallax. Regenerates
// docs/quality.md and its plots (`standee-cli quality`).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "standee/runtime/expected.h"

namespace standee::authoring {

struct QualityParams {
  double stepDeg = 1.0;      ///< Azimuth step.
  int threads = 2;           ///< Truth renders run in parallel (the ray caster is the slow part).
  int truthSupersample = 3;  ///< Rays per pixel per axis of the truth (3 = as the drawings were made).
};

/// One method's curves over the azimuths.
struct QualityCurve {
  std::string method;  ///< "snap", "cross-fade", "linear", "arap", "bdh", each with "+parallax" or not.
  std::vector<double> azimuth;
  std::vector<double> iou;          ///< Silhouette IoU against the truth (alpha >= 128).
  std::vector<double> colourError;  ///< Mean absolute RGB difference (0..1) over the union of both silhouettes.
  std::vector<double> change;       ///< Mean absolute RGBA change from the previous azimuth, per degree.
  double meanIoU = 0, minIoU = 0, meanColourError = 0;
  /// Largest change per degree divided by the truth's median change per degree.
  double smoothness = 0;
  int fallbacks = 0;  ///< Transitions this method could not build (shown with BDH instead).
};

struct QualityReport {
  std::vector<QualityCurve> curves;
  double milliseconds = 0;
};

/// Runs the comparison on a built mannequin project (`standee-cli mannequin`, then `build`).
Expected<QualityReport> measureQuality(const std::filesystem::path& projectFile, const QualityParams& params);

/// Writes `markdown` (the report) and its plots (PNG, beside it: `<stem>_iou.png`,
/// `<stem>_change.png`). Returns the markdown text.
Expected<std::string> writeQualityReport(const QualityReport& report, const std::filesystem::path& markdownFile,
                                         const QualityParams& params);

}  // namespace standee::authoring
