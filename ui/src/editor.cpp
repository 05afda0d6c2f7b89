#include "standee/ui/editor.h"

#include "native_dialog.h"
#include "ui_scale.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <set>
#include <tuple>

#include "editor_state.h"
#include "file_browser.h"
#include "import_dialog.h"
#include "key_presses.h"
#include "panels/layout.h"
#include "recent_files.h"
#include "shortcuts.h"
#include "standee/authoring/build/package_export.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/build_staging.h"
#include "standee/authoring/document/project_edits.h"
#include "standee/authoring/import/import_art.h"
#include "standee/authoring/import/reimport.h"
#include "standee/authoring/mesh/mesh_build.h"
#include "standee/render/gl.h"
#include "standee/render/scene_renderer.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/package.h"
#include "standee/runtime/project_json.h"

namespace standee::ui {
namespace {

/// A font with the Greek letters the parameters are named by (λ, ζ, ξ, δ), which ImGui's built-in
/// font lacks: the one fontconfig picks for a sans-serif with λ, else DejaVu Sans where Debian
/// puts it, else none (the built-in font; the names then read "?").
std::string findUiFont() {
  if (std::FILE* pipe = ::popen("fc-match -f '%{file}' 'sans-serif:charset=3bb 3b6 3be 3b4' 2>/dev/null", "r")) {
    char path[1024] = {};
    const std::size_t n = std::fread(path, 1, sizeof path - 1, pipe);
    ::pclose(pipe);
    const std::string file(path, n);
    std::error_code ec;
    if (file.size() > 4 && (file.ends_with(".ttf") || file.ends_with(".otf")) && std::filesystem::exists(file, ec))
      return file;
  }
  const char* debian = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::error_code ec;
  return std::filesystem::exists(debian, ec) ? debian : "";
}

/// Fonts rasterised at the scale (crisp, not stretched) and the style's sizes scaled from the
/// defaults; `rebuild`: the GL font texture is made again (after start-up).
void applyUiScale(float scale, const std::string& fontFile, bool rebuild) {
  static const ImWchar ranges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2190, 0x21FF, 0x2200, 0x22FF, 0};
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  ImFont* font =
      fontFile.empty() ? nullptr : io.Fonts->AddFontFromFileTTF(fontFile.c_str(), 15.0f * scale, nullptr, ranges);
  if (!font) {
    ImFontConfig config;
    config.SizePixels = 13.0f * scale;
    io.Fonts->AddFontDefault(&config);
  }
  ImGuiStyle style;
  ImGui::StyleColorsDark(&style);
  style.WindowRounding = 0;
  style.ScaleAllSizes(scale);
  ImGui::GetStyle() = style;
  uiScale() = scale;
  if (rebuild) {
    ImGui_ImplOpenGL3_DestroyFontsTexture();
    ImGui_ImplOpenGL3_CreateFontsTexture();
  }
}

enum class PathDialog { None, Open, SaveAs, Export };

/// What to do once the artist has answered "save changes?".
enum class Pending { None, Quit, New, Open, Import };

std::string fileLabel(const authoring::EditDocument& document) {
  return document.path().empty() ? std::string("untitled") : document.path().filename().string();
}

}  // namespace

struct Editor::Impl {
  std::string uiFont;  // the font file the UI is drawn with (findUiFont)
  render::Window* window = nullptr;
  EditorOptions options;
  std::unique_ptr<render::SceneRenderer> renderer;
  render::RenderTarget previewTarget;
  std::unique_ptr<authoring::EditDocument> document;
  DocumentTextures textures;
  EditorState state;
  std::vector<DrawItem> drawList;
  BuildJob build;
  std::optional<authoring::AutoLambda> autoLambda;
  std::vector<Problem> loadProblems, buildProblems, otherProblems, problems;
  std::tuple<const void*, int, bool, std::size_t, std::size_t, std::size_t> problemsKey{};
  EditorActions actions;
  /// A command with a shortcut: its menu label (Undo names its step), when it can run, and what
  /// it does.
  struct Action {
    ShortcutId id;
    std::function<std::string()> label;
    std::function<bool()> enabled;
    std::function<void()> run;
  };
  std::vector<Action> actionTable;

  // Dialogs.
  PathDialog pathDialog = PathDialog::None;
  NativeDialog nativeDialog;  // the desktop's file dialog, when there is one (native_dialog.h)
  PathDialog nativeDialogKind = PathDialog::None;
  bool openPathPopup = false;
  char pathBuffer[1024] = {};
  ImportDialog importDialog;
  ImportDialog::Choice pendingImport;
  std::string message;  // shown in a modal until dismissed
  std::string messageTitle;
  Pending pending = Pending::None;
  std::filesystem::path pendingPath;
  bool openConfirm = false;
  std::filesystem::path recoveryOffer;
  bool showHelp = false;
  bool quit = false;

