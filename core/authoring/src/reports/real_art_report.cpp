#include "standee/authoring/reports/real_art_report.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <regex>

#include "silhouette_scores.h"
#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/authoring/reports/software_raster.h"
#include "standee/runtime/character.h"
#include "standee/runtime/file_io.h"

namespace standee::authoring {

namespace {

std::string degrees(double azimuth) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", azimuth);
  return text;
}

double wrap(double azimuth) {
  const double a = std::fmod(azimuth, 360.0);
  return a < 0 ? a + 360.0 : a;
}

// One compared method: the asset it shows and how the rig evaluates it (kRealArtMethods order).
struct Shown {
  const CharacterAsset* asset;
  RigOptions options;
};

// Renders whole characters and parts of one method on the CPU rasterizer, orthographic at
// elevation 0 with the canvas 1:1 (the `render --ortho` picture).
class Renderer {
 public:
  explicit Renderer(const Shown& shown)
      : instance_(*shown.asset),
        options_(shown.options),
        canvas_(shown.asset->project.canvasWidth, shown.asset->project.canvasHeight),
        partCanvas_(canvas_.width, canvas_.height) {}

  Image whole(double azimuth) {
    std::fill(canvas_.rgba.begin(), canvas_.rgba.end(), 0.f);
    rasterizeCharacter(instance_.evaluate({wrap(azimuth), 0.0}, options_), canvas_);
    return canvas_.toImage();
  }

  // IoU of `part` alone at `azimuth` against `truth` (alpha), or -1 when it does not count.
  double partIoU(double azimuth, int part, const Image& truth) {
    const CharacterFrame& frame = instance_.evaluate({wrap(azimuth), 0.0}, options_);
    PixelRect drawn;
    for (const PartState& state : frame.parts) {
      if (state.part == part) drawn = scores::unite(drawn, rasterizePart(state, partCanvas_));
    }
    const scores::PartScore score = scores::scorePart(
        scores::unite(drawn, opaqueBounds(truth)), [&](int x, int y) { return scores::canvasAlpha(partCanvas_, x, y); },
        [&](int x, int y) { return truth.alpha(x, y) / 255.0; }, 1.0);
    scores::clearRect(partCanvas_, drawn);
    return score.counted ? score.iou : -1.0;
  }

 private:
  CharacterInstance instance_;
  RigOptions options_;
  RasterCanvas canvas_, partCanvas_;
};

// The turn strips show the first two methods (as built, cross-fade): snap only repeats the views.
constexpr std::size_t kStripMethods = 2;

// Rows of cells over backgrounds, each cell the same crop of a canvas-sized picture.
class StripSheet {
 public:
  static constexpr int kCellGap = 2, kZoneGap = 12, kRowGap = 4;
  StripSheet(PixelRect crop, int rows, int zones, int cellsPerZone)
      : crop_(crop),
        cellsPerZone_(cellsPerZone),
        image_(zones * (cellsPerZone * (crop.width + kCellGap) - kCellGap) + (zones - 1) * kZoneGap,
               rows * (crop.height + kRowGap) - kRowGap) {
    for (std::size_t i = 0; i < image_.rgba.size(); i += 4) {
      image_.rgba[i] = image_.rgba[i + 1] = image_.rgba[i + 2] = image_.rgba[i + 3] = 255;
    }
  }

  // Draws `picture` (may be empty: background only) over `background` in a cell.
  void cell(int row, int zone, int column, const Image* picture, std::array<std::uint8_t, 3> background) {
    const int x0 =
        zone * (cellsPerZone_ * (crop_.width + kCellGap) - kCellGap + kZoneGap) + column * (crop_.width + kCellGap);
    const int y0 = row * (crop_.height + kRowGap);
    for (int y = 0; y < crop_.height; ++y) {
      for (int x = 0; x < crop_.width; ++x) {
        std::uint8_t* out = image_.pixel(x0 + x, y0 + y);
        const int sx = crop_.x + x, sy = crop_.y + y;
        const bool inside = picture && sx >= 0 && sy >= 0 && sx < picture->width && sy < picture->height;
        const std::uint8_t* in = inside ? picture->pixel(sx, sy) : nullptr;
        const double a = in ? in[3] / 255.0 : 0.0;
        for (int c = 0; c < 3; ++c) {
          out[c] = static_cast<std::uint8_t>(
              std::lround((in ? in[c] : 0) * a + background[static_cast<std::size_t>(c)] * (1 - a)));
        }
      }
    }
  }

