// Photoshop documents (.psd), read from Adobe's published "Photoshop File Formats Specification":
// the file header, the layer records (groups from their section dividers, names from the Unicode
// 'luni' block), and each layer's channels, raw, RLE (PackBits) or ZIP, at 8 or 16 bits in RGB.
// A layer's path is its group names and its own name joined by '/', named by the pattern as for
// OpenRaster (composeLayeredArt). Written for hostile input: every length is checked against what
// is left before it is used, and every size against the limits before anything is allocated.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <set>

#include "import_canvas_layers.h"
#include "standee/authoring/import/import_art.h"
#include "standee/runtime/detail/deflate.h"
#include "standee/runtime/limits.h"

namespace standee::authoring {
namespace {

/// The spec's largest PSD side; larger documents are PSB, which we do not read.
constexpr int kPsdMaxSide = 30000;
/// Groups nested deeper than this are refused (Photoshop allows 10).
constexpr int kMaxGroupDepth = 64;

/// Big-endian reads over a byte range. A read past the end makes the reader fail (and return 0s);
/// the caller checks ok() before using what it read.
class BigEndian {
 public:
  explicit BigEndian(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::size_t at() const { return at_; }
  [[nodiscard]] std::size_t left() const { return bytes_.size() - at_; }
  std::uint32_t u8() { return read(1); }
  std::uint32_t u16() { return read(2); }
  std::uint32_t u32() { return read(4); }
  std::int32_t i16() { return static_cast<std::int16_t>(read(2)); }
  std::int32_t i32() { return static_cast<std::int32_t>(read(4)); }
  std::string chars(std::size_t n) {
    const auto span = take(n);
    return {span.begin(), span.end()};
  }
  std::span<const std::uint8_t> take(std::size_t n) {
    if (!ok_ || n > left()) {
      ok_ = false;
      return {};
    }
    const auto span = bytes_.subspan(at_, n);
    at_ += n;
    return span;
  }
  void skip(std::size_t n) { take(n); }

 private:
  std::uint32_t read(int n) {
    const auto span = take(static_cast<std::size_t>(n));
    std::uint32_t value = 0;
    for (std::uint8_t b : span) value = value << 8 | b;
    return value;
  }
  std::span<const std::uint8_t> bytes_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

struct Rect {
  std::int32_t top = 0, left = 0, bottom = 0, right = 0;
  [[nodiscard]] int width() const { return right - left; }  // once sane()
  [[nodiscard]] int height() const { return bottom - top; }
  /// A rectangle of at most kPsdMaxSide a side whose corners lie within twice that of the origin
  /// (so no sum or difference of its coordinates can overflow).
  [[nodiscard]] bool sane() const {
    const auto near = [](std::int64_t v) { return v >= -2 * kPsdMaxSide && v <= 2 * kPsdMaxSide; };
    return near(top) && near(left) && near(bottom) && near(right) && bottom >= top && right >= left &&
           bottom - top <= kPsdMaxSide && right - left <= kPsdMaxSide;
  }
};

struct Channel {
  int id = 0;                          ///< 0 red, 1 green, 2 blue, -1 transparency, -2 user mask, -3 real user mask.
  std::span<const std::uint8_t> data;  ///< Compression (2 bytes) and the samples.
  std::uint32_t length = 0;
};

struct LayerRecord {
  Rect rect;
  std::vector<Channel> channels;
  std::string blendKey;
  int opacity = 255;
  bool clipped = false, hidden = false;
  Rect maskRect;
  int maskDefault = 0;
  bool hasMask = false, maskDisabled = false, maskRelative = false;
  std::string name;
  int section = 0;          ///< lsct/lsdk: 1, 2 open or closed group, 3 end of a group; 0 a layer.
  std::string adjustment;   ///< The key of an adjustment or fill layer ("levl", "SoCo", ...).
  bool vectorMask = false;  ///< vmsk / vsms: a vector mask (not applied).
};

std::string utf16ToUtf8(std::span<const std::uint8_t> bytes, std::size_t units) {
  std::string out;
  for (std::size_t i = 0; i < units && 2 * i + 1 < bytes.size(); ++i) {
    std::uint32_t c = static_cast<std::uint32_t>(bytes[2 * i]) << 8 | bytes[2 * i + 1];
    if (c >= 0xD800 && c < 0xDC00 && i + 1 < units && 2 * i + 3 < bytes.size()) {
      const std::uint32_t low = static_cast<std::uint32_t>(bytes[2 * i + 2]) << 8 | bytes[2 * i + 3];
      if (low >= 0xDC00 && low < 0xE000) {
        c = 0x10000 + ((c - 0xD800) << 10) + (low - 0xDC00);
        ++i;
      }
    }
    if (c == 0) break;
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xC0 | c >> 6);
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xE0 | c >> 12);
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | c >> 18);
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

/// Keys of the additional layer information that make a layer an adjustment or a fill layer.
bool adjustmentKey(const std::string& key) {
  static const std::set<std::string> keys = {"SoCo", "GdFl", "PtFl", "brit", "levl", "curv", "expA",
                                             "vibA", "hue ", "hue2", "blnc", "blwh", "phfl", "mixr",
                                             "clrL", "nvrt", "post", "thrs", "grdm", "selc", "CgEd"};
  return keys.count(key) > 0;
}

class PsdReader {
 public:
  PsdReader(std::span<const std::uint8_t> bytes, std::string fileName) : bytes_(bytes), file_(std::move(fileName)) {}

