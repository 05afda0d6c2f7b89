// A small Photoshop document writer for the PSD reader's tests and fuzz seeds, from Adobe's file
// format specification: layer records bottom to top, groups as their section dividers, Unicode
// names, raw, RLE, ZIP (stored deflate blocks) and ZIP-with-prediction channels at 8 or 16 bits,
// and 16-bit layers in a global 'Lr16' block as Photoshop writes them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "standee/runtime/image.h"

namespace standee::test {

struct PsdLayer {
  std::string name;
  Image pixels;  ///< The layer's bounds, straight RGBA; empty for groups and their ends.
  int left = 0, top = 0;
  int opacity = 255;
  bool hidden = false, clipped = false;
  std::string blend = "norm";
  int section = 0;            ///< 1: a group's own record (above its layers), 3: the group's end (below them).
  std::string extraKey;       ///< An additional information block with this key (an adjustment, say).
  std::optional<Image> mask;  ///< A user mask over the layer's bounds (its red channel).
  bool noAlpha = false;       ///< Leave out the transparency channel.
};

/// A group: its end marker, its layers (bottom to top), its own record.
inline std::vector<PsdLayer> psdGroup(const std::string& name, std::vector<PsdLayer> children, bool hidden = false,
                                      int opacity = 255) {
  std::vector<PsdLayer> out;
  PsdLayer end;
  end.name = "</Layer group>";
  end.section = 3;
  out.push_back(end);
  out.insert(out.end(), children.begin(), children.end());
  PsdLayer group;
  group.name = name;
  group.section = 1;
  group.blend = "pass";
  group.hidden = hidden;
  group.opacity = opacity;
  out.push_back(group);
  return out;
}

struct PsdOptions {
  int depth = 8;        ///< 8 or 16.
  int compression = 1;  ///< 0 raw, 1 RLE, 2 ZIP, 3 ZIP with prediction.
  bool lr16 = false;    ///< The layers in a global Lr16 block (as Photoshop writes 16-bit files).
  int version = 1;      ///< 2 writes a PSB signature (which the reader refuses).
  int colourMode = 3;   ///< 3 RGB.
};

namespace psd_detail {

inline void u8(std::vector<std::uint8_t>& out, unsigned v) { out.push_back(static_cast<std::uint8_t>(v)); }
inline void u16(std::vector<std::uint8_t>& out, unsigned v) {
  u8(out, v >> 8);
  u8(out, v & 0xFF);
}
inline void u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  u16(out, v >> 16);
  u16(out, v & 0xFFFF);
}
inline void chars(std::vector<std::uint8_t>& out, const std::string& s) { out.insert(out.end(), s.begin(), s.end()); }
inline void bytes(std::vector<std::uint8_t>& out, const std::vector<std::uint8_t>& b) {
  out.insert(out.end(), b.begin(), b.end());
}

/// PackBits of one row: literal runs and repeats, as Photoshop writes them.
inline std::vector<std::uint8_t> packBits(const std::uint8_t* row, std::size_t n) {
  std::vector<std::uint8_t> out;
  std::size_t i = 0;
  while (i < n) {
    std::size_t run = 1;
    while (i + run < n && run < 128 && row[i + run] == row[i]) ++run;
    if (run >= 2) {
      out.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(1 - static_cast<int>(run))));
      out.push_back(row[i]);
      i += run;
      continue;
    }
    std::size_t literal = 1;
    while (i + literal < n && literal < 128 && !(i + literal + 1 < n && row[i + literal] == row[i + literal + 1]))
      ++literal;
    out.push_back(static_cast<std::uint8_t>(literal - 1));
    out.insert(out.end(), row + i, row + i + literal);
    i += literal;
  }
  return out;
}

/// A zlib stream of stored (uncompressed) deflate blocks.
inline std::vector<std::uint8_t> zlibStored(const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> out = {0x78, 0x01};
  std::size_t at = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, data.size() - at);
    u8(out, at + n == data.size() ? 1 : 0);
    out.push_back(static_cast<std::uint8_t>(n & 0xFF));
    out.push_back(static_cast<std::uint8_t>(n >> 8));
    out.push_back(static_cast<std::uint8_t>(~n & 0xFF));
    out.push_back(static_cast<std::uint8_t>((~n >> 8) & 0xFF));
    out.insert(out.end(), data.begin() + static_cast<std::ptrdiff_t>(at),
               data.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
  } while (at < data.size());
  std::uint32_t a = 1, b = 0;
  for (std::uint8_t c : data) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  u32(out, b << 16 | a);
  return out;
}

