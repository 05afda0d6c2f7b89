// The editor's UI scale: 1 on a 96-dpi screen; the monitor's content scale (or --ui-scale) on a
// high-DPI one. Fonts are rasterised at that size and ImGui's style sizes scaled by it (editor.cpp);
// every width given in pixels goes through px().
#pragma once

namespace standee::ui {

inline float& uiScale() {
  static float scale = 1.0f;
  return scale;
}

/// A width or height in the pixels of a 96-dpi screen, on this one.
inline float px(float logical) { return logical * uiScale(); }

}  // namespace standee::ui
