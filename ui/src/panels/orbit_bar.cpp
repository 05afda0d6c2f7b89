// Orbit bar: azimuth 0-360 with the sector boundaries and the transition zones drawn on it
// (the paper's fig. 5 unrolled), elevation, distance and play/loop; under it the clip timeline
// (timeline.cpp).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../editor_state.h"
#include "../shortcuts.h"
#include "layout.h"
#include "ui_scale.h"

namespace standee::ui {

void drawOrbitBar(PanelContext& context) {
  placeInSlot(Slot::OrbitBar);
  ImGui::Begin("Orbit", nullptr, kPanelFlags | ImGuiWindowFlags_NoTitleBar);
  EditorState& state = *context.state;
  ImGui::Checkbox("play", &state.playOrbit);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Orbit the preview camera around the character (%s)",
                      shortcutLabel(ShortcutId::kPlayOrbit).c_str());
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - px(420));
  float azimuth = static_cast<float>(state.orbit.azimuthDeg - 360.0 * std::floor(state.orbit.azimuthDeg / 360.0));
  if (ImGui::SliderFloat("##azimuth", &azimuth, 0.0f, 360.0f, "azimuth %.1f")) state.orbit.azimuthDeg = azimuth;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Camera azimuth around the character (drag in the preview too). Red lines: view sector\n"
        "boundaries; shaded: the transition zones (half-width delta) where neighbouring views morph.\n"
        "Ctrl+click to type a value.");
  const ImVec2 barMin = ImGui::GetItemRectMin(), barMax = ImGui::GetItemRectMax();
  // Sector boundaries (red) and transition zones (shaded), under the slider. With δ <= 22.5°
  // no zone crosses 360°.
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const double delta = context.document ? context.document->project().settings.thresholdHalfWidthDeg : 8.0;
  auto xAt = [&](double degrees) { return barMin.x + static_cast<float>(degrees / 360.0) * (barMax.x - barMin.x); };
  const float y0 = barMax.y + 2, y1 = barMax.y + 10;
  for (View view : kAllViews) {
    const ZoneBounds zone = zoneBounds(view, delta);
    draw->AddRectFilled(ImVec2(xAt(zone.first), y0), ImVec2(xAt(std::min(360.0, zone.last)), y1),
                        IM_COL32(230, 160, 60, 140));
    draw->AddLine(ImVec2(xAt(zone.boundary), y0 - 2), ImVec2(xAt(zone.boundary), y1 + 2), IM_COL32(230, 60, 50, 255),
                  2);
    draw->AddText(ImVec2(xAt(viewCentreDegrees(view)) + 2, y1), IM_COL32(200, 200, 200, 255),
                  std::string(viewName(view)).c_str());
  }
  ImGui::SameLine();
  float elevation = static_cast<float>(state.orbit.elevationDeg);
  ImGui::SetNextItemWidth(px(170));
  if (ImGui::SliderFloat("##elevation", &elevation, -60.0f, 80.0f, "elevation %.0f"))
    state.orbit.elevationDeg = elevation;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Camera elevation in degrees: the billboard tilts by xi times this (Ctrl+click to type)");
  ImGui::SameLine();
  float distance = static_cast<float>(state.orbit.distance);
  ImGui::SetNextItemWidth(px(170));
  if (ImGui::SliderFloat("##distance", &distance, 0.8f, 30.0f, "distance %.1f m")) state.orbit.distance = distance;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Camera distance in metres (the wheel in the preview zooms too)");
  const float windowTop = ImGui::GetWindowPos().y;
  const float used = drawTimeline(context, ImGui::GetWindowPos().x + 8, y1 + 18, ImGui::GetWindowWidth() - 16);
  orbitBarHeight() = std::max(px(96.0f), y1 + px(18) + used + px(8) - windowTop);
  ImGui::End();
}

}  // namespace standee::ui
