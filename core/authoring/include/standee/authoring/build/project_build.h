// Building a whole character (what `standee-cli build` and the editor run): every part's eight
// transitions, on two threads, with progress and cancellation, cached by content hash in the
// build folder beside the project (`<project stem>.build/`), so that repainting one drawing or
// mask rebuilds only the transitions that use that drawing.
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "standee/authoring/build/transition_build.h"
#include "standee/authoring/mesh/alpha_mesh.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

struct ProjectBuildParams {
  /// The build keeps the centred outline for now: on the mannequin, outward outlines (spill
  /// 0.95 px) turn 36 of its 126 certified morphs into cross-fades (keyframe fits fold on 1-3
  /// triangles along the stepped outlines) and leave a 5.3 px seam gap on one transition. Switch
  /// to OutlineMode::Outward once transitions morph as well on them (issue 17 items 4 and 6).
  AlphaMeshParams mesh{.contour = {.mode = OutlineMode::Centred}};
  TransitionBuildParams transition;
  int threads = 2;         ///< Worker threads (the machines we target have two cores).
  bool useCache = true;    ///< Reuse cached transitions whose inputs are unchanged.
  bool writeCache = true;  ///< Write the build folder (off: build in memory only).
};

struct BuiltTransition {
  int part = 0;
  View from = View::Front;
  View to = View::FrontRight;
  /// -1: a turn, part's view `from` to its view `to` = nextView(from). Else a vertical transition
  /// (the elevation ring): part's view `from` to the same view (`to` = `from`) of this part, the
  /// ring part ("<part>@ring") of expandDrawingFrames().
  int targetPart = -1;
  std::string key;      ///< Content hash of everything the transition depends on.
  bool reused = false;  ///< Loaded from the build folder instead of rebuilt.
  TransitionData data;
  TransitionReport report;
};

/// A region or pin problem an artist should look at, with the drawing it concerns (a
/// transition's warning: its source drawing). The Warning names that drawing as "part/view".
struct BuildIssue : Warning {
  int part = -1;  ///< Index among expandDrawingFrames(project).project.parts; -1: no drawing.
  View view = View::Front;
};

struct ProjectBuild {
  std::vector<BuiltTransition> transitions;  ///< Expanded-part-major, from = front .. front_left.
  /// Per part with an elevation ring, its views front .. front_left toward the same views from above.
  std::vector<BuiltTransition> verticalTransitions;
  std::vector<Error> errors;  ///< Drawings or masks that could not be read or meshed.
  /// Every drawing's region problems (also of drawings whose transitions were all reused: they
  /// are cached beside the transitions), then every transition's warnings.
  std::vector<BuildIssue> issues;
  bool cancelled = false;
  int rebuilt = 0;
  int reused = 0;
  double milliseconds = 0;  ///< Wall time of the whole build.
};

/// `<folder>/<stem>.build` for `<folder>/<stem>.json`.
std::filesystem::path buildFolderFor(const std::filesystem::path& projectFile);

/// Builds every transition of the project, with those of its drawing frames (parts
/// project.parts.size() and up of expandDrawingFrames(project), named "<part>#<k>"). `progress(done, total)` is called
/// from the calling thread; returning false cancels (the result then holds what was finished, and nothing already in
/// the build folder is removed). A drawing that cannot be read or meshed is reported in `errors` and its transitions
/// fall back to cross-fades (or fades), so the rest still builds.
ProjectBuild buildProject(const Project& project, const std::filesystem::path& projectFile,
                          const ProjectBuildParams& params, const std::function<bool(int, int)>& progress = {});

/// The transitions between two present drawings that did not become morphs (cross-fades), one
/// issue each on its source drawing: "part/from: transition to TO: no certified morph, a
/// cross-fade: REASON". What `build --strict` refuses and the editor's problems panel lists.
std::vector<BuildIssue> buildFallbacks(const ProjectBuild& build);

/// The `build --report` entry of one transition, and back (for cached transitions).
nlohmann::ordered_json transitionReportJson(const TransitionReport& report);
TransitionReport transitionReportFromJson(const nlohmann::ordered_json& json);

}  // namespace standee::authoring
