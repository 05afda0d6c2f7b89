// standee-viewer's program: characters standing in a 3D scene (app/README.md § standee-viewer).
// Each frame: the head pose (orbit, walk, automatic orbit or a recorded path), every character
// evaluated once for the head, then the scene drawn into each eye of the view target (one for
// mono, two side by side for the headset view), characters back to front over the props.
// Links the runtime and the renderer only (no authoring code, no CGAL).
#pragma once

#include <string>

#include "standee/render/run_options.h"
#include "standee/render/viewer_navigation.h"

namespace standee::render {

struct ViewerOptions {
  RunOptions run;
  std::string input;  ///< A scene file, a built project or a package.
  NavigationMode mode = NavigationMode::Orbit;
  int focus = 0;
  double azimuthDeg = 20, elevationDeg = 8, distance = -1;  ///< distance <= 0: the default.
  double orbitSpeed = 20;
  double fovDeg = -1;  ///< <= 0: 40 mono, 90 per eye in stereo.
  bool stereo = false;
  double ipdMm = 63;
  std::string path, recordPath;
  int crowd = 0;
  std::string clip;     ///< Overrides every character's clip.
  bool overlay = true;  ///< The frame-time overlay at start.
  double uiScale = 0;   ///< Size of the overlay's text; <= 0: the monitor's content scale.
  int benchFrames = 0;
};

/// Opens the window and runs until it closes (or the frames asked for are done); the exit code.
/// Problems are reported on stderr as "standee-viewer: FILE: where: what".
int runViewer(const ViewerOptions& options);

}  // namespace standee::render