  // Bookkeeping.
  double lastTime = 0;
  long long benchStrokeFrames = 0;  // frames of the benchmark stroke so far
  double lastAutosave = 0;
  std::uint64_t autosavedVersion = 0;
  std::uint64_t syncedRevision = ~std::uint64_t{0};
  bool builtIsStale = false;  // edits the built character does not have yet (a staged build follows)
  double lastEditTime = 0;    // of the last mask or pin edit: staged builds wait for a pause
  std::string title;

  // ---- Documents -------------------------------------------------------------------------------

  std::filesystem::path recoveryFile() const { return document->recoveryPath(stateFolder()); }

  void adopt(std::unique_ptr<authoring::EditDocument> next) {
    build.stop();
    build.clearFindings();
    textures.clear();
    document = std::move(next);
    state.selectedPart = 0;
    autoLambda.reset();
    syncedRevision = ~std::uint64_t{0};
    autosavedVersion = document->history().version();
    builtIsStale = false;
    loadProblems.clear();
    problemsKey = {};
    for (const Error& e : document->problems()) loadProblems.push_back({"load", e.message(), -1, std::nullopt});
    for (const Warning& w : document->warnings())
      loadProblems.push_back({"load", "warning: " + w.message(), -1, std::nullopt});
    buildProblems.clear();
    textures.sync(*document);
    if (!document->path().empty()) build.start(document->project(), document->path());
  }

  Status openNow(const std::filesystem::path& path) {
    auto loaded = authoring::EditDocument::load(path);
    if (!loaded) {
      showMessage("Cannot open project", loaded.error().message());
      return loaded.error();
    }
    adopt(std::make_unique<authoring::EditDocument>(std::move(*loaded)));
    rememberRecentFile(path);
    std::snprintf(pathBuffer, sizeof pathBuffer, "%s", path.c_str());
    if (std::filesystem::exists(recoveryFile())) recoveryOffer = recoveryFile();
    return Done{};
  }

  /// Imports art (any source import_art.h reads) into a new project and opens it.
  void importNow(const ImportDialog::Choice& choice) {
    std::error_code ec;
    if (std::filesystem::exists(choice.target, ec)) {
      showMessage("Cannot import", displayPath(choice.target) +
                                       " already exists: choose another project file, or open it and re-import "
                                       "(File > Re-import Art) to update its drawings");
      return;
    }
    auto imported = authoring::importArt(choice.source, choice.target, choice.options);
    if (!imported) {
      showMessage("Cannot import", imported.error().message());
      return;
    }
    if (openNow(choice.target)) {
      for (const Warning& w : imported->warnings)
        otherProblems.push_back({"import", "warning: " + w.message(), -1, std::nullopt});
    }
  }

  /// Replaces the open project's drawings with the art's, keeping the artist's work: one undo step.
  void reimportNow(const ImportDialog::Choice& choice) {
    if (!document) return;
    auto art = authoring::readArt(choice.source, choice.options);
    if (!art) {
      showMessage("Cannot re-import", art.error().message());
      return;
    }
    auto plan = authoring::planReimport(*document, *art);
    if (!plan) {
      showMessage("Cannot re-import", plan.error().message());
      return;
    }
    const std::string summary = plan->summary();
    std::vector<Warning> warnings = art->warnings;
    warnings.insert(warnings.end(), plan->warnings.begin(), plan->warnings.end());
    if (Status applied = authoring::applyReimport(*document, std::move(*plan)); !applied) {
      showMessage("Cannot re-import", applied.error().message());
      return;
    }
    for (const Warning& w : warnings) otherProblems.push_back({"import", "warning: " + w.message(), -1, std::nullopt});
    showMessage("Re-imported",
                summary + ". Undo (" + shortcutLabel(ShortcutId::kUndo) + ") brings the previous art back.");
  }

  /// A dropped or chosen path: a project opens, art goes to the import dialog.
  void openOrImport(const std::filesystem::path& path) {
    std::error_code ec;
    const bool project = std::filesystem::is_regular_file(path, ec) && path.extension() == ".json" &&
                         !authoring::detectArtFormat(path).ok();
    if (project) {
      guarded(Pending::Open, path);
      return;
    }
    // A .json that reads as an atlas, or any other art: preview it first.
    importDialog.open(path, document.get(), document && !document->path().empty());
  }

