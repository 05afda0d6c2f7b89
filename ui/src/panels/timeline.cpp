// The clip timeline and the clip inspector (docs/editor.md, Timeline). The timeline sits under the
// orbit bar: the clip the preview plays, play/pause, a ruler to scrub, and one row per channel of
// the selected part's track in the selected view with its keys, which can be selected, dragged in
// time, added (double-click) and deleted (Delete, or the right-click menu). The inspector's clip
// section edits the clip's settings, the track's pivot and sharing, and the channel values at the
// clip time (editing a value keys it). Every change is one command; a drag is one step.
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <tuple>

#include "../editor_state.h"
#include "../key_presses.h"
#include "../shortcuts.h"
#include "edit_widgets.h"
#include "layout.h"
#include "standee/authoring/document/animation_authoring.h"
#include "standee/authoring/document/document_commands.h"
#include "ui_scale.h"

namespace standee::ui {
namespace {

const char* channelLabel(Channel channel) {
  switch (channel) {
    case Channel::X:
      return "x";
    case Channel::Y:
      return "y";
    case Channel::Rotation:
      return "rotation";
    case Channel::ScaleX:
      return "scale x";
    case Channel::ScaleY:
      return "scale y";
    case Channel::Opacity:
      return "opacity";
    case Channel::Drawing:
      return "drawing";
  }
  return "?";
}

/// The track the timeline shows: the selected part in the selected view of the chosen clip, and
/// the view whose keys it uses (another one when the view shares its track).
struct Selection {
  const Clip* clip = nullptr;
  std::size_t part = 0;
  View view = View::Front;
  View keysView = View::Front;
  bool mirrored = false;
  const ViewTrack* keys = nullptr;  // null: the part is not animated in this clip yet
  double time = 0;                  // clip-local time
};

std::optional<Selection> selection(const PanelContext& context) {
  if (!context.document) return std::nullopt;
  const Project& project = context.document->project();
  const EditorState& state = *context.state;
  if (state.clip < 0 || state.clip >= static_cast<int>(project.clips.size()) || project.parts.empty())
    return std::nullopt;
  Selection s;
  s.clip = &project.clips[static_cast<std::size_t>(state.clip)];
  s.part = static_cast<std::size_t>(std::clamp(state.selectedPart, 0, static_cast<int>(project.parts.size()) - 1));
  s.view = s.keysView = state.selectedView;
  s.time = clipLocalTime(*s.clip, state.clipTime);
  if (const PartTracks* tracks = s.clip->findPart(project.parts[s.part].name)) {
    const ViewTrack& own = tracks->view(s.view);
    if (own.sharedFrom) {
      s.keysView = *own.sharedFrom;
      s.mirrored = own.mirrored;
    }
    s.keys = &tracks->view(s.keysView);
  }
  return s;
}

/// Where a part's rotation and scale turn by default: the centre of its drawing in that view.
Vec2 defaultPivot(const authoring::EditDocument& document, std::size_t part, View view) {
  const PartView& pv = document.project().parts[part].view(view);
  const auto& drawing = document.images(part, view).drawing;
  if (pv.absent || !drawing) return {document.project().canvasWidth / 2.0, document.project().canvasHeight / 2.0};
  return {pv.placement.x + drawing->width / 2.0, pv.placement.y + drawing->height / 2.0};
}

/// One command changing the keys of the selection's track (created at rest when the part has
/// none in this clip yet).
bool editKeys(authoring::EditDocument& document, const EditorState& state, const Selection& s, const std::string& label,
              const std::function<bool(const Clip&, ViewTrack&)>& change, const std::string& mergeKey = {}) {
  const std::string part = document.project().parts[s.part].name;
  const Vec2 pivot = defaultPivot(document, s.part, s.keysView);
  return authoring::editProject(
      document, label,
      [&](Project& p) {
        Clip& clip = p.clips[static_cast<std::size_t>(state.clip)];
        auto track = authoring::trackFor(p, clip, part, s.keysView, pivot);
        return track && change(clip, **track);
      },
      mergeKey);
}

double snapTime(const Clip& clip, double t) {
  const double step = clip.frameRate > 0 ? 1.0 / clip.frameRate : 0.01;
  return std::clamp(std::round(t / step) * step, 0.0, clip.duration);
}

double sampled(const ViewTrack* keys, Channel channel, double time) {
  return keys ? sampleChannel(keys->keys(channel), time, channelRestValue(channel)) : channelRestValue(channel);
}

// The key being dragged: its channel, where it started, and the press position.
struct KeyDrag {
  bool active = false;
  Channel channel = Channel::X;
  double from = 0;
  float pressX = 0;
};
// A clip being made in the New clip popup, and the clip being renamed in the inspector.
struct NewClip {
  char name[64] = "";
  double duration = 1.0;
  double frameRate = 12.0;
  std::string shownProblem;
};
struct ClipRename {
  char name[64] = "";
  bool typing = false;
};

}  // namespace

struct TimelineGestures {
  KeyDrag keyDrag;
  bool scrubbing = false;
  std::tuple<double, std::size_t, View> drawingShownAt{-1.0, 0, View::Front};  // clip time, part, view
  NewClip newClip;
  ClipRename rename;
};

namespace {

TimelineGestures& gestures(EditorState& state) { return gestureState(state.timelineGestures); }

void newClipPopup(authoring::EditDocument& document, EditorState& state) {
  NewClip& popup = gestures(state).newClip;
  char(&name)[64] = popup.name;
  double& duration = popup.duration;
  double& frameRate = popup.frameRate;
  if (ImGui::IsWindowAppearing()) {
    int n = static_cast<int>(document.project().clips.size()) + 1;
    do {
      std::snprintf(name, sizeof name, "clip%d", n++);
    } while (document.project().findClip(name));
  }
  ImGui::SetNextItemWidth(px(160));
  ImGui::InputText("name", name, sizeof name);
  ImGui::SetNextItemWidth(px(160));
  const double minDuration = 0.05, maxDuration = 600, minRate = 0, maxRate = 120;
  ImGui::DragScalar("duration (s)", ImGuiDataType_Double, &duration, 0.01f, &minDuration, &maxDuration, "%.2f",
                    ImGuiSliderFlags_AlwaysClamp);
  ImGui::SetNextItemWidth(px(160));
  ImGui::DragScalar("frame rate", ImGuiDataType_Double, &frameRate, 0.1f, &minRate, &maxRate, "%.1f",
                    ImGuiSliderFlags_AlwaysClamp);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Frames per second the clip time is held on (sprite timing); 0: continuous");
  std::string problem;
  const bool create = ImGui::Button("Create") || keys::take(GLFW_KEY_ENTER);
  if (create) {
    const std::string clipName = name;
    bool made = false;
    authoring::editProject(document, "new clip " + clipName, [&](Project& p) {
      if (p.findClip(clipName)) {
        problem = "a clip is already named " + clipName;
        return false;
      }
      auto clip = authoring::addClip(p, clipName, duration);
      if (!clip) {
        problem = clip.error().what;
        return false;
      }
      (*clip)->frameRate = frameRate;
      made = true;
      return true;
    });
    if (made) {
      state.clip = static_cast<int>(document.project().clips.size()) - 1;
      state.clipTime = 0;
      state.keyChannel.reset();
      ImGui::CloseCurrentPopup();
    }
  }
  std::string& shownProblem = popup.shownProblem;
  if (create) shownProblem = problem;
  ImGui::SameLine();
  if (ImGui::Button("Cancel") || keys::take(GLFW_KEY_ESCAPE)) {
    shownProblem.clear();
    ImGui::CloseCurrentPopup();
  }
  if (!shownProblem.empty()) ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", shownProblem.c_str());
}

}  // namespace

float drawTimeline(PanelContext& context, float x, float y, float width) {
  EditorState& state = *context.state;
  ImGui::SetCursorScreenPos(ImVec2(x, y));
  if (!context.document) return 0;
  authoring::EditDocument& document = *context.document;
  const std::vector<Clip>& clips = document.project().clips;
  if (state.clip >= static_cast<int>(clips.size())) state.clip = -1;
  const Clip* clip = state.clip >= 0 ? &clips[static_cast<std::size_t>(state.clip)] : nullptr;
  ImGui::SetNextItemWidth(px(150));
  if (ImGui::BeginCombo("##clip", clip ? clip->name.c_str() : "(rest pose)")) {
    if (ImGui::Selectable("(rest pose)", state.clip < 0)) state.clip = -1;
    for (std::size_t i = 0; i < clips.size(); ++i) {
      if (ImGui::Selectable(clips[i].name.c_str(), state.clip == static_cast<int>(i))) {
        state.clip = static_cast<int>(i);
        state.clipTime = 0;
        state.keyChannel.reset();
      }
    }
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The clip the preview plays while you orbit, and whose keys you edit");
  ImGui::SameLine();
  if (ImGui::Button("+##newClip")) ImGui::OpenPopup("New clip");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("A new clip (one undo step)");
  if (ImGui::BeginPopup("New clip")) {
    newClipPopup(document, state);
    ImGui::EndPopup();
  }
  clip = state.clip >= 0 && state.clip < static_cast<int>(clips.size()) ? &clips[static_cast<std::size_t>(state.clip)]
                                                                        : nullptr;
  ImGui::SameLine();
  ImGui::BeginDisabled(clip == nullptr);
  if (ImGui::Button(state.playClip ? "Pause" : "Play", ImVec2(px(56), 0))) state.playClip = !state.playClip;
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Play or pause the clip (%s)", shortcutLabel(ShortcutId::kPlayClip).c_str());
  if (!clip) {
    state.playClip = false;
    ImGui::SameLine();
    ImGui::TextDisabled(clips.empty() ? "No clips: + makes one (docs/animation.md)" : "Choose a clip to edit its keys");
    return ImGui::GetItemRectMax().y - y;
  }
  const auto sel = selection(context);
  if (!sel) {  // a clip but no parts yet
    ImGui::SameLine();
    ImGui::TextDisabled("Import art to animate its parts");
    return ImGui::GetItemRectMax().y - y;
  }
  const Project& project = document.project();
  const Part& part = project.parts[sel->part];
  ImGui::SameLine();
  ImGui::Text("%.2f / %.2f s  %s", sel->time, clip->duration, std::string(clipModeName(clip->mode)).c_str());
  ImGui::SameLine();
  if (sel->keysView != sel->view) {
    ImGui::TextDisabled("%s %s: keys of %s%s", part.name.c_str(), std::string(viewName(sel->view)).c_str(),
                        std::string(viewName(sel->keysView)).c_str(), sel->mirrored ? ", mirrored" : "");
  } else {
    ImGui::TextDisabled("%s %s", part.name.c_str(), std::string(viewName(sel->view)).c_str());
  }

  // The dopesheet: a ruler, then one row per channel; time runs from x0 to x1.
  const float labelWidth = 70, rulerHeight = 14, rowHeight = 15;
  const float top = ImGui::GetItemRectMax().y + 4;
  const float x0 = x + labelWidth, x1 = x + width - 16;
  const float bottom = top + rulerHeight + rowHeight * kChannelCount;
  auto xAt = [&](double t) { return x0 + static_cast<float>(t / clip->duration) * (x1 - x0); };
  auto timeAt = [&](float px) { return snapTime(*clip, (px - x0) / (x1 - x0) * clip->duration); };
  auto rowTop = [&](int row) { return top + rulerHeight + rowHeight * static_cast<float>(row); };
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(ImVec2(x0, top), ImVec2(x1, top + rulerHeight), IM_COL32(50, 52, 58, 255));
  const double step = clip->duration <= 1.5 ? 0.1 : clip->duration <= 6 ? 0.5 : clip->duration <= 30 ? 2.0 : 10.0;
  for (int i = 0; i * step <= clip->duration + 1e-9; ++i) {
    const float tx = xAt(i * step);
    draw->AddLine(ImVec2(tx, top + rulerHeight - 4), ImVec2(tx, top + rulerHeight), IM_COL32(170, 170, 170, 255));
    if (i % (step < 0.5 ? 5 : step < 2.0 ? 2 : 1) == 0) {
      char label[16];
      std::snprintf(label, sizeof label, "%g", i * step);
      draw->AddText(ImVec2(tx + 2, top), IM_COL32(170, 170, 170, 255), label);
    }
  }
  if (clip->frameRate > 0 && (x1 - x0) / (clip->duration * clip->frameRate) >= 4) {
    for (int f = 0; f / clip->frameRate <= clip->duration + 1e-9; ++f) {
      const float fx = xAt(f / clip->frameRate);
      draw->AddLine(ImVec2(fx, top + rulerHeight - 2), ImVec2(fx, top + rulerHeight), IM_COL32(120, 120, 120, 255));
    }
  }
  const std::optional<Channel> selectedChannel = state.keyChannel;
  for (int row = 0; row < kChannelCount; ++row) {
    const Channel channel = kAllChannels[static_cast<std::size_t>(row)];
    const float ry = rowTop(row);
    draw->AddRectFilled(ImVec2(x0, ry), ImVec2(x1, ry + rowHeight - 1),
                        row % 2 ? IM_COL32(40, 42, 46, 255) : IM_COL32(46, 48, 53, 255));
    draw->AddText(ImVec2(x + 4, ry), IM_COL32(200, 200, 200, 255), channelLabel(channel));
    if (!sel->keys) continue;
    const auto& keys = sel->keys->keys(channel);
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const float kx = xAt(keys[k].time), cy = ry + rowHeight / 2 - 0.5f;
      if (k + 1 < keys.size() && keys[k].interpolation != KeyInterpolation::Step && channel != Channel::Drawing)
        draw->AddLine(ImVec2(kx, cy), ImVec2(xAt(keys[k + 1].time), cy), IM_COL32(110, 140, 170, 160), 1);
      const bool selected = selectedChannel == channel && std::abs(keys[k].time - state.keyTime) <= 1e-9;
      const ImU32 colour = selected                      ? IM_COL32(255, 255, 255, 255)
                           : channel == Channel::Drawing ? IM_COL32(250, 200, 60, 255)
                                                         : IM_COL32(120, 200, 255, 255);
      const float r = 5;
      draw->AddQuadFilled(ImVec2(kx, cy - r), ImVec2(kx + r, cy), ImVec2(kx, cy + r), ImVec2(kx - r, cy), colour);
      if (channel == Channel::Drawing) {
        char label[8];
        std::snprintf(label, sizeof label, "%d", static_cast<int>(keys[k].value));
        draw->AddText(ImVec2(kx + 6, ry), IM_COL32(250, 200, 60, 255), label);
      }
    }
  }
  // The playhead.
  const float px = xAt(sel->time);
  draw->AddLine(ImVec2(px, top), ImVec2(px, bottom), IM_COL32(255, 90, 70, 255), 2);

  // Input: one invisible button over the ruler and the rows.
  ImGui::SetCursorScreenPos(ImVec2(x0 - 6, top));
  ImGui::InvisibleButton("##dopesheet", ImVec2(x1 - x0 + 12, bottom - top),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const ImGuiIO& io = ImGui::GetIO();
  const bool hovered = ImGui::IsItemHovered();
  const int hoveredRow = io.MousePos.y >= rowTop(0)
                             ? std::min(kChannelCount - 1, static_cast<int>((io.MousePos.y - rowTop(0)) / rowHeight))
                             : -1;
  // The key under the mouse (within 6 px) in the hovered row.
  std::optional<double> keyUnder;
  if (hovered && hoveredRow >= 0 && sel->keys) {
    float best = 6;
    for (const Key& key : sel->keys->keys(kAllChannels[static_cast<std::size_t>(hoveredRow)])) {
      const float d = std::abs(xAt(key.time) - io.MousePos.x);
      if (d <= best) {
        best = d;
        keyUnder = key.time;
      }
    }
  }
  KeyDrag& drag = gestures(state).keyDrag;
  bool& scrubbing = gestures(state).scrubbing;
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    state.playClip = false;
    if (keyUnder) {
      const Channel channel = kAllChannels[static_cast<std::size_t>(hoveredRow)];
      state.keyChannel = channel;
      state.keyTime = *keyUnder;
      state.clipTime = *keyUnder;
      drag = {true, channel, *keyUnder, io.MousePos.x};
    } else {
      state.keyChannel.reset();
      scrubbing = true;
    }
  }
  if (scrubbing && ImGui::IsMouseDown(ImGuiMouseButton_Left)) state.clipTime = timeAt(io.MousePos.x);
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) scrubbing = false;
  if (drag.active && ImGui::IsMouseDown(ImGuiMouseButton_Left) && io.MousePos.x != drag.pressX) {
    // The moves of one drag merge into one step; a time another key holds is skipped over.
    const double to = timeAt(xAt(drag.from) + (io.MousePos.x - drag.pressX));
    const Channel channel = drag.channel;
    const double from = state.keyTime;
    if (std::abs(to - from) > 1e-9 &&
        editKeys(
            document, state, *sel, "move key",
            [&](const Clip& c, ViewTrack& track) { return authoring::moveKey(c, track, channel, from, to).ok(); },
            "move key")) {
      state.keyTime = to;
      state.clipTime = to;
    }
  }
  if (drag.active && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    drag.active = false;
    document.history().closeGesture();
  }
  if (hovered && hoveredRow >= 0 && !keyUnder && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
    const Channel channel = kAllChannels[static_cast<std::size_t>(hoveredRow)];
    const double t = timeAt(io.MousePos.x);
    const double value = sampled(sel->keys, channel, t);
    if (editKeys(document, state, *sel, "add key", [&](const Clip& c, ViewTrack& track) {
          return authoring::setKey(c, track, channel, {t, value, KeyInterpolation::Linear}).ok();
        })) {
      state.keyChannel = channel;
      state.keyTime = t;
      state.clipTime = t;
    }
  }
  if (hovered && keyUnder && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
    state.keyChannel = kAllChannels[static_cast<std::size_t>(hoveredRow)];
    state.keyTime = *keyUnder;
    ImGui::OpenPopup("key menu");
  }
  auto deleteSelectedKey = [&] {
    const Channel channel = *state.keyChannel;
    const double t = state.keyTime;
    editKeys(document, state, *sel, "delete key",
             [&](const Clip&, ViewTrack& track) { return authoring::removeKey(track, channel, t); });
    state.keyChannel.reset();
  };
  if (ImGui::BeginPopup("key menu")) {
    const Key* key =
        state.keyChannel && sel->keys ? authoring::findKey(*sel->keys, *state.keyChannel, state.keyTime) : nullptr;
    if (!key) {
      ImGui::CloseCurrentPopup();
    } else {
      ImGui::TextDisabled("%s key at %.2f s", channelLabel(*state.keyChannel), key->time);
      if (*state.keyChannel != Channel::Drawing) {
        for (KeyInterpolation mode : {KeyInterpolation::Step, KeyInterpolation::Linear, KeyInterpolation::Smooth}) {
          if (ImGui::MenuItem(std::string(keyInterpolationName(mode)).c_str(), nullptr, key->interpolation == mode)) {
            const Channel channel = *state.keyChannel;
            Key changed = *key;
            changed.interpolation = mode;
            editKeys(document, state, *sel, "set key interpolation", [&](const Clip& c, ViewTrack& track) {
              return authoring::setKey(c, track, channel, changed).ok();
            });
          }
        }
      }
      if (ImGui::MenuItem("Delete", shortcutLabel(ShortcutId::kDeleteKey).c_str())) deleteSelectedKey();
    }
    ImGui::EndPopup();
  }
  if (state.keyChannel && !io.WantTextInput && shortcutPressed(ShortcutId::kDeleteKey) && sel->keys &&
      authoring::findKey(*sel->keys, *state.keyChannel, state.keyTime))
    deleteSelectedKey();
  if (hovered) {
    if (keyUnder) {
      ImGui::SetTooltip("%s key at %.2f s: drag to move, right-click for interpolation, Del deletes",
                        channelLabel(kAllChannels[static_cast<std::size_t>(hoveredRow)]), *keyUnder);
    } else if (hoveredRow >= 0) {
      ImGui::SetTooltip("%s at %.2f s: click to scrub, double-click to add a key",
                        channelLabel(kAllChannels[static_cast<std::size_t>(hoveredRow)]), timeAt(io.MousePos.x));
    }
  }
  // The canvas shows the drawing the clip shows at this time (until a drawing is picked there).
  std::tuple<double, std::size_t, View>& shownAt = gestures(state).drawingShownAt;
  if (std::tuple(sel->time, sel->part, sel->view) != shownAt) {
    shownAt = {sel->time, sel->part, sel->view};
    state.selectedDrawing = static_cast<int>(sampleViewPose(clip->findPart(part.name), sel->view, sel->time).drawing);
  }
  return bottom - y;
}

