// The Standee editor: owns the open project, its GPU resources and the panels.
// app/editor_main.cpp creates the window and calls frame() in its loop.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "standee/render/window.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/views.h"

namespace standee::ui {

struct EditorOptions {
  std::optional<std::filesystem::path> project;  ///< Opened at start.
  double azimuthDeg = 20;                        ///< Initial orbit azimuth of the preview.
  std::string selectPart;                        ///< Initially selected part (by name), if any.
  std::optional<View> selectView;
  std::string clip;             ///< The clip chosen in the timeline at start (by name), if any.
  double clipTime = 0;          ///< Its time, seconds.
  bool waitForBuild = false;    ///< Finish the character build before the first frame (scripts, tests).
  double autosaveSeconds = 60;  ///< Unsaved work goes to the recovery file this often.
  double uiScale = 0;           ///< Fonts and sizes; <= 0: the monitor's content scale.
  bool playOrbit = false;       ///< Start with the orbit playing (benchmarks).
  bool playClip = false;        ///< Start with the chosen clip playing.
  /// Benchmarks: every frame the pointer moves on a circle over the canvas's left drawing with
  /// the button held (lifted one frame in 120), so the eraser paints strokes through the real
  /// input path.
  bool benchStroke = false;
  /// Art to preview in the import dialog at start, as if dropped on the window.
  std::optional<std::filesystem::path> importArt;
};

class Editor {
 public:
  /// Needs a current OpenGL 3.3 context (the window's); initialises Dear ImGui on it.
  static Expected<std::unique_ptr<Editor>> create(render::Window& window, const EditorOptions& options);
  ~Editor();
  Editor(const Editor&) = delete;
  Editor& operator=(const Editor&) = delete;

  /// Opens a project: on failure the current project stays open and the error is shown.
  Status openProject(const std::filesystem::path& path);
  /// Builds and renders one frame into the window's framebuffer (does not swap).
  void frame();
  [[nodiscard]] bool quitRequested() const;

 private:
  Editor() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace standee::ui
