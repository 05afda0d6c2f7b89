// OpenRaster (.ora): a zip holding "mimetype" ("image/openraster"), "stack.xml" (nested <stack>
// groups of <layer src x y opacity visibility composite-op>, the top-most first) and the layer
// PNGs. A layer's path is its group names and its own name joined by '/', named by the pattern.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "import_canvas_layers.h"
#include "standee/authoring/import/import_art.h"
#include "standee/authoring/import/zip_archive.h"
#include "standee/runtime/limits.h"

namespace standee::authoring {
namespace {

// ---- A small XML reader: elements, attributes, entities; no DTD, text ignored ------------------

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<XmlElement> children;
  [[nodiscard]] std::string attribute(const std::string& key, std::string fallback = {}) const {
    auto it = attributes.find(key);
    return it == attributes.end() ? fallback : it->second;
  }
};

class XmlReader {
 public:
  XmlReader(std::string_view text, std::string fileName) : text_(text), fileName_(std::move(fileName)) {}

  Expected<XmlElement> document() {
    skipMisc();
    if (at_ < text_.size() && text_.substr(at_, 9) == "<!DOCTYPE") return fail("DOCTYPE declarations are not accepted");
    if (at_ >= text_.size() || text_[at_] != '<') return fail("no root element");
    auto root = element(0);
    if (!root) return root;
    skipMisc();
    if (at_ != text_.size()) return fail("content after the root element");
    return root;
  }

 private:
  Error fail(const std::string& what) const {
    // Line of the failure, for the artist who opens the file.
    const auto line =
        1 + std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(std::min(at_, text_.size())), '\n');
    return Error{fileName_, "line " + std::to_string(line), what};
  }
  void skipSpace() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
  }
  // Whitespace, comments and processing instructions (<?xml ...?>).
  void skipMisc() {
    while (true) {
      skipSpace();
      if (text_.substr(at_, 4) == "<!--") {
        const std::size_t end = text_.find("-->", at_ + 4);
        at_ = end == std::string_view::npos ? text_.size() : end + 3;
      } else if (text_.substr(at_, 2) == "<?") {
        const std::size_t end = text_.find("?>", at_ + 2);
        at_ = end == std::string_view::npos ? text_.size() : end + 2;
      } else {
        return;
      }
    }
  }
  static bool nameChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':' || c == '.' ||
           static_cast<unsigned char>(c) >= 0x80;
  }
  std::string name() {
    const std::size_t start = at_;
    while (at_ < text_.size() && nameChar(text_[at_])) ++at_;
    return std::string(text_.substr(start, at_ - start));
  }
  Expected<std::string> decode(std::string_view raw) {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const std::size_t end = raw.find(';', i);
      if (end == std::string_view::npos || end - i > 10) return fail("malformed entity in an attribute");
      const std::string_view entity = raw.substr(i + 1, end - i - 1);
      if (entity == "amp")
        out += '&';
      else if (entity == "lt")
        out += '<';
      else if (entity == "gt")
        out += '>';
      else if (entity == "quot")
        out += '"';
      else if (entity == "apos")
        out += '\'';
      else if (entity.size() > 1 && entity[0] == '#') {
        const bool hex = entity[1] == 'x' || entity[1] == 'X';
        unsigned long code = 0;
        const std::string digits(entity.substr(hex ? 2 : 1));
        if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [&](char c) {
              return hex ? std::isxdigit(static_cast<unsigned char>(c)) : std::isdigit(static_cast<unsigned char>(c));
            }))
          return fail("malformed character reference");
        code = std::stoul(digits, nullptr, hex ? 16 : 10);
        if (code == 0 || code > 0x10FFFF) return fail("character reference out of range");
        // UTF-8 encode.
        if (code < 0x80) {
          out += static_cast<char>(code);
        } else if (code < 0x800) {
          out += static_cast<char>(0xC0 | (code >> 6));
          out += static_cast<char>(0x80 | (code & 0x3F));
        } else if (code < 0x10000) {
          out += static_cast<char>(0xE0 | (code >> 12));
          out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
          out += static_cast<char>(0x80 | (code & 0x3F));
        } else {
          out += static_cast<char>(0xF0 | (code >> 18));
          out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
          out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
          out += static_cast<char>(0x80 | (code & 0x3F));
        }
      } else {
        return fail("unknown entity &" + std::string(entity) + ";");
      }
      i = end;
    }
    return out;
  }
  Expected<XmlElement> element(int depth) {
    if (depth > limits::kMaxStackDepth)
      return fail("elements nested deeper than " + std::to_string(limits::kMaxStackDepth));
    if (++elements_ > limits::kMaxStackLayers * 2) return fail("too many elements");
    ++at_;  // '<'
    XmlElement node;
    node.name = name();
    if (node.name.empty()) return fail("element without a name");
    while (true) {
      skipSpace();
      if (at_ >= text_.size()) return fail("file ends inside <" + node.name + ">");
      if (text_[at_] == '/') {
        if (text_.substr(at_, 2) != "/>") return fail("malformed tag <" + node.name + ">");
        at_ += 2;
        return node;
      }
      if (text_[at_] == '>') {
        ++at_;
        break;
      }
      std::string key = name();
      if (key.empty()) return fail("malformed attribute in <" + node.name + ">");
      skipSpace();
      if (at_ >= text_.size() || text_[at_] != '=') return fail("attribute '" + key + "' has no value");
      ++at_;
      skipSpace();
      if (at_ >= text_.size() || (text_[at_] != '"' && text_[at_] != '\''))
        return fail("attribute '" + key + "' is not quoted");
      const char quote = text_[at_++];
      const std::size_t end = text_.find(quote, at_);
      if (end == std::string_view::npos) return fail("attribute '" + key + "' is not closed");
      auto value = decode(text_.substr(at_, end - at_));
      if (!value) return value.error();
      at_ = end + 1;
      if (!node.attributes.emplace(std::move(key), std::move(*value)).second)
        return fail("attribute repeated in <" + node.name + ">");
    }
    // Content: children, comments, text (ignored), then the end tag.
    while (true) {
      const std::size_t next = text_.find('<', at_);
      if (next == std::string_view::npos) return fail("<" + node.name + "> is not closed");
      at_ = next;
      if (text_.substr(at_, 4) == "<!--" || text_.substr(at_, 2) == "<?") {
        skipMisc();
        continue;
      }
      if (text_.substr(at_, 9) == "<![CDATA[") {
        const std::size_t end = text_.find("]]>", at_);
        if (end == std::string_view::npos) return fail("CDATA section is not closed");
        at_ = end + 3;
        continue;
      }
      if (text_.substr(at_, 2) == "</") {
        at_ += 2;
        const std::string closing = name();
        skipSpace();
        if (closing != node.name || at_ >= text_.size() || text_[at_] != '>')
          return fail("<" + node.name + "> is closed by </" + closing + ">");
        ++at_;
        return node;
      }
      auto child = element(depth + 1);
      if (!child) return child;
      node.children.push_back(std::move(*child));
    }
  }

  std::string_view text_;
  std::string fileName_;
  std::size_t at_ = 0;
  int elements_ = 0;
};