  Expected<ArtSet> read(const ImportOptions& options) {
    BigEndian in(bytes_);
    if (in.chars(4) != "8BPS") return fail("not a Photoshop document (no 8BPS signature)");
    const std::uint32_t version = in.u16();
    if (version == 2)
      return fail("is a large document (PSB); Standee reads PSD: save it as .psd (at most 30,000 pixels a side)");
    if (version != 1) return fail("unknown Photoshop file version " + std::to_string(version));
    in.skip(6);
    const std::uint32_t channels = in.u16();
    const std::uint32_t height = in.u32(), width = in.u32();
    depth_ = static_cast<int>(in.u16());
    const std::uint32_t mode = in.u16();
    if (!in.ok()) return fail("the file header is cut short");
    if (channels < 1 || channels > 56) return fail("the header gives " + std::to_string(channels) + " channels");
    if (width < 1 || height < 1 || width > kPsdMaxSide || height > kPsdMaxSide)
      return fail("the header gives a " + std::to_string(width) + "x" + std::to_string(height) + " canvas");
    if (width > static_cast<std::uint32_t>(limits::kMaxCanvasSide) ||
        height > static_cast<std::uint32_t>(limits::kMaxCanvasSide))
      return fail("the canvas is " + std::to_string(width) + "x" + std::to_string(height) + ", larger than " +
                  std::to_string(limits::kMaxCanvasSide) + " pixels a side");
    if (depth_ != 8 && depth_ != 16)
      return fail("has " + std::to_string(depth_) +
                  " bits per channel; Standee reads 8 and 16: convert it (Image > Mode)");
    if (mode != 3) {
      static const std::array<const char*, 10> names = {"bitmap", "grayscale", "indexed",      "RGB",     "CMYK",
                                                        "?",      "?",         "multichannel", "duotone", "Lab"};
      const std::string name = mode < names.size() ? names[mode] : "unknown";
      return fail("is in " + name + " colour mode; Standee reads RGB: convert it (Image > Mode > RGB Color)");
    }
    width_ = static_cast<int>(width);
    height_ = static_cast<int>(height);
    in.skip(in.u32());  // colour mode data
    in.skip(in.u32());  // image resources
    const std::uint32_t layerAndMaskLength = in.u32();
    if (!in.ok()) return fail("the file is cut short before its layers");
    auto section = in.take(layerAndMaskLength);
    if (!in.ok()) return fail("the layer section is longer than the file");
    if (layerAndMaskLength == 0) return fail("has no layers (a flattened image): save it with its layers");
    BigEndian layers(section);
    const std::uint32_t layerInfoLength = layers.u32();
    auto layerInfo = layers.take(layerInfoLength);
    if (!layers.ok()) return fail("the layer info is longer than its section");
    if (layerInfoLength == 0) {
      // 16-bit documents keep their layers in a global 'Lr16' block after the global mask info.
      layers.skip(layers.u32());
      while (layers.ok() && layers.left() >= 12) {
        const std::string signature = layers.chars(4), key = layers.chars(4);
        const std::uint32_t length = layers.u32();
        auto data = layers.take(length);
        if (!layers.ok() || (signature != "8BIM" && signature != "8B64")) break;
        if (key == "Lr16" || key == "Lr32") {
          layerInfo = data;
          break;
        }
        layers.skip(length % 2 == 1 && layers.left() > 0 ? 1 : 0);
      }
      if (layerInfo.empty()) return fail("has no layers (a flattened image): save it with its layers");
    }
    if (Status s = readLayerInfo(layerInfo); !s) return s.error();
    return compose(options);
  }