  [[nodiscard]] Image take() { return std::move(image_); }

 private:
  PixelRect crop_;
  int cellsPerZone_;
  Image image_;
};

constexpr std::array<std::uint8_t, 3> kWhite = {255, 255, 255};
constexpr std::array<std::uint8_t, 3> kZoneCentre = {228, 236, 252};  // the column at the zone centre
constexpr std::array<std::uint8_t, 3> kNoTruth = {240, 240, 240};

Expected<RealArtCharacterReport> measureCharacter(const RealArtCharacter& character, const RealArtParams& params) {
  auto asset = loadBuiltCharacter(character.project);
  if (!asset) return asset.error();
  const Project& project = asset->project;
  RealArtCharacterReport report;
  report.name = character.project.stem().string();
  report.canvasWidth = project.canvasWidth;
  report.canvasHeight = project.canvasHeight;
  const int parts = static_cast<int>(project.parts.size());
  for (int part = 0; part < parts; ++part) {
    for (View from : kAllViews) {
      const TransitionKind kind = asset->transition(part, from).kind;
      if (kind == TransitionKind::Morph || kind == TransitionKind::CrossFade) ++report.presentTransitions;
      if (kind == TransitionKind::Morph) ++report.morphs;
      if (kind == TransitionKind::FadeIn || kind == TransitionKind::FadeOut) ++report.fades;
    }
  }
  {
    // The certificates are in the build's reports: the build again in memory, from its cache (the
    // characters are built with the default settings before the page is written).
    auto opened = openProject(character.project);
    if (!opened) return opened.error();
    ProjectBuildParams buildParams;
    buildParams.writeCache = false;
    const ProjectBuild build = buildProject(opened->project, character.project, buildParams);
    for (const BuiltTransition& t : build.transitions) {
      const TransitionReport& r = t.report;
      if (t.part >= parts || r.kind != TransitionKind::Morph || !r.certified) continue;
      ++report.certifiedMorphs;
      if (std::any_of(r.pieces.begin(), r.pieces.end(),
                      [](const PieceReport& p) { return p.certificate == "frames"; })) {
        ++report.certifiedFrameByFrame;
      }
    }
  }
  std::map<std::string, int> reasons;
  for (int part = 0; part < parts; ++part) {
    for (View from : kAllViews) {
      const TransitionData& data = asset->transition(part, from);
      if (data.kind == TransitionKind::CrossFade) ++reasons[shortenedReason(data.reason)];
    }
  }
  report.fallbackReasons.assign(reasons.begin(), reasons.end());
  std::stable_sort(report.fallbackReasons.begin(), report.fallbackReasons.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  for (View view : kAllViews) report.zoneCentres.push_back(zoneBounds(view, kMaxZoneHalfWidthDeg).boundary);

  // Truth: the part folders that exist, then the whole character.
  std::vector<int> truthParts;                                 // project part index per row, -1 for "whole"
  std::map<std::pair<std::size_t, std::size_t>, Image> truth;  // (row, zone) -> drawing
  if (!character.truth.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(character.truth, ec)) {
      return Error{displayPath(character.truth), "", "not a folder (the truth drawings of " + report.name + ")"};
    }
    for (int part = 0; part < parts; ++part) {
      if (std::filesystem::is_directory(character.truth / project.parts[static_cast<std::size_t>(part)].name, ec)) {
        truthParts.push_back(part);
        report.truthRows.push_back(project.parts[static_cast<std::size_t>(part)].name);
      }
    }
    if (std::filesystem::is_directory(character.truth / "whole", ec)) {
      truthParts.push_back(-1);
      report.truthRows.emplace_back("whole");
    }
    if (truthParts.empty()) {
      return Error{displayPath(character.truth), "",
                   "holds no folder named after a part of " + report.name + " or \"whole\""};
    }
    for (std::size_t row = 0; row < truthParts.size(); ++row) {
      for (std::size_t zone = 0; zone < report.zoneCentres.size(); ++zone) {
        const std::filesystem::path file =
            character.truth / report.truthRows[row] / (degrees(report.zoneCentres[zone]) + ".png");
        if (!std::filesystem::exists(file, ec)) continue;  // not compared at this zone
        auto image = loadPng(file);
        if (!image) return image.error();
        if (image->width != project.canvasWidth || image->height != project.canvasHeight) {
          return Error{displayPath(file), "",
                       "is " + std::to_string(image->width) + "x" + std::to_string(image->height) +
                           ", not the character's canvas " + std::to_string(project.canvasWidth) + "x" +
                           std::to_string(project.canvasHeight)};
        }
        truth[{row, zone}] = std::move(*image);
      }
    }
  }

  const CharacterAsset crossFade = scores::crossFadeEverywhere(*asset);
  RigOptions parallax;
  RigOptions snap;
  snap.snap = true;
  const std::array<Shown, 3> shown = {Shown{&*asset, parallax}, Shown{&crossFade, parallax}, Shown{&*asset, snap}};
  static_assert(shown.size() == 3, "kRealArtMethods has three methods");

  // Strip frames: [method][strip zone][column], canvas-sized.
  const int half = static_cast<int>(std::floor(params.stripHalfSpanDeg / params.stripStepDeg + 1e-9));
  const int columns = 2 * half + 1;
  std::vector<std::vector<std::vector<Image>>> frames(shown.size());
  report.ghosting.assign(shown.size(), {});
  report.ghostingAtCentre.assign(shown.size(), {});
  report.iou.assign(shown.size(), std::vector<std::vector<double>>(truthParts.size()));
  for (std::size_t m = 0; m < shown.size(); ++m) {
    Renderer renderer(shown[m]);
    std::vector<double> atView;
    for (View view : kAllViews) atView.push_back(ghostingShare(renderer.whole(viewCentreDegrees(view))));
    for (std::size_t zone = 0; zone < report.zoneCentres.size(); ++zone) {
      const double centre = report.zoneCentres[zone];
      const double g = ghostingShare(renderer.whole(centre));
      report.ghostingAtCentre[m].push_back(g);
      report.ghosting[m].push_back(g - std::max(atView[zone], atView[(zone + 1) % kViewCount]));
      for (std::size_t row = 0; row < truthParts.size(); ++row) {
        const auto found = truth.find({row, zone});
        double iou = -1.0;
        if (found != truth.end()) {
          if (truthParts[row] < 0) {
            double colour = 0;
            scores::compare(found->second, renderer.whole(centre), iou, colour);
          } else {
            iou = renderer.partIoU(centre, truthParts[row], found->second);
          }
        }
        report.iou[m][row].push_back(iou);
      }
    }
    for (double zone : params.stripZones) {
      if (m >= kStripMethods) break;
      frames[m].emplace_back();
      for (int c = -half; c <= half; ++c) frames[m].back().push_back(renderer.whole(zone + c * params.stripStepDeg));
    }
  }

  // The strip: one row per method, then the whole-character truth at the zone centres.
  std::vector<const Image*> stripTruth;
  const auto wholeRow = std::find(truthParts.begin(), truthParts.end(), -1);
  for (double zone : params.stripZones) {
    const Image* found = nullptr;
    if (wholeRow != truthParts.end()) {
      const std::size_t row = static_cast<std::size_t>(wholeRow - truthParts.begin());
      for (std::size_t z = 0; z < report.zoneCentres.size(); ++z) {
        if (std::abs(report.zoneCentres[z] - wrap(zone)) < 1e-9 && truth.count({row, z})) found = &truth.at({row, z});
      }
    }
    stripTruth.push_back(found);
  }
  const bool truthRow = std::any_of(stripTruth.begin(), stripTruth.end(), [](const Image* i) { return i != nullptr; });
  PixelRect crop;
  for (const auto& method : frames) {
    for (const auto& zone : method) {
      for (const Image& frame : zone) crop = scores::unite(crop, opaqueBounds(frame));
    }
  }
  for (const Image* t : stripTruth) {
    if (t) crop = scores::unite(crop, opaqueBounds(*t));
  }
  if (crop.empty()) crop = {0, 0, project.canvasWidth, project.canvasHeight};
  crop = {crop.x - 2, crop.y - 2, crop.width + 4, crop.height + 4};
  StripSheet sheet(crop, static_cast<int>(kStripMethods) + (truthRow ? 1 : 0),
                   static_cast<int>(params.stripZones.size()), columns);
  for (std::size_t m = 0; m < kStripMethods; ++m) {
    for (std::size_t z = 0; z < frames[m].size(); ++z) {
      for (int c = 0; c < columns; ++c) {
        sheet.cell(static_cast<int>(m), static_cast<int>(z), c, &frames[m][z][static_cast<std::size_t>(c)],
                   c == half ? kZoneCentre : kWhite);
      }
    }
  }
  if (truthRow) {
    for (std::size_t z = 0; z < stripTruth.size(); ++z) {
      for (int c = 0; c < columns; ++c) {
        sheet.cell(static_cast<int>(kStripMethods), static_cast<int>(z), c, c == half ? stripTruth[z] : nullptr,
                   c == half ? kZoneCentre : kNoTruth);
      }
    }
  }
  report.strip = sheet.take();
  return report;
}

}  // namespace

