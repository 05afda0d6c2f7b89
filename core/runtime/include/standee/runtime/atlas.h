// Texture atlases of a character's drawings: the layout (which page and rectangle holds each
// part's drawing in each view) and the pages themselves, composed from the drawings on demand.
//
// Packing is a deterministic shelf packer, largest first: the same drawing sizes always give the
// same layout. Pages are at most kAtlasMaxSide on a side, with kAtlasPadding transparent pixels
// between rectangles; a drawing larger than a page gets a page of its own, of its own size.
#pragma once

#include <vector>

#include "standee/runtime/image.h"

namespace standee {

inline constexpr int kAtlasMaxSide = 4096;
inline constexpr int kAtlasPadding = 2;

/// Where one drawing is in the atlas; page -1 when there is no drawing (the part is absent).
struct AtlasRect {
  int page = -1;
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  [[nodiscard]] bool empty() const { return page < 0; }
  bool operator==(const AtlasRect&) const = default;
};

struct AtlasLayout {
  std::vector<ImageSize> pages;  ///< Page sizes, in pixels.
  std::vector<AtlasRect> rects;  ///< One per drawing, in the order given to packAtlas().
  bool operator==(const AtlasLayout&) const = default;
};

/// Packs drawings of these sizes (0 x 0: no drawing, page -1) into as few pages as the packer
/// finds, then the squarest (smallest longest side), then the smallest total area. Each page is trimmed to the
/// rectangles it holds.
AtlasLayout packAtlas(const std::vector<ImageSize>& sizes);
/// The sizes of these images (an empty image: 0 x 0).
std::vector<ImageSize> imageSizes(const std::vector<Image>& images);

/// Page `page` of `layout`: transparent black, with images[i] copied to rects[i] for every
/// rectangle on that page. `images` must match the layout's rectangles in size.
Image composeAtlasPage(const std::vector<Image>& images, const AtlasLayout& layout, int page);

}  // namespace standee
