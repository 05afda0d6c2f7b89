#include "import_dialog.h"

#include "ui_scale.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "file_browser.h"
#include "key_presses.h"

namespace standee::ui {

void ImportDialog::open(const std::filesystem::path& source, const authoring::EditDocument* document, bool reimport,
                        std::vector<std::filesystem::path> sheets) {
  openRequested_ = true;
  sheets_ = std::move(sheets);
  if (!source.empty()) std::snprintf(source_, sizeof source_, "%s", source.c_str());
  const bool canReimport = document && !document->path().empty();
  mode_ = reimport && canReimport ? Mode::Reimport : Mode::NewProject;
  if (target_[0] == 0 || !source.empty()) {
    // A new project beside the art: "<art>.json" next to the folder or file.
    std::filesystem::path art = source.empty() ? std::filesystem::current_path() / "character" : source;
    if (art.filename().empty()) art = art.parent_path();
    std::snprintf(target_, sizeof target_, "%s", (art.parent_path() / (art.stem().string() + ".json")).c_str());
  }
  previewKey_.clear();
  art_.reset();
  plan_.reset();
}

void ImportDialog::refresh(const authoring::EditDocument* document) {
  authoring::ImportOptions options;
  options.namePattern = pattern_;
  options.gridColumns = gridColumns_;
  options.sheets = sheets_;
  std::error_code ec;
  if (source_[0] == 0 || !std::filesystem::exists(source_, ec)) {
    art_.reset();
  } else {
    art_ = authoring::readArt(source_, options);
  }
  plan_.reset();
  planForVersion_ = ~std::uint64_t{0};
  (void)document;
}

std::optional<ImportDialog::Choice> ImportDialog::draw(const authoring::EditDocument* document, double now) {
  if (openRequested_) {
    ImGui::OpenPopup("Import art");
    openRequested_ = false;
  }
  visible_ = false;
  std::optional<Choice> choice;
  // Centred every frame: the dialog grows as the preview fills in and must stay on screen.
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  if (!ImGui::BeginPopupModal("Import art", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return choice;
  visible_ = true;

  ImGui::TextUnformatted("Art to import: a layer folder (DIR/<part>/<view>.png), sprite sheets (DIR/<part>.png or");
  ImGui::TextUnformatted(
      "one .png; rows = views), an atlas (.json), an OpenRaster file (.ora: Krita, GIMP, MyPaint) or a");
  ImGui::TextUnformatted("Photoshop document (.psd: Photoshop, Clip Studio Paint, Krita, Procreate, Affinity).");
  ImGui::SetNextItemWidth(px(560));
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  ImGui::InputText("##source", source_, sizeof source_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Type a path, pick one below, or drop the art on the window");
  drawFileBrowser("##browse", source_, sizeof source_, {".psd", ".ora", ".json", ".png"}, true, 96);

  ImGui::SetNextItemWidth(px(260));
  ImGui::InputTextWithHint("name pattern", "automatic: {part}/{view} and the usual separators", pattern_,
                           sizeof pattern_);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "How atlas frame names and OpenRaster and PSD layer paths (group/layer) name a part and a view:\n"
        "{part} {view} {frame} {*}, e.g. \"{part}/{view}\" or \"{*} ({part}) {view}\".\n"
        "A \".joint-<view>\" suffix marks a joint mask.");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(px(90));
  if (ImGui::InputInt("sheet columns", &gridColumns_)) gridColumns_ = std::clamp(gridColumns_, 0, 4096);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Grid sprite sheets: frames per row (0 = square cells, side = sheet height / 8)");

  // Recompute the preview once the inputs stop changing for a quarter second.
  const std::string key = std::string(source_) + "\n" + pattern_ + "\n" + std::to_string(gridColumns_);
  if (key != pendingKey_) {
    pendingKey_ = key;
    pendingSince_ = now;
  }
  if (key != previewKey_ && now - pendingSince_ > 0.25) {
    previewKey_ = key;
    refresh(document);
  }

  ImGui::Separator();
  const authoring::ArtSet* art = art_ && art_->ok() ? &art_->value() : nullptr;
  if (!art_) {
    ImGui::TextDisabled(source_[0] ? "(reading...)" : "(choose the art)");
  } else if (!art_->ok()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", art_->error().message().c_str());
    ImGui::PopStyleColor();
  } else {
    ImGui::Text("%s, canvas %dx%d: %zu parts, %d drawings (+%d frames), %d joint masks%s%s",
                std::string(authoring::artFormatName(art->format)).c_str(), art->stack.canvasWidth,
                art->stack.canvasHeight, art->stack.parts.size(), art->drawingsFound(), art->extraFrames,
                art->masksFound, art->patternUsed.empty() ? "" : ", names ", art->patternUsed.c_str());
    if (ImGui::BeginTable(
            "##preview", kViewCount + 1,
            ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit,
            ImVec2(px(720), std::min(150.0f, 26.0f + 20.0f * static_cast<float>(art->stack.parts.size()))))) {
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableSetupColumn("part", ImGuiTableColumnFlags_WidthFixed, 110);
      static constexpr const char* kShort[kViewCount] = {"F", "FR", "R", "RR", "B", "RL", "L", "FL"};
      for (View v : kAllViews) ImGui::TableSetupColumn(kShort[viewIndex(v)], ImGuiTableColumnFlags_WidthFixed, 62);
      ImGui::TableHeadersRow();
      for (const auto& part : art->stack.parts) {
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextUnformatted(part.name.c_str());
        for (View v : kAllViews) {
          ImGui::TableSetColumnIndex(1 + viewIndex(v));
          const auto& layer = part.views[static_cast<std::size_t>(viewIndex(v))];
          if (!layer) {
            ImGui::TextColored(ImVec4(1.0f, 0.7f, 0.3f, 1.0f), "missing");
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("No drawing: the part will be absent in this view");
            continue;
          }
          // Green: both joint masks come with the art; white: to be painted (or proposed) later.
          const int masks = layer->jointMasks[0].has_value() + layer->jointMasks[1].has_value();
          const ImVec4 colour = masks == 2 ? ImVec4(0.5f, 0.9f, 0.5f, 1.0f) : ImVec4(0.9f, 0.9f, 0.9f, 1.0f);
          const std::size_t frames = part.frames[static_cast<std::size_t>(viewIndex(v))].size();
          if (frames > 0)
            ImGui::TextColored(colour, "%dx%d+%zu", layer->drawing.width, layer->drawing.height, frames);
          else
            ImGui::TextColored(colour, "%dx%d", layer->drawing.width, layer->drawing.height);
          if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s: %dx%d at %d,%d on the canvas; %d of 2 joint masks imported; %zu further frames",
                              std::string(viewName(v)).c_str(), layer->drawing.width, layer->drawing.height,
                              layer->rect.x, layer->rect.y, masks, frames);
        }
      }
      ImGui::EndTable();
    }
    if (!art->warnings.empty()) {
      ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.4f, 1.0f), "%zu warning(s):", art->warnings.size());
      if (ImGui::BeginChild("##warnings",
                            ImVec2(px(720), std::min(90.0f, 18.0f * static_cast<float>(art->warnings.size()) + 8)),
                            true)) {
        for (const Warning& w : art->warnings) ImGui::TextUnformatted(w.message().c_str());
      }
      ImGui::EndChild();
    }
  }