std::string shortenedReason(std::string_view reason) {
  static const std::regex kJointPrefix(R"(^\S+ \(joint toward [^)]*\): )"), kDrawingPrefix(R"(^\S+/[a-z_]+: )"),
      kNumber(R"([0-9]+(\.[0-9]+)?)");
  std::string text(reason);
  text = std::regex_replace(text, kJointPrefix, "", std::regex_constants::format_first_only);
  text = std::regex_replace(text, kDrawingPrefix, "", std::regex_constants::format_first_only);
  text = std::regex_replace(text, kNumber, "N");
  return text.empty() ? std::string("(no reason given)") : text;
}

double ghostingShare(const Image& picture) {
  const int w = picture.width, h = picture.height;
  if (w <= 0 || h <= 0) return 0.0;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<char> inside(n), edge(n, 0);
  for (std::size_t i = 0; i < n; ++i) inside[i] = scores::solid(picture.rgba[i * 4 + 3] / 255.0);
  auto at = [w](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x; };
  constexpr std::array<std::array<int, 2>, 4> kNeighbours = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
  // An edge pixel has a 4-neighbour on the other side of alpha 1/2: the isoline runs within half
  // a pixel of its centre, so pixels within 1 px of it are within about 1.5 px of the isoline.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (const auto& [dx, dy] : kNeighbours) {
        const int nx = x + dx, ny = y + dy;
        if (nx >= 0 && ny >= 0 && nx < w && ny < h && inside[at(nx, ny)] != inside[at(x, y)]) edge[at(x, y)] = 1;
      }
    }
  }
  std::size_t ghost = 0, seen = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double a = picture.rgba[at(x, y) * 4 + 3] / 255.0;
      if (a <= 0.15) continue;
      ++seen;
      if (a >= 0.85) continue;
      bool band = edge[at(x, y)] != 0;
      for (const auto& [dx, dy] : kNeighbours) {
        const int nx = x + dx, ny = y + dy;
        band = band || (nx >= 0 && ny >= 0 && nx < w && ny < h && edge[at(nx, ny)]);
      }
      ghost += !band;
    }
  }
  return seen ? static_cast<double>(ghost) / static_cast<double>(seen) : 0.0;
}