 private:
  Error fail(const std::string& what, const std::string& where = "") const { return Error{file_, where, what}; }
  static std::string layerWhere(const LayerRecord& layer) { return "layer \"" + layer.name + "\""; }

  Status readLayerInfo(std::span<const std::uint8_t> info) {
    BigEndian in(info);
    const int count = std::abs(in.i16());  // negative: the first alpha channel is the merged transparency
    if (!in.ok() || count == 0) return fail("has no layers (a flattened image): save it with its layers");
    if (count > limits::kMaxStackLayers)
      return fail("has " + std::to_string(count) + " layers, more than " + std::to_string(limits::kMaxStackLayers));
    records_.resize(static_cast<std::size_t>(count));
    for (LayerRecord& layer : records_) {
      layer.rect = {in.i32(), in.i32(), in.i32(), in.i32()};
      const std::uint32_t channels = in.u16();
      if (!in.ok()) return fail("the layer records are cut short");
      if (channels > 56) return fail("a layer record gives " + std::to_string(channels) + " channels");
      for (std::uint32_t c = 0; c < channels; ++c) {
        Channel channel;
        channel.id = in.i16();
        channel.length = in.u32();
        layer.channels.push_back(channel);
      }
      if (in.chars(4) != "8BIM") return fail("a layer record has no 8BIM blend mode signature (the file is damaged)");
      layer.blendKey = in.chars(4);
      layer.opacity = static_cast<int>(in.u8());
      layer.clipped = in.u8() != 0;
      layer.hidden = (in.u8() & 0x02) != 0;
      in.skip(1);
      const std::uint32_t extraLength = in.u32();
      auto extra = in.take(extraLength);
      if (!in.ok()) return fail("the layer records are cut short");
      if (Status s = readExtra(extra, layer); !s) return s;
      if (!layer.rect.sane())
        return fail("its bounds are not a rectangle of at most 30,000 pixels a side", layerWhere(layer));
      if (layer.hasMask && !layer.maskDisabled && !layer.maskRect.sane())
        return fail("its layer mask's bounds are not a rectangle of at most 30,000 pixels a side", layerWhere(layer));
    }
    // The channel data follows the records, layer by layer, channel by channel.
    for (LayerRecord& layer : records_) {
      for (Channel& channel : layer.channels) {
        channel.data = in.take(channel.length);
        if (!in.ok()) return fail("its channel data is longer than the file", layerWhere(layer));
      }
    }
    return Done{};
  }