/// One channel's data: compression, then the samples (8 bits widened to 16 by repeating the byte).
inline std::vector<std::uint8_t> channelData(const std::vector<std::uint8_t>& samples, int width, int height,
                                             const PsdOptions& o) {
  std::vector<std::uint8_t> raw;
  for (std::uint8_t s : samples) {
    raw.push_back(s);
    if (o.depth == 16) raw.push_back(s);
  }
  const std::size_t rowBytes = static_cast<std::size_t>(width) * (o.depth == 16 ? 2 : 1);
  std::vector<std::uint8_t> out;
  u16(out, static_cast<unsigned>(o.compression));
  if (o.compression == 0) {
    bytes(out, raw);
  } else if (o.compression == 1) {
    std::vector<std::vector<std::uint8_t>> rows;
    for (int y = 0; y < height; ++y)
      rows.push_back(packBits(raw.data() + static_cast<std::size_t>(y) * rowBytes, rowBytes));
    for (const auto& row : rows) u16(out, static_cast<unsigned>(row.size()));
    for (const auto& row : rows) bytes(out, row);
  } else {
    if (o.compression == 3) {  // delta per row, by sample
      for (int y = height - 1; y >= 0; --y) {
        std::uint8_t* r = raw.data() + static_cast<std::size_t>(y) * rowBytes;
        if (o.depth == 8) {
          for (std::size_t i = rowBytes; i-- > 1;) r[i] = static_cast<std::uint8_t>(r[i] - r[i - 1]);
        } else {
          for (std::size_t i = rowBytes; i >= 4; i -= 2) {
            const unsigned value = ((r[i - 2] << 8 | r[i - 1]) - (r[i - 4] << 8 | r[i - 3])) & 0xFFFF;
            r[i - 2] = static_cast<std::uint8_t>(value >> 8);
            r[i - 1] = static_cast<std::uint8_t>(value & 0xFF);
          }
        }
      }
    }
    bytes(out, zlibStored(raw));
  }
  return out;
}

}  // namespace psd_detail

