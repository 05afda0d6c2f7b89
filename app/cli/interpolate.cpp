// standee-cli interpolate.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/mesh/mesh_build.h"
#include "standee/authoring/reports/interpolation_report.h"

namespace standee::cli {
namespace {

int runInterpolate(const Args& args) {
  constexpr const char* kUsage =
      "usage: standee-cli interpolate A.obj B.obj --method bdh|bdh-eta|bdh-nu|arap|linear --steps N -o DIR "
      "[--report R.json]\n";
  Parsed parsed;
  if (!parseArgs(args, {"--method", "--steps", "-o", "--report"}, parsed) || parsed.positional.size() != 2 ||
      !parsed.option("-o")) {
    std::fprintf(stderr, "%s", kUsage);
    return 2;
  }
  InterpolationMethod method = InterpolationMethod::kBdhMetric;
  if (const auto* m = parsed.option("--method"); m && !parseMethodName(*m, method)) {
    std::fprintf(stderr, "standee-cli: unknown method '%s'\n%s", m->c_str(), kUsage);
    return 2;
  }
  int steps = 10;
  if (const auto* s = parsed.option("--steps"); s && !parsePositiveInt(*s, steps)) {
    std::fprintf(stderr, "standee-cli: --steps needs a positive integer, got '%s'\n", s->c_str());
    return 2;
  }
  const std::string& fileA = parsed.positional[0];
  const std::string& fileB = parsed.positional[1];
  auto a = orSay(authoring::readObj(fileA));
  if (!a) return 1;
  auto b = orSay(authoring::readObj(fileB));
  if (!b) return 1;
  if (b->vertexCount() != a->vertexCount() || b->triangles != a->triangles) {
    printDiagnostic("", {fileB, "faces",
                         "connectivity differs from " + fileA +
                             " (the two meshes must have the same vertices and faces, in order)"});
    return 1;
  }
  const std::filesystem::path folder = *parsed.option("-o");
  const std::vector<std::filesystem::path> inputs = {fileA, fileB};
  std::vector<std::filesystem::path> outputs;
  for (int i = 0; i <= steps; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "step_%04d.obj", i);
    outputs.push_back(folder / name);
  }
  const std::string* reportPath = parsed.option("--report");
  for (const auto& out : outputs) {
    if (isSameFile(out, inputs)) {
      printDiagnostic("", {out.string(), "", "refusing to overwrite an input file"});
      return 1;
    }
  }
  if (reportPath && isSameFile(*reportPath, inputs)) {
    printDiagnostic("", {*reportPath, "", "refusing to overwrite an input file"});
    return 1;
  }
  std::vector<Eigen::MatrixX2d> frames;
  auto report = orSay(authoring::runInterpolationSequence(*a, b->vertices, method, {}, steps, &frames, fileA, fileB));
  if (!report) return 1;
  if (!createOutputFolder(folder)) return 1;
  TriMesh2 frame{Eigen::MatrixX2d(), a->triangles};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    frame.vertices = frames[i];
    char comment[96];
    std::snprintf(comment, sizeof comment, "standee-cli interpolate --method %s, t = %.6g",
                  std::string(methodName(method)).c_str(), report->steps[i].t);
    if (!orSay(authoring::writeFileAtomic(outputs[i], authoring::objText(frame, comment)))) return 1;
  }
  if (reportPath) {
    if (!orSay(authoring::writeFileAtomic(*reportPath, authoring::sequenceReportJson(*report)))) return 1;
  }
  std::printf("%s: %zu meshes in %s; flipped triangle-frames %d, max k %.4f, max sigma1 %.4f, min sigma2 %.4f\n",
              std::string(methodName(method)).c_str(), frames.size(), folder.c_str(), report->overall.flipped,
              report->overall.maxK, report->overall.maxSigma1, report->overall.minSigma2);
  return 0;
}

}  // namespace

Command interpolateCommand() {
  return {"interpolate",
          "interpolate A.obj B.obj --method bdh|bdh-eta|bdh-nu|arap|linear --steps N -o DIR [--report R.json]",
          "Interpolates between two triangle meshes with the same connectivity (OBJ 'v x y [z]' and 'f'\n"
          "lines; z is ignored). Writes N + 1 meshes DIR/step_0000.obj .. (t = 0, 1/N, .., 1) and, with\n"
          "--report, a JSON report: per step the flipped triangles, max k, max sigma1, min sigma2 and the\n"
          "milliseconds of the evaluation; for BDH also the keyframe bounds and the fit residual.\n"
          "Methods: bdh (metric variant, default), bdh-eta, bdh-nu, arap (Alexa 2000), linear.\n"
          "BDH's t = 0 and t = 1 are A and B exactly when its harmonic fits are close enough for the\n"
          "residual to be blended in safely (residual Jacobian <= half the inputs' min sigma2), else\n"
          "the certified fits.\n"
          "A keyframe whose harmonic fit is not locally injective is refused with its location.\n"
          "Never overwrites an input file.",
          runInterpolate};
}

}  // namespace standee::cli
