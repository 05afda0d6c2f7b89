#include "standee/runtime/atlas.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <tuple>

#include "standee/runtime/expected.h"

namespace standee {

namespace {

struct Shelf {
  int page = 0;
  int y = 0;
  int height = 0;
  int x = 0;  // next free column
};

bool oversize(const ImageSize& s) { return s.width > kAtlasMaxSide || s.height > kAtlasMaxSide; }

// Shelf packing, first fit, into pages `width` wide and at most kAtlasMaxSide high; `order` is
// largest first. Drawings larger than a page are left for the caller.
AtlasLayout shelfPack(const std::vector<ImageSize>& sizes, const std::vector<std::size_t>& order, int width) {
  AtlasLayout out;
  out.rects.assign(sizes.size(), {});
  std::vector<Shelf> shelves;
  std::vector<int> pageBottom;  // per page: y of the next shelf (padding included)
  for (std::size_t i : order) {
    const ImageSize s = sizes[i];
    if (oversize(s)) continue;
    AtlasRect& r = out.rects[i];
    const auto shelf = std::find_if(shelves.begin(), shelves.end(),
                                    [&](const Shelf& sh) { return s.height <= sh.height && sh.x + s.width <= width; });
    if (shelf != shelves.end()) {
      r = {shelf->page, shelf->x, shelf->y, s.width, s.height};
      shelf->x += s.width + kAtlasPadding;
      continue;
    }
    std::size_t page = 0;
    while (page < pageBottom.size() && pageBottom[page] + s.height > kAtlasMaxSide) ++page;
    if (page == pageBottom.size()) pageBottom.push_back(0);
    const Shelf opened{static_cast<int>(page), pageBottom[page], s.height, s.width + kAtlasPadding};
    pageBottom[page] += s.height + kAtlasPadding;
    r = {opened.page, 0, opened.y, s.width, s.height};
    shelves.push_back(opened);
  }
  out.pages.assign(pageBottom.size(), {});
  return out;
}

std::int64_t area(const std::vector<ImageSize>& pages) {
  std::int64_t total = 0;
  for (const ImageSize& p : pages) total += static_cast<std::int64_t>(p.width) * p.height;
  return total;
}

int longestSide(const std::vector<ImageSize>& pages) {
  int side = 0;
  for (const ImageSize& p : pages) side = std::max({side, p.width, p.height});
  return side;
}

}  // namespace

AtlasLayout packAtlas(const std::vector<ImageSize>& sizes) {
  std::vector<std::size_t> order;
  int widest = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i].width <= 0 || sizes[i].height <= 0) continue;
    order.push_back(i);
    if (!oversize(sizes[i])) widest = std::max(widest, sizes[i].width);
  }
  // Largest first: taller, then wider, then the earlier drawing (a total order: deterministic).
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (sizes[a].height != sizes[b].height) return sizes[a].height > sizes[b].height;
    if (sizes[a].width != sizes[b].width) return sizes[a].width > sizes[b].width;
    return a < b;
  });
  // Try page widths 16, 32, ..., 4096; keep the fewest pages, then the squarest (the smallest
  // longest side), then the smallest area. Pages are trimmed to what they hold, so the width is
  // only a packing bound.
  AtlasLayout best;
  bool have = false;
  for (int width = 16; width <= kAtlasMaxSide; width *= 2) {
    if (width < widest) continue;
    AtlasLayout candidate = shelfPack(sizes, order, width);
    for (const AtlasRect& r : candidate.rects) {
      if (r.empty()) continue;
      ImageSize& page = candidate.pages[static_cast<std::size_t>(r.page)];
      page.width = std::max(page.width, r.x + r.width);
      page.height = std::max(page.height, r.y + r.height);
    }
    const auto score = [](const AtlasLayout& l) {
      return std::tuple(l.pages.size(), longestSide(l.pages), area(l.pages));
    };
    if (!have || score(candidate) < score(best)) {
      best = std::move(candidate);
      have = true;
    }
  }
  if (!have) best.rects.assign(sizes.size(), {});
  // A drawing larger than a page: a page of its own.
  for (std::size_t i : order) {
    if (!oversize(sizes[i])) continue;
    best.rects[i] = {static_cast<int>(best.pages.size()), 0, 0, sizes[i].width, sizes[i].height};
    best.pages.push_back(sizes[i]);
  }
  return best;
}

std::vector<ImageSize> imageSizes(const std::vector<Image>& images) {
  std::vector<ImageSize> sizes(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (!images[i].empty()) sizes[i] = {images[i].width, images[i].height};
  }
  return sizes;
}

Image composeAtlasPage(const std::vector<Image>& images, const AtlasLayout& layout, int page) {
  STANDEE_ASSERT(
      page >= 0 && static_cast<std::size_t>(page) < layout.pages.size() && images.size() == layout.rects.size(),
      "standee::composeAtlasPage(): no such page, or images that do not match the layout");
  const ImageSize size = layout.pages[static_cast<std::size_t>(page)];
  Image out(size.width, size.height);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const AtlasRect& r = layout.rects[i];
    if (r.page != page) continue;
    const Image& image = images[i];
    STANDEE_ASSERT(image.width == r.width && image.height == r.height && r.x >= 0 && r.y >= 0 &&
                       r.x + r.width <= size.width && r.y + r.height <= size.height,
                   "standee::composeAtlasPage(): a drawing does not match its rectangle");
    for (int y = 0; y < r.height; ++y) {
      std::memcpy(out.pixel(r.x, r.y + y), image.pixel(0, y), static_cast<std::size_t>(r.width) * 4);
    }
  }
  return out;
}

}  // namespace standee
