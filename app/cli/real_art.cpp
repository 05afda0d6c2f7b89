// standee-cli real-art.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.h"
#include "standee/authoring/reports/real_art_report.h"

namespace standee::cli {
namespace {

int runRealArt(const Args& args) {
  Parsed parsed;
  const char* usage = "usage: standee-cli real-art PROJECT.json... [--truth STEM=DIR]... -o PAGE.md\n";
  if (!parseArgs(args, {"-o", "--truth"}, parsed) || parsed.positional.empty() || !parsed.option("-o")) {
    std::fputs(usage, stderr);
    return 2;
  }
  std::vector<authoring::RealArtCharacter> characters;
  std::vector<std::filesystem::path> inputs;
  for (const std::string& project : parsed.positional) {
    characters.push_back({project, {}});
    inputs.emplace_back(project);
  }
  for (const auto& option : parsed.options) {
    const std::string& key = option.first;
    const std::string& value = option.second;
    if (key != "--truth") continue;
    const auto equals = value.find('=');
    auto named = characters.end();
    if (equals != std::string::npos) {
      named = std::find_if(characters.begin(), characters.end(),
                           [&](const auto& c) { return c.project.stem().string() == value.substr(0, equals); });
    }
    if (named == characters.end()) {
      std::fprintf(stderr,
                   "standee-cli real-art: --truth %s: needs STEM=DIR, STEM a project's file name without .json\n",
                   value.c_str());
      return 2;
    }
    named->truth = value.substr(equals + 1);
  }
  if (isInput(*parsed.option("-o"), inputs)) return 1;
  const authoring::RealArtParams params;
  auto report = orSay(authoring::measureRealArt(characters, params));
  if (!report) return 1;
  if (!orSay(authoring::writeRealArtPage(*report, *parsed.option("-o"), params))) return 1;
  for (const auto& c : report->characters) {
    double worst = -1;
    for (double g : c.ghosting[0]) worst = std::max(worst, g);
    std::printf("%-16s %d of %d transitions morph; mid-turn ghosting as built max %.3f", c.name.c_str(), c.morphs,
                c.presentTransitions, worst);
    const auto whole = std::find(c.truthRows.begin(), c.truthRows.end(), "whole");
    if (whole != c.truthRows.end()) {
      const auto row = static_cast<std::size_t>(whole - c.truthRows.begin());
      for (std::size_t m = 0; m < c.iou.size(); ++m) {
        double sum = 0;
        int n = 0;
        for (double v : c.iou[m][row]) {
          if (v >= 0) sum += v, ++n;
        }
        std::printf("; whole IoU %s %.3f", authoring::kRealArtMethods[m].c_str(), n ? sum / n : 0.0);
      }
    }
    std::printf("\n");
  }
  std::printf("%s written (%.1f s)\n", parsed.option("-o")->c_str(), report->milliseconds / 1000.0);
  return 0;
}

}  // namespace

Command realArtCommand() {
  return {"real-art", "real-art PROJECT.json... [--truth STEM=DIR]... -o PAGE.md",
          "Writes the real-art page (docs/real_art.md; scripts/real_art_measure.sh --page runs it on the\n"
          "converted freedroidrpg characters) and its pictures beside it: per built character a turn\n"
          "strip every 5 degrees across two transition zones (as built, cross-fade, snap, all with\n"
          "parallax) and the mid-turn ghosting of real-art.md section 7 at the 8 zone centres. --truth\n"
          "STEM=DIR gives the project STEM.json held-out in-between drawings, DIR/<part>/<deg>.png and\n"
          "DIR/whole/<deg>.png at the zone centres (22.5, 67.5, ...), compared by silhouette IoU.",
          runRealArt};
}

}  // namespace standee::cli