  ImGui::Separator();
  const bool canReimport = document && !document->path().empty();
  if (ImGui::RadioButton("New project", mode_ == Mode::NewProject)) mode_ = Mode::NewProject;
  ImGui::SameLine();
  ImGui::BeginDisabled(!canReimport);
  if (ImGui::RadioButton("Re-import into the open project", mode_ == Mode::Reimport)) mode_ = Mode::Reimport;
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip(canReimport ? "Replaces the drawings and keeps masks, pins, settings and the λ and draw orders\n"
                                    "set by hand; automatic λ follows the new drawings; masks and pins move with a\n"
                                    "drawing whose trim moved. One undo step."
                                  : "Open (and save) a project first");
  if (mode_ == Mode::NewProject) {
    ImGui::SetNextItemWidth(px(560));
    ImGui::InputText("project file", target_, sizeof target_);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The new project; drawings are written beside it in drawings/");
  } else if (art && canReimport) {
    if (!plan_ || planForVersion_ != document->history().version()) {
      plan_ = authoring::planReimport(*document, *art);
      planForVersion_ = document->history().version();
    }
    if (plan_->ok()) {
      ImGui::TextWrapped("Into %s: %s", document->path().filename().c_str(), plan_->value().summary().c_str());
      for (const Warning& w : plan_->value().warnings) ImGui::TextDisabled("%s", w.message().c_str());
    } else {
      ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", plan_->error().message().c_str());
    }
  }

  // Only a preview of what is typed now can be confirmed.
  const bool ready = art != nullptr && key == previewKey_ &&
                     (mode_ == Mode::NewProject ? target_[0] != 0 : canReimport && plan_ && plan_->ok());
  ImGui::BeginDisabled(!ready);
  const bool confirm =
      ImGui::Button(mode_ == Mode::NewProject ? "Import" : "Re-import") || (ready && keys::take(GLFW_KEY_ENTER));
  ImGui::EndDisabled();
  if (confirm && ready) {
    Choice c;
    c.mode = mode_;
    c.source = source_;
    c.target = target_;
    c.options.namePattern = pattern_;
    c.options.gridColumns = gridColumns_;
    c.options.sheets = sheets_;
    choice = std::move(c);
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel") || keys::take(GLFW_KEY_ESCAPE)) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
  return choice;
}

}  // namespace standee::ui