  /// Files dropped on the window: one is opened or previewed for import; several sprite sheets of
  /// one folder are previewed as one character (a sheet per part); of anything else the first is
  /// taken and the rest named as left out.
  void dropped(const std::vector<std::filesystem::path>& paths) {
    if (paths.empty()) return;
    const bool sheets = paths.size() > 1 && std::all_of(paths.begin(), paths.end(), [&](const auto& p) {
                          std::error_code ec;
                          return p.extension() == ".png" && p.parent_path() == paths.front().parent_path() &&
                                 std::filesystem::is_regular_file(p, ec);
                        });
    if (sheets) {
      importDialog.open(paths.front().parent_path(), document.get(), document && !document->path().empty(), paths);
      return;
    }
    openOrImport(paths.front());
    if (paths.size() > 1) {
      std::string rest;
      for (std::size_t i = 1; i < paths.size(); ++i) rest += "\n" + displayPath(paths[i]);
      showMessage("Several files dropped", "Took " + displayPath(paths.front()) +
                                               "; one project or one piece of art at a time (several sprite "
                                               "sheets of one folder import together). Left out:" +
                                               rest);
    }
  }

  void newNow() {
    adopt(std::make_unique<authoring::EditDocument>());
    if (std::filesystem::exists(recoveryFile())) recoveryOffer = recoveryFile();
  }

  /// Runs `action` now, or after asking to save when the document has unsaved changes.
  void guarded(Pending action, const std::filesystem::path& path = {}) {
    if (document && document->dirty()) {
      pending = action;
      pendingPath = path;
      openConfirm = true;
      return;
    }
    runPending(action, path);
  }

  void runPending(Pending action, const std::filesystem::path& path) {
    if (document && !document->dirty()) removeRecovery();
    switch (action) {
      case Pending::Quit:
        quit = true;
        break;
      case Pending::New:
        newNow();
        break;
      case Pending::Open:
        (void)openNow(path);
        break;
      case Pending::Import:
        importNow(pendingImport);
        break;
      case Pending::None:
        break;
    }
  }

  void removeRecovery() {
    if (!document) return;
    std::error_code ec;
    std::filesystem::remove(recoveryFile(), ec);
  }

  bool saveTo(const std::optional<std::filesystem::path>& as) {
    if (!document) return false;
    if (!as && document->path().empty()) {
      askPath(PathDialog::SaveAs);
      return false;
    }
    const auto oldRecovery = recoveryFile();
    const Status saved = as ? document->saveAs(*as) : document->save();
    if (!saved) {
      showMessage("Cannot save", saved.error().message() + "\n\nNothing was lost: the document is still open.");
      return false;
    }
    std::error_code ec;
    std::filesystem::remove(oldRecovery, ec);
    removeRecovery();
    rememberRecentFile(document->path());
    autosavedVersion = document->history().version();
    // The saved files are what the build reads (and export packages): build them. Unchanged
    // transitions come from the cache, so this is quick when only parameters changed.
    builtIsStale = false;
    build.start(document->project(), document->path());
    return true;
  }

