// standee-cli mannequin.
#include <cstdio>
#include <filesystem>

#include "cli.h"
#include "standee/authoring/sample/mannequin.h"

namespace standee::cli {
namespace {

int runMannequin(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {"-o", "--truth-elevation", "--pose", "--ring"}, parsed, {"--clips"}) ||
      !parsed.positional.empty() || !parsed.option("-o")) {
    std::fprintf(stderr,
                 "usage: standee-cli mannequin -o DIR [--clips] [--truth-elevation DEG] [--pose walking|reaching] "
                 "[--ring DEG]\n");
    return 2;
  }
  authoring::MannequinParams params;
  if (!poseOption(parsed, params.pose)) return 2;
  double elevation = 0;
  if (!numberOption(parsed, "--truth-elevation", -89, 89, elevation)) return 2;
  if (!numberOption(parsed, "--ring", 0, 80, params.ringElevationDeg)) return 2;
  const std::filesystem::path folder = *parsed.option("-o");
  if (!createOutputFolder(folder)) return 1;
  if (!orSay(authoring::writeMannequinProject(folder, params))) return 1;
  if (elevation != 0 && !orSay(authoring::writeMannequinTruth(folder, elevation, params))) return 1;
  if (parsed.flag("--clips")) {
    if (!orSay(authoring::addMannequinClips(folder / "mannequin.json"))) return 1;
  }
  std::printf("wrote %s\n", (folder / "mannequin.json").c_str());
  return 0;
}

}  // namespace

Command mannequinCommand() {
  return {"mannequin", "mannequin -o DIR [--clips] [--truth-elevation DEG] [--pose walking|reaching] [--ring DEG]",
          "Writes the procedural sample character: DIR/mannequin.json, its drawings and joint masks,\n"
          "and DIR/truth/ (true 3D renders every 22.5 degrees and true part depths). Deterministic:\n"
          "the same build writes byte-identical files. --clips: the animated test character (as\n"
          "mannequin-clips). --truth-elevation DEG: also the true renders from that elevation\n"
          "(truth/elevation_+EEE_azimuth_AAAA.png, tenths of a degree), which compare pixel by pixel\n"
          "with `render --ortho --elevation DEG`. --pose reaching: a second figure (an arm stretched\n"
          "toward the viewer, a knee raised) for the reports; the sample walks. --ring DEG: every part\n"
          "also drawn in every view from DEG above (the elevation ring, <view>@ring.png); the sample has\n"
          "none.",
          runMannequin};
}

}  // namespace standee::cli
