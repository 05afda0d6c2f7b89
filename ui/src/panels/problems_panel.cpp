// Problems: everything that went wrong loading, building or autosaving, in one list. Clicking a
// problem that belongs to a part and view selects it; nothing is only printed to a terminal.
#include <imgui.h>

#include "../editor_state.h"
#include "layout.h"

namespace standee::ui {

void drawProblemsPanel(PanelContext& context) {
  placeInSlot(Slot::Problems);
  const std::size_t count = context.problems ? context.problems->size() : 0;
  const std::string title = "Problems (" + std::to_string(count) + ")###Problems";
  ImGui::Begin(title.c_str(), nullptr, kPanelFlags);
  if (count == 0) {
    ImGui::TextDisabled(context.document ? "No problems." : "No project open.");
    ImGui::End();
    return;
  }
  for (std::size_t i = 0; i < count; ++i) {
    const Problem& problem = (*context.problems)[i];
    ImGui::PushID(static_cast<int>(i));
    const ImVec4 colour =
        problem.message.rfind("warning", 0) == 0 ? ImVec4(1.0f, 0.8f, 0.4f, 1.0f) : ImVec4(1.0f, 0.5f, 0.4f, 1.0f);
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    const std::string line = "[" + problem.source + "] " + problem.message;
    const bool clicked = ImGui::Selectable(line.c_str(), false);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(problem.part >= 0 ? "%s\n\nClick to select its part and view" : "%s", problem.message.c_str());
    if (clicked && problem.part >= 0) {
      context.state->selectedPart = problem.part;
      if (problem.view) context.state->selectedView = *problem.view;
      context.state->selectedDrawing = problem.drawing;
    }
    ImGui::PopStyleColor();
    ImGui::PopID();
  }
  ImGui::End();
}

}  // namespace standee::ui