  Status readExtra(std::span<const std::uint8_t> extra, LayerRecord& layer) {
    BigEndian in(extra);
    const std::uint32_t maskLength = in.u32();
    auto mask = in.take(maskLength);
    if (maskLength >= 18) {
      BigEndian m(mask);
      layer.maskRect = {m.i32(), m.i32(), m.i32(), m.i32()};
      layer.maskDefault = static_cast<int>(m.u8());
      const std::uint32_t flags = m.u8();
      layer.hasMask = true;
      layer.maskRelative = (flags & 0x01) != 0;
      layer.maskDisabled = (flags & 0x02) != 0;
    }
    in.skip(in.u32());  // blending ranges
    const std::uint32_t nameLength = in.u8();
    layer.name = in.chars(nameLength);
    in.skip((4 - (1 + nameLength) % 4) % 4);
    if (!in.ok()) return fail("a layer record's extra data is cut short");
    while (in.left() >= 12) {
      const std::string signature = in.chars(4), key = in.chars(4);
      const std::uint32_t length = in.u32();
      auto data = in.take(length);
      if (!in.ok() || (signature != "8BIM" && signature != "8B64"))
        return fail("damaged additional layer information", "layer \"" + layer.name + "\"");
      BigEndian d(data);
      if (key == "luni") {
        const std::uint32_t units = d.u32();
        if (d.ok() && units <= (data.size() - 4) / 2) layer.name = utf16ToUtf8(data.subspan(4), units);
      } else if (key == "lsct" || key == "lsdk") {
        layer.section = static_cast<int>(d.u32());
        if (data.size() >= 12) {
          d.skip(4);
          layer.blendKey = d.chars(4);
        }
      } else if (key == "vmsk" || key == "vsms") {
        layer.vectorMask = true;
      } else if (adjustmentKey(key)) {
        layer.adjustment = key;
      }
    }
    return Done{};
  }

  /// Whether a channel's data can hold `width` x `height` samples at all, before anything that
  /// size is allocated: raw data holds every byte, a PackBits pair gives at most 128 bytes, and
  /// deflate expands at most about 1032:1.
  Status plausible(const Channel& channel, int width, int height, const std::string& where) const {
    const std::uint64_t size =
        static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) * (depth_ == 16 ? 2u : 1u);
    if (size == 0) return Done{};
    if (channel.data.size() < 2) return Error{file_, where, "a channel has no compression field"};
    const std::uint64_t bytes = channel.data.size() - 2;
    const std::uint32_t compression = static_cast<std::uint32_t>(channel.data[0]) << 8 | channel.data[1];
    bool enough = true;
    if (compression == 0) enough = bytes >= size;
    if (compression == 1)
      enough = bytes >= 2ull * static_cast<std::uint64_t>(height) &&
               size <= 64 * (bytes - 2ull * static_cast<std::uint64_t>(height));
    if (compression == 2 || compression == 3) enough = size <= 1032 * bytes + 1032;
    if (!enough)
      return Error{file_, where,
                   "a channel's data (" + std::to_string(bytes) + " bytes) cannot hold its " + std::to_string(width) +
                       "x" + std::to_string(height) + " samples"};
    return Done{};
  }

