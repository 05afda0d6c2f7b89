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
#include "standee/authoring/auto_lambda.h"
#include "standee/authoring/edit_document.h"
#include "standee/render/scene_renderer.h"
#include "standee/runtime/frame.h"

namespace standee::ui {

enum class Tool { Brush, Eraser, Fill, Pin };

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
  MorphMethod previewMethod = MorphMethod::Bdh;
  bool previewMargins = true;
  bool previewHeat = false;
  // Timeline: the clip playing in the preview (index into the built project's clips; -1: rest
  // pose) and its playback time.
  int clip = -1;
  double clipTime = 0;
  bool playClip = false;
};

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
void drawInspectorPanel(PanelContext& context);
void drawProblemsPanel(PanelContext& context);

}  // namespace standee::ui
