#include "standee/authoring/reports/quality_report.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <numbers>
#include <random>
#include <thread>

#include "silhouette_scores.h"
#include "standee/authoring/build/project_build.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/authoring/reports/morph_comparison.h"
#include "standee/authoring/reports/software_raster.h"
#include "standee/authoring/sample/mannequin.h"
#include "standee/runtime/character.h"
#include "standee/runtime/file_io.h"

namespace standee::authoring {

namespace {

using scores::clearRect;
using scores::compare;
using scores::PartScore;
using scores::premultiplied;
using scores::scorePart;
using scores::unite;

struct MethodSpec {
  MorphMethod method;
  bool parallax;
  std::string name;
  std::size_t variant = 0;  // into QualityParams::variants
};

std::vector<MethodSpec> methods() {
  std::vector<MethodSpec> out;
  for (MorphMethod m :
       {MorphMethod::Snap, MorphMethod::CrossFade, MorphMethod::Linear, MorphMethod::Arap, MorphMethod::Bdh}) {
    const std::string name(morphMethodName(m));
    out.push_back({m, false, name});
    out.push_back({m, true, name + "+parallax"});
  }
  return out;
}

// A scratch folder under the system's temporary folder, removed with its contents.
class ScratchFolder {
 public:
  ScratchFolder()
      : path_(std::filesystem::temp_directory_path() /
              ("standee-quality-" + std::to_string(std::random_device{}()) + "-" +
               std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()))) {}
  ~ScratchFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

int jointMaskCount(const Project& project) {
  int count = 0;
  for (const Part& part : project.parts) {
    for (const PartView& pv : part.views) {
      for (int k = 0; k < pv.drawingCount(); ++k) {
        for (const std::string& mask : pv.jointMasksOf(k)) count += mask.empty() ? 0 : 1;
      }
    }
  }
  return count;
}

// The variant's project: a copy of `project` changed as the variant says.
Project variantProject(const Project& project, const QualityVariant& variant) {
  Project out = project;
  if (variant.xi) out.settings.xi = *variant.xi;
  if (!variant.clearJointMasks) return out;
  for (Part& part : out.parts) {
    for (PartView& pv : part.views) {
      for (int k = 0; k < pv.drawingCount(); ++k) {
        pv.jointMasksOf(k) = {};
        pv.jointMaskProposedOf(k) = {};
      }
    }
  }
  return out;
}

// Builds the variant in `folder` (a copy of the project's files) as `standee-cli build` does and
// loads it as the runtime does; `summary` gets what became of its transitions.
Expected<CharacterAsset> buildVariant(const Project& project, const std::filesystem::path& projectFile,
                                      const QualityVariant& variant, const std::filesystem::path& folder, int threads,
                                      MannequinPose pose, QualityBuildSummary& summary) {
  Project changed = variantProject(project, variant);
  Expected<std::filesystem::path> file = folder / "mannequin.json";
  if (variant.ringElevationDeg > 0) {
    MannequinParams drawn;
    drawn.pose = pose;
    drawn.ringElevationDeg = variant.ringElevationDeg;
    if (Status written = writeMannequinProject(folder, drawn); !written) return written.error();
    auto loaded = loadProject(*file);
    if (!loaded) return loaded.error();
    changed = std::move(loaded->project);
  } else {
    file = copyProject(changed, projectFile, folder);
    if (!file) return file.error();
  }
  ProjectBuildParams buildParams;
  buildParams.threads = threads;
  const ProjectBuild build = buildProject(changed, *file, buildParams);
  if (!build.errors.empty()) return build.errors.front();
  summary.variant = variant.name;
  summary.description = variant.description;
  summary.milliseconds = build.milliseconds;
  for (const BuiltTransition& t : build.transitions) {
    const TransitionReport& r = t.report;
    ++summary.transitions;
    if (r.kind == TransitionKind::Morph) ++summary.morphs;
    if (r.kind == TransitionKind::Morph && r.certified) ++summary.certifiedMorphs;
    if (r.kind == TransitionKind::CrossFade) ++summary.crossFades;
    if (r.kind == TransitionKind::FadeIn || r.kind == TransitionKind::FadeOut) ++summary.fades;
    summary.maxFlippedTriangles = std::max(summary.maxFlippedTriangles, r.flippedTriangles);
  }
  auto asset = loadBuiltCharacter(*file);
  if (!asset) return asset.error();
  summary.jointMasks = jointMaskCount(asset->project);
  return asset;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double meanChange(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.rgba.size() / 4; ++i) {
    for (int c = 0; c < 4; ++c) sum += std::abs(premultiplied(a, i, c) - premultiplied(b, i, c));
  }
  return sum / static_cast<double>(a.rgba.size());
}

// A line plot of the curves (x: azimuth 0..360, y: [lo, hi]); sector boundaries are grey lines,
// transition zones light bands.
Image plot(const std::vector<const QualityCurve*>& curves, const std::vector<std::vector<double>>& values, double lo,
           double hi, double zoneHalfWidth) {
  const int w = 1440, h = 360, pad = 10;
  Image image(w, h);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    image.rgba[i] = image.rgba[i + 1] = image.rgba[i + 2] = 255;
    image.rgba[i + 3] = 255;
  }
  auto xOf = [&](double a) { return pad + (w - 2 * pad) * a / 360.0; };
  auto yOf = [&](double v) { return h - pad - (h - 2 * pad) * (std::clamp(v, lo, hi) - lo) / (hi - lo); };
  auto set = [&](int x, int y, std::array<std::uint8_t, 3> c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    std::uint8_t* p = image.pixel(x, y);
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  };
  for (View view : kAllViews) {
    const ZoneBounds zone = zoneBounds(view, zoneHalfWidth);
    for (int x = static_cast<int>(xOf(zone.first)); x <= static_cast<int>(xOf(zone.last)); ++x) {
      for (int y = pad; y < h - pad; ++y) set(x, y, {236, 240, 248});
    }
    for (int y = pad; y < h - pad; ++y) set(static_cast<int>(xOf(viewCentreDegrees(view))), y, {200, 200, 200});
  }
  const std::array<std::array<std::uint8_t, 3>, 5> palette = {
      {{230, 120, 20}, {150, 150, 150}, {200, 40, 160}, {40, 140, 220}, {20, 150, 60}}};
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto colour = palette[c % palette.size()];
    const auto& a = curves[c]->azimuth;
    for (std::size_t i = 1; i < a.size(); ++i) {
      const double x0 = xOf(a[i - 1]), x1 = xOf(a[i]), y0 = yOf(values[c][i - 1]), y1 = yOf(values[c][i]);
      const int n = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
      for (int s = 0; s <= n; ++s) {
        const double x = x0 + (x1 - x0) * s / n, y = y0 + (y1 - y0) * s / n;
        for (int dy = -1; dy <= 1; ++dy) set(static_cast<int>(x), static_cast<int>(y) + dy, colour);
      }
    }
  }
  return image;
}

}  // namespace

