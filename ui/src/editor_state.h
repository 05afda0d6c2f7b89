// What the panels share: the open document (changed only through its commands), the editor
// state that is not undoable and never saved into the project (style.md: three kinds of
// state), the GPU copies of the document's images, and the editor's actions.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "build_job.h"
#include "standee/authoring/build/auto_lambda.h"
#include "standee/authoring/document/edit_document.h"
#include "standee/render/scene_renderer.h"
#include "standee/runtime/frame.h"

namespace standee::ui {

enum class Tool { Brush, Eraser, Fill, Pin };

struct CanvasGestures;    // panels/canvas_panel.cpp
struct TimelineGestures;  // panels/timeline.cpp

/// Per-document editor state: selection, camera, overlays, tool settings.
struct EditorState {
  int selectedPart = 0;
  View selectedView = View::Front;
  render::OrbitCamera orbit;
  bool playOrbit = false;
  double orbitDegreesPerSecond = 30;
  bool showJointToward[2] = {true, true};  // joint-mask overlays (red) in the canvas
  bool showMargins = false;                // the rest of the drawing (blue)
  bool showOnionSkin = false;              // the neighbouring view, faint
  bool showWireframe = false;              // the built meshes
  float canvasZoom = 0;                    // 0 = fit
  float canvasPan[2] = {0, 0};
  Tool tool = Tool::Brush;
  int paintSlot = 1;  // which joint mask the brush paints: 0 toward k-1, 1 toward k+1
  float brushRadius = 8;
  float brushHardness = 0.8f;
  bool parallax = true;  // preview toggles
  bool snapPreview = false;
  authoring::MorphMethod previewMethod = authoring::MorphMethod::Bdh;
  bool previewMargins = true;
  bool previewHeat = false;
  // Timeline: the clip shown (index into the project's clips, which the built character's follow;
  // -1: rest pose), its playback time, and the selected key (of the selected part's track in the
  // selected view).
  int clip = -1;
  double clipTime = 0;
  bool playClip = false;
  std::optional<Channel> keyChannel;
  double keyTime = 0;
  // The drawing of the selected part the canvas shows (0: the view's own; k >= 1: frame k); the
  // timeline sets it to the clip's drawing at the clip time.
  int selectedDrawing = 0;
  bool showFrameOnion = false;  // the previous and next drawings, tinted, behind the one shown
  // What a panel keeps between frames while a gesture lasts (the stroke or pin being dragged, the
  // key being dragged, a name being typed), defined in the panel's file and made on its first
  // frame; per document, so a gesture never outlives the document it was made in.
  std::shared_ptr<CanvasGestures> canvasGestures;
  std::shared_ptr<TimelineGestures> timelineGestures;
};

/// A panel's gesture state held in `slot` of the EditorState, made on first use (instantiated in
/// the panel's file, where T is complete).
template <class T>
T& gestureState(std::shared_ptr<T>& slot) {
  if (!slot) slot = std::make_shared<T>();
  return *slot;
}

/// GPU copies of a document's images, indexed part * 8 + view; masks re-uploaded when their
/// revision changes.
struct DocumentTextures {
  std::vector<render::Texture> drawings;
  std::vector<std::array<render::Texture, 2>> masks;
  std::vector<std::array<std::uint64_t, 2>> maskRevisions;
  std::vector<std::array<int, 2>> drawingSizes;
  std::vector<std::uint64_t> drawingRevisions;
  const authoring::EditDocument* uploadedFor = nullptr;
  std::size_t documentSlots = 0;              // parts * 8 of the document; frame drawings follow
  const CharacterAsset* framesFor = nullptr;  // the build whose frame drawings are uploaded
  /// The document's frames (drawing k >= 1) for the canvas, with their masks: part * 8 + view, then
  /// k - 1. (The preview draws frames from the build, above: the build's expanded parts.)
  struct Frame {
    render::Texture drawing;
    std::array<render::Texture, 2> masks;
    std::uint64_t drawingRevision = ~std::uint64_t{0};
    std::array<std::uint64_t, 2> maskRevisions{~std::uint64_t{0}, ~std::uint64_t{0}};
  };
  std::vector<std::vector<Frame>> frames;
  /// The texture of drawing `k` of a part in a view, and of its mask in `slot` (0 when none).
  [[nodiscard]] unsigned drawingTexture(std::size_t part, View view, int k) const;
  [[nodiscard]] unsigned maskTexture(std::size_t part, View view, int k, int slot) const;

  /// Uploads what is new or changed since the last call (everything for another document).
  /// Returns whether an image (a mask, or a drawing replaced by a re-import) changed.
  bool sync(const authoring::EditDocument& document);
  /// The drawing frames (drawing index >= 1, the build's expanded parts after the document's
  /// parts) from the built character, which decoded them: the preview plays clips with them.
  void syncFrames(const CharacterAsset* built);
  void clear() { *this = {}; }
};

/// One problem shown in the problems panel; clicking it selects its part and view.
struct Problem {
  std::string source;  // "load", "build", "lambda"...
  std::string message;
  int part = -1;
  std::optional<View> view;
  int drawing = 0;  // the drawing of the part it concerns (k >= 1: a drawing frame)
};

/// Verbs of the editor that panels may call (menus, buttons); implemented by the editor.
struct EditorActions {
  std::function<void()> save, saveAs, open, newProject, undo, redo, rebuild, exportPackage;
};

/// Shared by the panels for one frame.
struct PanelContext {
  authoring::EditDocument* document = nullptr;  // null when nothing is open
  const DocumentTextures* textures = nullptr;
  EditorState* state = nullptr;
  render::SceneRenderer* renderer = nullptr;
  render::RenderTarget* previewTarget = nullptr;
  std::vector<DrawItem>* drawList = nullptr;
  BuildJob* build = nullptr;  // the character build and the built character for the preview
  const authoring::AutoLambda* autoLambda = nullptr;
  std::vector<Problem>* problems = nullptr;
  EditorActions* actions = nullptr;
};

void drawCoveragePanel(PanelContext& context);
void drawCanvasPanel(PanelContext& context);
void drawPreviewPanel(PanelContext& context);
void drawOrbitBar(PanelContext& context);
/// The clip timeline (in the orbit bar's window, below it): clips, play, scrub and the keys of the
/// selected part's track; returns the height it used.
float drawTimeline(PanelContext& context, float x, float y, float width);
/// The inspector's clip section: the clip's settings, the track of the selected part in the
/// selected view, and its channel values at the clip time with their keys.
void drawClipInspector(PanelContext& context);
void drawInspectorPanel(PanelContext& context);
void drawProblemsPanel(PanelContext& context);

}  // namespace standee::ui
