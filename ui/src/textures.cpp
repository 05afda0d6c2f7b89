#include <algorithm>

#include "editor_state.h"

namespace standee::ui {

bool DocumentTextures::sync(const authoring::EditDocument& document) {
  const std::size_t count = partViewSlots(document.project().parts.size());
  bool masksChanged = false;
  const bool fresh = uploadedFor != &document || documentSlots != count;
  if (fresh) {
    clear();
    uploadedFor = &document;
    documentSlots = count;
    drawings.resize(count);
    masks.resize(count);
    maskRevisions.assign(count, {~std::uint64_t{0}, ~std::uint64_t{0}});
    drawingSizes.assign(count, {0, 0});
    drawingRevisions.assign(count, 0);
    for (std::size_t part = 0; part < document.project().parts.size(); ++part) {
      for (View view : kAllViews) {
        const std::size_t i = partViewSlot(part, view);
        const auto& images = document.images(part, view);
        if (!images.drawing) continue;
        drawings[i] = render::Texture(*images.drawing);
        drawingSizes[i] = {images.drawing->width, images.drawing->height};
        drawingRevisions[i] = images.drawingRevision;
      }
    }
  }
  for (std::size_t part = 0; part < document.project().parts.size(); ++part) {
    for (View view : kAllViews) {
      const std::size_t i = partViewSlot(part, view);
      const auto& images = document.images(part, view);
      if (drawingRevisions[i] != images.drawingRevision) {
        drawingRevisions[i] = images.drawingRevision;
        masksChanged = true;
        drawings[i] = images.drawing ? render::Texture(*images.drawing) : render::Texture();
        drawingSizes[i] = images.drawing ? std::array<int, 2>{images.drawing->width, images.drawing->height}
                                         : std::array<int, 2>{0, 0};
      }
      for (std::size_t slot = 0; slot < 2; ++slot) {
        if (maskRevisions[i][slot] == images.maskRevision[slot]) continue;
        maskRevisions[i][slot] = images.maskRevision[slot];
        masksChanged = masksChanged || !fresh;
        masks[i][slot] = images.jointMasks[slot] ? render::Texture(*images.jointMasks[slot]) : render::Texture();
      }
    }
  }
  // The document's frames (the canvas shows and paints them).
  frames.resize(count);
  for (std::size_t part = 0; part < document.project().parts.size(); ++part) {
    for (View view : kAllViews) {
      const std::size_t i = partViewSlot(part, view);
      const int drawingsHeld = std::max(1, document.project().parts[part].view(view).drawingCount());
      frames[i].resize(static_cast<std::size_t>(drawingsHeld - 1));
      for (int k = 1; k < drawingsHeld; ++k) {
        Frame& frame = frames[i][static_cast<std::size_t>(k - 1)];
        const auto& images = document.images(part, view, k);
        if (frame.drawingRevision != images.drawingRevision) {
          frame.drawingRevision = images.drawingRevision;
          frame.drawing = images.drawing ? render::Texture(*images.drawing) : render::Texture();
        }
        for (std::size_t slot = 0; slot < 2; ++slot) {
          if (frame.maskRevisions[slot] == images.maskRevision[slot]) continue;
          frame.maskRevisions[slot] = images.maskRevision[slot];
          masksChanged = masksChanged || !fresh;
          frame.masks[slot] = images.jointMasks[slot] ? render::Texture(*images.jointMasks[slot]) : render::Texture();
        }
      }
    }
  }
  return masksChanged;
}

unsigned DocumentTextures::drawingTexture(std::size_t part, View view, int k) const {
  const std::size_t i = partViewSlot(part, view);
  if (k == 0) return i < documentSlots && i < drawings.size() ? drawings[i].id() : 0;
  if (i >= frames.size() || k < 1 || static_cast<std::size_t>(k) > frames[i].size()) return 0;
  return frames[i][static_cast<std::size_t>(k - 1)].drawing.id();
}

unsigned DocumentTextures::maskTexture(std::size_t part, View view, int k, int slot) const {
  const std::size_t i = partViewSlot(part, view);
  const auto s = static_cast<std::size_t>(slot);
  if (k == 0) return i < masks.size() ? masks[i][s].id() : 0;
  if (i >= frames.size() || k < 1 || static_cast<std::size_t>(k) > frames[i].size()) return 0;
  return frames[i][static_cast<std::size_t>(k - 1)].masks[s].id();
}

void DocumentTextures::syncFrames(const CharacterAsset* built) {
  if (built == framesFor) return;
  framesFor = built;
  drawings.resize(documentSlots);
  drawingSizes.resize(documentSlots);
  if (!built || built->drawings.size() <= documentSlots) return;
  drawings.resize(built->drawings.size());
  drawingSizes.resize(built->drawings.size(), {0, 0});
  for (std::size_t i = documentSlots; i < built->drawings.size(); ++i) {
    const Image& image = built->drawings[i];
    if (image.empty()) continue;
    drawings[i] = render::Texture(image);
    drawingSizes[i] = {image.width, image.height};
  }
}

}  // namespace standee::ui
