// Authoring of animation (docs/animation.md): the drawing frames of a part in a view, the joint
// masks of those frames, and clips, tracks and keys. Every function edits the project data it is
// given (and writes the image files it names), so importers call them on a loaded project and the
// editor calls them inside editProject() (document_commands.h): the project snapshot then covers
// clips and frames in undo. Image files are named by their content, so an undone step still finds
// the files it named.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

/// One drawing to put in a part view: its pixels (cropped or full-canvas) and where its top-left
/// pixel is on the canvas.
struct FrameImage {
  Image image;
  Vec2 placement;
};

/// Replaces every drawing of part `part` in `view`: drawings[0] becomes drawing 0 (PartView::drawing),
/// the rest its frames 1, 2, ... Writes each as `<project folder>/frames/<part>/<view>/<hash>.png`
/// (a drawing whose pixels and placement are unchanged keeps its file and its joint masks; the masks
/// of changed drawings are dropped). The view stops being absent. Errors name the file or the part.
Status setPartViewDrawings(Project& project, const std::filesystem::path& projectFile, std::string_view part, View view,
                           const std::vector<FrameImage>& drawings);

/// Re-fits the joint masks painted on drawing 0 of `part` in `view` to its other drawings: a frame
/// pixel is in the mask when it is opaque and the drawing-0 pixel at the same canvas point is in
/// drawing 0's mask (an opaque frame pixel over a transparent drawing-0 pixel takes the mask of the
/// nearest opaque drawing-0 pixel within 8 px). The masks are written (content-named) and marked
/// proposed, for the artist to review. Masks already painted or accepted on a frame are left alone,
/// and so are slots with no mask on drawing 0. Returns how many masks were proposed.
Expected<int> propagateFrameMasks(Project& project, const std::filesystem::path& projectFile, std::string_view part,
                                  View view);

/// The mask of drawing 0 (`mask0`, drawn at `placement0`) carried over to a frame drawn at
/// `placement`, by the rule of propagateFrameMasks(); frame-sized.
Image refitFrameMask(const Image& drawing0, Vec2 placement0, const Image& mask0, const Image& frame, Vec2 placement);

/// The clip named `name`, added (empty, with this duration and mode) if there is none.
/// Errors: an invalid name, a non-positive duration, or too many clips.
Expected<Clip*> addClip(Project& project, std::string_view name, double duration, ClipMode mode = ClipMode::Loop);
/// Removes the clip; false if there was none.
bool removeClip(Project& project, std::string_view name);

/// The track of `part` in `view` in `clip`, created (at rest, pivot at `defaultPivot`) if the clip
/// has none. Errors when the project has no such part.
Expected<ViewTrack*> trackFor(Project& project, Clip& clip, std::string_view part, View view, Vec2 defaultPivot = {});

/// Sets a key (replacing one at the same time, within 1e-9 s), keeping the keys in time order.
/// Drawing keys step and are rounded to whole indices. Errors when the time is outside the clip
/// or the value outside the channel's range (docs/animation.md).
Status setKey(const Clip& clip, ViewTrack& track, Channel channel, Key key);
/// Removes the key at `time` (within 1e-9 s); false if there was none.
bool removeKey(ViewTrack& track, Channel channel, double time);

/// The key at `time` (within 1e-9 s), or null.
const Key* findKey(const ViewTrack& track, Channel channel, double time);
/// Moves the key at `from` to `to`, keeping its value and interpolation and the keys in time order.
/// Errors (the track unchanged) when there is no key at `from`, another key is at `to`, or `to` is
/// outside the clip.
Status moveKey(const Clip& clip, ViewTrack& track, Channel channel, double from, double to);

/// Makes `view`'s track of `part` the same as `source`'s, mirrored or not; a mirrored view's pivot is
/// `source`'s reflected about the character's anchor (x' = 2 anchor.x - x). `source` must have a
/// track of its own.
Status shareTrack(Project& project, Clip& clip, std::string_view part, View view, View source, bool mirrored);

/// Every problem of the project's clips and frames, exactly as loading the saved file would report
/// them (the editor shows these; a command can refuse a change that adds one).
std::vector<Error> animationProblems(const Project& project);

}  // namespace standee::authoring
