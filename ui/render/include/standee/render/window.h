// A GLFW window with an OpenGL 3.3 core context. Shared by the editor, the viewer and headless
// rendering (a hidden window under Xvfb).
#pragma once

#include <array>
#include <memory>
#include <string>

#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"

struct GLFWwindow;

namespace standee::render {

struct WindowOptions {
  std::string title = "Standee";
  int width = 1280;
  int height = 720;
  bool visible = true;
  bool vsync = true;
};

class Window {
 public:
  /// Initialises GLFW (once per process) and opens a window; errors say why (no display...).
  static Expected<std::unique_ptr<Window>> open(const WindowOptions& options);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  [[nodiscard]] GLFWwindow* handle() const { return window_; }
  [[nodiscard]] bool shouldClose() const;
  void swapBuffers();
  static void pollEvents();
  /// Framebuffer size in pixels.
  [[nodiscard]] std::array<int, 2> framebufferSize() const;
  /// The monitor's content scale (1 on a 96-dpi screen, 2 on a high-DPI one; Xft.dpi / 96 on X11).
  [[nodiscard]] float contentScale() const;

 private:
  explicit Window(GLFWwindow* window) : window_(window) {}
  GLFWwindow* window_ = nullptr;
};

/// Reads the currently bound framebuffer's colour (RGBA8, rows top to bottom).
Image readFramebuffer(int width, int height);

}  // namespace standee::render