// ---- The stack -------------------------------------------------------------------------------------

struct OraLayer {
  std::string path;  // group names and layer name, '/'-joined
  std::string src;
  int x = 0, y = 0;
  double opacity = 1.0;
  bool hidden = false;
  std::string compositeOp;
};

Expected<int> intAttribute(const XmlElement& e, const char* key, const std::string& file) {
  const std::string text = e.attribute(key, "0");
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used != text.size() || !(std::abs(value) <= 1 << 20)) throw std::invalid_argument(text);
    return static_cast<int>(std::lround(value));
  } catch (const std::exception&) {
    return Error{file, "<" + e.name + " name=\"" + e.attribute("name") + "\">",
                 std::string(key) + "=\"" + text + "\" is not a number"};
  }
}

Status collectLayers(const XmlElement& stack, const std::string& prefix, int dx, int dy, double opacity, bool hidden,
                     const std::string& file, std::vector<OraLayer>& out) {
  for (const XmlElement& child : stack.children) {
    if (child.name != "stack" && child.name != "layer") continue;
    auto x = intAttribute(child, "x", file);
    if (!x) return x.error();
    auto y = intAttribute(child, "y", file);
    if (!y) return y.error();
    double childOpacity = 1.0;
    try {
      childOpacity = std::clamp(std::stod(child.attribute("opacity", "1")), 0.0, 1.0);
    } catch (const std::exception&) {
      return Error{file, "<" + child.name + " name=\"" + child.attribute("name") + "\">", "opacity is not a number"};
    }
    const bool childHidden = hidden || child.attribute("visibility", "visible") == "hidden";
    const std::string name = child.attribute("name");
    if (child.name == "stack") {
      const std::string groupPath = name.empty() ? prefix : prefix + name + "/";
      if (Status s = collectLayers(child, groupPath, dx + *x, dy + *y, opacity * childOpacity, childHidden, file, out);
          !s)
        return s;
      continue;
    }
    if (out.size() >= static_cast<std::size_t>(limits::kMaxStackLayers))
      return Error{file, "stack.xml", "more than " + std::to_string(limits::kMaxStackLayers) + " layers"};
    out.push_back({prefix + name, child.attribute("src"), dx + *x, dy + *y, opacity * childOpacity, childHidden,
                   child.attribute("composite-op", "svg:src-over")});
  }
  return Done{};
}

}  // namespace