/// A PSD of `layers` (bottom to top) on a width x height canvas.
inline std::vector<std::uint8_t> writePsd(int width, int height, const std::vector<PsdLayer>& layers,
                                          const PsdOptions& o = {}) {
  using namespace psd_detail;
  std::vector<std::uint8_t> out;
  chars(out, "8BPS");
  u16(out, static_cast<unsigned>(o.version));
  out.insert(out.end(), 6, 0);
  u16(out, 4);
  u32(out, static_cast<std::uint32_t>(height));
  u32(out, static_cast<std::uint32_t>(width));
  u16(out, static_cast<unsigned>(o.depth));
  u16(out, static_cast<unsigned>(o.colourMode));
  u32(out, 0);  // colour mode data
  u32(out, 0);  // image resources

  std::vector<std::uint8_t> info;  // layer count, records, channel data
  u16(info, static_cast<unsigned>(layers.size()));
  std::vector<std::vector<std::vector<std::uint8_t>>> channels;
  for (const PsdLayer& layer : layers) {
    const int w = layer.pixels.width, h = layer.pixels.height;
    std::vector<std::pair<int, std::vector<std::uint8_t>>> data;
    for (int c : {-1, 0, 1, 2}) {
      if (c == -1 && layer.noAlpha) continue;
      std::vector<std::uint8_t> samples(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
      for (std::size_t p = 0; p < samples.size(); ++p)
        samples[p] = layer.pixels.rgba[p * 4 + static_cast<std::size_t>(c < 0 ? 3 : c)];
      data.emplace_back(c, channelData(samples, w, h, o));
    }
    if (layer.mask) {
      std::vector<std::uint8_t> samples(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
      for (std::size_t p = 0; p < samples.size(); ++p) samples[p] = layer.mask->rgba[p * 4];
      data.emplace_back(-2, channelData(samples, w, h, o));
    }
    u32(info, static_cast<std::uint32_t>(layer.top));
    u32(info, static_cast<std::uint32_t>(layer.left));
    u32(info, static_cast<std::uint32_t>(layer.top + h));
    u32(info, static_cast<std::uint32_t>(layer.left + w));
    u16(info, static_cast<unsigned>(data.size()));
    std::vector<std::vector<std::uint8_t>> layerChannels;
    for (auto& [id, bytesOf] : data) {
      u16(info, static_cast<unsigned>(id) & 0xFFFF);
      u32(info, static_cast<std::uint32_t>(bytesOf.size()));
      layerChannels.push_back(bytesOf);
    }
    channels.push_back(std::move(layerChannels));
    chars(info, "8BIM");
    chars(info, layer.blend);
    u8(info, static_cast<unsigned>(layer.opacity));
    u8(info, layer.clipped ? 1 : 0);
    u8(info, (layer.hidden ? 0x02 : 0) | 0x08);
    u8(info, 0);
    std::vector<std::uint8_t> extra;
    if (layer.mask) {
      u32(extra, 20);
      u32(extra, static_cast<std::uint32_t>(layer.top));
      u32(extra, static_cast<std::uint32_t>(layer.left));
      u32(extra, static_cast<std::uint32_t>(layer.top + h));
      u32(extra, static_cast<std::uint32_t>(layer.left + w));
      u8(extra, 0);  // default colour outside
      u8(extra, 0);  // flags
      u16(extra, 0);
    } else {
      u32(extra, 0);
    }
    u32(extra, 0);  // blending ranges
    // A Pascal name (ASCII stand-in) padded to 4, then the Unicode name.
    std::string ascii;
    for (char c : layer.name) ascii += static_cast<unsigned char>(c) < 0x80 ? c : '?';
    u8(extra, static_cast<unsigned>(ascii.size()));
    chars(extra, ascii);
    while ((extra.size() - 8) % 4 != 0) u8(extra, 0);
    // UTF-8 to UTF-16 (the tests' names stay in the basic plane).
    std::vector<unsigned> units;
    for (std::size_t i = 0; i < layer.name.size();) {
      const auto c = static_cast<unsigned char>(layer.name[i]);
      unsigned code = c;
      std::size_t n = 1;
      if (c >= 0xE0) {
        code = (c & 0x0F) << 12 | (layer.name[i + 1] & 0x3F) << 6 | (layer.name[i + 2] & 0x3F);
        n = 3;
      } else if (c >= 0xC0) {
        code = (c & 0x1F) << 6 | (layer.name[i + 1] & 0x3F);
        n = 2;
      }
      units.push_back(code);
      i += n;
    }
    chars(extra, "8BIMluni");
    u32(extra, static_cast<std::uint32_t>(4 + units.size() * 2 + (units.size() % 2 ? 2 : 0)));
    u32(extra, static_cast<std::uint32_t>(units.size()));
    for (unsigned u : units) u16(extra, u);
    if (units.size() % 2) u16(extra, 0);
    if (layer.section != 0) {
      chars(extra, "8BIMlsct");
      u32(extra, 12);
      u32(extra, static_cast<std::uint32_t>(layer.section));
      chars(extra, "8BIM");
      chars(extra, layer.blend);
    }
    if (!layer.extraKey.empty()) {
      chars(extra, "8BIM");
      chars(extra, layer.extraKey);
      u32(extra, 4);
      u32(extra, 0);
    }
    u32(info, static_cast<std::uint32_t>(extra.size()));
    bytes(info, extra);
  }
  for (const auto& layerChannels : channels)
    for (const auto& c : layerChannels) bytes(info, c);
  if (info.size() % 2) u8(info, 0);

  std::vector<std::uint8_t> section;
  if (o.lr16) {
    u32(section, 0);  // no layer info in its usual place
    u32(section, 0);  // global layer mask info
    chars(section, "8BIMLr16");
    u32(section, static_cast<std::uint32_t>(info.size()));
    bytes(section, info);
  } else {
    u32(section, static_cast<std::uint32_t>(info.size()));
    bytes(section, info);
    u32(section, 0);  // global layer mask info
  }
  u32(out, static_cast<std::uint32_t>(section.size()));
  bytes(out, section);
  // The merged image: raw, transparent.
  u16(out, 0);
  out.insert(out.end(), static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4 * (o.depth / 8), 0);
  return out;
}

}  // namespace standee::test
