// The real-art page (issue #17 item 8, `standee-cli real-art`): built characters made from other
// people's art (scripts/real_art.sh), shown turning and measured without a reference where there
// is none (mid-turn ghosting, real-art.md §7) and against held-out in-between drawings where there
// are (Tux: 16 directions, 8 of them the views). Regenerates docs/real_art.md and its pictures.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"

namespace standee::authoring {

/// One character of the page: a built project and, optionally, its truth folder of in-between
/// drawings on the project's canvas, TRUTH/<part>/<azimuth>.png and TRUTH/whole/<azimuth>.png,
/// the azimuth in degrees as "%g" prints it ("22.5"); parts without a folder are not compared.
struct RealArtCharacter {
  std::filesystem::path project;
  std::filesystem::path truth;  ///< empty: none
};

struct RealArtParams {
  /// Zone centres (degrees) of the turn strips; each strip runs ±stripHalfSpanDeg around one.
  std::vector<double> stripZones = {22.5, 67.5};
  double stripStepDeg = 5.0;
  double stripHalfSpanDeg = 10.0;
};

/// The methods compared, all with parallax: the project as built (BDH where it morphs, its own
/// fallbacks elsewhere), every transition a cross-fade, and the nearest view only.
inline const std::vector<std::string> kRealArtMethods = {"as built (bdh+parallax)", "cross-fade+parallax",
                                                         "snap+parallax"};

struct RealArtCharacterReport {
  std::string name;  ///< The project file's stem.
  int canvasWidth = 0, canvasHeight = 0;
  /// Transitions of the build between two drawn views, how many morph, and fades (a view absent).
  int presentTransitions = 0, morphs = 0, fades = 0;
  /// Morphs certified at every t (the build's reports), and of those how many frame by frame
  /// (frame_certificate.h) rather than by BDH's own bounds.
  int certifiedMorphs = 0, certifiedFrameByFrame = 0;
  /// The cross-fades' reasons, shortened (shortenedReason), with their counts, most frequent first.
  std::vector<std::pair<std::string, int>> fallbackReasons;
  std::vector<double> zoneCentres;  ///< 22.5°, 67.5°, ... 337.5°
  /// [method][zone]: ghosting at the zone centre minus the larger of the two view centres'.
  std::vector<std::vector<double>> ghosting;
  /// [method][zone]: ghosting at the zone centre itself.
  std::vector<std::vector<double>> ghostingAtCentre;
  /// Compared with truth: names of the parts with a truth folder, then "whole" if there is one.
  std::vector<std::string> truthRows;
  /// [method][row][zone]: silhouette IoU at the zone centre, -1 where it does not count (neither
  /// drawn nor in the truth) or the truth drawing is missing.
  std::vector<std::vector<std::vector<double>>> iou;
  Image strip;  ///< The turn strips (rows: methods, then the truth at the zone centres).
};

struct RealArtReport {
  std::vector<RealArtCharacterReport> characters;
  double milliseconds = 0;
};

/// Mid-turn ghosting of one rendered picture (real-art.md §7): with α its alpha and B the band of
/// pixels within 1.5 px of the α = ½ isoline (within 1 px of a pixel whose 4-neighbour lies on
/// the other side of ½), G = |{x ∉ B : 0.15 < α < 0.85}| / |{x : α > 0.15}| (0 for an empty
/// picture). A cross-fade of two disjoint opaque silhouettes gives about |A △ B| / |A ∪ B|.
double ghostingShare(const Image& picture);

/// A fallback reason without the names and numbers that differ between transitions, so that equal
/// causes count together: the leading "part/view (joint toward part/view): " or "part/view: " is
/// dropped and every number becomes N.
std::string shortenedReason(std::string_view reason);

/// Measures the characters (each must be built: `standee-cli build`).
Expected<RealArtReport> measureRealArt(const std::vector<RealArtCharacter>& characters, const RealArtParams& params);

/// Writes `markdownFile` and its pictures beside it (`<stem>_<character>.png`). Returns the text.
Expected<std::string> writeRealArtPage(const RealArtReport& report, const std::filesystem::path& markdownFile,
                                       const RealArtParams& params);

}  // namespace standee::authoring