Expected<ArtSet> readOpenRasterBytes(std::vector<std::uint8_t> bytes, const std::string& fileName,
                                     const ImportOptions& options) {
  auto archive = ZipArchive::open(std::move(bytes), fileName);
  if (!archive) return archive.error();
  ArtSet art;
  art.format = ArtFormat::OpenRaster;
  if (const ZipEntry* mimetype = archive->find("mimetype")) {
    auto type = archive->read(*mimetype);
    if (!type) return type.error();
    if (std::string(type->begin(), type->end()) != "image/openraster")
      return Error{fileName, "mimetype", "is not \"image/openraster\": not an OpenRaster file"};
  } else {
    art.warnings.push_back({fileName, "", "has no mimetype entry; read as OpenRaster anyway"});
  }
  const ZipEntry* stackEntry = archive->find("stack.xml");
  if (!stackEntry) return Error{fileName, "", "has no stack.xml: not an OpenRaster file"};
  auto stackBytes = archive->read(*stackEntry);
  if (!stackBytes) return stackBytes.error();
  const std::string stackText(stackBytes->begin(), stackBytes->end());
  auto root = XmlReader(stackText, fileName + ": stack.xml").document();
  if (!root) return root.error();
  if (root->name != "image")
    return Error{fileName + ": stack.xml", "", "root element is <" + root->name + ">, not <image>"};
  auto width = intAttribute(*root, "w", fileName);
  if (!width) return width.error();
  auto height = intAttribute(*root, "h", fileName);
  if (!height) return height.error();
  if (*width <= 0 || *height <= 0 || *width > limits::kMaxCanvasSide || *height > limits::kMaxCanvasSide) {
    return Error{fileName, "stack.xml <image>",
                 "canvas " + std::to_string(*width) + "x" + std::to_string(*height) + " is empty or larger than " +
                     std::to_string(limits::kMaxCanvasSide)};
  }
  std::vector<OraLayer> layers;
  for (const XmlElement& child : root->children) {
    if (child.name != "stack") continue;
    // The root stack's own name (if any) is not part of the layer paths.
    if (Status s = collectLayers(child, "", 0, 0, 1.0, false, fileName, layers); !s) return s.error();
  }

  std::vector<PathLayer> paths;
  paths.reserve(layers.size());
  for (const OraLayer& layer : layers)
    paths.push_back({layer.path, layer.x, layer.y, layer.opacity, layer.hidden,
                     layer.compositeOp == "svg:src-over" ? std::string() : layer.compositeOp});
  // Decoded pixels of every layer together, from the PNG headers before anything is decoded.
  std::uint64_t decodedBytes = 0;
  return composeLayeredArt(std::move(art), paths, *width, *height, fileName, "stack.xml", options,
                           [&](std::size_t index) -> Expected<Image> {
                             const OraLayer& layer = layers[index];
                             const ZipEntry* entry = archive->find(layer.src);
                             if (layer.src.empty() || !entry)
                               return Error{fileName + ": layer \"" + layer.path + "\"", "",
                                            "its image \"" + layer.src + "\" is not in the file"};
                             auto png = archive->read(*entry);
                             if (!png) return png.error();
                             auto size = probePng(*png, fileName + ": " + layer.src);
                             if (!size) return size.error();
                             decodedBytes +=
                                 static_cast<std::uint64_t>(size->width) * static_cast<std::uint64_t>(size->height) * 4;
                             if (decodedBytes > limits::kMaxAtlasDecodedBytes)
                               return Error{fileName, "",
                                            "its layers decode to more than " +
                                                std::to_string(limits::kMaxAtlasDecodedBytes >> 20) + " MiB"};
                             return decodePng(*png, fileName + ": " + layer.src);
                           });
}

}  // namespace standee::authoring