  /// One channel's samples as 8 bits, `width` x `height`.
  Expected<std::vector<std::uint8_t>> channelSamples(const Channel& channel, int width, int height,
                                                     const std::string& where) const {
    const std::size_t bytesPerSample = depth_ == 16 ? 2 : 1;
    const std::size_t rowBytes = static_cast<std::size_t>(width) * bytesPerSample;
    const std::size_t size = rowBytes * static_cast<std::size_t>(height);
    std::vector<std::uint8_t> out(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
    if (size == 0) return out;
    BigEndian in(channel.data);
    const std::uint32_t compression = in.u16();
    if (!in.ok()) return Error{file_, where, "a channel has no compression field"};
    std::vector<std::uint8_t> raw;
    if (compression == 0) {
      auto samples = in.take(size);
      if (!in.ok()) return Error{file_, where, "a channel's raw data is shorter than its size"};
      raw.assign(samples.begin(), samples.end());
    } else if (compression == 1) {
      // PackBits, a row at a time; the rows' byte counts first.
      std::vector<std::uint32_t> counts(static_cast<std::size_t>(height));
      std::size_t total = 0;
      for (auto& count : counts) total += count = in.u16();
      if (!in.ok() || total > in.left()) return Error{file_, where, "a channel's RLE row lengths exceed its data"};
      raw.resize(size);
      for (int row = 0; row < height; ++row) {
        auto packed = in.take(counts[static_cast<std::size_t>(row)]);
        std::uint8_t* target = raw.data() + static_cast<std::size_t>(row) * rowBytes;
        std::size_t written = 0;
        for (std::size_t i = 0; i < packed.size();) {
          const int header = static_cast<std::int8_t>(packed[i++]);
          if (header >= 0) {
            const auto n = static_cast<std::size_t>(header) + 1;
            if (i + n > packed.size() || written + n > rowBytes)
              return Error{file_, where, "RLE data runs past the end of a row"};
            std::memcpy(target + written, packed.data() + i, n);
            i += n;
            written += n;
          } else if (header != -128) {
            const auto n = static_cast<std::size_t>(1 - header);
            if (i >= packed.size() || written + n > rowBytes)
              return Error{file_, where, "RLE data runs past the end of a row"};
            std::memset(target + written, packed[i++], n);
            written += n;
          }
        }
        if (written != rowBytes) return Error{file_, where, "an RLE row is shorter than the layer"};
      }
    } else if (compression == 2 || compression == 3) {
      // zlib: a 2-byte header, raw DEFLATE, an Adler-32 we do not need.
      auto stream = in.take(in.left());
      if (stream.size() < 2 || (stream[0] & 0x0F) != 8) return Error{file_, where, "a channel's ZIP data is not zlib"};
      auto inflated = inflateRaw(stream.subspan(2), size, file_ + ": " + where);
      if (!inflated) return inflated.error();
      raw = std::move(*inflated);
      if (compression == 3) {  // each row delta-coded, by sample
        for (int row = 0; row < height; ++row) {
          std::uint8_t* r = raw.data() + static_cast<std::size_t>(row) * rowBytes;
          if (bytesPerSample == 1) {
            for (std::size_t i = 1; i < rowBytes; ++i) r[i] = static_cast<std::uint8_t>(r[i] + r[i - 1]);
          } else {
            for (std::size_t i = 2; i < rowBytes; i += 2) {
              const unsigned value = ((r[i] << 8 | r[i + 1]) + (r[i - 2] << 8 | r[i - 1])) & 0xFFFF;
              r[i] = static_cast<std::uint8_t>(value >> 8);
              r[i + 1] = static_cast<std::uint8_t>(value & 0xFF);
            }
          }
        }
      }
    } else {
      return Error{file_, where, "unknown channel compression " + std::to_string(compression)};
    }
    if (bytesPerSample == 1) return raw;
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = static_cast<std::uint8_t>(((raw[2 * i] << 8 | raw[2 * i + 1]) * 255 + 32767) / 65535);
    return out;
  }

  /// A pixel layer's straight RGBA over its bounds, its user mask applied.
  Expected<Image> layerPixels(const LayerRecord& layer) {
    const std::string where = layerWhere(layer);
    const int w = layer.rect.width(), h = layer.rect.height();
    decodedBytes_ += static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) * 8;
    if (decodedBytes_ > limits::kMaxAtlasDecodedBytes)
      return fail("its layers decode to more than " + std::to_string(limits::kMaxAtlasDecodedBytes >> 20) + " MiB");
    for (const Channel& channel : layer.channels) {
      const bool mask = channel.id == -2 && layer.hasMask && !layer.maskDisabled;
      if (!(channel.id >= -1 && channel.id <= 2) && !mask) continue;
      const int cw = mask ? layer.maskRect.width() : w, ch = mask ? layer.maskRect.height() : h;
      if (Status s = plausible(channel, cw, ch, where); !s) return s.error();
    }
    Image image(w, h);
    bool alpha = false;
    for (std::size_t i = 0; i + 3 < image.rgba.size(); i += 4) image.rgba[i + 3] = 255;
    for (const Channel& channel : layer.channels) {
      if (channel.id >= 0 && channel.id <= 2) {
        auto samples = channelSamples(channel, w, h, where);
        if (!samples) return samples.error();
        for (std::size_t p = 0; p < samples->size(); ++p)
          image.rgba[p * 4 + static_cast<std::size_t>(channel.id)] = (*samples)[p];
      } else if (channel.id == -1) {
        auto samples = channelSamples(channel, w, h, where);
        if (!samples) return samples.error();
        for (std::size_t p = 0; p < samples->size(); ++p) image.rgba[p * 4 + 3] = (*samples)[p];
        alpha = true;
      } else if (channel.id == -2 && layer.hasMask && !layer.maskDisabled) {
        const Rect& m = layer.maskRect;
        auto samples = channelSamples(channel, m.width(), m.height(), where);
        if (!samples) return samples.error();
        // Mask bounds are on the canvas; outside them the mask is its default colour.
        for (int y = 0; y < h; ++y) {
          for (int x = 0; x < w; ++x) {
            const int cx = layer.rect.left + x, cy = layer.rect.top + y;
            const bool inside = cx >= m.left && cx < m.right && cy >= m.top && cy < m.bottom;
            const int value =
                inside ? (*samples)[static_cast<std::size_t>(cy - m.top) * static_cast<std::size_t>(m.width()) +
                                    static_cast<std::size_t>(cx - m.left)]
                       : layer.maskDefault;
            std::uint8_t& a = image.pixel(x, y)[3];
            a = static_cast<std::uint8_t>((a * value + 127) / 255);
          }
        }
      }
    }
    if (!alpha) warnings_.push_back({file_, where, "has no transparency channel: imported opaque"});
    return image;
  }

