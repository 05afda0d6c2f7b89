// Drawing canvas: the selected view and its neighbour side by side, each with its joint mask
// toward the other (red) and the rest of the drawing as margin (blue), as in the paper's figures.
// Brush, eraser and fill paint the masks (one stroke = one undo step); the pin tool places,
// moves and deletes correspondence pins between the two; the built mesh shows as a wireframe.
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "../editor_state.h"
#include "../key_presses.h"
#include "../shortcuts.h"
#include "layout.h"
#include "standee/authoring/document/document_commands.h"
#include "ui_scale.h"

namespace standee::ui {
namespace {

/// One of the two drawings shown.
struct Side {
  std::size_t part = 0;
  View view = View::Front;
  int drawing = 0;  // which of the part's drawings in this view (0: its own, k: frame k)
  View toward = View::Front;
  int slot = 0;  // the mask of `view` toward `toward`
  ImVec2 origin;
  ImVec2 size;
  int width = 0, height = 0;
  bool valid = false;

  [[nodiscard]] ImVec2 toScreen(double x, double y, float zoom) const {
    return {origin.x + static_cast<float>(x) * zoom, origin.y + static_cast<float>(y) * zoom};
  }
  [[nodiscard]] bool contains(ImVec2 p) const {
    return p.x >= origin.x && p.y >= origin.y && p.x < origin.x + size.x && p.y < origin.y + size.y;
  }
};

// The stroke in progress (at most one: one mouse).
struct ActiveStroke {
  std::optional<authoring::MaskStroke> stroke;
  int side = -1;
  render::Texture preview;
};

// The pin being placed (first point set) or dragged.
struct PinEdit {
  std::optional<Vec2> firstPoint;  // on side 0, waiting for the point on side 1
  int dragging = -1;               // pin index
  int draggingEnd = 0;             // which of its two points (0: views[0])
};

}  // namespace

struct CanvasGestures {
  ActiveStroke stroke;
  PinEdit pin;
};

namespace {

CanvasGestures& gestures(EditorState& state) { return gestureState(state.canvasGestures); }

void drawCheckerboard(ImDrawList* draw, ImVec2 origin, ImVec2 size) {
  const float check = 12;
  for (float y = 0; y < size.y; y += check) {
    for (float x = 0; x < size.x; x += check) {
      const bool dark = (static_cast<int>(x / check) + static_cast<int>(y / check)) % 2 == 0;
      draw->AddRectFilled(ImVec2(origin.x + x, origin.y + y),
                          ImVec2(origin.x + std::min(x + check, size.x), origin.y + std::min(y + check, size.y)),
                          dark ? IM_COL32(90, 90, 96, 255) : IM_COL32(120, 120, 128, 255));
    }
  }
}

void drawWireframe(ImDrawList* draw, const Side& side, float zoom, const Eigen::MatrixX3i& triangles,
                   const Eigen::MatrixX2d& uv, ImU32 colour) {
  for (int t = 0; t < triangles.rows(); ++t) {
    for (int e = 0; e < 3; ++e) {
      const int a = triangles(t, e), b = triangles(t, (e + 1) % 3);
      if (a < 0 || b < 0 || a >= uv.rows() || b >= uv.rows()) continue;
      draw->AddLine(side.toScreen(uv(a, 0), uv(a, 1), zoom), side.toScreen(uv(b, 0), uv(b, 1), zoom), colour, 1.0f);
    }
  }
}

/// The built transition between the two views, and whether `side` is its source.
const TransitionData* builtTransition(const PanelContext& context, const Side& side, bool& isSource) {
  const CharacterAsset* built = context.build ? context.build->character() : nullptr;
  if (!built || side.part >= built->project.parts.size()) return nullptr;
  isSource = nextView(side.view) == side.toward;
  // Drawing k of the part has its transitions in the build's expanded part for k.
  const int shown = built->drawingLayout.partFor(static_cast<int>(side.part), side.drawing);
  if (shown < 0 || shown >= built->expandedPartCount()) return nullptr;
  const TransitionData& t = built->transition(shown, isSource ? side.view : side.toward);
  return t.kind == TransitionKind::Morph ? &t : nullptr;
}

void drawToolbar(EditorState& state) {
  auto toolButton = [&](const char* label, Tool tool, ShortcutId key, const char* tip) {
    const bool active = state.tool == tool;
    if (active) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
    if (ImGui::Button(label)) state.tool = tool;
    if (active) ImGui::PopStyleColor();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s (%s)", tip, shortcutLabel(key).c_str());
    ImGui::SameLine();
  };
  toolButton("Brush", Tool::Brush, ShortcutId::kBrush, "Paint the joint mask; one stroke is one undo step");
  toolButton("Eraser", Tool::Eraser, ShortcutId::kEraser, "Erase the joint mask");
  toolButton("Fill", Tool::Fill, ShortcutId::kFill,
             "Fill the drawing's connected opaque region; Shift+click clears it");
  toolButton("Pins", Tool::Pin, ShortcutId::kPin,
             "Correspondence pins: click a point on the left drawing, then where it lands on the right;\n"
             "drag a pin end to move it; right-click a pin end to delete the pin");
  ImGui::SetNextItemWidth(px(110));
  ImGui::SliderFloat("##size", &state.brushRadius, 1.0f, 80.0f, "size %.0f px");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Brush radius in drawing pixels ([ and ] change it)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(px(110));
  ImGui::SliderFloat("##hardness", &state.brushHardness, 0.0f, 1.0f, "hardness %.2f");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Share of the radius painted at full strength");
  ImGui::Checkbox("joints", &state.showJointToward[0]);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Show the joint masks (red)");
  state.showJointToward[1] = state.showJointToward[0];
  ImGui::SameLine();
  ImGui::Checkbox("margins", &state.showMargins);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Show the margins, the drawing outside the joint (blue)");
  ImGui::SameLine();
  ImGui::Checkbox("onion skin", &state.showOnionSkin);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Show the other view's drawing faintly, where it sits on the canvas");
  ImGui::SameLine();
  ImGui::Checkbox("mesh", &state.showWireframe);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Show the built morph mesh (white) and margin meshes (blue)");
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantTextInput && !io.KeyCtrl) {
    if (shortcutPressed(ShortcutId::kBrush)) state.tool = Tool::Brush;
    if (shortcutPressed(ShortcutId::kEraser)) state.tool = Tool::Eraser;
    if (shortcutPressed(ShortcutId::kFill)) state.tool = Tool::Fill;
    if (shortcutPressed(ShortcutId::kPin)) state.tool = Tool::Pin;
    if (shortcutPressed(ShortcutId::kSmallerBrush)) state.brushRadius = std::max(1.0f, state.brushRadius / 1.25f);
    if (shortcutPressed(ShortcutId::kLargerBrush)) state.brushRadius = std::min(80.0f, state.brushRadius * 1.25f);
  }
}

/// The drawings of the selected part in the selected view (the frames of a frame-by-frame
/// animation): which one the canvas shows, its onion skin, and proposing masks for the frames.
void drawFrameRow(authoring::EditDocument& document, EditorState& state, std::size_t partIndex, View view,
                  int drawingCount) {
  ImGui::TextUnformatted("drawing");
  for (int k = 0; k < drawingCount; ++k) {
    ImGui::SameLine();
    const bool shown = state.selectedDrawing == k;
    if (shown) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
    if (ImGui::SmallButton(std::to_string(k).c_str())) state.selectedDrawing = k;
    if (shown) ImGui::PopStyleColor();
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(k == 0 ? "The view's own drawing" : "Frame %d of a frame-by-frame animation (%s and %s step)",
                        k, shortcutLabel(ShortcutId::kPreviousDrawing).c_str(),
                        shortcutLabel(ShortcutId::kNextDrawing).c_str());
  }
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantTextInput && !io.KeyCtrl) {
    if (shortcutPressed(ShortcutId::kPreviousDrawing)) state.selectedDrawing = std::max(0, state.selectedDrawing - 1);
    if (shortcutPressed(ShortcutId::kNextDrawing))
      state.selectedDrawing = std::min(drawingCount - 1, state.selectedDrawing + 1);
  }
  ImGui::SameLine(0, 16);
  ImGui::Checkbox("frame onion skin", &state.showFrameOnion);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Show the previous drawing (red) and the next one (green) faintly (%s)",
                      shortcutLabel(ShortcutId::kFrameOnionSkin).c_str());
  if (!io.WantTextInput && !io.KeyCtrl && shortcutPressed(ShortcutId::kFrameOnionSkin))
    state.showFrameOnion = !state.showFrameOnion;
  ImGui::SameLine();
  const Part& part = document.project().parts[partIndex];
  ImGui::BeginDisabled(part.view(view).frames.empty());
  if (ImGui::SmallButton("Propagate masks")) authoring::proposeFrameMasks(document, partIndex, view);
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip(
        "Re-fit drawing 0's joint masks in %s to its other drawings, marked for review (masks painted\n"
        "on a frame are kept). One undo step.",
        std::string(viewName(view)).c_str());
}

}  // namespace

