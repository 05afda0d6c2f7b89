// 3D preview: the character standing on a ground grid, seen from the orbit camera. Renders into
// an offscreen target shown as an image. Drag to orbit, wheel to zoom.
#include <imgui.h>

#include <algorithm>

#include "../editor_state.h"
#include "layout.h"
#include "standee/render/gl.h"
#include "ui_scale.h"

namespace standee::ui {

void drawPreviewPanel(PanelContext& context) {
  placeInSlot(Slot::Preview);
  ImGui::Begin("Preview", nullptr, kPanelFlags);
  EditorState& state = *context.state;
  const double azimuth = state.orbit.azimuthDeg - 360.0 * std::floor(state.orbit.azimuthDeg / 360.0);
  BuildJob* build = context.build;
  CharacterInstance* rig = build && context.document ? build->instance(state.previewMethod) : nullptr;
  const CharacterFrame* frame = nullptr;
  if (rig) {
    RigOptions options;
    options.parallax = state.parallax;
    options.snap = state.snapPreview;
    options.clip = state.clip;
    options.clipTime = state.clipTime;
    frame = &rig->evaluate({azimuth, state.orbit.elevationDeg}, options);
    const PartState* selected = nullptr;
    for (const PartState& p : frame->parts) {
      if (p.part == state.selectedPart) selected = &p;
    }
    if (selected && selected->inZone) {
      ImGui::Text("azimuth %.1f deg, %s -> %s, t = %.2f", azimuth, std::string(viewName(selected->from)).c_str(),
                  std::string(viewName(nextView(selected->from))).c_str(), selected->t);
    } else {
      ImGui::Text("azimuth %.1f deg, view %s", azimuth, std::string(viewName(sectorView(azimuth))).c_str());
    }
  } else {
    ImGui::Text("azimuth %.1f deg, view %s (nearest view only)", azimuth,
                std::string(viewName(sectorView(azimuth))).c_str());
  }
  if (build && context.document) {
    if (build->running()) {
      ImGui::SameLine();
      ImGui::ProgressBar(build->progress(), ImVec2(px(140), 0), "building");
      ImGui::SameLine();
      if (ImGui::SmallButton("Cancel")) build->cancel();
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Stop the build; the preview keeps the last good build");
    } else if (!rig) {
      ImGui::SameLine();
      ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.3f, 1.0f), "%s", build->problem().c_str());
      ImGui::SameLine();
      if (ImGui::SmallButton("Build")) context.actions->rebuild();
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Build the meshes and transitions (F5)");
    } else if (!build->summary().empty()) {
      ImGui::SameLine();
      ImGui::TextDisabled("%s", build->summary().c_str());
    }
  }
  ImGui::Checkbox("parallax", &state.parallax);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Shift the parts by their λ as the camera turns (off: flat layers)");
  ImGui::SameLine();
  ImGui::Checkbox("nearest view only", &state.snapPreview);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Compare with snapping to the nearest view (no morph)");
  ImGui::SameLine();
  ImGui::Checkbox("margins", &state.previewMargins);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Show the margins (off: the morphing joint parts alone)");
  ImGui::SameLine();
  ImGui::Checkbox("k", &state.previewHeat);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Distortion heat map of the morphs: conformal distortion k per triangle\n"
        "(green 0, yellow 0.25, red >= 0.5, magenta flipped)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(px(90));
  const char* methods[] = {"BDH", "ARAP", "linear"};
  int method = static_cast<int>(state.previewMethod);
  if (ImGui::Combo("morph", &method, methods, 3)) state.previewMethod = static_cast<authoring::MorphMethod>(method);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "How the joint parts morph between views: BDH (the product), or ARAP and linear\n"
        "vertex interpolation between the same two meshes, for comparison");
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
      render::CharacterPlacement placement;
      placement.billboardAzimuthDeg = azimuth;
      placement.tiltDeg = context.document->project().settings.xi * state.orbit.elevationDeg;
      if (frame) {
        context.renderer->drawCharacterFrame(
            *frame, build->character()->project, context.textures->drawings, placement, viewProjection,
            render::SceneRenderer::FrameStyle{state.previewMargins, state.previewHeat});
      } else {
        buildSnapDrawList(context.document->project(), context.textures->drawingSizes, azimuth, *context.drawList);
        context.renderer->drawCharacter(*context.drawList, context.textures->drawings, placement,
                                        context.document->project(), viewProjection);
      }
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
