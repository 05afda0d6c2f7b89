// Coverage matrix: parts x eight views, showing at a glance what is drawn, what is absent and
// which joint masks are still unpainted. Clicking a cell selects that part and view.
#include <imgui.h>

#include "../editor_state.h"
#include "../shortcuts.h"
#include "layout.h"

namespace standee::ui {
namespace {

constexpr const char* kShortViewNames[kViewCount] = {"F", "FR", "R", "RR", "B", "RL", "L", "FL"};

}  // namespace

void drawCoveragePanel(PanelContext& context) {
  placeInSlot(Slot::Coverage);
  ImGui::Begin("Character", nullptr, kPanelFlags);
  if (!context.document) {
    ImGui::TextWrapped("No project open. File > Open... (%s)", shortcutLabel(ShortcutId::kOpen).c_str());
    ImGui::End();
    return;
  }
  const authoring::EditDocument& document = *context.document;
  const Project& project = document.project();
  ImGui::Text("%s", project.name.c_str());
  ImGui::SameLine();
  ImGui::TextDisabled("canvas %dx%d, %zu parts", project.canvasWidth, project.canvasHeight, project.parts.size());
  ImGui::TextDisabled(
      "green: drawn, both joints painted   amber: a joint unpainted or only proposed   grey: absent   red: file "
      "problem   red dot: no certified morph toward the next view");

  const float cell = 26;
  const ImGuiTableFlags flags =
      ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
  if (ImGui::BeginTable("coverage", kViewCount + 1, flags)) {
    ImGui::TableSetupScrollFreeze(1, 1);
    ImGui::TableSetupColumn("part", ImGuiTableColumnFlags_WidthStretch, 90);
    for (View view : kAllViews)
      ImGui::TableSetupColumn(kShortViewNames[viewIndex(view)], ImGuiTableColumnFlags_WidthFixed, cell);
    ImGui::TableHeadersRow();
    for (std::size_t index = 0; index < project.parts.size(); ++index) {
      const Part& part = project.parts[index];
      ImGui::TableNextRow(ImGuiTableRowFlags_None, cell + 4);
      ImGui::TableSetColumnIndex(0);
      const bool rowSelected = context.state->selectedPart == static_cast<int>(index);
      if (ImGui::Selectable(part.name.c_str(), rowSelected, ImGuiSelectableFlags_None, ImVec2(0, cell))) {
        context.state->selectedPart = static_cast<int>(index);
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Select %s (Up/Down)", part.name.c_str());
      for (View view : kAllViews) {
        ImGui::TableSetColumnIndex(viewIndex(view) + 1);
        const PartView& pv = part.view(view);
        const authoring::DrawingImages& files = document.images(index, view);
        const std::size_t texture = static_cast<std::size_t>(drawingTextureIndex(static_cast<int>(index), view));
        ImVec4 colour;
        if (pv.absent) {
          colour = ImVec4(0.30f, 0.30f, 0.32f, 1);
        } else if (!files.error.empty() || !files.drawing) {
          colour = ImVec4(0.75f, 0.20f, 0.18f, 1);
        } else if (!files.jointMasks[0] || !files.jointMasks[1] || pv.jointMaskProposed[0] || pv.jointMaskProposed[1]) {
          colour = ImVec4(0.80f, 0.58f, 0.15f, 1);
        } else {
          colour = ImVec4(0.22f, 0.55f, 0.30f, 1);
        }
        const bool selected = rowSelected && context.state->selectedView == view;
        ImGui::PushID(static_cast<int>(texture));
        const ImVec2 start = ImGui::GetCursorScreenPos();
        ImGui::PushStyleColor(ImGuiCol_Button, colour);
        ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4(colour.x + 0.1f, colour.y + 0.1f, colour.z + 0.1f, 1));
        bool clicked = false;
        const auto& tex = context.textures->drawings[texture];
        if (tex.id() != 0) {
          // Thumbnail fitted into the cell, aspect kept.
          const float aspect = static_cast<float>(tex.width()) / static_cast<float>(tex.height());
          const ImVec2 thumb =
              aspect > 1 ? ImVec2(cell - 6, (cell - 6) / aspect) : ImVec2((cell - 6) * aspect, cell - 6);
          ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2((cell - thumb.x) / 2, (cell - thumb.y) / 2));
          clicked = ImGui::ImageButton(textureId(tex.id()), thumb, ImVec2(0, 0), ImVec2(1, 1), -1, colour);
          ImGui::PopStyleVar();
        } else {
          clicked = ImGui::Button(pv.absent ? "-" : "!", ImVec2(cell, cell));
        }
        ImGui::PopStyleColor(2);
        // Uncertified transition toward the next view (the build fell back to a cross-fade).
        if (const CharacterAsset* built = context.build ? context.build->character() : nullptr;
            built && index < built->project.parts.size() &&
            built->transition(static_cast<int>(index), view).kind == TransitionKind::CrossFade) {
          ImGui::GetWindowDrawList()->AddCircleFilled(ImVec2(start.x + cell - 4, start.y + 4), 3.5f,
                                                      IM_COL32(240, 60, 50, 255));
        }
        if (selected) {
          ImGui::GetWindowDrawList()->AddRect(start, ImVec2(start.x + cell, start.y + cell),
                                              IM_COL32(255, 255, 255, 255), 0, 0, 2);
        }
        if (ImGui::IsItemHovered()) {
          ImGui::BeginTooltip();
          ImGui::Text("%s / %s", part.name.c_str(), std::string(viewName(view)).c_str());
          if (pv.absent) {
            ImGui::TextUnformatted("absent in this view");
          } else {
            ImGui::Text("lambda %.2f, draw order %d", pv.lambda, pv.drawOrder);
            for (int slot = 0; slot < 2; ++slot) {
              const View toward = slot == 0 ? previousView(view) : nextView(view);
              const auto s = static_cast<std::size_t>(slot);
              ImGui::Text("joint toward %s: %s", std::string(viewName(toward)).c_str(),
                          !files.jointMasks[s]      ? "not painted"
                          : pv.jointMaskProposed[s] ? "automatic proposal, not accepted yet"
                                                    : "painted");
            }
            if (!files.error.empty()) ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", files.error.c_str());
          }
          ImGui::EndTooltip();
        }
        if (clicked) {
          context.state->selectedPart = static_cast<int>(index);
          context.state->selectedView = view;
        }
        ImGui::PopID();
      }
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace standee::ui
