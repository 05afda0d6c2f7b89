// standee-cli render.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli.h"
#include "standee/authoring/document/atomic_file.h"
#if STANDEE_CLI_HAS_GL
#include "standee/render/offscreen.h"
#endif
#include "standee/authoring/reports/software_raster.h"
#include "standee/runtime/character.h"
#include "standee/runtime/image.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/package.h"

namespace standee::cli {
namespace {

int runRender(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args,
                 {"-o", "--azimuth", "--elevation", "--size", "--method", "--fov", "--distance", "--clip", "--time"},
                 parsed, {"--ortho", "--no-parallax", "--no-vertical-parallax", "--no-ground"}) ||
      parsed.positional.size() != 1 || !parsed.option("-o") || !parsed.option("--azimuth")) {
    std::fprintf(
        stderr,
        "usage: standee-cli render PROJECT.json|PACKAGE --azimuth DEG [--elevation DEG] [--ortho] [--size WxH] "
        "[--fov DEG] [--distance M] [--no-ground] [--method bdh|snap] [--no-parallax] [--no-vertical-parallax] "
        "[--clip NAME [--time S]] -o OUT.png\n");
    return 2;
  }
  const bool ortho = parsed.flag("--ortho");
  double azimuth = 0, elevation = 0, fov = 30, distance = 0;
  try {
    azimuth = std::stod(*parsed.option("--azimuth"));
    if (const auto* e = parsed.option("--elevation")) elevation = std::stod(*e);
    if (const auto* f = parsed.option("--fov")) fov = std::stod(*f);
    if (const auto* d = parsed.option("--distance")) distance = std::stod(*d);
  } catch (...) {
    std::fprintf(stderr, "standee-cli render: --azimuth, --elevation, --fov and --distance need numbers\n");
    return 2;
  }
  if (ortho && (parsed.option("--fov") || parsed.option("--distance") || parsed.flag("--no-ground"))) {
    std::fprintf(stderr,
                 "standee-cli render: --ortho is the orthographic view of the canvas (no field of view, distance or "
                 "ground)\n");
    return 2;
  }
  if (!(elevation > -89 && elevation < 89) || !(fov >= 5 && fov <= 120) || distance < 0) {
    std::fprintf(stderr,
                 "standee-cli render: --elevation must be in (-89, 89), --fov in [5, 120] degrees, --distance > 0\n");
    return 2;
  }
  RigOptions rig;
  rig.parallax = !parsed.flag("--no-parallax");
  rig.verticalParallax = !parsed.flag("--no-vertical-parallax");
  if (const auto* m = parsed.option("--method")) {
    if (*m != "bdh" && *m != "snap") {
      std::fprintf(stderr, "standee-cli render: --method is bdh or snap\n");
      return 2;
    }
    rig.snap = *m == "snap";
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  if (isInput(*parsed.option("-o"), {projectPath})) return 1;
  auto asset = orSay(loadCharacter(projectPath));
  if (!asset) return 1;
  if (!clipOptions(parsed, asset->project, rig)) return 2;
  int width = ortho ? asset->project.canvasWidth : 512, height = ortho ? asset->project.canvasHeight : 512;
  if (const auto* size = parsed.option("--size")) {
    if (std::sscanf(size->c_str(), "%dx%d", &width, &height) != 2 || width < 1 || height < 1 ||
        width > limits::kMaxCanvasSide || height > limits::kMaxCanvasSide) {
      std::fprintf(stderr, "standee-cli render: --size needs WxH\n");
      return 2;
    }
  }
  Image picture;
  if (ortho) {
    CharacterInstance instance(*asset);
    const auto& frame = instance.evaluate({azimuth, elevation}, rig);
    // Canvas scaled to fit the output, centred.
    const double scale = std::min(static_cast<double>(width) / asset->project.canvasWidth,
                                  static_cast<double>(height) / asset->project.canvasHeight);
    authoring::RasterCanvas canvas(width, height);
    authoring::rasterizeCharacterSeenFromElevation(
        frame, canvas, asset->project.anchor.y, scale,
        {(width - scale * asset->project.canvasWidth) / 2, (height - scale * asset->project.canvasHeight) / 2});
    picture = canvas.toImage();
  } else {
#if STANDEE_CLI_HAS_GL
    render::OffscreenShot shot;
    shot.camera = render::framingCamera(asset->project, azimuth, elevation, fov);
    if (distance > 0) shot.camera.distance = distance;
    shot.width = width;
    shot.height = height;
    shot.ground = !parsed.flag("--no-ground");
    shot.rig = rig;
    auto rendered = orSay(render::renderCharacterShot(*asset, shot));
    if (!rendered) return 1;
    picture = std::move(*rendered);
#else
    std::fprintf(stderr,
                 "standee-cli render: this build has no OpenGL renderer (STANDEE_BUILD_GUI=OFF); use --ortho\n");
    return 2;
#endif
  }
  if (!orSay(authoring::writeFileAtomic(*parsed.option("-o"), encodePng(picture)))) return 1;
  std::printf("%s: azimuth %.2f deg, elevation %.2f deg, %s\n", parsed.option("-o")->c_str(), azimuth, elevation,
              ortho ? "orthographic (CPU)" : "perspective (OpenGL)");
  return 0;
}

}  // namespace

Command renderCommand() {
  return {
      "render",
      "render PROJECT.json|PACKAGE --azimuth DEG [--elevation DEG] [--ortho] [--size WxH] [--fov DEG] [--distance M] "
      "[--no-ground] [--method bdh|snap] [--no-parallax] [--no-vertical-parallax] [--clip NAME [--time S]] -o OUT.png",
      "Renders the built character at an azimuth. By default as the scene shows it: OpenGL,\n"
      "perspective, the camera aimed at the middle of the canvas from --distance metres (default:\n"
      "the canvas fills 80 % of the height), on the ground, 512x512; needs a display (run under\n"
      "xvfb-run when headless). --ortho: orthographic from --elevation (default 0) on the CPU\n"
      "rasterizer, the canvas mapped 1:1 (scaled to --size) with the anchor at its canvas pixel:\n"
      "screen right unchanged, screen up = y cos E - d sin E; transparent, so it compares pixel by\n"
      "pixel with a true 3D render from that elevation (the mannequin's truth renders).\n"
      "--no-vertical-parallax keeps the layers' shift horizontal. --method snap shows the nearest\n"
      "view only. --clip NAME plays that clip, posed at --time S seconds since it started (default 0).",
      runRender};
}

}  // namespace standee::cli