void drawCanvasPanel(PanelContext& context) {
  placeInSlot(Slot::Canvas);
  ImGui::Begin("Canvas", nullptr, kPanelFlags);
  if (!context.document || context.document->project().parts.empty()) {
    ImGui::TextDisabled("Nothing to show. Open a project (%s).", shortcutLabel(ShortcutId::kOpen).c_str());
    ImGui::End();
    return;
  }
  EditorState& state = *context.state;
  authoring::EditDocument& document = *context.document;
  const Project& project = document.project();
  const auto partIndex =
      static_cast<std::size_t>(std::clamp(state.selectedPart, 0, static_cast<int>(project.parts.size()) - 1));
  const Part& part = project.parts[partIndex];
  const View view = state.selectedView;

  // The pair: the selected view and the neighbour chosen with the arrows.
  ImGui::Text("%s:", part.name.c_str());
  ImGui::SameLine();
  if (ImGui::ArrowButton("##pairLeft", ImGuiDir_Left)) state.paintSlot = 0;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Pair with the previous view (k-1)");
  ImGui::SameLine();
  const View neighbour = state.paintSlot == 0 ? previousView(view) : nextView(view);
  ImGui::Text("%s  <->  %s", std::string(viewName(view)).c_str(), std::string(viewName(neighbour)).c_str());
  ImGui::SameLine();
  if (ImGui::ArrowButton("##pairRight", ImGuiDir_Right)) state.paintSlot = 1;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Pair with the next view (k+1)");
  // The drawing shown: the one chosen (or the clip's at the clip time) in the selected view; a view
  // with fewer drawings shows its last, as the build pairs them (expandDrawingFrames).
  const int drawingCount = std::max(part.view(view).drawingCount(), part.view(neighbour).drawingCount());
  state.selectedDrawing = std::clamp(state.selectedDrawing, 0, std::max(0, drawingCount - 1));
  auto drawingIn = [&](View v) {
    return std::clamp(state.selectedDrawing, 0, std::max(0, part.view(v).drawingCount() - 1));
  };
  bool anyProposal = false;
  for (int slot = 0; slot < 2; ++slot) {
    const View owner = slot == 0 ? view : neighbour;
    const View toward = slot == 0 ? neighbour : view;
    const int maskSlot = jointSlotToward(owner, toward);
    const int ownerDrawing = drawingIn(owner);
    const bool proposed = !part.view(owner).absent &&
                          part.view(owner).jointMaskProposedOf(ownerDrawing)[static_cast<std::size_t>(maskSlot)];
    if (!proposed) continue;
    // On a line of their own under the pair (they do not fit beside it at 1280 px).
    if (anyProposal) ImGui::SameLine(0, 16);
    anyProposal = true;
    ImGui::PushID(slot);
    ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f), "%s: automatic joint", std::string(viewName(owner)).c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("Accept")) {
      authoring::editProject(document, "accept joint proposal", [&](Project& p) {
        p.parts[partIndex].view(owner).jointMaskProposedOf(ownerDrawing)[static_cast<std::size_t>(maskSlot)] = false;
        return true;
      });
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Keep the proposed joint mask as painted");
    ImGui::SameLine();
    if (ImGui::SmallButton("Reject")) {
      // Rejecting clears the proposal to paint it by hand: an empty mask, one undo step.
      authoring::MaskStroke clear(document, partIndex, owner, maskSlot, ownerDrawing);
      clear.clearAll();
      if (!clear.commit(document, "reject joint proposal")) {
        // Already empty: rejecting only drops the proposal mark.
        authoring::editProject(document, "reject joint proposal", [&](Project& p) {
          p.parts[partIndex].view(owner).jointMaskProposedOf(ownerDrawing)[static_cast<std::size_t>(maskSlot)] = false;
          return true;
        });
      }
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Clear the proposed mask and paint the joint by hand");
    ImGui::PopID();
  }
  drawToolbar(state);
  if (drawingCount > 1) drawFrameRow(document, state, partIndex, view, drawingCount);

  std::array<Side, 2> sides;
  sides[0] = {partIndex, view, drawingIn(view), neighbour, jointSlotToward(view, neighbour), {}, {}, 0, 0, false};
  sides[1] = {partIndex, neighbour, drawingIn(neighbour), view, jointSlotToward(neighbour, view), {}, {}, 0, 0, false};
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float half = (avail.x - 12) / 2;
  float fit = 1e9f;
  for (Side& side : sides) {
    const auto& images = document.images(side.part, side.view, side.drawing);
    if (part.view(side.view).absent || !images.drawing) continue;
    side.width = images.drawing->width;
    side.height = images.drawing->height;
    side.valid = true;
    fit = std::min({fit, half / static_cast<float>(side.width), avail.y / static_cast<float>(side.height)});
  }
  if (fit > 1e8f) fit = 1;
  const ImGuiIO& io = ImGui::GetIO();
  // canvasZoom 0 is "fit", recomputed every frame (another part, a resized window); the wheel
  // sets an explicit zoom, Home goes back to fit.
  float zoom = state.canvasZoom > 0 ? state.canvasZoom : std::max(0.1f, std::floor(fit * 4) / 4);
  const ImVec2 cursor = ImGui::GetCursorScreenPos();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->PushClipRect(cursor, ImVec2(cursor.x + avail.x, cursor.y + avail.y), true);
  for (int i = 0; i < 2; ++i) {
    Side& side = sides[static_cast<std::size_t>(i)];
    const float left = cursor.x + static_cast<float>(i) * (half + 12);
    side.size = ImVec2(static_cast<float>(side.width) * zoom, static_cast<float>(side.height) * zoom);
    side.origin = ImVec2(left + std::max(0.0f, (half - side.size.x) / 2) + state.canvasPan[0],
                         cursor.y + std::max(0.0f, (avail.y - side.size.y) / 2) + state.canvasPan[1]);
    if (!side.valid) {
      draw->AddText(ImVec2(left + 8, cursor.y + 8), IM_COL32(160, 160, 160, 255),
                    part.view(side.view).absent ? "absent in this view (hidden behind the body)"
                                                : document.images(side.part, side.view, side.drawing).error.c_str());
      continue;
    }
    const unsigned texture = context.textures->drawingTexture(side.part, side.view, side.drawing);
    const ImVec2 end(side.origin.x + side.size.x, side.origin.y + side.size.y);
    drawCheckerboard(draw, side.origin, side.size);
    // A drawing placed on the shared canvas, relative to this side's drawing.
    auto drawPlaced = [&](View otherView, int otherDrawing, ImU32 tint) {
      const auto& other = document.images(side.part, otherView, otherDrawing);
      const unsigned id = context.textures->drawingTexture(side.part, otherView, otherDrawing);
      if (!other.drawing || id == 0) return;
      const Vec2 a = part.view(side.view).drawingPlacement(side.drawing);
      const Vec2 b = part.view(otherView).drawingPlacement(otherDrawing);
      const ImVec2 o = side.toScreen(b.x - a.x, b.y - a.y, zoom);
      draw->AddImage(textureId(id), o,
                     ImVec2(o.x + static_cast<float>(other.drawing->width) * zoom,
                            o.y + static_cast<float>(other.drawing->height) * zoom),
                     ImVec2(0, 0), ImVec2(1, 1), tint);
    };
    if (state.showOnionSkin) {
      const Side& other = sides[static_cast<std::size_t>(1 - i)];  // the other view, faint
      if (other.valid) drawPlaced(other.view, other.drawing, IM_COL32(255, 255, 255, 70));
    }
    if (state.showFrameOnion) {
      // The previous drawing reddish, the next one greenish, as animators' light tables show them.
      const int count = part.view(side.view).drawingCount();
      if (side.drawing > 0) drawPlaced(side.view, side.drawing - 1, IM_COL32(255, 120, 110, 110));
      if (side.drawing + 1 < count) drawPlaced(side.view, side.drawing + 1, IM_COL32(120, 255, 140, 110));
    }
    draw->AddImage(textureId(texture), side.origin, end);
    if (state.showMargins) {
      draw->AddImage(textureId(texture), side.origin, end, ImVec2(0, 0), ImVec2(1, 1), IM_COL32(60, 110, 255, 90));
    }
    const ActiveStroke& active = gestures(state).stroke;
    const unsigned mask = active.stroke && active.side == i
                              ? active.preview.id()
                              : context.textures->maskTexture(side.part, side.view, side.drawing, side.slot);
    if (state.showJointToward[0] && mask != 0) {
      draw->AddImage(textureId(mask), side.origin, end, ImVec2(0, 0), ImVec2(1, 1), IM_COL32(255, 255, 255, 130));
    }
    if (state.showWireframe) {
      bool isSource = false;
      if (const TransitionData* t = builtTransition(context, side, isSource)) {
        drawWireframe(draw, side, zoom, t->morphTriangles, isSource ? t->morphUvSource : t->morphUvTarget,
                      IM_COL32(255, 255, 255, 110));
        const MarginLayer& margin = isSource ? t->sourceMargin : t->targetMargin;
        drawWireframe(draw, side, zoom, margin.triangles, margin.uv, IM_COL32(90, 150, 255, 140));
      }
    }
    if (zoom >= 8) {
      // Pixel grid at high zoom.
      for (int x = 0; x <= side.width; ++x)
        draw->AddLine(side.toScreen(x, 0, zoom), side.toScreen(x, side.height, zoom), IM_COL32(0, 0, 0, 50));
      for (int y = 0; y <= side.height; ++y)
        draw->AddLine(side.toScreen(0, y, zoom), side.toScreen(side.width, y, zoom), IM_COL32(0, 0, 0, 50));
    }
    draw->AddRect(side.origin, end, IM_COL32(200, 200, 200, 120));
    const std::string caption = std::string(viewName(side.view)) +
                                (drawingCount > 1 ? " drawing " + std::to_string(side.drawing) : std::string()) +
                                ", joint toward " + std::string(viewName(side.toward));
    // Clipped to this side's half: the two captions sit side by side.
    draw->PushClipRect(ImVec2(left, side.origin.y - 18), ImVec2(left + half, side.origin.y), true);
    draw->AddText(ImVec2(std::max(left, side.origin.x), side.origin.y - 16), IM_COL32(220, 220, 220, 255),
                  caption.c_str());
    draw->PopClipRect();
  }

  // Pins between the pair (points in drawing pixels of each side).
  std::vector<std::pair<int, std::array<Vec2, 2>>> pins;                  // pin index, points on side 0 / side 1
  const bool pinsShown = sides[0].drawing == 0 && sides[1].drawing == 0;  // pins are in drawing 0's pixels
  for (std::size_t p = 0; pinsShown && p < part.pins.size(); ++p) {
    const Pin& pin = part.pins[p];
    if (pin.views[0] == view && pin.views[1] == neighbour) pins.push_back({static_cast<int>(p), pin.points});
    if (pin.views[0] == neighbour && pin.views[1] == view)
      pins.push_back({static_cast<int>(p), {pin.points[1], pin.points[0]}});
  }
  for (std::size_t k = 0; k < pins.size(); ++k) {
    const auto& pts = pins[k].second;
    const ImVec2 a = sides[0].toScreen(pts[0].x, pts[0].y, zoom), b = sides[1].toScreen(pts[1].x, pts[1].y, zoom);
    draw->AddLine(a, b, IM_COL32(255, 220, 60, 120), 1.0f);
    for (const ImVec2& c : {a, b}) {
      draw->AddCircleFilled(c, 5, IM_COL32(255, 220, 60, 255));
      draw->AddText(ImVec2(c.x + 6, c.y - 6), IM_COL32(255, 220, 60, 255), std::to_string(k + 1).c_str());
    }
  }
  if (gestures(state).pin.firstPoint) {
    const ImVec2 a = sides[0].toScreen(gestures(state).pin.firstPoint->x, gestures(state).pin.firstPoint->y, zoom);
    draw->AddCircle(a, 6, IM_COL32(255, 220, 60, 255), 0, 2);
    draw->AddLine(a, io.MousePos, IM_COL32(255, 220, 60, 120));
  }
  draw->PopClipRect();

  // Input over the canvas.
  ImGui::InvisibleButton(
      "##canvas", ImVec2(std::max(1.0f, avail.x), std::max(1.0f, avail.y)),
      ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
  const bool hovered = ImGui::IsItemHovered();
  int hoveredSide = -1;
  for (int i = 0; i < 2; ++i)
    if (sides[static_cast<std::size_t>(i)].valid && sides[static_cast<std::size_t>(i)].contains(io.MousePos))
      hoveredSide = i;
  auto drawingPoint = [&](int i) {
    const Side& side = sides[static_cast<std::size_t>(i)];
    return Vec2{(io.MousePos.x - side.origin.x) / zoom, (io.MousePos.y - side.origin.y) / zoom};
  };
  if (hovered && io.MouseWheel != 0) {
    state.canvasZoom = std::clamp(zoom * (io.MouseWheel > 0 ? 1.25f : 0.8f), 0.1f, 32.0f);
  }
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
    state.canvasPan[0] += io.MouseDelta.x;
    state.canvasPan[1] += io.MouseDelta.y;
  }
  if (hovered && shortcutPressed(ShortcutId::kFitCanvas)) {
    state.canvasZoom = 0;
    state.canvasPan[0] = state.canvasPan[1] = 0;
  }

  ActiveStroke& active = gestures(state).stroke;
  const bool painting = state.tool == Tool::Brush || state.tool == Tool::Eraser;
  if (painting) {
    const bool erase = state.tool == Tool::Eraser;
    if (hovered && hoveredSide >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      const Side& side = sides[static_cast<std::size_t>(hoveredSide)];
      active.stroke.emplace(document, side.part, side.view, side.slot, side.drawing);
      active.preview = render::Texture();  // made from this stroke's mask below
      active.side = hoveredSide;
      const Vec2 p = drawingPoint(hoveredSide);
      active.stroke->dab(p.x, p.y, state.brushRadius, state.brushHardness, erase);
    } else if (active.stroke && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      const Vec2 p = drawingPoint(active.side);
      active.stroke->line(p.x, p.y, state.brushRadius, state.brushHardness, erase);
    }
    if (active.stroke) {
      // The whole mask once when the stroke starts, then only what each frame's dabs changed.
      const PixelRect changed = active.stroke->takeUnshown();
      if (!active.preview.id()) {
        active.preview = render::Texture(active.stroke->mask());
      } else {
        active.preview.update(active.stroke->mask(), changed);
      }
    }
    if (active.stroke && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      active.stroke->commit(document, erase ? "erase joint" : "paint joint");
      active.stroke.reset();
      active.side = -1;
    }
    if (hovered && hoveredSide >= 0) {
      // Brush outline.
      draw->AddCircle(io.MousePos, state.brushRadius * zoom, IM_COL32(255, 255, 255, 200), 0, 1.0f);
    }
  } else if (state.tool == Tool::Fill) {
    if (hovered && hoveredSide >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      const Side& side = sides[static_cast<std::size_t>(hoveredSide)];
      authoring::MaskStroke fill(document, side.part, side.view, side.slot, side.drawing);
      const Vec2 p = drawingPoint(hoveredSide);
      if (fill.fill(static_cast<int>(p.x), static_cast<int>(p.y), io.KeyShift))
        fill.commit(document, io.KeyShift ? "clear joint region" : "fill joint region");
    }
  } else if (state.tool == Tool::Pin && pinsShown) {
    PinEdit& edit = gestures(state).pin;
    auto nearestEnd = [&](int& pinIndex, int& end) {
      float best = 8;
      pinIndex = -1;
      for (const auto& [index, pts] : pins) {
        for (int s = 0; s < 2; ++s) {
          const ImVec2 c = sides[static_cast<std::size_t>(s)].toScreen(pts[static_cast<std::size_t>(s)].x,
                                                                       pts[static_cast<std::size_t>(s)].y, zoom);
          const float d = std::hypot(c.x - io.MousePos.x, c.y - io.MousePos.y);
          if (d < best) {
            best = d;
            pinIndex = index;
            end = s;
          }
        }
      }
    };
    int pinIndex = -1, end = 0;
    nearestEnd(pinIndex, end);
    if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right) && pinIndex >= 0) {
      authoring::editProject(document, "delete pin", [&](Project& p) {
        auto& list = p.parts[partIndex].pins;
        list.erase(list.begin() + pinIndex);
        return true;
      });
    } else if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
      if (pinIndex >= 0 && !edit.firstPoint) {
        edit.dragging = pinIndex;
        edit.draggingEnd = end;
      } else if (hoveredSide == 0 && !edit.firstPoint) {
        edit.firstPoint = drawingPoint(0);
      } else if (hoveredSide == 1 && edit.firstPoint) {
        const Vec2 first = *edit.firstPoint, second = drawingPoint(1);
        authoring::editProject(document, "add pin", [&](Project& p) {
          p.parts[partIndex].pins.push_back({{view, neighbour}, {first, second}});
          return true;
        });
        edit.firstPoint.reset();
      }
    }
    if (shortcutPressed(ShortcutId::kCancelPin)) edit.firstPoint.reset();
    if (edit.dragging >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left) &&
        static_cast<std::size_t>(edit.dragging) < part.pins.size()) {
      const Vec2 p = drawingPoint(edit.draggingEnd);
      const int pinIndexNow = edit.dragging;
      const int sideNow = edit.draggingEnd;
      // One drag = one step: the moves merge under one key until the release closes it.
      authoring::editProject(
          document, "move pin",
          [&](Project& project2) {
            Pin& pin = project2.parts[partIndex].pins[static_cast<std::size_t>(pinIndexNow)];
            const std::size_t slot = pin.views[0] == (sideNow == 0 ? view : neighbour) ? 0 : 1;
            pin.points[slot] = p;
            return true;
          },
          "move pin " + std::to_string(pinIndexNow));
    }
    if (edit.dragging >= 0 && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      edit.dragging = -1;
      document.history().closeGesture();
    }
  }
  if (hovered && hoveredSide >= 0) {
    const Vec2 p = drawingPoint(hoveredSide);
    ImGui::SetTooltip("%s pixel %d, %d  (zoom %.2fx; wheel zooms, middle-drag pans, Home fits)",
                      std::string(viewName(sides[static_cast<std::size_t>(hoveredSide)].view)).c_str(),
                      static_cast<int>(p.x), static_cast<int>(p.y), static_cast<double>(zoom));
  }
  ImGui::End();
}

}  // namespace standee::ui
