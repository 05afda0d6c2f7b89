#include "standee/ui/editor.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <cstring>

#include "document.h"
#include "editor_state.h"
#include "standee/render/gl.h"
#include "standee/render/scene_renderer.h"
#include "standee/runtime/file_io.h"

namespace standee::ui {

struct Editor::Impl {
  render::Window* window = nullptr;
  std::unique_ptr<render::SceneRenderer> renderer;
  render::RenderTarget previewTarget;
  std::optional<Document> document;
  DocumentTextures textures;
  EditorState state;
  std::vector<DrawItem> drawList;
  BuildJob build;
  std::string openError;  // shown in a modal until dismissed
  char openPath[1024] = {};
  bool showOpenDialog = false;
  bool quit = false;
  double lastTime = 0;

  void uploadTextures() {
    textures = {};
    if (!document) return;
    const std::size_t count = document->files.size();
    textures.drawings.resize(count);
    textures.masksPrevious.resize(count);
    textures.masksNext.resize(count);
    textures.drawingSizes.assign(count, {0, 0});
    for (std::size_t i = 0; i < count; ++i) {
      const DrawingFiles& files = document->files[i];
      if (files.drawing) {
        textures.drawings[i] = render::Texture(*files.drawing);
        textures.drawingSizes[i] = {files.drawing->width, files.drawing->height};
      }
      if (files.jointMasks[0]) textures.masksPrevious[i] = render::Texture(*files.jointMasks[0]);
      if (files.jointMasks[1]) textures.masksNext[i] = render::Texture(*files.jointMasks[1]);
    }
  }

  void drawMenuBar() {
    if (!ImGui::BeginMainMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("Open...", "Ctrl+O")) showOpenDialog = true;
      ImGui::Separator();
      if (ImGui::MenuItem("Quit", "Ctrl+Q")) quit = true;
      ImGui::EndMenu();
    }
    if (document) {
      ImGui::SameLine(0, 24);
      ImGui::TextDisabled("%s  (%zu parts)", displayPath(document->path).c_str(), document->project.parts.size());
      if (!document->problems.empty()) {
        ImGui::SameLine(0, 16);
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f), "%zu file problem(s)", document->problems.size());
        if (ImGui::IsItemHovered()) {
          ImGui::BeginTooltip();
          for (const Error& e : document->problems) ImGui::TextUnformatted(e.message().c_str());
          ImGui::EndTooltip();
        }
      }
    }
    ImGui::EndMainMenuBar();
  }

  void drawDialogs(Editor& editor) {
    if (showOpenDialog) {
      ImGui::OpenPopup("Open project");
      showOpenDialog = false;
    }
    if (ImGui::BeginPopupModal("Open project", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::TextUnformatted("Project file (.json):");
      ImGui::SetNextItemWidth(480);
      const bool entered = ImGui::InputText("##path", openPath, sizeof openPath, ImGuiInputTextFlags_EnterReturnsTrue);
      if (ImGui::Button("Open") || entered) {
        ImGui::CloseCurrentPopup();
        (void)editor.openProject(openPath);
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
    }
    if (!openError.empty()) ImGui::OpenPopup("Cannot open project");
    if (ImGui::BeginPopupModal("Cannot open project", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::TextUnformatted(openError.c_str());
      if (ImGui::Button("OK")) {
        openError.clear();
        ImGui::CloseCurrentPopup();
      }
      ImGui::EndPopup();
    }
  }

  void handleShortcuts() {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_O)) showOpenDialog = true;
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Q)) quit = true;
  }
};

Expected<std::unique_ptr<Editor>> Editor::create(render::Window& window, const EditorOptions& options) {
  std::unique_ptr<Editor> editor(new Editor());
  editor->impl_ = std::make_unique<Impl>();
  Impl& impl = *editor->impl_;
  impl.window = &window;
  auto renderer = render::SceneRenderer::create();
  if (!renderer) return renderer.error();
  impl.renderer = std::move(*renderer);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // fixed layout; per-user layout files come with the editor issue
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 0;
  ImGui_ImplGlfw_InitForOpenGL(window.handle(), true);
  ImGui_ImplOpenGL3_Init("#version 330");

  impl.state.orbit.azimuthDeg = options.azimuthDeg;
  if (options.project) {
    if (Status opened = editor->openProject(*options.project); !opened) {
      // Shown in the window; the editor still starts.
    }
    if (impl.document) {
      for (std::size_t i = 0; i < impl.document->project.parts.size(); ++i) {
        if (impl.document->project.parts[i].name == options.selectPart) impl.state.selectedPart = static_cast<int>(i);
      }
      if (options.selectView) impl.state.selectedView = *options.selectView;
      if (options.waitForBuild) impl.build.wait();
    }
  }
  impl.lastTime = glfwGetTime();
  return editor;
}

Editor::~Editor() {
  if (impl_) {
    impl_->build.stop();
    impl_->textures = {};
    impl_->renderer.reset();
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
}

Status Editor::openProject(const std::filesystem::path& path) {
  auto document = loadDocument(path);
  if (!document) {
    impl_->openError = document.error().message();
    return document.error();
  }
  impl_->document = std::move(*document);
  impl_->state.selectedPart = 0;
  impl_->uploadTextures();
  impl_->build.start(impl_->document->project, impl_->document->path);
  std::snprintf(impl_->openPath, sizeof impl_->openPath, "%s", path.c_str());
  return Done{};
}

bool Editor::quitRequested() const { return impl_->quit; }

void Editor::frame() {
  Impl& impl = *impl_;
  const double now = glfwGetTime();
  const double dt = now - impl.lastTime;
  impl.lastTime = now;
  if (impl.state.playOrbit) {
    impl.state.orbit.azimuthDeg += impl.state.orbitDegreesPerSecond * dt;
    if (impl.state.orbit.azimuthDeg >= 360) impl.state.orbit.azimuthDeg -= 360;
  }

  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  impl.handleShortcuts();
  impl.drawMenuBar();

  PanelContext context;
  context.document = impl.document ? &*impl.document : nullptr;
  context.textures = &impl.textures;
  context.state = &impl.state;
  context.renderer = impl.renderer.get();
  context.previewTarget = &impl.previewTarget;
  context.drawList = &impl.drawList;
  impl.build.poll();
  context.build = &impl.build;
  drawCoveragePanel(context);
  drawCanvasPanel(context);
  drawPreviewPanel(context);
  drawOrbitBar(context);
  impl.drawDialogs(*this);

  ImGui::Render();
  const auto size = impl.window->framebufferSize();
  render::RenderTarget::bindDefault(size[0], size[1]);
  glClearColor(0.11f, 0.11f, 0.12f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace standee::ui
