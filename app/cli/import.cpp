// standee-cli import.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli.h"
#include "standee/authoring/document/edit_document.h"
#include "standee/authoring/import/import_art.h"
#include "standee/authoring/import/reimport.h"

namespace standee::cli {
namespace {

int runImport(const Args& args) {
  Parsed parsed;
  const char* usage =
      "usage: standee-cli import SOURCE (-o NEW.json | --into PROJECT.json) [--names PATTERN] [--grid COLUMNS]\n"
      "                          [--fps N] [--dry-run] [--json]\n";
  if (!parseArgs(args, {"-o", "--into", "--names", "--grid", "--fps"}, parsed, {"--dry-run"}) ||
      parsed.positional.size() != 1 || (!parsed.option("-o") == !parsed.option("--into"))) {
    std::fputs(usage, stderr);
    return 2;
  }
  authoring::ImportOptions options;
  if (const auto* pattern = parsed.option("--names")) {
    if (auto ok = authoring::checkNamePattern(*pattern); !ok) {
      printDiagnostic("", ok.error());
      return 2;
    }
    options.namePattern = *pattern;
  }
  if (const auto* grid = parsed.option("--grid")) {
    char* end = nullptr;
    const long columns = std::strtol(grid->c_str(), &end, 10);
    if (end == grid->c_str() || *end != 0 || columns < 1 || columns > 4096) {
      std::fprintf(stderr, "standee-cli: --grid needs a number of columns (1-4096), not '%s'\n", grid->c_str());
      return 2;
    }
    options.gridColumns = static_cast<int>(columns);
  }
  if (const auto* fps = parsed.option("--fps")) {
    char* end = nullptr;
    options.clipFrameRate = std::strtod(fps->c_str(), &end);
    if (end == fps->c_str() || *end != 0 || !(options.clipFrameRate > 0 && options.clipFrameRate <= 240)) {
      std::fprintf(stderr, "standee-cli: --fps needs a frame rate in (0, 240], not '%s'\n", fps->c_str());
      return 2;
    }
  }
  const std::filesystem::path source = parsed.positional[0];
  auto art = orSay(authoring::readArt(source, options));
  if (!art) return 1;
  for (const auto& w : art->warnings) printDiagnostic("warning: ", w);
  if (auto* json = jsonResult()) {
    *json = {{"source", source.string()},         {"format", std::string(authoring::artFormatName(art->format))},
             {"parts", art->stack.parts.size()},  {"drawings", art->drawingsFound()},
             {"furtherFrames", art->extraFrames}, {"jointMasks", art->masksFound},
             {"clips", art->clips.size()},        {"pattern", art->patternUsed},
             {"dryRun", parsed.flag("--dry-run")}};
  }
  say("%s: %s, %zu parts, %d drawings, %d further frames, %d joint masks%s%s\n", source.c_str(),
      std::string(authoring::artFormatName(art->format)).c_str(), art->stack.parts.size(), art->drawingsFound(),
      art->extraFrames, art->masksFound, art->patternUsed.empty() ? "" : ", names ", art->patternUsed.c_str());
  if (const auto* into = parsed.option("--into")) {
    auto document = orSay(authoring::EditDocument::load(*into));
    if (!document) return 1;
    auto plan = orSay(authoring::planReimport(*document, *art));
    if (!plan) return 1;
    for (const auto& w : plan->warnings) printDiagnostic("warning: ", w);
    if (auto* json = jsonResult()) {
      (*json)["into"] = *into;
      (*json)["reimport"] = {{"summary", plan->summary()},         {"partsAdded", plan->partsAdded},
                             {"viewsUpdated", plan->viewsUpdated}, {"viewsUnchanged", plan->viewsUnchanged},
                             {"viewsKept", plan->viewsKept},       {"lambdaUpdated", plan->lambdaUpdated}};
    }
    say("re-import into %s: %s\n", into->c_str(), plan->summary().c_str());
    if (parsed.flag("--dry-run")) return 0;
    if (!orSay(authoring::applyReimport(*document, std::move(*plan)))) return 1;
    if (!orSay(document->save())) return 1;
    say("saved %s\n", into->c_str());
    return 0;
  }
  if (parsed.flag("--dry-run")) return 0;
  const std::filesystem::path target = *parsed.option("-o");
  std::error_code ec;
  if (std::filesystem::exists(target, ec)) {
    std::fprintf(stderr, "%s: already exists; to update its art keeping masks and settings use --into\n",
                 target.c_str());
    return 1;
  }
  auto imported = orSay(authoring::importArt(source, target, options));
  if (!imported) return 1;
  // The art's warnings were printed above; the project's own (automatic λ) follow.
  for (const auto& w : imported->warnings)
    if (std::find(art->warnings.begin(), art->warnings.end(), w) == art->warnings.end())
      printDiagnostic("warning: ", w);
  if (auto* json = jsonResult()) (*json)["project"] = target.string();
  say("imported %zu parts into %s\n", imported->project.parts.size(), target.c_str());
  return 0;
}

}  // namespace

Command importCommand() {
  return {"import",
          "import SOURCE (-o NEW.json | --into PROJECT.json) [--names PATTERN] [--grid COLUMNS] [--fps N] [--dry-run]\n"
          "       [--json]",
          "Imports a character's art (formats and naming: docs/import.md). SOURCE is one of:\n"
          "  DIR/<part>/<view>.png      full-canvas layers, optional <view>.joint-<neighbour>.png masks\n"
          "  SHEET.png or DIR/*.png     grid sprite sheets, one per part (rows = the 8 views, columns =\n"
          "                             frames; --grid COLUMNS, default square cells)\n"
          "  ATLAS.json                 TexturePacker / Aseprite atlas (frames array or object, trimmed\n"
          "                             and rotated frames); frame names say part and view\n"
          "  FILE.ora                   OpenRaster (Krita, GIMP, MyPaint): layer paths say part and view\n"
          "  FILE.psd                   Photoshop document (8/16-bit RGB): group/layer paths say part and view\n"
          "--names PATTERN maps names with {part} {view} {frame} {clip} {*} (default: tries \"{part}/{view}\",\n"
          "\"{part}/{view}/{clip}/{frame}\" and the usual separators); frames become drawing frames, and\n"
          "each {clip} a looping clip stepping through its frames at --fps (default 12); frames without\n"
          "a clip name make one looping clip named after SOURCE.\n"
          "-o writes a new project (drawings trimmed into drawings/<part>/ beside it; missing views\n"
          "marked absent; automatic lambda and draw order from the drawings). --into updates an\n"
          "existing project's art and keeps its masks, pins, settings and the lambda and draw orders set\n"
          "by hand (masks and pins move with a drawing's trim; automatic lambda follows the new art).\n"
          "--dry-run prints what would be imported and writes nothing. Never overwrites an input.\n"
          "--json prints the result as one JSON object (what was read, the project written or the\n"
          "re-import's counts, every warning and error).",
          runImport, true};
}

}  // namespace standee::cli
