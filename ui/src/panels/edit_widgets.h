// Drag widgets whose edits are commands: while the widget is held, its edits merge into one
// undo step under a key (the preview follows live); releasing it closes the gesture. Shared by the
// inspector's parameter rows and the clip inspector.
#pragma once

#include <imgui.h>

#include <functional>
#include <string>

#include "standee/authoring/document/document_commands.h"

namespace standee::ui {

/// The history side of a drag widget: the edit goes to the history under `key` while the widget
/// is held (one merged step, the preview follows live), and the gesture closes on release.
template <class T>
inline void commitDrag(authoring::EditDocument& document, const std::string& key, bool changed, T edited, T value,
                       const char* tooltip, const std::function<void(Project&, T)>& set) {
  if (tooltip && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tooltip);
  if (changed && edited != value) {
    authoring::editProject(
        document, "set " + key,
        [&](Project& p) {
          set(p, edited);
          return true;
        },
        key);
  }
  if (ImGui::IsItemDeactivated()) document.history().closeGesture();
}

inline void dragValue(authoring::EditDocument& document, const char* label, const std::string& key, double value,
                      double lo, double hi, const char* format, const char* tooltip,
                      const std::function<void(Project&, double)>& set, float speed = 0.01f) {
  double edited = value;
  const bool changed =
      ImGui::DragScalar(label, ImGuiDataType_Double, &edited, speed, &lo, &hi, format, ImGuiSliderFlags_AlwaysClamp);
  commitDrag(document, key, changed, edited, value, tooltip, set);
}

inline void dragInt(authoring::EditDocument& document, const char* label, const std::string& key, int value,
                    const char* tooltip, const std::function<void(Project&, int)>& set) {
  int edited = value;
  const bool changed = ImGui::DragInt(label, &edited, 0.1f, -1000, 1000, "%d", ImGuiSliderFlags_AlwaysClamp);
  commitDrag(document, key, changed, edited, value, tooltip, set);
}

}  // namespace standee::ui
