// standee-cli mesh.
#include <array>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/mesh/mesh_build.h"
#include "standee/runtime/image.h"

namespace standee::cli {
namespace {

int runMesh(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args,
                 {"-o", "--joint", "--joint-previous", "--max-edge", "--edges-across", "--min-angle",
                  "--alpha-threshold", "--report", "--outline", "--spill"},
                 parsed) ||
      parsed.positional.size() != 1 || !parsed.option("-o")) {
    std::fprintf(
        stderr,
        "usage: standee-cli mesh IMAGE.png [--joint MASK.png] [--max-edge PX] [--edges-across N] [--min-angle DEG] "
        "[--outline outward|centred] [--spill PX] -o OUT.obj [--report R.json]\n");
    return 2;
  }
  authoring::AlphaMeshParams params;
  if (!meshParams(parsed, params) || !meshOutlineParams(parsed, params)) return 2;
  const std::filesystem::path imagePath = parsed.positional[0];
  std::vector<std::filesystem::path> inputs{imagePath};
  auto image = orSay(loadPng(imagePath));
  if (!image) return 1;
  std::array<std::optional<Image>, 2> masks;
  const char* maskOptions[2] = {"--joint-previous", "--joint"};
  for (std::size_t s = 0; s < 2; ++s) {
    const std::string* maskPath = parsed.option(maskOptions[s]);
    if (!maskPath) continue;
    inputs.emplace_back(*maskPath);
    auto mask = orSay(loadPng(*maskPath));
    if (!mask) return 1;
    masks[s] = std::move(*mask);
  }
  const std::filesystem::path out = *parsed.option("-o");
  const std::string* reportPath = parsed.option("--report");
  if (isInput(out, inputs) || (reportPath && isInput(*reportPath, inputs))) return 1;
  auto meshed = orSay(authoring::meshDrawing(*image, {masks[0] ? &*masks[0] : nullptr, masks[1] ? &*masks[1] : nullptr},
                                             params, imagePath.generic_string()));
  if (!meshed) return 1;
  for (const auto& issue : meshed->issues) printDiagnostic("warning: ", issue);
  if (!orSay(authoring::writeFileAtomic(out, authoring::meshToObj(meshed->mesh)))) return 1;
  if (reportPath) {
    const std::string text = authoring::meshReport(*meshed).dump(2) + "\n";
    if (!orSay(authoring::writeFileAtomic(*reportPath, text))) return 1;
  }
  const auto& s = meshed->stats;
  std::printf(
      "%s: %d vertices, %d triangles, min angle %.1f deg (5th percentile %.1f), outline within %.2f px, "
      "cover %.2f %% (%d of %d opaque pixels uncovered), spill %.2f %%\n",
      out.c_str(), s.vertices, s.triangles, s.minAngleDeg, s.minAngleP5Deg, s.outlineDistancePx, 100 * s.cover,
      s.uncoveredPixels, s.opaquePixels, 100 * s.spill);
  return 0;
}

}  // namespace

Command meshCommand() {
  return {"mesh",
          "mesh IMAGE.png [--joint MASK.png] [--max-edge PX] [--edges-across N] [--min-angle DEG] [--outline "
          "outward|centred]\n"
          "      [--spill PX] -o OUT.obj [--report R.json]",
          "Meshes one drawing from its alpha: an outline around every pixel at least as opaque as the\n"
          "threshold (holes kept, specks under 4 px² dropped, simplified outward: it spills at most\n"
          "--spill px, default 0.75, past those pixels; --outline centred: the marching-squares outline\n"
          "through the edge pixels, simplified within 0.5 px), then a CGAL constrained Delaunay\n"
          "triangulation with Delaunay refinement (min angle, default 25; max edge in px, default 12, and\n"
          "in a small drawing at most the side of its opaque area over --edges-across, default 10, but not\n"
          "under 2 px; --edges-across 0: the max edge alone).\n"
          "--joint MASK.png (toward the next view) and --joint-previous MASK.png split the mesh into joint\n"
          "and margin regions along constrained seams. Writes OUT.obj (drawing pixels); prints and\n"
          "--report writes statistics (cover: share of the opaque pixels whose square the mesh covers;\n"
          "spill: share of the mesh's area over pixels that are not; the 5th-percentile min angle),\n"
          "issues, the region of every triangle and the margin coordinate of every vertex.\n"
          "--alpha-threshold N (default 128) sets what counts as opaque.",
          runMesh};
}

}  // namespace standee::cli
