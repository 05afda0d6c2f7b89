// Inspector: the character's parameters (ζ, ξ, δ, D, the zero of λ), the selected part's
// overrides, and its λ and draw order in every view with the automatic values beside them.
// Every drag is one undo step (edits merge under one key until the widget is released);
// typed values are range-checked by the widgets' clamping.
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "../editor_state.h"
#include "edit_widgets.h"
#include "layout.h"
#include "standee/authoring/document/document_commands.h"
#include "standee/authoring/document/project_edits.h"
#include "ui_scale.h"

namespace standee::ui {
namespace {

void overrideRow(authoring::EditDocument& document, std::size_t partIndex, const char* name, const char* key,
                 double characterValue, double lo, double hi, std::optional<double>& (*field)(Part&),
                 std::optional<double> current) {
  ImGui::PushID(key);
  bool on = current.has_value();
  if (ImGui::Checkbox("##on", &on)) {
    authoring::editProject(document, std::string(on ? "override " : "clear override of ") + name, [&](Project& p) {
      field(p.parts[partIndex]) = on ? std::optional<double>(characterValue) : std::nullopt;
      return true;
    });
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Override the character's %s for this part", name);
  ImGui::SameLine();
  if (on) {
    ImGui::SetNextItemWidth(px(140));
    dragValue(document, name, std::string("part ") + key, current.value_or(characterValue), lo, hi, "%.3f", nullptr,
              [&](Project& p, double v) { field(p.parts[partIndex]) = v; });
  } else {
    ImGui::TextDisabled("%s %.3f (character)", name, characterValue);
  }
  ImGui::PopID();
}

std::optional<double>& zetaOf(Part& p) { return p.overrides.zeta; }
std::optional<double>& xiOf(Part& p) { return p.overrides.xi; }
std::optional<double>& deltaOf(Part& p) { return p.overrides.thresholdHalfWidthDeg; }

}  // namespace

void drawInspectorPanel(PanelContext& context) {
  placeInSlot(Slot::Inspector);
  ImGui::Begin("Inspector", nullptr, kPanelFlags);
  if (!context.document) {
    ImGui::TextDisabled("No project open.");
    ImGui::End();
    return;
  }
  authoring::EditDocument& document = *context.document;
  const Project& project = document.project();
  EditorState& state = *context.state;

  // While a clip is chosen in the timeline, its keys come first (animating is what the artist is doing).
  drawClipInspector(context);
  if (ImGui::CollapsingHeader("Character", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::SetNextItemWidth(px(160));
    dragValue(document, "zeta", "zeta", project.settings.zeta, 0.05, 20.0, "%.3f",
              "ζ: how far one λ unit moves a part; larger = less parallax",
              [](Project& p, double v) { p.settings.zeta = v; });
    ImGui::SetNextItemWidth(px(160));
    dragValue(document, "xi", "xi", project.settings.xi, 0.0, 1.0, "%.3f",
              "ξ: how much of the camera's pitch the billboard follows (0 = stays upright)",
              [](Project& p, double v) { p.settings.xi = v; });
    bool vertical = project.settings.verticalParallax;
    if (ImGui::Checkbox("vertical parallax", &vertical)) {
      authoring::editProject(document, vertical ? "vertical parallax on" : "vertical parallax off",
                             [vertical](Project& p) {
                               p.settings.verticalParallax = vertical;
                               return true;
                             });
    }
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip(
          "Seen from above or below, each layer also moves down or up the screen by its depth (λ), as a body's "
          "nearer parts do");
    }
    ImGui::SetNextItemWidth(px(160));
    dragValue(
        document, "delta (deg)", "delta", project.settings.thresholdHalfWidthDeg, kMinEditableZoneHalfWidthDeg,
        kMaxZoneHalfWidthDeg, "%.2f", "δ: half-width of each transition zone around a sector boundary, degrees",
        [](Project& p, double v) { p.settings.thresholdHalfWidthDeg = v; }, 0.05f);
    ImGui::SetNextItemWidth(px(160));
    dragValue(
        document, "D (px)", "depth unit", project.depthUnitPx, 0.0, 500.0, "%.2f",
        "D: parallax shift in canvas pixels of one λ unit at ζ = 1", [](Project& p, double v) { p.depthUnitPx = v; },
        0.1f);
    ImGui::SetNextItemWidth(px(160));
    const char* zeroLabel = project.lambdaZeroPart.empty() ? "(character axis)" : project.lambdaZeroPart.c_str();
    if (ImGui::BeginCombo("λ = 0 at", zeroLabel)) {
      if (ImGui::Selectable("(character axis)", project.lambdaZeroPart.empty()))
        authoring::editProject(document, "set the zero of λ", [](Project& p) {
          p.lambdaZeroPart.clear();
          return true;
        });
      for (const Part& part : project.parts) {
        if (ImGui::Selectable(part.name.c_str(), project.lambdaZeroPart == part.name)) {
          const std::string name = part.name;
          authoring::editProject(document, "set the zero of λ", [&](Project& p) {
            p.lambdaZeroPart = name;
            return true;
          });
        }
      }
      ImGui::EndCombo();
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The part whose depth is λ = 0 for the automatic values");
    ImGui::SameLine();
    // Recomputed for the current zero part (the cached values use the zero of the last load).
    if (ImGui::Button("Apply automatic λ") && context.autoLambda) authoring::applyAutomaticLambda(document);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "Sets λ of every part and view from the drawings (overridden values are kept) and\n"
          "re-derives the draw order from λ where it is not pinned. One undo step.");
  }

  if (project.parts.empty()) {
    ImGui::End();
    return;
  }
  const auto partIndex =
      static_cast<std::size_t>(std::clamp(state.selectedPart, 0, static_cast<int>(project.parts.size()) - 1));
  const Part& part = project.parts[partIndex];
  const std::string header = "Part: " + part.name;
  if (ImGui::CollapsingHeader(header.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
    overrideRow(document, partIndex, "zeta", "zeta", project.settings.zeta, 0.05, 20, zetaOf, part.overrides.zeta);
    overrideRow(document, partIndex, "xi", "xi", project.settings.xi, 0, 1, xiOf, part.overrides.xi);
    overrideRow(document, partIndex, "delta", "delta", project.settings.thresholdHalfWidthDeg,
                kMinEditableZoneHalfWidthDeg, kMaxZoneHalfWidthDeg, deltaOf, part.overrides.thresholdHalfWidthDeg);
    const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit;
    if (ImGui::BeginTable("views", 5, flags)) {
      ImGui::TableSetupColumn("view");
      ImGui::TableSetupColumn("λ", ImGuiTableColumnFlags_WidthFixed, 80);
      ImGui::TableSetupColumn("auto", ImGuiTableColumnFlags_WidthFixed, 70);
      ImGui::TableSetupColumn("order", ImGuiTableColumnFlags_WidthFixed, 60);
      ImGui::TableSetupColumn("pin", ImGuiTableColumnFlags_WidthFixed, 30);
      ImGui::TableHeadersRow();
      for (View view : kAllViews) {
        const PartView& pv = part.view(view);
        ImGui::TableNextRow();
        ImGui::PushID(viewIndex(view));
        ImGui::TableSetColumnIndex(0);
        const bool selected = state.selectedView == view;
        if (ImGui::Selectable(std::string(viewName(view)).c_str(), selected)) state.selectedView = view;
        if (pv.absent) {
          ImGui::TableSetColumnIndex(1);
          ImGui::TextDisabled("absent");
          ImGui::PopID();
          continue;
        }
        ImGui::TableSetColumnIndex(1);
        ImGui::SetNextItemWidth(-1);
        const std::string key = "lambda " + part.name + " " + std::string(viewName(view));
        dragValue(document, "##lambda", key, pv.lambda, -100, 100, "%.2f",
                  "λ: nearer the viewer is larger; editing it marks it overridden",
                  [&](Project& p, double v) { authoring::setLambdaByHand(p, partIndex, view, v); });
        ImGui::TableSetColumnIndex(2);
        const double automatic = context.autoLambda && partIndex < context.autoLambda->lambda.size()
                                     ? context.autoLambda->lambda[partIndex][static_cast<std::size_t>(viewIndex(view))]
                                     : 0.0;
        bool overridden = pv.lambdaOverride;
        if (ImGui::Checkbox("##override", &overridden)) {
          authoring::editProject(document, overridden ? "override λ" : "use automatic λ", [&](Project& p) {
            authoring::setLambdaOverridden(p, partIndex, view, overridden, automatic);
            return true;
          });
        }
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip("Checked: λ is set by hand. Unchecked: λ follows the drawings (%.2f)", automatic);
        ImGui::SameLine();
        ImGui::TextDisabled("%.2f", automatic);
        ImGui::TableSetColumnIndex(3);
        ImGui::SetNextItemWidth(-1);
        dragInt(document, "##order", "draw order " + part.name + " " + std::string(viewName(view)), pv.drawOrder,
                "Draw order in this view: higher is drawn later (on top); editing it pins it",
                [&](Project& p, int v) { authoring::setDrawOrderByHand(p, partIndex, view, v); });
        ImGui::TableSetColumnIndex(4);
        bool pinned = pv.drawOrderOverride;
        if (ImGui::Checkbox("##pinOrder", &pinned)) {
          authoring::editProject(document, pinned ? "pin draw order" : "draw order from λ", [&](Project& p) {
            authoring::setDrawOrderPinned(p, partIndex, view, pinned);
            return true;
          });
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Pinned: automatic λ leaves this draw order alone");
        ImGui::PopID();
      }
      ImGui::EndTable();
    }
    ImGui::TextDisabled("%zu correspondence pin(s)", part.pins.size());
  }
  ImGui::End();
}

}  // namespace standee::ui
