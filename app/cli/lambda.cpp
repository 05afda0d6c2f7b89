// standee-cli lambda.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.h"
#include "standee/authoring/document/edit_document.h"
#include "standee/authoring/document/project_edits.h"

namespace standee::cli {
namespace {

int runLambda(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"--zero-part"}, parsed, {"--ranked", "--dry-run"}) || parsed.positional.size() != 1) {
    std::fprintf(stderr, "usage: standee-cli lambda PROJECT.json [--zero-part PART] [--ranked] [--dry-run]\n");
    return 2;
  }
  const std::filesystem::path projectPath = parsed.positional[0];
  auto document = orSay(authoring::EditDocument::load(projectPath));
  if (!document) return 1;
  // λ needs every drawn view's drawing; a mask or frame that failed to load only warns.
  for (const auto& e : document->problems()) printDiagnostic("warning", e);
  const Project& project = document->project();
  bool drawingMissing = false;
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    for (View view : kAllViews) {
      const PartView& pv = project.parts[p].view(view);
      if (pv.absent || document->images(p, view).drawing) continue;
      printDiagnostic("error", Error{(projectPath.parent_path() / pv.drawing).string(), "",
                                     "the drawing could not be read, and λ is computed from it"});
      drawingMissing = true;
    }
  }
  if (drawingMissing) return 1;
  authoring::AutoLambdaParams params;
  if (parsed.option("--zero-part")) params.zeroPart = *parsed.option("--zero-part");
  params.ranked = parsed.flag("--ranked");
  const auto automatic = authoring::automaticLambda(*document, params);
  for (const auto& w : automatic.warnings) printDiagnostic("warning", w);
  std::printf("%-16s", "part");
  for (View view : kAllViews) std::printf(" %11s", std::string(viewName(view)).c_str());
  std::printf("\n");
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    std::printf("%-16s", project.parts[p].name.c_str());
    for (View view : kAllViews) {
      const PartView& pv = project.parts[p].view(view);
      const double value = automatic.lambda[p][static_cast<std::size_t>(viewIndex(view))];
      if (pv.absent)
        std::printf(" %11s", "-");
      else if (pv.lambdaOverride)
        std::printf(" %6.2f(%4.2f)", pv.lambda, value);
      else
        std::printf(" %11.2f", value);
    }
    std::printf("\n");
  }
  if (parsed.flag("--dry-run")) return 0;
  const int changed = authoring::applyAutomaticLambda(*document, automatic, params);
  if (document->dirty() && !orSay(document->save())) return 1;
  std::printf("%d values changed in %s (overridden values kept, shown as set(automatic))\n", changed,
              projectPath.c_str());
  return 0;
}

}  // namespace

Command lambdaCommand() {
  return {"lambda", "lambda PROJECT.json [--zero-part PART] [--ranked] [--dry-run]",
          "Computes λ for every part and view from the drawings (product.md §2.1 step 5): depth toward\n"
          "the front from the horizontal positions in the left and right views, toward the right side\n"
          "from the front and rear views; each view gets the depth along its viewer's direction, in\n"
          "units of depthUnitPx (--ranked: the paper's consecutive integers), 0 at the character's axis\n"
          "or at --zero-part. Values marked lambdaOverride are kept; the draw order of each view is\n"
          "re-derived from λ except where drawOrderOverride is set. Prints the table; saves the\n"
          "project (with backups) unless --dry-run.",
          runLambda};
}

}  // namespace standee::cli
