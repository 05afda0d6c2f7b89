// The editor's fixed layout: where each panel sits, as fractions of the main viewport.
#pragma once

#include <imgui.h>

#include "ui_scale.h"

#include <algorithm>
#include <cstdint>

namespace standee::ui {

enum class Slot { Coverage, Inspector, Canvas, Preview, Problems, OrbitBar };

/// The height of the orbit bar at the bottom: it grows to hold the timeline's key rows while a
/// clip is chosen (the orbit bar sets it; the other panels follow from the next frame).
inline float& orbitBarHeight() {
  static float height = 96;  // at scale 1; the orbit bar sets it from its content
  return height;
}

/// Where a slot is in the main viewport: its top-left corner and size.
struct SlotRect {
  ImVec2 pos, extent;
};
inline SlotRect slotRect(Slot slot) {
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  const ImVec2 origin = viewport->WorkPos;
  const ImVec2 size = viewport->WorkSize;
  const float orbitHeight = std::min(orbitBarHeight(), size.y * 0.45f);
  const float leftWidth = std::max(px(380.0f), size.x * 0.33f);
  const float rightWidth = size.x * 0.32f;
  const float top = origin.y, bottom = origin.y + size.y - orbitHeight;
  const float leftSplit = top + (bottom - top) * 0.5f, rightSplit = top + (bottom - top) * 0.72f;
  ImVec2 pos, extent;
  switch (slot) {
    case Slot::Coverage:
      pos = {origin.x, top};
      extent = {leftWidth, leftSplit - top};
      break;
    case Slot::Inspector:
      pos = {origin.x, leftSplit};
      extent = {leftWidth, bottom - leftSplit};
      break;
    case Slot::Problems:
      pos = {origin.x + size.x - rightWidth, rightSplit};
      extent = {rightWidth, bottom - rightSplit};
      break;
    case Slot::Canvas:
      pos = {origin.x + leftWidth, top};
      extent = {size.x - leftWidth - rightWidth, bottom - top};
      break;
    case Slot::Preview:
      pos = {origin.x + size.x - rightWidth, top};
      extent = {rightWidth, rightSplit - top};
      break;
    case Slot::OrbitBar:
      pos = {origin.x, bottom};
      extent = {size.x, orbitHeight};
      break;
  }
  return {pos, extent};
}

/// Positions the next window in its slot (call before ImGui::Begin).
inline void placeInSlot(Slot slot) {
  const auto [pos, extent] = slotRect(slot);
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(extent);
}

/// The panels tile the screen, so their backgrounds are not drawn: the frame is cleared to the
/// window colour instead (on Mesa's software renderer every blended, textured background pixel
/// costs shader time; a clear is a memset). Popups and tooltips keep theirs.
inline constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                                ImGuiWindowFlags_NoBackground;

inline ImTextureID textureId(unsigned id) { return reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(id)); }

}  // namespace standee::ui