std::vector<QualityVariant> defaultQualityVariants() {
  return {{"", "the project as painted", false, {}, {}, 0},
          {"automatic joints",
           "the same project with every joint mask deleted (painted and proposed), so the build derives each joint "
           "itself: the path of art with no painted masks",
           true,
           {},
           {"cross-fade+parallax", "bdh+parallax"},
           0},
          {"ξ = 0.3",
           "the same project with ξ = 0.3 (the planes lean toward a camera above by 0.3 × the elevation; the "
           "default before vertical parallax): the same at elevation 0, compared from above",
           false,
           0.3,
           {"snap+parallax", "bdh+parallax"},
           0},
          {"ring 30°",
           "the mannequin drawn again with an elevation ring from 30° (`standee-cli mannequin --ring 30`: every part "
           "in every view also drawn from above, which the runtime morphs to between 7° and 23°; "
           "docs/transitions.md, \"Elevation ring\")",
           false,
           {},
           {"snap+parallax", "bdh+parallax"},
           30}};
}

Expected<QualityReport> measureQuality(const std::filesystem::path& projectFile, const QualityParams& params) {
  const auto start = std::chrono::steady_clock::now();
  if (params.variants.empty()) return Error{displayPath(projectFile), "", "no build to score (no variants)"};
  auto loaded = loadProject(projectFile);
  if (!loaded) return loaded.error();
  const Mannequin mannequin = buildMannequin(params.pose);
  if (loaded->project.parts.size() != mannequin.parts.size()) {
    return Error{displayPath(projectFile), "", "not the mannequin: the quality report compares with its 3D truth"};
  }
  QualityReport report;
  // The parts compared one by one (indices into the project and the mannequin, the same order).
  std::vector<std::size_t> parts;
  for (std::size_t i = 0; i < mannequin.parts.size(); ++i) {
    const bool chosen = params.parts.empty() || std::find(params.parts.begin(), params.parts.end(),
                                                          mannequin.parts[i].name) != params.parts.end();
    if (chosen) {
      parts.push_back(i);
      report.partNames.push_back(mannequin.parts[i].name);
    }
  }
  if (parts.size() != (params.parts.empty() ? mannequin.parts.size() : params.parts.size())) {
    return Error{displayPath(projectFile), "", "unknown part name in the parts to compare"};
  }
  // Progress, one call at a time from whichever thread advanced it.
  std::mutex progressMutex;
  auto advanced = [&](std::string_view stage, std::atomic<int>& done, std::size_t total) {
    const int now = ++done;
    if (!params.progress) return;
    const std::lock_guard<std::mutex> lock(progressMutex);
    params.progress(stage, now, static_cast<int>(total));
  };
  // Each variant built in its own scratch folder (removed at the end; the assets are in memory).
  std::vector<CharacterAsset> assets;
  {
    const ScratchFolder scratch;
    std::atomic<int> built{0};
    for (std::size_t v = 0; v < params.variants.size(); ++v) {
      QualityBuildSummary summary;
      auto asset = buildVariant(loaded->project, projectFile, params.variants[v], scratch.path() / std::to_string(v),
                                params.threads, params.pose, summary);
      if (!asset) return asset.error();
      assets.push_back(std::move(*asset));
      report.builds.push_back(std::move(summary));
      advanced("builds", built, params.variants.size());
    }
  }
  const auto truthStart = std::chrono::steady_clock::now();
  const Project& project = assets.front().project;
  MannequinParams mannequinParams;
  mannequinParams.pose = params.pose;
  mannequinParams.canvasWidth = project.canvasWidth;
  mannequinParams.canvasHeight = project.canvasHeight;
  mannequinParams.pixelsPerUnit = project.pixelsPerUnit;
  mannequinParams.supersample = std::max(1, params.truthSupersample);
  std::vector<double> azimuths;
  for (double a = 0; a < 360.0 - 1e-9; a += params.stepDeg) azimuths.push_back(a);
  // The elevation grid: every k-th azimuth of the curves.
  const std::size_t every =
      static_cast<std::size_t>(std::max(1.0, std::round(params.elevationStepDeg / params.stepDeg)));
  std::vector<std::size_t> elevationIndices;
  for (std::size_t i = 0; i < azimuths.size(); i += every) elevationIndices.push_back(i);
  report.elevations = params.elevations;
  report.elevationStepDeg = static_cast<double>(every) * params.stepDeg;
  report.elevationAzimuths = elevationIndices.size();
  report.xi = project.settings.xi;
  // Truth renders, in parallel: the curves' azimuths with each part's own coverage, then the
  // elevation grid (elevation 0 reuses the curves' renders).
  std::vector<Image> truth(azimuths.size());
  std::vector<std::vector<TruthPartCoverage>> truthParts(azimuths.size());
  std::vector<std::vector<Image>> elevationTruth(params.elevations.size());
  std::vector<std::vector<std::vector<TruthPartCoverage>>> elevationTruthParts(params.elevations.size());
  // The elevation sweep at one azimuth, every 1°.
  if (params.sweepToDeg > 0) {
    report.sweepAzimuthDeg = params.sweepAzimuthDeg;
    for (double e = 0; e <= params.sweepToDeg + 1e-9; e += 1.0) report.sweepElevations.push_back(e);
  }
  std::vector<Image> sweepTruth(report.sweepElevations.size());
  struct Job {
    std::size_t elevation;  // index into params.elevations, or kCurves / kSweep
    std::size_t index;      // into azimuths / elevationIndices / sweepElevations
  };
  constexpr std::size_t kCurves = static_cast<std::size_t>(-1), kSweep = static_cast<std::size_t>(-2);
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < azimuths.size(); ++i) jobs.push_back({kCurves, i});
  for (std::size_t e = 0; e < params.elevations.size(); ++e) {
    if (params.elevations[e] == 0.0) continue;
    elevationTruth[e].resize(elevationIndices.size());
    elevationTruthParts[e].resize(elevationIndices.size());
    for (std::size_t j = 0; j < elevationIndices.size(); ++j) jobs.push_back({e, j});
  }
  for (std::size_t j = 0; j < report.sweepElevations.size(); ++j) jobs.push_back({kSweep, j});
  auto parallel = [&params](std::size_t count, const std::function<void(std::size_t)>& work) {
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t i; (i = next++) < count;) work(i);
    };
    std::vector<std::thread> threads;
    for (int t = 1; t < params.threads; ++t) threads.emplace_back(worker);
    worker();
    for (auto& t : threads) t.join();
  };
  std::atomic<int> rendered{0};
  parallel(jobs.size(), [&](std::size_t k) {
    const Job& job = jobs[k];
    if (job.elevation == kSweep) {
      sweepTruth[job.index] =
          renderMannequinTruth(mannequin, report.sweepAzimuthDeg, report.sweepElevations[job.index], mannequinParams);
    } else {
      const bool curves = job.elevation == kCurves;
      const double azimuth = azimuths[curves ? job.index : elevationIndices[job.index]];
      std::vector<TruthPartCoverage> coverage;
      Image image = renderMannequinTruth(mannequin, azimuth, curves ? 0.0 : params.elevations[job.elevation],
                                         mannequinParams, &coverage);
      auto& chosen = curves ? truthParts[job.index] : elevationTruthParts[job.elevation][job.index];
      for (std::size_t p : parts) chosen.push_back(std::move(coverage[p]));
      (curves ? truth[job.index] : elevationTruth[job.elevation][job.index]) = std::move(image);
    }
    advanced("truth renders", rendered, jobs.size());
  });
  for (std::size_t e = 0; e < params.elevations.size(); ++e) {
    if (params.elevations[e] != 0.0) continue;
    for (std::size_t i : elevationIndices) {
      elevationTruth[e].push_back(truth[i]);
      elevationTruthParts[e].push_back(truthParts[i]);
    }
  }
  report.truthMilliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - truthStart).count();
  // The cross-fade assets: every morph replaced by a cross-fade of the two drawings.
  std::vector<CharacterAsset> crossFades;
  for (const CharacterAsset& asset : assets) crossFades.push_back(scores::crossFadeEverywhere(asset));
  std::vector<MethodSpec> specs;
  for (std::size_t v = 0; v < params.variants.size(); ++v) {
    const std::vector<std::string>& chosen = params.variants[v].methods;
    for (MethodSpec spec : methods()) {
      if (!chosen.empty() && std::find(chosen.begin(), chosen.end(), spec.name) == chosen.end()) continue;
      spec.variant = v;
      specs.push_back(spec);
    }
  }
  report.curves.resize(specs.size());
  const std::size_t partCount = parts.size();
  // Per-part accumulation of one method (or of the truth against itself).
  struct PartTotals {
    std::vector<double> iouSum, centroidSum;
    std::vector<int> iouCount, centroidCount;
    double noFadeSum = 0;
    int noFadeCount = 0;
    explicit PartTotals(std::size_t n) : iouSum(n, 0), centroidSum(n, 0), iouCount(n, 0), centroidCount(n, 0) {}
  };
  auto addScore = [](QualityCurve& curve, PartTotals& totals, std::size_t k, const PartScore& score, double azimuth,
                     const std::string& name, double& azimuthSum, int& azimuthCount, bool fade) {
    if (!score.counted) {
      ++curve.skippedPairs;
      return;
    }
    totals.iouSum[k] += score.iou;
    ++totals.iouCount[k];
    azimuthSum += score.iou;
    ++azimuthCount;
    if (!score.centroid) return;
    totals.centroidSum[k] += score.centroidError;
    ++totals.centroidCount[k];
    if (score.centroidError > curve.maxCentroidError) {
      curve.maxCentroidError = score.centroidError;
      curve.maxCentroidPart = name;
      curve.maxCentroidAzimuth = azimuth;
      curve.maxCentroidInFade = fade;
    }
    if (!fade) {
      totals.noFadeSum += score.centroidError;
      ++totals.noFadeCount;
      curve.maxCentroidErrorNoFade = std::max(curve.maxCentroidErrorNoFade, score.centroidError);
    }
  };
  auto finishParts = [&report](QualityCurve& curve, const PartTotals& totals) {
    double iou = 0, centroid = 0;
    int iouPairs = 0;
    curve.worstPartIoU = 2.0;
    for (std::size_t k = 0; k < totals.iouSum.size(); ++k) {
      const int n = totals.iouCount[k], m = totals.centroidCount[k];
      curve.partIoU.push_back(n ? totals.iouSum[k] / n : -1.0);
      curve.partCentroidError.push_back(m ? totals.centroidSum[k] / m : -1.0);
      iou += totals.iouSum[k];
      iouPairs += n;
      centroid += totals.centroidSum[k];
      curve.centroidPairs += m;
      if (n && curve.partIoU.back() < curve.worstPartIoU) {
        curve.worstPartIoU = curve.partIoU.back();
        curve.worstPart = report.partNames[k];
      }
    }
    if (curve.worstPart.empty()) curve.worstPartIoU = 0;
    curve.partPairs = iouPairs;
    curve.meanPartIoU = iouPairs ? iou / iouPairs : 0.0;
    curve.meanCentroidError = curve.centroidPairs ? centroid / curve.centroidPairs : 0.0;
    curve.meanCentroidErrorNoFade = totals.noFadeCount ? totals.noFadeSum / totals.noFadeCount : 0.0;
  };
  const double anchorY = project.anchor.y;
  std::atomic<int> measured{0};
  parallel(specs.size(), [&](std::size_t m) {
    const MethodSpec& spec = specs[m];
    QualityCurve& curve = report.curves[m];
    curve.method = spec.name;
    curve.variant = params.variants[spec.variant].name;
    const CharacterInstance::MorphFactory factory = morphFactoryFor(spec.method, &curve.fallbacks);
    const CharacterAsset& shownAsset =
        spec.method == MorphMethod::CrossFade ? crossFades[spec.variant] : assets[spec.variant];
    CharacterInstance instance(shownAsset, factory);
    RigOptions options;
    options.parallax = spec.parallax;
    options.snap = spec.method == MorphMethod::Snap;
    RasterCanvas canvas(project.canvasWidth, project.canvasHeight);
    RasterCanvas partCanvas(project.canvasWidth, project.canvasHeight);
    PartTotals totals(partCount);
    std::vector<const PartState*> byPart(mannequin.parts.size());
    Image previous;
    for (std::size_t i = 0; i < azimuths.size(); ++i) {
      std::fill(canvas.rgba.begin(), canvas.rgba.end(), 0.f);
      const CharacterFrame& frame = instance.evaluate({azimuths[i], 0.0}, options);
      rasterizeCharacter(frame, canvas);
      Image shown = canvas.toImage();
      double iou = 0, colour = 0;
      compare(truth[i], shown, iou, colour);
      curve.azimuth.push_back(azimuths[i]);
      curve.iou.push_back(iou);
      curve.colourError.push_back(colour);
      curve.change.push_back(i > 0 ? meanChange(shown, previous) / params.stepDeg : 0.0);
      previous = std::move(shown);
      // Each part alone.
      std::fill(byPart.begin(), byPart.end(), nullptr);
      for (const PartState& p : frame.parts) {
        if (p.part >= 0 && static_cast<std::size_t>(p.part) < byPart.size())
          byPart[static_cast<std::size_t>(p.part)] = &p;
      }
      double azimuthSum = 0;
      int azimuthCount = 0;
      for (std::size_t k = 0; k < partCount; ++k) {
        const PartState* state = byPart[parts[k]];
        const PixelRect drawn = state ? rasterizePart(*state, partCanvas) : PixelRect{};
        const TruthPartCoverage& t = truthParts[i][k];
        const PartScore score = scorePart(
            unite(drawn, t.rect), [&](int x, int y) { return scores::canvasAlpha(partCanvas, x, y); },
            [&](int x, int y) { return t.at(x, y) / 255.0; }, t.visibleFraction);
        const TransitionKind kind =
            state ? shownAsset.transition(state->part, state->from).kind : TransitionKind::Morph;
        const bool fade = state && state->inZone && (kind == TransitionKind::FadeOut || kind == TransitionKind::FadeIn);
        addScore(curve, totals, k, score, azimuths[i], report.partNames[k], azimuthSum, azimuthCount, fade);
        clearRect(partCanvas, drawn);
      }
      curve.partIoUByAzimuth.push_back(azimuthCount ? azimuthSum / azimuthCount : 1.0);
    }
    finishParts(curve, totals);
    // The elevations: each part's plane tilted by its ξ·e toward a camera at elevation e, seen
    // orthographically (rasterizeCharacterSeenFromElevation, as `render --ortho --elevation`),
    // with the horizontal shift only and, for the methods with parallax, with vertical parallax.
    auto scoreElevations = [&](const RigOptions& rig, ElevationScores& out, bool unscaledCheck) {
      for (std::size_t e = 0; e < params.elevations.size(); ++e) {
        double sum = 0, lowest = 1.0, unscaled = 0, partSum = 0;
        int partPairs = 0;
        for (std::size_t j = 0; j < elevationIndices.size(); ++j) {
          const CharacterFrame& frame = instance.evaluate({azimuths[elevationIndices[j]], params.elevations[e]}, rig);
          std::fill(canvas.rgba.begin(), canvas.rgba.end(), 0.f);
          rasterizeCharacterSeenFromElevation(frame, canvas, anchorY);
          double iou = 0, colour = 0;
          compare(elevationTruth[e][j], canvas.toImage(), iou, colour);
          sum += iou;
          lowest = std::min(lowest, iou);
          for (std::size_t k = 0; k < partCount; ++k) {
            // Every draw of the part (between the level views and the ring it has up to four, each
            // with its share of the opacity), composited.
            PixelRect drawn{};
            for (const PartState& p : frame.parts) {
              if (p.part >= 0 && static_cast<std::size_t>(p.part) == parts[k])
                drawn = unite(drawn, rasterizePartSeenFromElevation(p, params.elevations[e], partCanvas, anchorY));
            }
            const TruthPartCoverage& t = elevationTruthParts[e][j][k];
            const PartScore score = scorePart(
                unite(drawn, t.rect), [&](int x, int y) { return scores::canvasAlpha(partCanvas, x, y); },
                [&](int x, int y) { return t.at(x, y) / 255.0; }, t.visibleFraction);
            if (score.counted) {
              partSum += score.iou;
              ++partPairs;
            }
            clearRect(partCanvas, drawn);
          }
          if (unscaledCheck) {
            std::fill(canvas.rgba.begin(), canvas.rgba.end(), 0.f);
            rasterizeCharacter(frame, canvas);
            compare(elevationTruth[e][j], canvas.toImage(), iou, colour);
            unscaled += iou;
          }
        }
        const double n = std::max<double>(1.0, static_cast<double>(elevationIndices.size()));
        if (unscaledCheck) curve.elevationMeanIoUUnscaled.push_back(unscaled / n);
        out.meanIoU.push_back(sum / n);
        out.minIoU.push_back(lowest);
        out.meanPartIoU.push_back(partPairs ? partSum / partPairs : 0.0);
      }
      // The sweep: change per degree of elevation at a fixed azimuth.
      Image last;
      std::vector<double> change;
      for (std::size_t j = 0; j < report.sweepElevations.size(); ++j) {
        const CharacterFrame& frame = instance.evaluate({report.sweepAzimuthDeg, report.sweepElevations[j]}, rig);
        std::fill(canvas.rgba.begin(), canvas.rgba.end(), 0.f);
        rasterizeCharacterSeenFromElevation(frame, canvas, anchorY);
        Image shown = canvas.toImage();
        if (j > 0) change.push_back(meanChange(shown, last));
        last = std::move(shown);
      }
      out.sweepSmoothness = change.empty() ? 0.0 : *std::max_element(change.begin(), change.end());
    };
    RigOptions level = options;
    level.verticalParallax = false;
    scoreElevations(level, curve.elevation, true);
    if (spec.parallax) scoreElevations(options, curve.elevationVertical, false);
    advanced("methods", measured, specs.size());
  });
  // The truth against itself: the yardstick of the change per degree, and a check of the per-part
  // scoring (IoU 1, centroid error 0).
  QualityCurve truthCurve;
  truthCurve.method = "truth";
  PartTotals truthTotals(partCount);
  for (std::size_t i = 0; i < azimuths.size(); ++i) {
    truthCurve.azimuth.push_back(azimuths[i]);
    truthCurve.iou.push_back(1.0);
    truthCurve.colourError.push_back(0.0);
    truthCurve.change.push_back(i > 0 ? meanChange(truth[i], truth[i - 1]) / params.stepDeg : 0.0);
    double azimuthSum = 0;
    int azimuthCount = 0;
    for (std::size_t k = 0; k < partCount; ++k) {
      const TruthPartCoverage& t = truthParts[i][k];
      auto alpha = [&](int x, int y) { return t.at(x, y) / 255.0; };
      addScore(truthCurve, truthTotals, k, scorePart(t.rect, alpha, alpha, t.visibleFraction), azimuths[i],
               report.partNames[k], azimuthSum, azimuthCount, false);
    }
    truthCurve.partIoUByAzimuth.push_back(azimuthCount ? azimuthSum / azimuthCount : 1.0);
  }
  finishParts(truthCurve, truthTotals);
  for (std::size_t e = 0; e < params.elevations.size(); ++e) {
    truthCurve.elevation.meanIoU.push_back(1.0);
    truthCurve.elevation.minIoU.push_back(1.0);
    truthCurve.elevation.meanPartIoU.push_back(1.0);
    truthCurve.elevationMeanIoUUnscaled.push_back(1.0);
  }
  // The sweep's yardstick: the truth's median change per degree of elevation.
  std::vector<double> sweepChange;
  for (std::size_t j = 1; j < sweepTruth.size(); ++j)
    sweepChange.push_back(meanChange(sweepTruth[j], sweepTruth[j - 1]));
  const double sweepMedian = sweepChange.empty() ? 0.0 : median(sweepChange);
  truthCurve.elevation.sweepSmoothness =
      sweepChange.empty() || sweepMedian <= 0 ? 0.0 : *std::max_element(sweepChange.begin(), sweepChange.end());
  for (QualityCurve& c : report.curves) {
    for (ElevationScores* scores : {&c.elevation, &c.elevationVertical}) {
      if (!scores->meanIoU.empty())
        scores->sweepSmoothness = sweepMedian > 0 ? scores->sweepSmoothness / sweepMedian : 0.0;
    }
  }
  truthCurve.elevation.sweepSmoothness = sweepMedian > 0 ? truthCurve.elevation.sweepSmoothness / sweepMedian : 0.0;
  report.curves.push_back(std::move(truthCurve));
  for (QualityCurve& c : report.curves) {
    if (c.azimuth.size() > 1) c.change[0] = c.change[1];  // the first azimuth has no predecessor
  }
  // Smoothness is measured against the truth's own median change per degree, so every method is
  // compared with the same yardstick (a method that stands still most of the time, as a snap
  // does, would otherwise have a median of zero).
  const double truthMedian = median(report.curves.back().change);
  for (QualityCurve& c : report.curves) {
    double sum = 0, colour = 0;
    c.minIoU = 1.0;
    for (std::size_t i = 0; i < c.iou.size(); ++i) {
      sum += c.iou[i];
      colour += c.colourError[i];
      c.minIoU = std::min(c.minIoU, c.iou[i]);
    }
    c.meanIoU = c.iou.empty() ? 0 : sum / static_cast<double>(c.iou.size());
    c.meanColourError = c.iou.empty() ? 0 : colour / static_cast<double>(c.iou.size());
    c.smoothness = truthMedian > 0 ? *std::max_element(c.change.begin(), c.change.end()) / truthMedian : 0.0;
  }
  report.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return report;
}