Expected<RealArtReport> measureRealArt(const std::vector<RealArtCharacter>& characters, const RealArtParams& params) {
  const auto start = std::chrono::steady_clock::now();
  if (characters.empty()) return Error{"", "", "no character to measure"};
  if (!(params.stripStepDeg > 0) || !(params.stripHalfSpanDeg >= 0) ||
      params.stripHalfSpanDeg / params.stripStepDeg > 36) {
    return Error{"", "", "the strip needs a positive step and at most 36 frames each side"};
  }
  RealArtReport report;
  for (const RealArtCharacter& character : characters) {
    auto measured = measureCharacter(character, params);
    if (!measured) return measured.error();
    report.characters.push_back(std::move(*measured));
  }
  report.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return report;
}

namespace {

std::string fixed(double value, int decimals) {
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0;  // no "-0.000"
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

// Mean and minimum of the counted values (>= 0), "-" when there are none.
std::string meanAndMin(const std::vector<double>& values) {
  double sum = 0, lowest = 2;
  int n = 0;
  for (double v : values) {
    if (v < 0) continue;
    sum += v;
    lowest = std::min(lowest, v);
    ++n;
  }
  return n ? fixed(sum / n, 3) + " / " + fixed(lowest, 3) : "-";
}

std::string meanAndMax(const std::vector<double>& values) {
  double sum = 0, highest = -2;
  for (double v : values) {
    sum += v;
    highest = std::max(highest, v);
  }
  return values.empty() ? "-" : fixed(sum / static_cast<double>(values.size()), 3) + " / " + fixed(highest, 3);
}

}  // namespace

Expected<std::string> writeRealArtPage(const RealArtReport& report, const std::filesystem::path& markdownFile,
                                       const RealArtParams& params) {
  const std::string stem = markdownFile.stem().string();
  const std::filesystem::path folder = markdownFile.parent_path();
  std::error_code ec;
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  std::string md;
  md += "# Real art\n\n";
  md +=
      "Generated by `scripts/real_art_measure.sh --page docs/real_art.md` (which runs `standee-cli real-art`; do "
      "not edit). The characters are Debian's `freedroidrpg-data` (GPL), rendered from 3D by FreedroidRPG's "
      "artists, converted by `scripts/real_art.sh` (not committed) and built with no painted masks or pins: "
      "`standee-cli import`, `lambda`, `build`.\n\n";
  md +=
      "**Direction convention** (checked by eye on contact sheets, `scripts/real_art.sh contact`): the game's "
      "`rot_00` faces the viewer and a rising index turns the character so that it faces screen-right next, "
      "so azimuth = 22.5° × index for Tux (16 directions) and 45° × index for the droids (8): Tux `rot_00` is "
      "`front`, `rot_04` `right` (the sword arm near the viewer), `rot_08` `rear`, `rot_12` `left`; the odd "
      "indices are the zone centres 22.5°, 67.5°, … and serve as true in-between drawings. The game's camera "
      "looks down at about 30°, not at elevation 0.\n\n";
  if (std::filesystem::exists(folder / (stem + "_directions.png"), ec)) {
    md += "![The game's direction indices and the views they become](" + stem +
          "_directions.png)\n\nTux's 16 directions and four of the red guard's 8, labelled with the game's index and "
          "the view or zone-centre azimuth it becomes (`scripts/real_art.sh contact`).\n\n";
  }
  md +=
      "- **ghosting** (real-art.md §7): G = the share of the silhouette (α > 0.15) that is semi-transparent "
      "(0.15 < α < 0.85) away from a 1.5 px band around the α = ½ outline; the figure is G at the zone centre "
      "minus the larger G of the two views (target ≤ 0.05).\n"
      "- **IoU**: silhouette (α > ½) intersection over union with the held-out drawing at the zone centre, "
      "each part alone and the whole character (orthographic, elevation 0, canvas 1:1: `render --ortho`).\n"
      "- Methods, all with parallax: **as built** (BDH where the build made a morph, its fallback elsewhere), "
      "**cross-fade** (every transition), **snap** (the nearest view).\n\n";
  char line[512];
  md += "## Summary\n\n";
  md +=
      "| character | canvas | transitions between drawn views | morphs | certified morphs (of them frame by frame) | "
      "ghosting as built, mean / max over the 8 zones | ghosting cross-fade | ghosting snap |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const RealArtCharacterReport& c : report.characters) {
    std::snprintf(line, sizeof line, "| %s | %dx%d | %d | %d | %d (%d) | %s | %s | %s |\n", c.name.c_str(),
                  c.canvasWidth, c.canvasHeight, c.presentTransitions, c.morphs, c.certifiedMorphs,
                  c.certifiedFrameByFrame, meanAndMax(c.ghosting[0]).c_str(), meanAndMax(c.ghosting[1]).c_str(),
                  meanAndMax(c.ghosting[2]).c_str());
    md += line;
  }
  md +=
      "\nA certified morph is proven locally injective at every t: by BDH's own bounds on its harmonic fit, or "
      "frame by frame where a piece interpolates its fold-free keyframe's own differentials or by ARAP (a bound on "
      "how fast its frames change between evaluated ones; docs/transitions.md, build step 11).\n";
  md += "\n## Why transitions fall back\n\n";
  const bool anyFallback = std::any_of(report.characters.begin(), report.characters.end(),
                                       [](const RealArtCharacterReport& c) { return !c.fallbackReasons.empty(); });
  if (!anyFallback) {
    md += "No transition between two drawn views falls back to a cross-fade.\n";
  } else {
    md += "The build's reasons for each cross-fade, names and numbers dropped.\n\n";
    md += "| character | cross-fades | reason |\n|---|---|---|\n";
    for (const RealArtCharacterReport& c : report.characters) {
      for (const auto& [reason, count] : c.fallbackReasons) {
        md += "| " + c.name + " | " + std::to_string(count) + " | " + reason + " |\n";
      }
    }
  }
  for (const RealArtCharacterReport& c : report.characters) {
    if (c.truthRows.empty()) continue;
    md += "\n## " + c.name + " against its in-between drawings\n\n";
    md += "Silhouette IoU at the zone centres, mean / min over the zones:\n\n| | ";
    for (const std::string& method : kRealArtMethods) md += method + " | ";
    md += "\n|---|";
    for (std::size_t m = 0; m < kRealArtMethods.size(); ++m) md += "---|";
    md += "\n";
    for (std::size_t row = 0; row < c.truthRows.size(); ++row) {
      md += "| " + c.truthRows[row] + " | ";
      for (std::size_t m = 0; m < kRealArtMethods.size(); ++m) md += meanAndMin(c.iou[m][row]) + " | ";
      md += "\n";
    }
    const auto whole = std::find(c.truthRows.begin(), c.truthRows.end(), "whole");
    if (whole != c.truthRows.end()) {
      const std::size_t row = static_cast<std::size_t>(whole - c.truthRows.begin());
      md += "\nWhole character per zone centre:\n\n| zone centre | ";
      for (const std::string& method : kRealArtMethods) md += method + " | ";
      md += "\n|---|";
      for (std::size_t m = 0; m < kRealArtMethods.size(); ++m) md += "---|";
      md += "\n";
      for (std::size_t z = 0; z < c.zoneCentres.size(); ++z) {
        md += "| " + degrees(c.zoneCentres[z]) + "° | ";
        for (std::size_t m = 0; m < kRealArtMethods.size(); ++m) {
          md += (c.iou[m][row][z] < 0 ? std::string("-") : fixed(c.iou[m][row][z], 3)) + " | ";
        }
        md += "\n";
      }
    }
  }
  md += "\n## Turn strips\n\n";
  std::string zones;
  for (double z : params.stripZones) zones += (zones.empty() ? "" : ", ") + degrees(z) + "°";
  std::snprintf(line, sizeof line,
                "Every %g° from %g° before to %g° after the zone centres %s (the tinted column); rows: as built, "
                "cross-fade, and the held-out drawing where there is one. 1 canvas pixel per pixel, on "
                "white.\n\n",
                params.stripStepDeg, params.stripHalfSpanDeg, params.stripHalfSpanDeg, zones.c_str());
  md += line;
  for (const RealArtCharacterReport& c : report.characters) {
    const std::string image = stem + "_" + c.name + ".png";
    if (Status s = writeFileAtomic(folder / image, encodePng(c.strip)); !s) return s.error();
    md += "### " + c.name + "\n\n![" + c.name + " turning](" + image + ")\n\n";
    md += "Ghosting at those zones, as built / cross-fade / snap:";
    for (double z : params.stripZones) {
      for (std::size_t k = 0; k < c.zoneCentres.size(); ++k) {
        if (std::abs(c.zoneCentres[k] - wrap(z)) > 1e-9) continue;
        md += " " + degrees(z) + "°: " + fixed(c.ghosting[0][k], 3) + " / " + fixed(c.ghosting[1][k], 3) + " / " +
              fixed(c.ghosting[2][k], 3) + ";";
      }
    }
    if (md.back() == ';') md.back() = '.';
    md += "\n\n";
  }
  std::snprintf(line, sizeof line, "Measured in %.1f s.\n", report.milliseconds / 1000.0);
  md += line;
  if (Status s = writeFileAtomic(markdownFile, md); !s) return s.error();
  return md;
}

}  // namespace standee::authoring
