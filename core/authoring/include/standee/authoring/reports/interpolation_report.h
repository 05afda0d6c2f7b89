// Running an interpolation over a sequence of t, measuring it (bdh.md §4.3), and the inputs used to
// compare methods: OBJ meshes and the generated test pairs of docs/interpolation.md.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "standee/authoring/fit/bdh_build.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/mesh2.h"
#include "standee/runtime/shape_interpolation.h"

namespace standee::authoring {

// [SECTION] OBJ ---------------------------------------------------------------------------------

/// Reads "v x y [z]" and "f a b c" lines (z ignored; "a/b/c" index forms and negative indices
/// accepted; polygons are fan-triangulated; other lines ignored). Errors name the file and line.
Expected<TriMesh2> readObj(const std::filesystem::path& path);
/// OBJ text of a mesh (z = 0), with an optional comment line.
std::string objText(const TriMesh2& mesh, std::string_view comment = {});

// [SECTION] Sequences ---------------------------------------------------------------------------

struct StepReport {
  double t = 0.0;
  DistortionStats triangles;            ///< Per triangle, from the final positions.
  std::optional<BdhFieldStats> fields;  ///< BDH only: analytic fields before integration.
  double milliseconds = 0.0;            ///< evaluate() only.
};

struct SequenceReport {
  InterpolationMethod method = InterpolationMethod::kBdhMetric;
  int vertices = 0;
  int triangles = 0;
  double buildMilliseconds = 0.0;
  double shapeSize = 0.0;
  std::vector<StepReport> steps;
  DistortionStats overall;          ///< All steps merged (per triangle).
  DistortionStats overallInterior;  ///< Steps with 0 < t < 1 only.
  DistortionStats inputEnvelope;    ///< Per triangle over the two input meshes (A -> A and A -> B).
  double endpointError0 = 0.0;      ///< max |p(0) - A| / shape size.
  double endpointError1 = 0.0;      ///< max |p(1) - B| / shape size.
  std::optional<BdhBuildReport> bdh;
  double bdhRawEndpointError = 0.0;  ///< BDH: integration error before calibration / shape size.
};

/// Evaluates steps + 1 frames t = i / steps (i = 0 .. steps) of `method` between a and b. If
/// `frames` is given, the positions are stored there.
Expected<SequenceReport> runInterpolationSequence(const TriMesh2& a, const Eigen::MatrixX2d& b,
                                                  InterpolationMethod method, const InterpolationParams& params,
                                                  int steps, std::vector<Eigen::MatrixX2d>* frames = nullptr,
                                                  const std::string& fileA = "A", const std::string& fileB = "B");

/// The JSON report of the `interpolate` command (product.md §7).
std::string sequenceReportJson(const SequenceReport& report);

// [SECTION] Generated test pairs ----------------------------------------------------------------

/// Structured triangulation of the rectangle [x0, x0 + w] x [y0, y0 + h] (nx x ny cells, CCW).
TriMesh2 rectangleMesh(double x0, double y0, double w, double h, int nx, int ny);

/// One generated pair: keyframe a (mesh) and keyframe b (positions on a's connectivity).
struct ShapePair {
  std::string name;
  std::string description;
  TriMesh2 a;
  Eigen::MatrixX2d b;
};

/// Names of the generated pairs: "bent-bar", "snake-curl", "star-twist", "blob-stretch".
std::vector<std::string> shapePairNames();
/// Look-alikes of the BDH paper's examples, drawn as images and meshed like drawings (meshDrawing),
/// the limbs bent by smooth bounded-distortion maps: "quadruped" (thin legs, long tail),
/// "elephant-gaps" (narrow gaps between legs and between tail and rump). Not in shapePairNames().
std::vector<std::string> animalPairNames();
/// Builds a pair with about `vertices` vertices. Precondition: a name from shapePairNames() or
/// animalPairNames().
ShapePair makeShapePair(std::string_view name, int vertices);

/// Markdown of docs/interpolation.md: every pair x every method, flipped triangles, max k, max
/// sigma1, min sigma2 over `steps` steps against the input envelope, at about `vertices` vertices.
std::string interpolationTableMarkdown(int vertices, int steps, const InterpolationParams& params);

}  // namespace standee::authoring