namespace {

// The curve of `method` on the build of `variant` ("" = the project as it is).
const QualityCurve* findCurve(const QualityReport& report, const std::string& method, const std::string& variant = "") {
  for (const QualityCurve& c : report.curves) {
    if (c.method == method && c.variant == variant) return &c;
  }
  return nullptr;
}

// "better than X (a vs b)" or "**not better** than X (a vs b)", higher or lower being better.
std::string versus(double ours, const QualityCurve* other, double theirs, bool higherIsBetter, int decimals) {
  if (!other) return "";
  char a[64], b[64];
  std::snprintf(a, sizeof a, "%.*f", decimals, ours);
  std::snprintf(b, sizeof b, "%.*f", decimals, theirs);
  const bool better = higherIsBetter ? ours > theirs : ours < theirs;
  const bool same = std::string(a) == b;
  std::string out = same ? "ties with " : better ? "beats " : "**does not beat** ";
  return out + other->method + " (" + a + " vs " + b + ")";
}

}  // namespace

Expected<std::string> writeQualityReport(const QualityReport& report, const std::filesystem::path& markdownFile,
                                         const QualityParams& params) {
  const std::string stem = markdownFile.stem().string();
  const std::filesystem::path folder = markdownFile.parent_path();
  std::error_code ec;
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  // Plots: with parallax (the product), one colour per method.
  std::vector<const QualityCurve*> chosen;
  for (const char* name :
       {"snap+parallax", "cross-fade+parallax", "linear+parallax", "arap+parallax", "bdh+parallax"}) {
    if (const QualityCurve* c = findCurve(report, name)) chosen.push_back(c);
  }
  std::vector<std::vector<double>> iou, change, partIoU;
  double maxChange = 0, minPartIoU = 1.0;
  for (const QualityCurve* c : chosen) {
    iou.push_back(c->iou);
    change.push_back(c->change);
    partIoU.push_back(c->partIoUByAzimuth);
    for (double v : c->change) maxChange = std::max(maxChange, v);
    for (double v : c->partIoUByAzimuth) minPartIoU = std::min(minPartIoU, v);
  }
  const double partLo = std::max(0.0, std::floor(minPartIoU * 20.0 - 1e-9) / 20.0);
  const double zone = 8.0;
  if (Status s = writeFileAtomic(folder / (stem + "_iou.png"), encodePng(plot(chosen, iou, 0.85, 1.0, zone))); !s) {
    return s.error();
  }
  if (Status s = writeFileAtomic(folder / (stem + "_change.png"),
                                 encodePng(plot(chosen, change, 0.0, std::max(maxChange, 1e-9), zone)));
      !s) {
    return s.error();
  }
  if (Status s = writeFileAtomic(folder / (stem + "_part_iou.png"),
                                 encodePng(plot(chosen, partIoU, std::min(partLo, 0.95), 1.0, zone)));
      !s) {
    return s.error();
  }
  std::string md;
  char line[2048];
  md += "# Quality against the 3D truth\n\n";
  const std::string reportName = "docs/" + markdownFile.filename().string();
  if (params.pose == MannequinPose::Walking) {
    md += "Generated by `standee-cli quality projects/mannequin/mannequin.json -o " + reportName + "` (do not edit).\n";
  } else {
    md +=
        "Generated by `standee-cli mannequin -o DIR --pose reaching`, then `standee-cli quality DIR/mannequin.json "
        "--pose reaching -o " +
        reportName +
        "` (do not edit): the reaching figure, the mannequin's parts with an arm stretched toward the viewer and a "
        "knee raised.\n";
  }
  std::snprintf(line, sizeof line,
                "The built mannequin at every %.3g° of azimuth (elevation 0, orthographic, the canvas 1:1) against "
                "its true 3D render, %zu azimuths, and at elevations on a %.3g° azimuth grid (%zu azimuths each); "
                "%.0f s in all, of which %.0f s truth renders (%d threads).",
                params.stepDeg, report.curves.empty() ? std::size_t{0} : report.curves[0].azimuth.size(),
                report.elevationStepDeg, report.elevationAzimuths, report.milliseconds / 1000.0,
                report.truthMilliseconds / 1000.0, params.threads);
  md += line;
  for (const QualityBuildSummary& b : report.builds) {
    if (!b.variant.empty()) md += " Rows ending in \", " + b.variant + "\" score " + b.description + " (see Builds).";
  }
  md += "\n\n";
  md +=
      "- **IoU**: silhouette (alpha ≥ 128) intersection over union with the truth.\n"
      "- **colour error**: mean absolute difference of premultiplied RGB (0..1) over the union of the two "
      "silhouettes.\n"
      "- **smoothness**: the largest picture change per degree divided by the truth's median change per "
      "degree (a snap shows as a spike; the truth's own value is the reference).\n"
      "- **part IoU**: each part's own silhouette as we draw it (its layers rasterized alone, parallax "
      "included) against the same part alone in the truth (the ray caster's hits on that part, whatever is in "
      "front of it): occlusion is ignored on both sides, as a layer is drawn whole. A (part, azimuth) pair "
      "counts when we draw the part or at least 3% of it is visible in the truth (the rule that marks a part "
      "absent in a view); pairs of a part hidden in the truth that we do not draw are skipped. The mean is over "
      "every counted pair; the worst part is the one with the lowest mean over its azimuths.\n"
      "- **centroid error**: distance in canvas pixels between the alpha-weighted centroid of the part as we "
      "draw it and in the truth (same per-part images), over the counted pairs where both are non-empty.\n\n";
  md += "## Whole character and parts, elevation 0\n\n";
  md +=
      "| method | mean IoU | min IoU | mean colour error | smoothness | mean part IoU | worst part (its IoU) | "
      "centroid error mean / max px (max at) |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const QualityCurve& c : report.curves) {
    std::snprintf(line, sizeof line, "| %s | %.4f | %.4f | %.4f | %.1f | %.4f | %s (%.4f) | %.2f / %.2f (%s, %g°) |\n",
                  c.label().c_str(), c.meanIoU, c.minIoU, c.meanColourError, c.smoothness, c.meanPartIoU,
                  c.worstPart.c_str(), c.worstPartIoU, c.meanCentroidError, c.maxCentroidError,
                  c.maxCentroidPart.empty() ? "-" : c.maxCentroidPart.c_str(), c.maxCentroidAzimuth);
    md += line;
  }
  if (!report.curves.empty()) {
    std::snprintf(line, sizeof line,
                  "\n%d (part, azimuth) pairs counted for bdh+parallax, %d skipped (hidden in the truth, not drawn).\n",
                  findCurve(report, "bdh+parallax") ? findCurve(report, "bdh+parallax")->partPairs : 0,
                  findCurve(report, "bdh+parallax") ? findCurve(report, "bdh+parallax")->skippedPairs : 0);
    md += line;
  }
  // The builds the rows score, and the variants against the first build.
  if (!report.builds.empty()) {
    md += "\n## Builds: painted and automatic joints\n\n";
    md +=
        "Each row is scored on a fresh build of its project in a scratch folder, made by the build's own code "
        "(as `standee-cli build`) and loaded as the runtime loads it; the project's own files are not touched. ";
    for (const QualityBuildSummary& b : report.builds) {
      md += b.variant.empty() ? "Rows without a suffix: " + b.description + ". "
                              : "Rows ending in \", " + b.variant + "\": " + b.description + ". ";
    }
    md +=
        "\n\n| build | joint masks | transitions | morphs | certified morphs | cross-fades | fades | max flipped "
        "triangles | build s |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const QualityBuildSummary& b : report.builds) {
      std::snprintf(line, sizeof line, "| %s | %d | %d | %d | %d | %d | %d | %d | %.1f |\n",
                    b.variant.empty() ? "(no suffix)" : b.variant.c_str(), b.jointMasks, b.transitions, b.morphs,
                    b.certifiedMorphs, b.crossFades, b.fades, b.maxFlippedTriangles, b.milliseconds / 1000.0);
      md += line;
    }
    const QualityCurve* reference = findCurve(report, "bdh+parallax", report.builds.front().variant);
    for (std::size_t v = 1; v < report.builds.size(); ++v) {
      const QualityCurve* other = findCurve(report, "bdh+parallax", report.builds[v].variant);
      if (!reference || !other) continue;
      std::snprintf(line, sizeof line,
                    "\n%s against %s: mean IoU %.4f vs %.4f (%+.4f), min IoU %.4f vs %.4f (%+.4f), smoothness %.2f vs "
                    "%.2f (%+.2f), mean part IoU %.4f vs %.4f (%+.4f).\n",
                    other->label().c_str(), reference->label().c_str(), other->meanIoU, reference->meanIoU,
                    other->meanIoU - reference->meanIoU, other->minIoU, reference->minIoU,
                    other->minIoU - reference->minIoU, other->smoothness, reference->smoothness,
                    other->smoothness - reference->smoothness, other->meanPartIoU, reference->meanPartIoU,
                    other->meanPartIoU - reference->meanPartIoU);
      md += line;
    }
  }
  // Where BDH with parallax stands against the baselines.
  const QualityCurve* bdh = findCurve(report, "bdh+parallax");
  const QualityCurve* snap = findCurve(report, "snap+parallax");
  const QualityCurve* fade = findCurve(report, "cross-fade+parallax");
  if (bdh && snap && fade) {
    md += "\n## BDH with parallax against snap and cross-fade (both with parallax)\n\n";
    md += "- smoothness: " + versus(bdh->smoothness, snap, snap->smoothness, false, 1) + "; " +
          versus(bdh->smoothness, fade, fade->smoothness, false, 1) + ".\n";
    md += "- mean IoU: " + versus(bdh->meanIoU, snap, snap->meanIoU, true, 4) + "; " +
          versus(bdh->meanIoU, fade, fade->meanIoU, true, 4) + ".\n";
    md += "- min IoU: " + versus(bdh->minIoU, snap, snap->minIoU, true, 4) + "; " +
          versus(bdh->minIoU, fade, fade->minIoU, true, 4) + ".\n";
    md += "- mean part IoU: " + versus(bdh->meanPartIoU, snap, snap->meanPartIoU, true, 4) + "; " +
          versus(bdh->meanPartIoU, fade, fade->meanPartIoU, true, 4) + ".\n";
    md += "- mean centroid error: " + versus(bdh->meanCentroidError, snap, snap->meanCentroidError, false, 2) + "; " +
          versus(bdh->meanCentroidError, fade, fade->meanCentroidError, false, 2) + ".\n";
    std::snprintf(line, sizeof line,
                  "- outside fades (a part absent in one of the two views fades in place while the truth part keeps "
                  "moving; a snap shows no part there): centroid error mean / max %.2f / %.2f px for bdh+parallax, "
                  "%.2f / %.2f snap+parallax, %.2f / %.2f cross-fade+parallax; bdh+parallax's largest error overall "
                  "is %s a fade.\n",
                  bdh->meanCentroidErrorNoFade, bdh->maxCentroidErrorNoFade, snap->meanCentroidErrorNoFade,
                  snap->maxCentroidErrorNoFade, fade->meanCentroidErrorNoFade, fade->maxCentroidErrorNoFade,
                  bdh->maxCentroidInFade ? "in" : "not in");
    md += line;
    md += "- max centroid error: " + versus(bdh->maxCentroidError, snap, snap->maxCentroidError, false, 2) + "; " +
          versus(bdh->maxCentroidError, fade, fade->maxCentroidError, false, 2) + ".\n";
    const std::vector<double>& bdhAbove = bdh->elevationVertical.meanIoU;
    for (std::size_t e = 0; e < report.elevations.size() && e < bdhAbove.size(); ++e) {
      if (snap->elevationVertical.meanIoU.size() <= e || fade->elevationVertical.meanIoU.size() <= e) break;
      std::snprintf(line, sizeof line,
                    "- mean IoU at elevation %g° (each with vertical parallax): ", report.elevations[e]);
      md += line + versus(bdhAbove[e], snap, snap->elevationVertical.meanIoU[e], true, 4) + "; " +
            versus(bdhAbove[e], fade, fade->elevationVertical.meanIoU[e], true, 4) + ".\n";
    }
    std::vector<std::string> belowSnap, belowFade;
    for (std::size_t k = 0; k < report.partNames.size(); ++k) {
      char a[32], b[32], c[32];
      std::snprintf(a, sizeof a, "%.4f", bdh->partIoU[k]);
      std::snprintf(b, sizeof b, "%.4f", snap->partIoU[k]);
      std::snprintf(c, sizeof c, "%.4f", fade->partIoU[k]);
      if (bdh->partIoU[k] < snap->partIoU[k] && std::string(a) != b) belowSnap.push_back(report.partNames[k]);
      if (bdh->partIoU[k] < fade->partIoU[k] && std::string(a) != c) belowFade.push_back(report.partNames[k]);
    }
    auto list = [](const std::vector<std::string>& names) {
      std::string out;
      for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
      return out.empty() ? std::string("none") : out;
    };
    std::snprintf(line, sizeof line, "- parts whose mean IoU is lower than with snap+parallax: %zu of %zu (",
                  belowSnap.size(), report.partNames.size());
    md += line + list(belowSnap) + ").\n";
    std::snprintf(line, sizeof line, "- parts whose mean IoU is lower than with cross-fade+parallax: %zu of %zu (",
                  belowFade.size(), report.partNames.size());
    md += line + list(belowFade) + ").\n";
    md += "\n## Per part, elevation 0\n\n";
    md +=
        "Mean IoU over the azimuths where the part counts, and mean centroid error (pixels).\n\n"
        "| part | IoU bdh+parallax | IoU snap+parallax | IoU cross-fade+parallax | centroid bdh+parallax | "
        "centroid snap+parallax | centroid cross-fade+parallax |\n"
        "|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < report.partNames.size(); ++k) {
      std::snprintf(line, sizeof line, "| %s | %.4f | %.4f | %.4f | %.2f | %.2f | %.2f |\n",
                    report.partNames[k].c_str(), bdh->partIoU[k], snap->partIoU[k], fade->partIoU[k],
                    bdh->partCentroidError[k], snap->partCentroidError[k], fade->partCentroidError[k]);
      md += line;
    }
  }
  md += "\n## Elevations\n\n";
  std::snprintf(line, sizeof line,
                "Whole-character IoU at each elevation over the azimuths 0°, %g°, %g°, ... (%zu each; a coarser "
                "step than the curves, to bound the run time: the truth renders are the slow part). Elevation 0 "
                "uses the curves' truth renders at those azimuths.\n\n",
                report.elevationStepDeg, 2 * report.elevationStepDeg, report.elevationAzimuths);
  md += line;
  std::snprintf(line, sizeof line,
                "How we draw at elevation e (`standee-cli render --ortho --elevation e`): the billboard stands at "
                "the anchor (the character's origin, between the feet), turned about y to face the camera (eq. 1) "
                "and tilted about its own x axis by ξ·e toward the camera (ξ = %.3g here), so its up axis is "
                "u = y·cos(ξe) − n·sin(ξe) (n the horizontal normal toward the viewer). The orthographic camera at "
                "elevation e has screen up v = y·cos(e) − n·sin(e) and the same screen right. A canvas point at "
                "height h above the anchor lands h·(u·v) = h·cos((1 − ξ)·e) above the anchor's image, and its x "
                "does not change: the canvas scaled vertically by cos((1 − ξ)·e) about the anchor, "
                "y' = y_a + (y − y_a)·cos((1 − ξ)·e); with vertical parallax each layer also moves down its plane "
                "first. At e = 0 the scale is 1 and the elevation-0 column equals the curves at those azimuths. "
                "The truth is the 3D mannequin ray-cast from that elevation (anchor at the same canvas point; "
                "`standee-cli mannequin --truth-elevation e` writes it), so the depth within a part, which a flat "
                "layer cannot show, still costs IoU as e grows.\n\n",
                report.xi);
  md += line;
  std::snprintf(line, sizeof line,
                "Rows ending in \"+vertical\" add vertical parallax (docs/transitions.md, \"Parallax\"): seen from "
                "above, a layer at depth d toward its view's viewer also moves down the screen by "
                "d·cos(a − a_c)·sin(e), as a point that much nearer the viewer does; the rows without it shift "
                "the layers horizontally only, as the paper does. Part IoU: each part alone against that part "
                "alone in the truth, as at elevation 0. Sweep: the camera rising from 0° to %g° at azimuth %g°, "
                "every 1°: the largest change per degree over the truth's median change per degree (1 = as "
                "smooth as the truth's steadiest change).\n\n",
                report.sweepElevations.empty() ? 0.0 : report.sweepElevations.back(), report.sweepAzimuthDeg);
  md += line;
  md += "| method |";
  for (double e : report.elevations) {
    std::snprintf(line, sizeof line, " mean IoU %g° | min IoU %g° | part IoU %g° |", e, e, e);
    md += line;
  }
  md += " sweep smoothness |\n|---|";
  for (std::size_t e = 0; e < report.elevations.size(); ++e) md += "---|---|---|";
  md += "---|\n";
  auto elevationRow = [&](const std::string& label, const ElevationScores& scores) {
    md += "| " + label + " |";
    for (std::size_t e = 0; e < scores.meanIoU.size(); ++e) {
      std::snprintf(line, sizeof line, " %.4f | %.4f | %.4f |", scores.meanIoU[e], scores.minIoU[e],
                    scores.meanPartIoU[e]);
      md += line;
    }
    std::snprintf(line, sizeof line, " %.1f |\n", scores.sweepSmoothness);
    md += line;
  };
  for (const QualityCurve& c : report.curves) {
    elevationRow(c.label(), c.elevation);
    if (!c.elevationVertical.meanIoU.empty()) {
      elevationRow(c.variant.empty() ? c.method + "+vertical" : c.method + "+vertical, " + c.variant,
                   c.elevationVertical);
    }
  }
  if (bdh && bdh->elevationMeanIoUUnscaled.size() == report.elevations.size()) {
    md += "\nCheck of the vertical scale: bdh+parallax drawn 1:1 instead (no scale) gets mean IoU";
    for (std::size_t e = 0; e < report.elevations.size(); ++e) {
      std::snprintf(line, sizeof line, "%s %.4f at %g° (scaled: %.4f)", e ? "," : "", bdh->elevationMeanIoUUnscaled[e],
                    report.elevations[e], bdh->elevation.meanIoU[e]);
      md += line;
    }
    md += ".\n";
  }
  md += "\n## Plots\n\n![IoU against azimuth](" + stem + "_iou.png)\n\n";
  md +=
      "IoU against azimuth (0°..360°; y from 0.85 to 1), with parallax: snap orange, cross-fade grey, linear "
      "magenta, ARAP blue, BDH green. Grey lines are the view centres, light bands the transition zones.\n\n";
  md += "![Mean part IoU against azimuth](" + stem + "_part_iou.png)\n\n";
  std::snprintf(line, sizeof line,
                "Mean part IoU (over the counted parts) against azimuth, y from %.2f to 1, same colours.\n\n",
                std::min(partLo, 0.95));
  md += line;
  md += "![Change per degree against azimuth](" + stem + "_change.png)\n\n";
  md += "Picture change per degree against azimuth, same colours.\n";
  if (Status s = writeFileAtomic(markdownFile, md); !s) return s.error();
  return md;
}

}  // namespace standee::authoring