void drawClipInspector(PanelContext& context) {
  const auto sel = selection(context);
  if (!sel) return;
  authoring::EditDocument& document = *context.document;
  EditorState& state = *context.state;
  const Project& project = document.project();
  const Clip& clip = *sel->clip;
  const std::string header = "Clip: " + clip.name;
  if (!ImGui::CollapsingHeader(header.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::PushID("clip inspector");
  const auto clipIndex = static_cast<std::size_t>(state.clip);
  auto editClip = [&](const std::string& label, const std::function<void(Clip&)>& change, const std::string& key) {
    authoring::editProject(
        document, label,
        [&](Project& p) {
          change(p.clips[clipIndex]);
          return true;
        },
        key);
  };
  // Renaming: typed into a buffer, applied on Enter or when the field is left (a valid, unused name).
  ClipRename& rename = gestures(state).rename;
  char(&name)[64] = rename.name;
  bool& typing = rename.typing;
  if (!typing) std::snprintf(name, sizeof name, "%s", clip.name.c_str());
  ImGui::SetNextItemWidth(px(160));
  ImGui::InputText("name", name, sizeof name);
  typing = ImGui::IsItemActive();
  if (ImGui::IsItemDeactivatedAfterEdit() && clip.name != name) {
    const std::string next = name;
    if (project.findClip(next)) {
      std::snprintf(name, sizeof name, "%s", clip.name.c_str());
    } else {
      const std::size_t problemsBefore = authoring::animationProblems(project).size();
      authoring::editProject(document, "rename clip", [&](Project& p) {
        p.clips[clipIndex].name = next;
        return authoring::animationProblems(p).size() <= problemsBefore;  // a valid name
      });
    }
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Letters, digits, '_', '-' and '.'; engines ask for clips by name");
  ImGui::SetNextItemWidth(px(160));
  dragValue(document, "duration (s)", "clip duration", clip.duration, 0.05, 600, "%.2f",
            "Seconds; it cannot be shorter than the last key", [&](Project& p, double duration) {
              // Keys past the new end would be outside the clip: the duration stops at the last key.
              Clip& c = p.clips[clipIndex];
              double lastKey = 0;
              for (const PartTracks& tracks : c.parts)
                for (const ViewTrack& track : tracks.views)
                  for (const auto& keys : track.channels)
                    if (!keys.empty()) lastKey = std::max(lastKey, keys.back().time);
              c.duration = std::max(duration, lastKey);
            });
  ImGui::SetNextItemWidth(px(160));
  dragValue(
      document, "frame rate", "clip frame rate", clip.frameRate, 0, 120, "%.1f",
      "Frames per second the clip time is held on (sprite timing); 0: continuous",
      [&](Project& p, double frameRate) { p.clips[clipIndex].frameRate = frameRate; }, 0.1f);
  ImGui::SetNextItemWidth(px(160));
  if (ImGui::BeginCombo("playback", std::string(clipModeName(clip.mode)).c_str())) {
    for (ClipMode mode : {ClipMode::Loop, ClipMode::PingPong, ClipMode::Once}) {
      if (ImGui::Selectable(std::string(clipModeName(mode)).c_str(), clip.mode == mode))
        editClip("set clip playback", [&](Clip& c) { c.mode = mode; }, {});
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  if (ImGui::Button("Delete clip")) {
    const std::string clipName = clip.name;
    authoring::editProject(document, "delete clip " + clipName,
                           [&](Project& p) { return authoring::removeClip(p, clipName); });
    state.clip = -1;
    state.keyChannel.reset();
    ImGui::PopID();
    return;
  }

  // The track of the selected part in the selected view.
  const Part& part = project.parts[sel->part];
  ImGui::Separator();
  ImGui::Text("%s in %s", part.name.c_str(), std::string(viewName(sel->view)).c_str());
  const PartTracks* tracks = clip.findPart(part.name);
  const ViewTrack* own = tracks ? &tracks->view(sel->view) : nullptr;
  const std::string shareLabel =
      own && own->sharedFrom ? "keys of " + std::string(viewName(*own->sharedFrom)) : std::string("own keys");
  ImGui::SetNextItemWidth(px(160));
  if (ImGui::BeginCombo("keys", shareLabel.c_str())) {
    if (ImGui::Selectable("own keys", !own || !own->sharedFrom)) {
      const std::string partName = part.name;
      const View view = sel->view;
      const Vec2 pivot = defaultPivot(document, sel->part, view);
      authoring::editProject(document, "own keys", [&](Project& p) {
        auto track = authoring::trackFor(p, p.clips[clipIndex], partName, view, pivot);
        if (!track) return false;
        (*track)->sharedFrom.reset();
        (*track)->mirrored = false;
        return true;
      });
    }
    for (View source : kAllViews) {
      if (source == sel->view) continue;
      const ViewTrack* sourceTrack = tracks ? &tracks->view(source) : nullptr;
      if (sourceTrack && sourceTrack->sharedFrom) continue;  // a shared track cannot be shared on
      const std::string label = "keys of " + std::string(viewName(source));
      if (ImGui::Selectable(label.c_str(), own && own->sharedFrom == source)) {
        const std::string partName = part.name;
        const View view = sel->view;
        const bool mirrored = own && own->mirrored;
        const Vec2 sourcePivot = defaultPivot(document, sel->part, source);
        authoring::editProject(document, "share keys", [&](Project& p) {
          Clip& c = p.clips[clipIndex];
          if (!authoring::trackFor(p, c, partName, source, sourcePivot)) return false;
          return authoring::shareTrack(p, c, partName, view, source, mirrored).ok();
        });
      }
    }
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("A view may play another view's keys (a mirrored pair: mirrored, x and rotation flip)");
  if (own && own->sharedFrom) {
    ImGui::SameLine();
    bool mirrored = own->mirrored;
    if (ImGui::Checkbox("mirrored", &mirrored)) {
      const std::string partName = part.name;
      const View view = sel->view, source = *own->sharedFrom;
      authoring::editProject(document, mirrored ? "mirror shared keys" : "unmirror shared keys", [&](Project& p) {
        return authoring::shareTrack(p, p.clips[clipIndex], partName, view, source, mirrored).ok();
      });
    }
  }
  // The pivot of this view's own track (also when it shares the channels).
  const Vec2 pivot =
      own && !own->empty() ? Vec2{own->pivotX, own->pivotY} : defaultPivot(document, sel->part, sel->view);
  double pivotXY[2] = {pivot.x, pivot.y};
  ImGui::SetNextItemWidth(px(160));
  const double lo = -4096, hi = 8192;
  if (ImGui::DragScalarN("pivot", ImGuiDataType_Double, pivotXY, 2, 0.5f, &lo, &hi, "%.1f",
                         ImGuiSliderFlags_AlwaysClamp)) {
    const std::string partName = part.name;
    const View view = sel->view;
    authoring::editProject(
        document, "move pivot",
        [&](Project& p) {
          auto track = authoring::trackFor(p, p.clips[clipIndex], partName, view, pivot);
          if (!track) return false;
          (*track)->pivotX = pivotXY[0];
          (*track)->pivotY = pivotXY[1];
          return true;
        },
        "pivot");
  }
  if (ImGui::IsItemDeactivated()) document.history().closeGesture();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Canvas pixels the rotation and scale turn about, in this view");

  // The channels at the clip time: editing a value keys it there.
  ImGui::TextDisabled("at %.2f s%s", sel->time, sel->keysView != sel->view ? " (the shared view's keys)" : "");
  const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit;
  if (ImGui::BeginTable("channels", 3, flags)) {
    ImGui::TableSetupColumn("channel");
    ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthFixed, 110);
    ImGui::TableSetupColumn("key", ImGuiTableColumnFlags_WidthFixed, 60);
    ImGui::TableHeadersRow();
    const int drawings = std::max(1, part.view(sel->keysView).drawingCount());
    for (Channel channel : kAllChannels) {
      ImGui::PushID(static_cast<int>(channel));
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted(channelLabel(channel));
      const Key* key = sel->keys ? authoring::findKey(*sel->keys, channel, sel->time) : nullptr;
      const double value = sampled(sel->keys, channel, sel->time);
      ImGui::TableSetColumnIndex(1);
      ImGui::SetNextItemWidth(-1);
      auto [rangeLo, rangeHi] = channelValueRange(channel);
      if (channel == Channel::Drawing) rangeHi = drawings - 1;
      const double speed = channel == Channel::X || channel == Channel::Y ? 0.5
                           : channel == Channel::Rotation                 ? 0.5
                           : channel == Channel::Drawing                  ? 0.05
                                                                          : 0.005;
      double edited = value;
      const std::string mergeKey = "key value " + std::string(channelName(channel));
      if (ImGui::DragScalar("##value", ImGuiDataType_Double, &edited, static_cast<float>(speed), &rangeLo, &rangeHi,
                            channel == Channel::Drawing ? "%.0f" : "%.3f", ImGuiSliderFlags_AlwaysClamp) &&
          edited != value) {
        const double t = sel->time;
        const KeyInterpolation interpolation = key ? key->interpolation : KeyInterpolation::Linear;
        editKeys(
            document, state, *sel, "key " + std::string(channelLabel(channel)),
            [&](const Clip& c, ViewTrack& track) {
              return authoring::setKey(c, track, channel, {t, edited, interpolation}).ok();
            },
            mergeKey);
        state.keyChannel = channel;
        state.keyTime = t;
      }
      if (ImGui::IsItemDeactivated()) document.history().closeGesture();
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Drag or Ctrl+click to type: sets a key at the clip time");
      ImGui::TableSetColumnIndex(2);
      if (key) {
        if (ImGui::SmallButton("unkey")) {
          const double t = sel->time;
          editKeys(document, state, *sel, "delete key",
                   [&](const Clip&, ViewTrack& track) { return authoring::removeKey(track, channel, t); });
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Delete the key at the clip time");
      } else if (ImGui::SmallButton("key")) {
        const double t = sel->time;
        editKeys(document, state, *sel, "add key", [&](const Clip& c, ViewTrack& track) {
          return authoring::setKey(c, track, channel, {t, value, KeyInterpolation::Linear}).ok();
        });
        state.keyChannel = channel;
        state.keyTime = t;
      } else if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Key the current value at the clip time");
      }
      ImGui::PopID();
    }
    ImGui::EndTable();
  }
  ImGui::PopID();
}

}  // namespace standee::ui
