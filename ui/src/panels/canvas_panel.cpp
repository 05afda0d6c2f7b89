// Drawing canvas: the selected part in the selected view on a checkerboard, with its joint
// masks as red overlays (as in the paper's figures). Painting comes with the editor issue.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "../editor_state.h"
#include "layout.h"

namespace standee::ui {

void drawCanvasPanel(PanelContext& context) {
  placeInSlot(Slot::Canvas);
  ImGui::Begin("Canvas", nullptr, kPanelFlags);
  if (!context.document || context.document->project.parts.empty()) {
    ImGui::TextDisabled("Nothing to show.");
    ImGui::End();
    return;
  }
  EditorState& state = *context.state;
  const Project& project = context.document->project;
  const auto partIndex =
      static_cast<std::size_t>(std::clamp(state.selectedPart, 0, static_cast<int>(project.parts.size()) - 1));
  const Part& part = project.parts[partIndex];
  const View view = state.selectedView;
  ImGui::Text("%s / %s", part.name.c_str(), std::string(viewName(view)).c_str());
  for (int slot = 0; slot < 2; ++slot) {
    const View toward = slot == 0 ? previousView(view) : nextView(view);
    ImGui::SameLine(0, 16);
    const std::string label = "joint toward " + std::string(viewName(toward));
    ImGui::Checkbox(label.c_str(), &state.showJointToward[slot]);
  }
  const std::size_t texture = static_cast<std::size_t>(drawingTextureIndex(static_cast<int>(partIndex), view));
  const auto& drawing = context.textures->drawings[texture];
  if (part.view(view).absent) {
    ImGui::TextDisabled("This part is absent in this view (hidden behind the body).");
    ImGui::End();
    return;
  }
  if (drawing.id() == 0) {
    ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", context.document->at(partIndex, view).error.c_str());
    ImGui::End();
    return;
  }
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float fit =
      std::min(avail.x / static_cast<float>(drawing.width()), avail.y / static_cast<float>(drawing.height()));
  const float zoom = state.canvasZoom > 0 ? state.canvasZoom : std::max(0.1f, std::floor(fit * 4) / 4);
  const ImVec2 size(static_cast<float>(drawing.width()) * zoom, static_cast<float>(drawing.height()) * zoom);
  const ImVec2 cursor = ImGui::GetCursorScreenPos();
  const ImVec2 origin(cursor.x + std::max(0.0f, (avail.x - size.x) / 2),
                      cursor.y + std::max(0.0f, (avail.y - size.y) / 2));
  ImDrawList* draw = ImGui::GetWindowDrawList();
  // Checkerboard shows transparency.
  const float check = 12;
  for (float y = 0; y < size.y; y += check) {
    for (float x = 0; x < size.x; x += check) {
      const bool dark = (static_cast<int>(x / check) + static_cast<int>(y / check)) % 2 == 0;
      draw->AddRectFilled(ImVec2(origin.x + x, origin.y + y),
                          ImVec2(origin.x + std::min(x + check, size.x), origin.y + std::min(y + check, size.y)),
                          dark ? IM_COL32(90, 90, 96, 255) : IM_COL32(120, 120, 128, 255));
    }
  }
  const ImVec2 end(origin.x + size.x, origin.y + size.y);
  draw->AddImage(textureId(drawing.id()), origin, end);
  const render::Texture* masks[2] = {&context.textures->masksPrevious[texture], &context.textures->masksNext[texture]};
  for (int slot = 0; slot < 2; ++slot) {
    if (state.showJointToward[slot] && masks[slot]->id() != 0) {
      draw->AddImage(textureId(masks[slot]->id()), origin, end, ImVec2(0, 0), ImVec2(1, 1),
                     IM_COL32(255, 255, 255, 110));
    }
  }
  draw->AddRect(origin, end, IM_COL32(200, 200, 200, 120));
  ImGui::Dummy(avail);
  if (ImGui::IsItemHovered()) {
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    ImGui::SetTooltip("pixel %d, %d  (zoom %.2fx)", static_cast<int>((mouse.x - origin.x) / zoom),
                      static_cast<int>((mouse.y - origin.y) / zoom), static_cast<double>(zoom));
  }
  ImGui::End();
}

}  // namespace standee::ui
