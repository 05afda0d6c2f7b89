#include "standee/authoring/quality_report.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "standee/authoring/atomic_file.h"
#include "standee/authoring/mannequin.h"
#include "standee/runtime/character.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/software_raster.h"

namespace standee::authoring {

namespace {

enum class Method { Snap, CrossFade, Linear, Arap, Bdh };

struct MethodSpec {
  Method method;
  bool parallax;
  std::string name;
};

std::vector<MethodSpec> methods() {
  std::vector<MethodSpec> out;
  for (const auto& [m, name] : std::vector<std::pair<Method, std::string>>{{Method::Snap, "snap"},
                                                                           {Method::CrossFade, "cross-fade"},
                                                                           {Method::Linear, "linear"},
                                                                           {Method::Arap, "arap"},
                                                                           {Method::Bdh, "bdh"}}) {
    out.push_back({m, false, name});
    out.push_back({m, true, name + "+parallax"});
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Premultiplied channel value (0..1).
double premultiplied(const Image& image, std::size_t pixel, int channel) {
  const std::uint8_t* p = image.rgba.data() + pixel * 4;
  return channel == 3 ? p[3] / 255.0 : p[channel] / 255.0 * p[3] / 255.0;
}

void compare(const Image& truth, const Image& shown, double& iou, double& colour) {
  std::size_t both = 0, either = 0;
  double error = 0;
  for (std::size_t i = 0; i < truth.rgba.size() / 4; ++i) {
    const bool t = truth.rgba[i * 4 + 3] >= 128, s = shown.rgba[i * 4 + 3] >= 128;
    both += t && s;
    either += t || s;
    if (t || s) {
      for (int c = 0; c < 3; ++c) error += std::abs(premultiplied(truth, i, c) - premultiplied(shown, i, c)) / 3.0;
    }
  }
  iou = either ? static_cast<double>(both) / static_cast<double>(either) : 1.0;
  colour = either ? error / static_cast<double>(either) : 0.0;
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
  for (int k = 0; k < 8; ++k) {
    const double b = 45.0 * k + 22.5;
    for (int x = static_cast<int>(xOf(b - zoneHalfWidth)); x <= static_cast<int>(xOf(b + zoneHalfWidth)); ++x) {
      for (int y = pad; y < h - pad; ++y) set(x, y, {236, 240, 248});
    }
    for (int y = pad; y < h - pad; ++y) set(static_cast<int>(xOf(45.0 * k)), y, {200, 200, 200});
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

Expected<QualityReport> measureQuality(const std::filesystem::path& projectFile, const QualityParams& params) {
  const auto start = std::chrono::steady_clock::now();
  auto asset = loadBuiltCharacter(projectFile);
  if (!asset) return asset.error();
  const Project& project = asset->project;
  const MannequinParams mannequinParams{project.canvasWidth, project.canvasHeight, project.pixelsPerUnit,
                                        std::max(1, params.truthSupersample)};
  const Mannequin mannequin = buildMannequin();
  if (project.parts.size() != mannequin.parts.size()) {
    return Error{displayPath(projectFile), "", "not the mannequin: the quality report compares with its 3D truth"};
  }
  std::vector<double> azimuths;
  for (double a = 0; a < 360.0 - 1e-9; a += params.stepDeg) azimuths.push_back(a);
  // Truth renders, in parallel.
  std::vector<Image> truth(azimuths.size());
  {
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t i; (i = next++) < azimuths.size();) {
        truth[i] = renderMannequinTruth(mannequin, azimuths[i], 0.0, mannequinParams);
      }
    };
    std::vector<std::thread> threads;
    for (int t = 1; t < params.threads; ++t) threads.emplace_back(worker);
    worker();
    for (auto& t : threads) t.join();
  }
  // The cross-fade asset: every morph replaced by a cross-fade of the two drawings.
  CharacterAsset crossFade = *asset;
  for (TransitionData& d : crossFade.transitions) {
    if (d.kind == TransitionKind::Morph) d.kind = TransitionKind::CrossFade;
  }
  crossFade.prepare();
  QualityReport report;
  QualityCurve truthCurve;
  truthCurve.method = "truth";
  for (const MethodSpec& spec : methods()) {
    QualityCurve curve;
    curve.method = spec.name;
    const CharacterInstance::MorphFactory factory = morphFactoryFor(spec.method == Method::Linear ? MorphMethod::Linear
                                                                    : spec.method == Method::Arap ? MorphMethod::Arap
                                                                                                  : MorphMethod::Bdh,
                                                                    &curve.fallbacks);
    CharacterInstance instance(spec.method == Method::CrossFade ? crossFade : *asset, factory);
    RigOptions options;
    options.parallax = spec.parallax;
    options.snap = spec.method == Method::Snap;
    Image previous;
    for (std::size_t i = 0; i < azimuths.size(); ++i) {
      RasterCanvas canvas(project.canvasWidth, project.canvasHeight);
      rasterizeCharacter(instance.evaluate({azimuths[i], 0.0}, options), canvas);
      Image shown = canvas.toImage();
      double iou = 0, colour = 0;
      compare(truth[i], shown, iou, colour);
      curve.azimuth.push_back(azimuths[i]);
      curve.iou.push_back(iou);
      curve.colourError.push_back(colour);
      curve.change.push_back(i > 0 ? meanChange(shown, previous) / params.stepDeg : 0.0);
      previous = std::move(shown);
    }
    report.curves.push_back(std::move(curve));
  }
  for (std::size_t i = 0; i < azimuths.size(); ++i) {
    truthCurve.azimuth.push_back(azimuths[i]);
    truthCurve.iou.push_back(1.0);
    truthCurve.colourError.push_back(0.0);
    truthCurve.change.push_back(i > 0 ? meanChange(truth[i], truth[i - 1]) / params.stepDeg : 0.0);
  }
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
    for (const QualityCurve& c : report.curves) {
      if (c.method == name) chosen.push_back(&c);
    }
  }
  std::vector<std::vector<double>> iou, change;
  double maxChange = 0;
  for (const QualityCurve* c : chosen) {
    iou.push_back(c->iou);
    change.push_back(c->change);
    for (double v : c->change) maxChange = std::max(maxChange, v);
  }
  const double zone = 8.0;
  if (Status s = writeFileAtomic(folder / (stem + "_iou.png"), encodePng(plot(chosen, iou, 0.85, 1.0, zone))); !s) {
    return s.error();
  }
  if (Status s = writeFileAtomic(folder / (stem + "_change.png"),
                                 encodePng(plot(chosen, change, 0.0, std::max(maxChange, 1e-9), zone)));
      !s) {
    return s.error();
  }
  std::string md;
  char line[512];
  md += "# Quality against the 3D truth\n\n";
  md += "Generated by `standee-cli quality projects/mannequin/mannequin.json -o docs/quality.md` (do not edit).\n";
  std::snprintf(line, sizeof line,
                "The built mannequin at every %.3g° of azimuth (elevation 0, orthographic, the canvas 1:1) against "
                "its true 3D render, %zu azimuths, %.0f s.\n\n",
                params.stepDeg, report.curves.empty() ? std::size_t{0} : report.curves[0].azimuth.size(),
                report.milliseconds / 1000.0);
  md += line;
  md +=
      "- **IoU**: silhouette (alpha ≥ 128) intersection over union with the truth.\n"
      "- **colour error**: mean absolute difference of premultiplied RGB (0..1) over the union of the two "
      "silhouettes.\n"
      "- **smoothness**: the largest picture change per degree divided by the truth's median change per "
      "degree (a snap shows as a spike; the truth's own value is the reference).\n\n";
  md += "| method | mean IoU | min IoU | mean colour error | smoothness (max change / truth median) |\n";
  md += "|---|---|---|---|---|\n";
  for (const QualityCurve& c : report.curves) {
    std::snprintf(line, sizeof line, "| %s | %.4f | %.4f | %.4f | %.1f |\n", c.method.c_str(), c.meanIoU, c.minIoU,
                  c.meanColourError, c.smoothness);
    md += line;
  }
  md += "\n![IoU against azimuth](" + stem + "_iou.png)\n\n";
  md +=
      "IoU against azimuth (0°..360°; y from 0.85 to 1), with parallax: snap orange, cross-fade grey, linear "
      "magenta, ARAP blue, BDH green. Grey lines are the view centres, light bands the transition zones.\n\n";
  md += "![Change per degree against azimuth](" + stem + "_change.png)\n\n";
  md += "Picture change per degree against azimuth, same colours.\n";
  if (Status s = writeFileAtomic(markdownFile, md); !s) return s.error();
  return md;
}

}  // namespace standee::authoring
