// 3D preview: the character standing on a ground grid, seen from the orbit camera. Renders into
// an offscreen target shown as an image. Drag to orbit, wheel to zoom.
#include <imgui.h>

#include <algorithm>

#include "../editor_state.h"
#include "layout.h"
#include "standee/render/gl.h"

namespace standee::ui {

void drawPreviewPanel(PanelContext& context) {
  placeInSlot(Slot::Preview);
  ImGui::Begin("Preview", nullptr, kPanelFlags);
  EditorState& state = *context.state;
  const double azimuth = state.orbit.azimuthDeg - 360.0 * std::floor(state.orbit.azimuthDeg / 360.0);
  const View shown = nearestView(azimuth);
  ImGui::Text("azimuth %.1f deg, view %s", azimuth, std::string(viewName(shown)).c_str());
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const int width = std::max(16, static_cast<int>(avail.x));
  const int height = std::max(16, static_cast<int>(avail.y));
  if (context.previewTarget->resize(width, height)) {
    context.previewTarget->bind();
    context.renderer->clear(width, height, glm::vec3(0.55f, 0.68f, 0.82f));
    const glm::mat4 viewProjection =
        state.orbit.projection(static_cast<float>(width) / static_cast<float>(height)) * state.orbit.view();
    context.renderer->drawGround(viewProjection);
    if (context.document) {
      buildSnapDrawList(context.document->project, context.textures->drawingSizes, azimuth, *context.drawList);
      render::CharacterPlacement placement;
      placement.billboardAzimuthDeg = azimuth;
      context.renderer->drawCharacter(*context.drawList, context.textures->drawings, placement, viewProjection);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    // GL textures are bottom-up: flip v.
    ImGui::Image(textureId(context.previewTarget->colourTexture()),
                 ImVec2(static_cast<float>(width), static_cast<float>(height)), ImVec2(0, 1), ImVec2(1, 0));
    if (ImGui::IsItemHovered()) {
      const ImGuiIO& io = ImGui::GetIO();
      if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
        state.orbit.azimuthDeg -= io.MouseDelta.x * 0.4;
        state.orbit.elevationDeg = std::clamp(state.orbit.elevationDeg + io.MouseDelta.y * 0.3, -60.0, 80.0);
      }
      if (io.MouseWheel != 0)
        state.orbit.distance = std::clamp(state.orbit.distance * (1.0 - io.MouseWheel * 0.1), 0.8, 30.0);
    }
  }
  ImGui::End();
}

}  // namespace standee::ui
