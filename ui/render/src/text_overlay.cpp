#include "standee/render/text_overlay.h"

#include <array>
#include <cctype>
#include <cstdint>

#include "gl_program.h"
#include "standee/render/gl.h"

namespace standee::render {

namespace viewer_shaders {
// Named after the shader files by EmbedResources. NOLINTBEGIN(readability-identifier-naming)
extern const char* const text_vert;
extern const char* const text_frag;
// NOLINTEND(readability-identifier-naming)
}  // namespace viewer_shaders

namespace {

// The atlas: 16 x 8 cells of 6 x 9 texels, cell c holds ASCII code c; code 127 is a solid block
// (panels). Each glyph is 7 rows of 5 bits, the high bit on the left.
constexpr int kCellW = 6, kCellH = 9, kColumns = 16, kRows = 8;
constexpr int kAtlasW = kCellW * kColumns, kAtlasH = kCellH * kRows;
constexpr char kSolid = 127;

struct Glyph {
  char code;
  std::array<std::uint8_t, 7> rows;
};

constexpr Glyph kGlyphs[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x11, 0x1F, 0x11, 0x11}}, {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}}, {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}}, {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}}, {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}}, {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}}, {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}}, {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}}, {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}}, {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}}, {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}}, {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}}, {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}}, {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}}, {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}}, {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'[', {0x0E, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0E}}, {']', {0x0E, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0E}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}}, {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
    {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}}, {'#', {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A}},
    {'|', {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}}, {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}},
    {'*', {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00}}, {'\'', {0x04, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00}},
};

std::vector<std::uint8_t> atlasTexels() {
  std::vector<std::uint8_t> texels(static_cast<std::size_t>(kAtlasW * kAtlasH), 0);
  auto cellOrigin = [](char code) {
    const int c = static_cast<unsigned char>(code);
    return std::array<int, 2>{(c % kColumns) * kCellW, (c / kColumns) * kCellH};
  };
  for (const Glyph& glyph : kGlyphs) {
    const auto [x0, y0] = cellOrigin(glyph.code);
    for (int row = 0; row < 7; ++row) {
      for (int column = 0; column < 5; ++column) {
        if (glyph.rows[static_cast<std::size_t>(row)] & (0x10 >> column)) {
          texels[static_cast<std::size_t>((y0 + row + 1) * kAtlasW + x0 + column)] = 255;
        }
      }
    }
  }
  const auto [sx, sy] = cellOrigin(kSolid);
  for (int y = 0; y < kCellH; ++y) {
    for (int x = 0; x < kCellW; ++x) texels[static_cast<std::size_t>((sy + y) * kAtlasW + sx + x)] = 255;
  }
  return texels;
}

}  // namespace

Expected<std::unique_ptr<TextOverlay>> TextOverlay::create() {
  std::unique_ptr<TextOverlay> overlay(new TextOverlay());
  auto program = gl_program::link(viewer_shaders::text_vert, viewer_shaders::text_frag, "overlay text shader");
  if (!program) return program.error();
  overlay->program_ = *program;
  glGenVertexArrays(1, &overlay->vao_);
  glGenBuffers(1, &overlay->vbo_);
  glBindVertexArray(overlay->vao_);
  glBindBuffer(GL_ARRAY_BUFFER, overlay->vbo_);
  constexpr GLsizei kStride = 8 * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, kStride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(2 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(4 * sizeof(float)));
  glBindVertexArray(0);
  const std::vector<std::uint8_t> texels = atlasTexels();
  glGenTextures(1, &overlay->atlas_);
  glBindTexture(GL_TEXTURE_2D, overlay->atlas_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, kAtlasW, kAtlasH, 0, GL_RED, GL_UNSIGNED_BYTE, texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return overlay;
}

TextOverlay::~TextOverlay() {
  glDeleteTextures(1, &atlas_);
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void TextOverlay::quad(float x0, float y0, float x1, float y1, float u0, float v0, float u1, float v1,
                       glm::vec4 colour) {
  const float c[4] = {colour.r, colour.g, colour.b, colour.a};
  auto vertex = [&](float x, float y, float u, float v) {
    vertices_.insert(vertices_.end(), {x, y, u, v, c[0], c[1], c[2], c[3]});
  };
  vertex(x0, y0, u0, v0), vertex(x1, y0, u1, v0), vertex(x1, y1, u1, v1);
  vertex(x0, y0, u0, v0), vertex(x1, y1, u1, v1), vertex(x0, y1, u0, v1);
}

void TextOverlay::panel(float x, float y, float width, float height, glm::vec4 colour) {
  const float u = (static_cast<float>((kSolid % kColumns) * kCellW) + 2.5f) / kAtlasW;
  const float v = (static_cast<float>((kSolid / kColumns) * kCellH) + 2.5f) / kAtlasH;
  quad(x, y, x + width, y + height, u, v, u, v, colour);
}

void TextOverlay::text(float x, float y, std::string_view text, glm::vec4 colour, int scale) {
  const auto s = static_cast<float>(scale);
  float pen = x;
  for (char raw : text) {
    const char code = static_cast<char>(std::toupper(static_cast<unsigned char>(raw)));
    const int c = static_cast<unsigned char>(code) < 128 ? static_cast<unsigned char>(code) : '?';
    if (c != ' ') {
      const float u0 = static_cast<float>((c % kColumns) * kCellW) / kAtlasW;
      const float v0 = static_cast<float>((c / kColumns) * kCellH) / kAtlasH;
      quad(pen, y, pen + kCellW * s, y + kCellH * s, u0, v0, u0 + static_cast<float>(kCellW) / kAtlasW,
           v0 + static_cast<float>(kCellH) / kAtlasH, colour);
    }
    pen += kCellW * s;
  }
}

void TextOverlay::draw(int width, int height) {
  if (vertices_.empty()) return;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(program_);
  glUniform2f(glGetUniformLocation(program_, "uScreen"), static_cast<float>(width), static_cast<float>(height));
  glUniform1i(glGetUniformLocation(program_, "uGlyphs"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, atlas_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices_.size() * sizeof(float)), vertices_.data(),
               GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices_.size() / 8));
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  vertices_.clear();
}

}  // namespace standee::render
