// RGBA8 images and the PNG codec (PNG only: the runtime decodes nothing else).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "standee/runtime/expected.h"

namespace standee {

/// Straight (non-premultiplied) RGBA8, rows top to bottom, 4 * width * height bytes.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4, 0) {}

  [[nodiscard]] bool empty() const { return width <= 0 || height <= 0; }
  std::uint8_t* pixel(int x, int y) { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
  [[nodiscard]] const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
  [[nodiscard]] std::uint8_t alpha(int x, int y) const { return pixel(x, y)[3]; }
  bool operator==(const Image&) const = default;
};

/// Width and height read from a PNG header without decoding.
struct ImageSize {
  int width = 0;
  int height = 0;
  bool operator==(const ImageSize&) const = default;
};

/// Reads the PNG header only. Refuses non-PNG data and sizes over the limits.
Expected<ImageSize> probePng(std::span<const std::uint8_t> bytes, std::string_view fileName);

/// Decodes a PNG to RGBA8. Checks signature and size limits before decoding.
Expected<Image> decodePng(std::span<const std::uint8_t> bytes, std::string_view fileName);

/// Reads and decodes a PNG file, with the file size limit of limits.h.
Expected<Image> loadPng(const std::filesystem::path& path);

/// Encodes a PNG. Deterministic: the same image gives the same bytes.
std::vector<std::uint8_t> encodePng(const Image& image);

/// Smallest rectangle holding every pixel with alpha > 0. Empty (w = h = 0) if there is none.
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  [[nodiscard]] bool empty() const { return width <= 0 || height <= 0; }
  bool operator==(const PixelRect&) const = default;
};
PixelRect opaqueBounds(const Image& image);

/// Copy of a rectangle of the image (the rectangle must lie inside the image).
Image crop(const Image& image, const PixelRect& rect);

}  // namespace standee
