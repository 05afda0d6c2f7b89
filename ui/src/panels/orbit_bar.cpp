// Orbit bar: azimuth 0-360 with the sector boundaries and the transition zones drawn on it
// (the paper's fig. 5 unrolled), elevation, distance and play/loop; under it the clip timeline.
#include <imgui.h>

#include <cmath>
#include <cstdio>

#include "../editor_state.h"
#include "layout.h"

namespace standee::ui {

namespace {

/// The clip timeline under the orbit bar: which clip plays in the preview, play/pause, and the
/// clip time with the keys of the selected part's track in the selected view as ticks. Clips
/// come from the built character (what the preview plays); editing keys is not here yet.
void drawTimeline(PanelContext& context, float rowY) {
  EditorState& state = *context.state;
  const CharacterAsset* built = context.build ? context.build->character() : nullptr;
  const std::vector<Clip>* clips = built ? &built->project.clips : nullptr;
  ImGui::SetCursorScreenPos(ImVec2(ImGui::GetWindowPos().x + 8, rowY));
  if (!clips || clips->empty()) {
    state.clip = -1;
    ImGui::TextDisabled("No animation clips (a project's clips play here: docs/animation.md)");
    return;
  }
  if (state.clip >= static_cast<int>(clips->size())) state.clip = -1;
  const Clip* clip = state.clip >= 0 ? &(*clips)[static_cast<std::size_t>(state.clip)] : nullptr;
  ImGui::SetNextItemWidth(150);
  if (ImGui::BeginCombo("##clip", clip ? clip->name.c_str() : "(rest pose)")) {
    if (ImGui::Selectable("(rest pose)", state.clip < 0)) state.clip = -1;
    for (std::size_t i = 0; i < clips->size(); ++i) {
      if (ImGui::Selectable((*clips)[i].name.c_str(), state.clip == static_cast<int>(i))) {
        state.clip = static_cast<int>(i);
        state.clipTime = 0;
      }
    }
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The clip the preview plays while you orbit");
  ImGui::SameLine();
  ImGui::BeginDisabled(clip == nullptr);
  if (ImGui::Button(state.playClip ? "Pause" : "Play", ImVec2(56, 0))) state.playClip = !state.playClip;
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Play or pause the clip (K)");
  if (!clip) return;
  ImGui::SameLine();
  const double local = clipLocalTime(*clip, state.clipTime);
  float shown = static_cast<float>(local);
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 150);
  char label[64];
  std::snprintf(label, sizeof label, "%.2f / %.2f s", local, clip->duration);
  if (ImGui::SliderFloat("##clipTime", &shown, 0.0f, static_cast<float>(clip->duration), label)) {
    state.clipTime = shown;
    state.playClip = false;
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Clip time (drag to scrub; %s). Ticks: keys of the selected part in the selected view",
                      std::string(clipModeName(clip->mode)).c_str());
  // Key ticks of the selected part's track in the selected view (following a shared track).
  const ImVec2 barMin = ImGui::GetItemRectMin(), barMax = ImGui::GetItemRectMax();
  const Part* part = state.selectedPart >= 0 && state.selectedPart < static_cast<int>(built->project.parts.size())
                         ? &built->project.parts[static_cast<std::size_t>(state.selectedPart)]
                         : nullptr;
  if (const PartTracks* tracks = part ? clip->findPart(part->name) : nullptr) {
    const ViewTrack* track = &tracks->view(state.selectedView);
    if (track->sharedFrom) track = &tracks->view(*track->sharedFrom);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    for (Channel channel : kAllChannels) {
      const ImU32 colour = channel == Channel::Drawing ? IM_COL32(250, 200, 60, 255) : IM_COL32(120, 200, 255, 255);
      for (const Key& key : track->keys(channel)) {
        const float x = barMin.x + static_cast<float>(key.time / clip->duration) * (barMax.x - barMin.x);
        draw->AddLine(ImVec2(x, barMax.y - 4), ImVec2(x, barMax.y), colour, 2);
      }
    }
  }
  ImGui::SameLine();
  ImGui::TextDisabled("%s", part ? part->name.c_str() : "");
}

}  // namespace

void drawOrbitBar(PanelContext& context) {
  placeInSlot(Slot::OrbitBar);
  ImGui::Begin("Orbit", nullptr, kPanelFlags | ImGuiWindowFlags_NoTitleBar);
  EditorState& state = *context.state;
  ImGui::Checkbox("play", &state.playOrbit);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Orbit the preview camera around the character (Space)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 420);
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
    const double boundary = viewCentreDegrees(view) + 22.5;
    draw->AddRectFilled(ImVec2(xAt(boundary - delta), y0), ImVec2(xAt(std::min(360.0, boundary + delta)), y1),
                        IM_COL32(230, 160, 60, 140));
    draw->AddLine(ImVec2(xAt(boundary), y0 - 2), ImVec2(xAt(boundary), y1 + 2), IM_COL32(230, 60, 50, 255), 2);
    draw->AddText(ImVec2(xAt(viewCentreDegrees(view)) + 2, y1), IM_COL32(200, 200, 200, 255),
                  std::string(viewName(view)).c_str());
  }
  ImGui::SameLine();
  float elevation = static_cast<float>(state.orbit.elevationDeg);
  ImGui::SetNextItemWidth(170);
  if (ImGui::SliderFloat("##elevation", &elevation, -60.0f, 80.0f, "elevation %.0f"))
    state.orbit.elevationDeg = elevation;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Camera elevation in degrees: the billboard tilts by xi times this (Ctrl+click to type)");
  ImGui::SameLine();
  float distance = static_cast<float>(state.orbit.distance);
  ImGui::SetNextItemWidth(170);
  if (ImGui::SliderFloat("##distance", &distance, 0.8f, 30.0f, "distance %.1f m")) state.orbit.distance = distance;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Camera distance in metres (the wheel in the preview zooms too)");
  drawTimeline(context, y1 + 18);
  ImGui::End();
}

}  // namespace standee::ui
