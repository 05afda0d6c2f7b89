// Per-document editor state: selection, camera, overlay toggles. Not undoable, never saved into
// the project (style.md: three kinds of state).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "build_job.h"
#include "document.h"
#include "standee/render/scene_renderer.h"
#include "standee/runtime/frame.h"

namespace standee::ui {

struct EditorState {
  int selectedPart = 0;
  View selectedView = View::Front;
  render::OrbitCamera orbit;
  bool playOrbit = false;
  double orbitDegreesPerSecond = 30;
  bool showJointToward[2] = {false, false};  // joint-mask overlays in the canvas
  float canvasZoom = 0;                      // 0 = fit
};

/// GPU copies of a document's images, indexed like Document::files.
struct DocumentTextures {
  std::vector<render::Texture> drawings;
  std::vector<render::Texture> masksPrevious;
  std::vector<render::Texture> masksNext;
  std::vector<std::array<int, 2>> drawingSizes;
};

/// Shared by the panels for one frame.
struct PanelContext {
  const Document* document = nullptr;  // null when nothing is open
  const DocumentTextures* textures = nullptr;
  EditorState* state = nullptr;
  render::SceneRenderer* renderer = nullptr;
  render::RenderTarget* previewTarget = nullptr;
  std::vector<DrawItem>* drawList = nullptr;
  BuildJob* build = nullptr;  // the character build and the built character for the preview
};

void drawCoveragePanel(PanelContext& context);
void drawCanvasPanel(PanelContext& context);
void drawPreviewPanel(PanelContext& context);
void drawOrbitBar(PanelContext& context);

}  // namespace standee::ui
