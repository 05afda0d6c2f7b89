// Screen-space text and panels for the viewer's overlay (frame time, per-character figures): a
// built-in 5x7 pixel font, upper case, digits and common punctuation (lower case is shown as
// upper case). Queue with panel()/text(), then draw() once per frame.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <string_view>
#include <vector>

#include "standee/runtime/expected.h"

namespace standee::render {

class TextOverlay {
 public:
  static Expected<std::unique_ptr<TextOverlay>> create();
  ~TextOverlay();
  TextOverlay(const TextOverlay&) = delete;
  TextOverlay& operator=(const TextOverlay&) = delete;

  /// Pixels of one character cell at `scale` (glyphs are 5x7 in a 6x9 cell).
  static int cellWidth(int scale) { return 6 * scale; }
  static int cellHeight(int scale) { return 9 * scale; }

  /// A filled rectangle, pixels from the top-left of the screen.
  void panel(float x, float y, float width, float height, glm::vec4 colour);
  void text(float x, float y, std::string_view text, glm::vec4 colour, int scale = 2);
  /// Draws what was queued over the whole `width` x `height` framebuffer, then forgets it.
  void draw(int width, int height);

 private:
  TextOverlay() = default;
  void quad(float x0, float y0, float x1, float y1, float u0, float v0, float u1, float v1, glm::vec4 colour);
  unsigned program_ = 0, vao_ = 0, vbo_ = 0, atlas_ = 0;
  std::vector<float> vertices_;
};

}  // namespace standee::render