  void exportTo(const std::filesystem::path& target) {
    if (!document || document->path().empty() || document->dirty()) {
      showMessage("Cannot export", "Save the project first: the package is made from the saved and built files.");
      return;
    }
    auto bytes = authoring::exportPackage(document->path());
    if (!bytes) {
      showMessage("Cannot export", bytes.error().message());
      return;
    }
    if (Status s = authoring::writeFileAtomic(target, *bytes); !s) {
      showMessage("Cannot export", s.error().message());
      return;
    }
    // Validation: the package must load the way an engine loads it.
    auto loaded = loadCharacter(target);
    if (!loaded) {
      showMessage("Export check failed", loaded.error().message());
      return;
    }
    int morphs = 0, fades = 0, crossFades = 0;
    for (const auto& t : loaded->transitions) {
      morphs += t.kind == TransitionKind::Morph;
      crossFades += t.kind == TransitionKind::CrossFade;
      fades += t.kind == TransitionKind::FadeIn || t.kind == TransitionKind::FadeOut;
    }
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s\n%.1f MB, %zu parts; it loads back as an engine loads it.\n"
                  "Transitions: %d morphs, %d fades, %d cross-fades (cross-fades are transitions that could\n"
                  "not be certified; the problems panel lists them).",
                  displayPath(target).c_str(), static_cast<double>(bytes->size()) / 1e6, loaded->project.parts.size(),
                  morphs, fades, crossFades);
    showMessage("Exported", line);
  }

  void showMessage(std::string titleText, std::string text) {
    messageTitle = std::move(titleText);
    message = std::move(text);
  }

  /// What a chosen path does, from the built-in dialog or the desktop's.
  void choosePath(PathDialog kind, const std::filesystem::path& path) {
    if (kind == PathDialog::Open) guarded(Pending::Open, path);
    if (kind == PathDialog::SaveAs) saveTo(path);
    if (kind == PathDialog::Export) exportTo(path);
  }

  void askPath(PathDialog kind) {
    if (nativeDialog.running()) return;  // the desktop's dialog is open already
    if (const auto program = nativeDialogProgram(); !program.empty()) {
      NativeDialogRequest request;
      request.save = kind != PathDialog::Open;
      request.title = kind == PathDialog::Open     ? "Open a Standee project"
                      : kind == PathDialog::SaveAs ? "Save the project as"
                                                   : "Export the character package";
      request.filterName = kind == PathDialog::Export ? "Standee character package" : "Standee project";
      request.extensions = {kind == PathDialog::Export ? ".stdpkg" : ".json"};
      request.start = std::filesystem::path(pathBuffer);
      if (nativeDialog.start(program, request)) {
        nativeDialogKind = kind;
        return;
      }
    }
    pathDialog = kind;
    openPathPopup = true;
    if (kind == PathDialog::Export && document && !document->path().empty()) {
      auto target = document->path();
      target.replace_extension(".stdpkg");
      std::snprintf(pathBuffer, sizeof pathBuffer, "%s", target.c_str());
    }
  }

  // ---- Per frame -------------------------------------------------------------------------------

  void afterEdits() {
    if (!document) return;
    const bool masksChanged = textures.sync(*document), projectChanged = syncedRevision != document->projectRevision();
    textures.syncFrames(build.character());
    if (projectChanged || masksChanged) {
      syncedRevision = document->projectRevision();
      if (masksChanged || !build.syncRigParameters(document->project())) {
        builtIsStale = build.character() != nullptr || build.running();
        lastEditTime = glfwGetTime();
      }
    }
  }

  /// Builds the document as it is (unsaved edits through authoring::stageForBuild) once the
  /// artist pauses (0.4 s without a mask or pin edit, no button held).
  void buildEditsWhenIdle(double now) {
    if (!builtIsStale || !document || document->path().empty() || build.running()) return;
    if (now - lastEditTime < 0.4 || ImGui::IsMouseDown(ImGuiMouseButton_Left)) return;
    builtIsStale = false;
    auto input = authoring::stageForBuild(*document);
    if (!input) {
      otherProblems.push_back({"build", "cannot stage the edits: " + input.error().message(), -1, {}});
      return;
    }
    if (input->staged) stagingFolders.insert(input->projectFile.parent_path());
    build.start(input->project, input->projectFile);
  }

  /// The staged copies this session made (derived data: unsaved work is in the recovery file).
  std::set<std::filesystem::path> stagingFolders;
  void removeStagingFolders() {
    for (const auto& folder : stagingFolders) {
      std::error_code ignored;
      std::filesystem::remove_all(folder, ignored);
    }
    stagingFolders.clear();
  }

  void autosave(double now) {
    if (!document || !document->dirty() || document->history().version() == autosavedVersion) return;
    if (now - lastAutosave < options.autosaveSeconds) return;
    lastAutosave = now;
    autosavedVersion = document->history().version();
    if (Status s = document->writeRecovery(recoveryFile()); !s)
      otherProblems.push_back({"autosave", "autosave failed: " + s.error().message(), -1, std::nullopt});
  }

  void updateTitle() {
    std::string next = "Standee";
    if (document) next = fileLabel(*document) + (document->dirty() ? " *" : "") + " - Standee";
    if (next != title) {
      title = next;
      glfwSetWindowTitle(window->handle(), title.c_str());
    }
  }

  /// Rebuilt only when one of its sources changed, not every frame.
  void collectProblems() {
    const auto key =
        std::make_tuple(static_cast<const void*>(document.get()), build.findingsVersion(), build.running(),
                        std::hash<std::string>{}(build.problem()), loadProblems.size(), otherProblems.size());
    if (key == problemsKey) return;
    problemsKey = key;
    buildProblems.clear();
    if (!document) {
      problems.clear();
      return;
    }
    const auto& findings = build.findings();
    const bool problemListed = std::any_of(findings.begin(), findings.end(),
                                           [&](const BuildFinding& f) { return f.message == build.problem(); });
    if (!build.running() && !build.problem().empty() && build.problem() != "not built yet" && !problemListed)
      buildProblems.push_back({"build", build.problem(), -1, std::nullopt});
    // Errors first, then the cross-fades, then the warnings (as the build reports them).
    for (const BuildFinding& f : findings) {
      const std::string prefix = f.kind == BuildFinding::Kind::Warning ? "warning: " : "";
      const bool located = f.part >= 0 && static_cast<std::size_t>(f.part) < document->project().parts.size();
      buildProblems.push_back({"build", prefix + f.message, located ? f.part : -1,
                               located ? std::optional<View>(f.view) : std::nullopt, f.drawing});
    }
    problems.clear();
    for (const auto* list : {&loadProblems, &buildProblems, &otherProblems})
      problems.insert(problems.end(), list->begin(), list->end());
  }

  void drawMenuBar() {
    if (!ImGui::BeginMainMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
      menuItem(ShortcutId::kNew);
      menuItem(ShortcutId::kOpen);
      menuItem(ShortcutId::kImport);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "A new project from a layer folder DIR/<part>/<view>.png, sprite sheets, a JSON atlas\n"
            "(TexturePacker, Aseprite), an OpenRaster file (Krita, GIMP, MyPaint) or a Photoshop document;\n"
            "you can also drop art or a project file onto the window");
      menuItem(ShortcutId::kReimport);
      if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("Update the drawings from changed art, keeping masks, pins, lambda and settings");
      if (ImGui::BeginMenu("Open Recent")) {
        const auto recent = loadRecentFiles();
        if (recent.empty()) ImGui::TextDisabled("(none)");
        for (const auto& path : recent) {
          if (ImGui::MenuItem(path.c_str())) guarded(Pending::Open, path);
        }
        ImGui::EndMenu();
      }
      ImGui::Separator();
      menuItem(ShortcutId::kSave);
      menuItem(ShortcutId::kSaveAs);
      menuItem(ShortcutId::kExport);
      ImGui::Separator();
      menuItem(ShortcutId::kQuit);
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
      menuItem(ShortcutId::kUndo);
      menuItem(ShortcutId::kRedo);
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Build")) {
      menuItem(ShortcutId::kRebuild);
      if (ImGui::MenuItem("Cancel build", nullptr, false, build.running())) build.cancel();
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Help")) {
      menuItem(ShortcutId::kHelp);
      ImGui::EndMenu();
    }
    if (document) {
      ImGui::SameLine(0, 24);
      ImGui::TextDisabled("%s%s  (%zu parts)",
                          document->path().empty() ? "untitled" : displayPath(document->path()).c_str(),
                          document->dirty() ? " - unsaved changes" : "", document->project().parts.size());
    }
    ImGui::EndMainMenuBar();
  }

  void drawDialogs() {
    if (auto choice = importDialog.draw(document.get(), glfwGetTime())) {
      if (choice->mode == ImportDialog::Mode::Reimport) {
        reimportNow(*choice);
      } else {
        pendingImport = *choice;
        guarded(Pending::Import, choice->source);
      }
    }
    if (const auto chosen = nativeDialog.poll(); chosen && !chosen->empty()) choosePath(nativeDialogKind, *chosen);
    if (openPathPopup) {
      ImGui::OpenPopup("Choose file");
      openPathPopup = false;
    }
    if (ImGui::BeginPopupModal("Choose file", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      const char* prompt = pathDialog == PathDialog::Open     ? "Open project (.json):"
                           : pathDialog == PathDialog::SaveAs ? "Save the project as (.json; drawings are copied):"
                                                              : "Export the character package to (.stdpkg):";
      ImGui::TextUnformatted(prompt);
      ImGui::SetNextItemWidth(px(560));
      if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
      const bool entered =
          ImGui::InputText("##path", pathBuffer, sizeof pathBuffer, ImGuiInputTextFlags_EnterReturnsTrue);
      const std::vector<std::string> extensions =
          pathDialog == PathDialog::Export ? std::vector<std::string>{".stdpkg"} : std::vector<std::string>{".json"};
      const bool picked = drawFileBrowser("##files", pathBuffer, sizeof pathBuffer, extensions, false, 180).picked;
      const char* verb = pathDialog == PathDialog::Open ? "Open" : pathDialog == PathDialog::SaveAs ? "Save" : "Export";
      if (ImGui::Button(verb) || entered || picked) {
        ImGui::CloseCurrentPopup();
        choosePath(pathDialog, std::filesystem::path(pathBuffer));
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel") || keys::take(GLFW_KEY_ESCAPE)) ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }

    if (openConfirm) {
      ImGui::OpenPopup("Unsaved changes");
      openConfirm = false;
    }
    if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::Text("Save the changes to %s first?", document ? fileLabel(*document).c_str() : "the project");
      if (ImGui::Button("Save (S)") || keys::pressed(GLFW_KEY_S)) {
        ImGui::CloseCurrentPopup();
        if (saveTo(std::nullopt)) runPending(pending, pendingPath);
      }
      ImGui::SameLine();
      if (ImGui::Button("Don't save (N)") || keys::pressed(GLFW_KEY_N)) {
        ImGui::CloseCurrentPopup();
        removeRecovery();  // the artist chose to drop them
        runPending(pending, pendingPath);
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel (Esc)") || keys::pressedAny(GLFW_KEY_ESCAPE)) {
        ImGui::CloseCurrentPopup();
        pending = Pending::None;
      }
      ImGui::EndPopup();
    }

    if (!recoveryOffer.empty()) ImGui::OpenPopup("Recover unsaved work");
    if (ImGui::BeginPopupModal("Recover unsaved work", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::TextUnformatted("Standee did not close cleanly last time. An autosave of this project has");
      ImGui::TextUnformatted("changes that were never saved:");
      ImGui::TextDisabled("%s", recoveryOffer.c_str());
      if (ImGui::Button("Restore (R)") || keys::pressed(GLFW_KEY_R)) {
        auto restored = authoring::EditDocument::loadRecovery(recoveryOffer);
        ImGui::CloseCurrentPopup();
        if (restored) {
          adopt(std::make_unique<authoring::EditDocument>(std::move(*restored)));
          builtIsStale = true;
        } else {
          showMessage("Cannot restore", restored.error().message() + "\n\nThe autosave is kept.");
        }
        recoveryOffer.clear();
      }
      ImGui::SameLine();
      if (ImGui::Button("Discard (D)") || keys::pressed(GLFW_KEY_D)) {
        std::error_code ec;
        std::filesystem::remove(recoveryOffer, ec);
        recoveryOffer.clear();
        ImGui::CloseCurrentPopup();
      }
      ImGui::EndPopup();
    }

    if (!message.empty()) ImGui::OpenPopup("##message");
    if (ImGui::BeginPopupModal("##message", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::TextUnformatted(messageTitle.c_str());
      ImGui::Separator();
      ImGui::TextUnformatted(message.c_str());
      if (ImGui::Button("OK") || keys::take(GLFW_KEY_ENTER)) {
        message.clear();
        ImGui::CloseCurrentPopup();
      }
      ImGui::EndPopup();
    }

    if (showHelp) {
      ImGui::SetNextWindowSize(ImVec2(px(560), 0), ImGuiCond_Appearing);
      if (ImGui::Begin("Help", &showHelp, ImGuiWindowFlags_NoCollapse)) {
        ImGui::TextUnformatted("Shortcuts");
        ImGui::Separator();
        if (ImGui::BeginTable("keys", 2)) {
          for (const Shortcut& shortcut : shortcuts()) {
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            ImGui::TextUnformatted(shortcutLabel(shortcut.id, true).c_str());
            ImGui::TableSetColumnIndex(1);
            ImGui::TextUnformatted(shortcut.help);
          }
          ImGui::EndTable();
        }
        ImGui::Spacing();
        ImGui::TextWrapped(
            "Every change is one undo step; a slider drag is one step. Unsaved work is autosaved every "
            "minute to a recovery file next to the project, offered back if Standee did not close cleanly. "
            "Changes to λ, ζ, ξ, δ and the draw order show in the preview at once; painted masks are built "
            "into the transitions when you save.");
      }
      ImGui::End();
    }
  }

  void handleShortcuts() {
    if (ImGui::GetIO().WantTextInput) return;
    for (const Action& a : actionTable) {
      if (shortcutPressed(a.id) && a.enabled()) a.run();
    }
  }

  const Action& action(ShortcutId id) const {
    for (const Action& a : actionTable) {
      if (a.id == id) return a;
    }
    STANDEE_ASSERT(false, "Editor: a menu names an action that is not in the table");
    return actionTable.front();
  }

  /// The menu item of an action: its label, its shortcut, greyed out when not enabled.
  void menuItem(ShortcutId id) {
    const Action& a = action(id);
    if (ImGui::MenuItem(a.label().c_str(), shortcutLabel(id).c_str(), false, a.enabled())) a.run();
  }

  void bindActions() {
    actions.newProject = [this] { guarded(Pending::New); };
    actions.open = [this] { askPath(PathDialog::Open); };
    actions.save = [this] { saveTo(std::nullopt); };
    actions.saveAs = [this] {
      if (document) askPath(PathDialog::SaveAs);
    };
    actions.exportPackage = [this] {
      if (document) askPath(PathDialog::Export);
    };
    actions.undo = [this] {
      if (document) document->undo();
    };
    actions.redo = [this] {
      if (document) document->redo();
    };
    actions.rebuild = [this] {
      if (!document || document->path().empty()) return;
      if (document->dirty()) {
        showMessage("Save first", "The build reads the saved files: save the project (" +
                                      shortcutLabel(ShortcutId::kSave) + "), which rebuilds.");
        return;
      }
      builtIsStale = false;
      build.start(document->project(), document->path());
    };
    // The commands with a shortcut, each once: the menus, the shortcut handler and (by id, in
    // shortcuts.h) the help window read this table.
    using enum ShortcutId;
    const auto always = [] { return true; };
    const auto open = [this] { return document != nullptr; };
    const auto saved = [this] { return document && !document->path().empty(); };
    const auto fixed = [](const char* text) { return [text] { return std::string(text); }; };
    const auto partCount = [this] { return document ? static_cast<int>(document->project().parts.size()) : 0; };
    actionTable = {
        {kNew, fixed("New"), always, [this] { actions.newProject(); }},
        {kOpen, fixed("Open..."), always, [this] { actions.open(); }},
        {kImport, fixed("Import Art..."), always, [this] { importDialog.open({}, document.get(), false); }},
        {kReimport, fixed("Re-import Art..."), saved, [this] { importDialog.open({}, document.get(), true); }},
        {kSave, fixed("Save"), open, [this] { actions.save(); }},
        {kSaveAs, fixed("Save As..."), open, [this] { actions.saveAs(); }},
        {kExport, fixed("Export Package..."), open, [this] { actions.exportPackage(); }},
        {kQuit, fixed("Quit"), always, [this] { guarded(Pending::Quit); }},
        {kUndo,
         [this] {
           return document && document->history().canUndo() ? "Undo " + document->history().undoLabel()
                                                            : std::string("Undo");
         },
         [this] { return document && document->history().canUndo(); }, [this] { actions.undo(); }},
        {kRedo,
         [this] {
           return document && document->history().canRedo() ? "Redo " + document->history().redoLabel()
                                                            : std::string("Redo");
         },
         [this] { return document && document->history().canRedo(); }, [this] { actions.redo(); }},
        {kRebuild, fixed("Rebuild transitions"), saved, [this] { actions.rebuild(); }},
        {kHelp, fixed("Shortcuts and help"), always, [this] { showHelp = !showHelp; }},
        {kPlayOrbit, fixed("Play orbit"), open, [this] { state.playOrbit = !state.playOrbit; }},
        {kPlayClip, fixed("Play clip"), open, [this] { state.playClip = !state.playClip; }},
        {kPreviousView, fixed("Previous view"), open,
         [this] { state.selectedView = previousView(state.selectedView); }},
        {kNextView, fixed("Next view"), open, [this] { state.selectedView = nextView(state.selectedView); }},
        {kPreviousPart, fixed("Previous part"), [partCount] { return partCount() > 0; },
         [this, partCount] { state.selectedPart = (state.selectedPart + partCount() - 1) % partCount(); }},
        {kNextPart, fixed("Next part"), [partCount] { return partCount() > 0; },
         [this, partCount] { state.selectedPart = (state.selectedPart + 1) % partCount(); }},
    };
  }
};

Expected<std::unique_ptr<Editor>> Editor::create(render::Window& window, const EditorOptions& options) {
  std::unique_ptr<Editor> editor(new Editor());
  editor->impl_ = std::make_unique<Impl>();
  Impl& impl = *editor->impl_;
  impl.window = &window;
  impl.options = options;
  impl.bindActions();
  auto renderer = render::SceneRenderer::create();
  if (!renderer) return renderer.error();
  impl.renderer = std::move(*renderer);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // fixed layout
  impl.uiFont = findUiFont();
  applyUiScale(options.uiScale > 0 ? static_cast<float>(options.uiScale) : window.contentScale(), impl.uiFont, false);
  ImGui_ImplGlfw_InitForOpenGL(window.handle(), true);
  keys::install(window.handle());
  // Drag and drop: a project file opens; art (a folder, sheet, atlas, .ora or .psd) is previewed for import.
  glfwSetWindowUserPointer(window.handle(), &impl);
  glfwSetDropCallback(window.handle(), [](GLFWwindow* w, int count, const char** paths) {
    if (count < 1) return;
    std::vector<std::filesystem::path> dropped(paths, paths + count);
    static_cast<Impl*>(glfwGetWindowUserPointer(w))->dropped(dropped);
  });
  ImGui_ImplOpenGL3_Init("#version 330");

  impl.state.orbit.azimuthDeg = options.azimuthDeg;
  impl.state.playOrbit = options.playOrbit;
  impl.state.playClip = options.playClip;
  if (options.benchStroke) impl.state.tool = Tool::Eraser;  // visible on a painted mask
  if (options.project) {
    (void)editor->openProject(*options.project);  // a failure is shown in the window
    if (impl.document) {
      for (std::size_t i = 0; i < impl.document->project().parts.size(); ++i) {
        if (impl.document->project().parts[i].name == options.selectPart) impl.state.selectedPart = static_cast<int>(i);
      }
      if (options.selectView) impl.state.selectedView = *options.selectView;
      const auto& clips = impl.document->project().clips;
      for (std::size_t i = 0; i < clips.size(); ++i) {
        if (clips[i].name == options.clip) impl.state.clip = static_cast<int>(i);
      }
      if (!options.clip.empty() && impl.state.clip < 0)
        impl.showMessage("No such clip", "The project has no clip named '" + options.clip + "'.");
      impl.state.clipTime = options.clipTime;
      if (options.waitForBuild) impl.build.wait();
    }
  }
  if (options.importArt) impl.openOrImport(*options.importArt);
  impl.lastTime = impl.lastAutosave = glfwGetTime();
  return editor;
}

Editor::~Editor() {
  if (impl_) {
    // A clean exit leaves no recovery file behind; unsaved work (a run stopped by --frames, a
    // crash) keeps it for the next start.
    if (impl_->document && !impl_->document->dirty()) impl_->removeRecovery();
    impl_->build.stop();
    impl_->removeStagingFolders();  // after the build that may read them has stopped
    impl_->textures.clear();
    impl_->renderer.reset();
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
}

Status Editor::openProject(const std::filesystem::path& path) { return impl_->openNow(path); }

bool Editor::quitRequested() const { return impl_->quit; }

void Editor::frame() {
  Impl& impl = *impl_;
  const double now = glfwGetTime();
  const double dt = now - impl.lastTime;
  impl.lastTime = now;
  if (impl.state.playClip) impl.state.clipTime += dt;
  if (impl.state.playOrbit) {
    impl.state.orbit.azimuthDeg += impl.state.orbitDegreesPerSecond * dt;
    if (impl.state.orbit.azimuthDeg >= 360) impl.state.orbit.azimuthDeg -= 360;
  }
  // The window's close button asks first when there are unsaved changes.
  if (glfwWindowShouldClose(impl.window->handle())) {
    glfwSetWindowShouldClose(impl.window->handle(), GLFW_FALSE);
    impl.guarded(Pending::Quit);
  }
  if (impl.document && !impl.autoLambda) impl.autoLambda = authoring::automaticLambda(*impl.document);

  // Moved to a monitor of another scale: fonts and sizes follow.
  const float scale = impl.options.uiScale > 0 ? static_cast<float>(impl.options.uiScale) : impl.window->contentScale();
  if (scale != uiScale()) applyUiScale(scale, impl.uiFont, true);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  if (impl.options.benchStroke) {
    // After the backend has read the real pointer, so this one wins.
    const SlotRect canvas = slotRect(Slot::Canvas);
    const float radius = std::min(canvas.extent.x, canvas.extent.y) * 0.08f;
    const double angle = 0.15 * static_cast<double>(impl.benchStrokeFrames++);
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = {canvas.pos.x + canvas.extent.x * 0.25f + radius * static_cast<float>(std::cos(angle)),
                   canvas.pos.y + canvas.extent.y * 0.5f + radius * static_cast<float>(std::sin(angle))};
    // Lifted for one frame in every 120: strokes of two seconds each, as an artist paints.
    io.MouseDown[ImGuiMouseButton_Left] = impl.benchStrokeFrames % 120 != 1;
  }
  ImGui::NewFrame();
  impl.handleShortcuts();
  impl.drawMenuBar();

  impl.build.poll();
  impl.afterEdits();
  impl.collectProblems();
  PanelContext context;
  context.document = impl.document.get();
  context.textures = &impl.textures;
  context.state = &impl.state;
  context.renderer = impl.renderer.get();
  context.previewTarget = &impl.previewTarget;
  context.drawList = &impl.drawList;
  context.build = &impl.build;
  context.autoLambda = impl.autoLambda ? &*impl.autoLambda : nullptr;
  context.problems = &impl.problems;
  context.actions = &impl.actions;
  drawCoveragePanel(context);
  drawInspectorPanel(context);
  drawCanvasPanel(context);
  drawPreviewPanel(context);
  drawProblemsPanel(context);
  drawOrbitBar(context);
  impl.drawDialogs();
  if (impl.builtIsStale && impl.document) {
    // Shown over the preview until the next build.
    ImGui::SetNextWindowBgAlpha(0.8f);
    ImGui::SetNextWindowPos(ImVec2(ImGui::GetMainViewport()->WorkPos.x + ImGui::GetMainViewport()->WorkSize.x - 16,
                                   ImGui::GetMainViewport()->WorkPos.y + 60),
                            ImGuiCond_Always, ImVec2(1, 0));
    ImGui::Begin("##stale", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                     ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs);
    ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f), "Masks or pins changed: the morphs rebuild when you pause");
    ImGui::End();
  }

  ImGui::Render();
  const auto size = impl.window->framebufferSize();
  render::RenderTarget::bindDefault(size[0], size[1]);
  // The panels draw no background (layout.h): the clear is their background.
  const ImVec4 background = ImGui::GetStyleColorVec4(ImGuiCol_WindowBg);
  glClearColor(background.x, background.y, background.z, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  impl.autosave(now);
  impl.buildEditsWhenIdle(now);
  impl.updateTitle();
  keys::endFrame();
}

}  // namespace standee::ui