  Expected<ArtSet> compose(const ImportOptions& options) {
    ArtSet art;
    art.format = ArtFormat::Psd;
    // Records run bottom to top; a group is its end marker (section 3) below its layers and its
    // own record (section 1 or 2) above them. Top to bottom, then: a group record opens a group.
    struct Group {
      std::string path;
      double opacity = 1;
      bool hidden = false;
    };
    std::vector<Group> groups = {{"", 1.0, false}};
    std::vector<PathLayer> layers;
    std::vector<const LayerRecord*> sources;
    int vectorMasks = 0;
    for (auto it = records_.rbegin(); it != records_.rend(); ++it) {
      const LayerRecord& layer = *it;
      const Group& parent = groups.back();
      if (layer.section == 1 || layer.section == 2) {
        if (groups.size() > static_cast<std::size_t>(kMaxGroupDepth))
          return fail("groups are nested more than " + std::to_string(kMaxGroupDepth) + " deep", layerWhere(layer));
        groups.push_back(
            {parent.path + layer.name + "/", parent.opacity * layer.opacity / 255.0, parent.hidden || layer.hidden});
        continue;
      }
      if (layer.section == 3) {
        if (groups.size() == 1) return fail("a group ends that never began (the file is damaged)", layerWhere(layer));
        groups.pop_back();
        continue;
      }
      const std::string path = parent.path + layer.name;
      if (!layer.adjustment.empty())
        return fail("is an adjustment or fill layer ('" + layer.adjustment +
                        "'): merge it into the layers it changes, or delete it, then import again",
                    "layer \"" + path + "\"");
      if (layer.clipped)
        return fail("is clipped to the layer below it (a clipping mask): merge it down or release the clipping mask",
                    "layer \"" + path + "\"");
      vectorMasks += layer.vectorMask;
      layers.push_back({path, layer.rect.left, layer.rect.top, parent.opacity * layer.opacity / 255.0,
                        parent.hidden || layer.hidden, layer.blendKey == "norm" ? std::string() : layer.blendKey});
      sources.push_back(&layer);
    }
    if (groups.size() != 1) warnings_.push_back({file_, "", "a group is not closed; its layers are read anyway"});
    if (vectorMasks > 0)
      warnings_.push_back(
          {file_, "", std::to_string(vectorMasks) + " layers with a vector mask: the mask is not applied"});
    auto composed = composeLayeredArt(std::move(art), layers, width_, height_, file_, "its layers", options,
                                      [&](std::size_t index) { return layerPixels(*sources[index]); });
    if (!composed) return composed.error();
    composed->warnings.insert(composed->warnings.begin(), warnings_.begin(), warnings_.end());
    return composed;
  }

  std::span<const std::uint8_t> bytes_;
  std::string file_;
  int width_ = 0, height_ = 0, depth_ = 8;
  std::vector<LayerRecord> records_;
  std::vector<Warning> warnings_;
  std::uint64_t decodedBytes_ = 0;
};

}  // namespace

Expected<ArtSet> readPsdBytes(std::span<const std::uint8_t> bytes, const std::string& fileName,
                              const ImportOptions& options) {
  return PsdReader(bytes, fileName).read(options);
}

}  // namespace standee::authoring
