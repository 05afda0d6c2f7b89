// One part's transition drawn as a strip of frames t = 0 .. 1 on the CPU rasterizer (what
// `standee-cli transition-strip` writes): for looking at a morph, with its triangles if asked.
#pragma once

#include <filesystem>
#include <string>

#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project.h"
#include "standee/runtime/transition.h"

namespace standee::authoring {

struct TransitionStripParams {
  int frames = 9;     ///< >= 2: t = 0, 1/(frames-1), .., 1.
  int scale = 2;      ///< Pixels per canvas pixel.
  bool wire = false;  ///< Overlay the triangles: morph dark, disappearing margins orange, appearing violet.
};

struct TransitionStrip {
  Image image;
  View from = View::Front, to = View::Front;
  TransitionKind kind = TransitionKind::Morph;
  std::string reason;  ///< Why a cross-fade, else empty.
};

/// Builds `project` (saved at `projectFile`, reusing its build folder) and draws the transition of
/// `part` from `from` to the next view. Errors name the project and what is missing (a build
/// error, a part absent in both views).
Expected<TransitionStrip> drawTransitionStrip(const Project& project, const std::filesystem::path& projectFile,
                                              int part, View from, const TransitionStripParams& params);

}  // namespace standee::authoring
