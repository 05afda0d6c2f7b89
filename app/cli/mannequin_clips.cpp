// standee-cli mannequin-clips.
#include <cstdio>
#include <filesystem>

#include "cli.h"
#include "standee/authoring/sample/mannequin.h"

namespace standee::cli {
namespace {

// The animated test character from an existing mannequin project (what `mannequin --clips` adds).
int runMannequinClips(const Args& args) {
  Parsed parsed;
  if (!parseArgs(args, {}, parsed) || parsed.positional.size() != 1) {
    std::fprintf(stderr, "usage: standee-cli mannequin-clips MANNEQUIN.json\n");
    return 2;
  }
  const std::filesystem::path project = parsed.positional[0];
  if (!orSay(authoring::addMannequinClips(project))) return 1;
  std::printf("%s: added the blink frames and the clips idle and walk\n", project.c_str());
  return 0;
}

}  // namespace

Command mannequinClipsCommand() {
  return {"mannequin-clips", "mannequin-clips MANNEQUIN.json",
          "Turns a mannequin project into the animated test character (docs/animation.md): a closed-eye\n"
          "drawing for both eyes in every view that draws them (masks propagated from the open eye and\n"
          "marked proposed) and the clips idle (3 s: breathing, bob, blink by drawing swap) and walk\n"
          "(1 s: legs and arms swinging, body bob) in all eight views. Rewrites the project file.",
          runMannequinClips};
}

}  // namespace standee::cli
