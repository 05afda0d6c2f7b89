#include "standee/runtime/package.h"

#include <algorithm>
#include <cstring>
#include <functional>
#include <map>
#include <span>

#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/project_json.h"

namespace standee {

namespace {

constexpr char kMagic[8] = {'S', 'T', 'D', 'P', 'K', 'G', '\0', '\1'};
constexpr std::uint32_t kMaxEntries = 16384;
constexpr std::uint64_t kMaxPackageBytes = 1ull << 30;
constexpr char kAtlasMagic[8] = {'S', 'T', 'D', 'A', 'T', 'L', 'A', 'S'};
constexpr std::size_t kAtlasHeaderBytes = 8 + 3 * 4;  // magic, version, page count, rect count
constexpr std::size_t kAtlasRectBytes = 7 * 4;        // part, view, page, x, y, width, height

// The version of a package decodePackage() accepted.
std::uint32_t decodedVersion(std::string_view bytes) {
  std::uint32_t version = 0;
  std::memcpy(&version, bytes.data() + sizeof kMagic, 4);
  return version;
}

template <class T>
void put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

}  // namespace

bool isSafePackageName(std::string_view name) {
  if (name.empty() || name.size() > 256 || name.front() == '/' || name.back() == '/') return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.' || c == '/';
    if (!ok) return false;
  }
  // No empty, "." or ".." path components.
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t end = std::min(name.find('/', start), name.size());
    const std::string_view part = name.substr(start, end - start);
    if (part.empty() || part == "." || part == "..") return false;
    start = end + 1;
  }
  return true;
}

namespace {
// The oldest package version whose readers understand this project (1 and 2 differ in the
// drawings' storage, not in the project).
std::uint32_t oldestPackageVersionHolding(const Project& project) {
  if (projectFormatVersionFor(project) >= 3) return 4;
  return project.animated() ? 3 : 1;
}
}  // namespace

std::uint32_t packageVersionFor(const Project& project, bool runtimeTransitions) {
  return std::max(runtimeTransitions ? 5u : 2u, oldestPackageVersionHolding(project));
}

std::string encodePackage(const std::vector<PackageEntry>& entries, std::uint32_t version) {
  std::string out(kMagic, sizeof kMagic);
  put<std::uint32_t>(out, version);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(entries.size()));
  for (const PackageEntry& e : entries) {
    put<std::uint32_t>(out, static_cast<std::uint32_t>(e.name.size()));
    out += e.name;
    put<std::uint64_t>(out, e.bytes.size());
    out += e.bytes;
  }
  return out;
}

Expected<std::vector<PackageEntry>> decodePackage(std::string_view bytes, const std::string& file) {
  if (bytes.size() < sizeof kMagic + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return Error{file, "header", "not a Standee character package"};
  }
  if (bytes.size() > kMaxPackageBytes) return Error{file, "", "the package is larger than 1 GiB"};
  std::size_t at = sizeof kMagic;
  auto read = [&](void* into, std::size_t size) {
    if (size > bytes.size() - at) return false;
    std::memcpy(into, bytes.data() + at, size);
    at += size;
    return true;
  };
  std::uint32_t version = 0, count = 0;
  read(&version, 4);
  read(&count, 4);
  if (version > kPackageFormatVersion) {
    return Error{file, "header",
                 "written by a newer Standee (package format " + std::to_string(version) + ", this one reads up to " +
                     std::to_string(kPackageFormatVersion) + ")"};
  }
  if (version < kOldestPackageFormatVersion) {
    return Error{file, "header", "unknown package format version " + std::to_string(version)};
  }
  if (count > kMaxEntries) return Error{file, "header", "absurd entry count " + std::to_string(count)};
  std::vector<PackageEntry> entries;
  std::map<std::string, bool> seen;
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::string where = "entry " + std::to_string(i);
    std::uint32_t nameSize = 0;
    if (!read(&nameSize, 4)) return Error{file, where, "the package is truncated"};
    if (nameSize > 256) return Error{file, where, "entry name too long"};
    std::string name(nameSize, '\0');
    if (!read(name.data(), nameSize)) return Error{file, where, "the package is truncated"};
    if (!isSafePackageName(name)) return Error{file, where, "unsafe entry name \"" + name + "\" (refused)"};
    if (seen[name]) return Error{file, name, "duplicate entry"};
    seen[name] = true;
    std::uint64_t size = 0;
    if (!read(&size, 8)) return Error{file, name, "the package is truncated"};
    if (size > bytes.size() - at) return Error{file, name, "the package is truncated"};
    entries.push_back({name, std::string(bytes.substr(at, size))});
    at += size;
  }
  if (at != bytes.size()) return Error{file, "end", "unexpected bytes after the last entry"};
  return entries;
}

std::string packageTransitionName(int part, View from) {
  return "transitions/" + std::to_string(part) + "/" + std::string(viewName(from)) + ".sdt";
}

std::string packageAtlasPageName(int page) { return "atlas/" + std::to_string(page) + ".png"; }

std::string encodeAtlasTable(const AtlasLayout& layout) {
  std::string out(kAtlasMagic, sizeof kAtlasMagic);
  std::uint32_t count = 0;
  for (const AtlasRect& r : layout.rects) count += r.empty() ? 0 : 1;
  put<std::uint32_t>(out, kAtlasTableVersion);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(layout.pages.size()));
  put<std::uint32_t>(out, count);
  for (std::size_t i = 0; i < layout.rects.size(); ++i) {
    const AtlasRect& r = layout.rects[i];
    if (r.empty()) continue;
    for (std::size_t v :
         {slotPart(i), static_cast<std::size_t>(viewIndex(slotView(i))), static_cast<std::size_t>(r.page),
          static_cast<std::size_t>(r.x), static_cast<std::size_t>(r.y), static_cast<std::size_t>(r.width),
          static_cast<std::size_t>(r.height)}) {
      put<std::uint32_t>(out, static_cast<std::uint32_t>(v));
    }
  }
  return out;
}

namespace {

std::uint32_t u32At(std::string_view bytes, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

}  // namespace

Expected<std::uint32_t> atlasTablePageCount(std::string_view bytes, const std::string& file) {
  const std::string where = kPackageAtlasTable;
  if (bytes.size() < kAtlasHeaderBytes || std::memcmp(bytes.data(), kAtlasMagic, sizeof kAtlasMagic) != 0) {
    return Error{file, where, "not an atlas table (bad header)"};
  }
  const std::uint32_t version = u32At(bytes, 8);
  if (version == 0 || version > kAtlasTableVersion) {
    return Error{file, where,
                 "atlas table version " + std::to_string(version) + " (this Standee reads up to " +
                     std::to_string(kAtlasTableVersion) + ")"};
  }
  const std::uint32_t pages = u32At(bytes, 12);
  if (pages > static_cast<std::uint32_t>(limits::kMaxAtlasPages)) {
    return Error{file, where,
                 "absurd atlas page count " + std::to_string(pages) + " (at most " +
                     std::to_string(limits::kMaxAtlasPages) + ")"};
  }
  return pages;
}

Expected<AtlasLayout> decodeAtlasTable(std::string_view bytes, const std::vector<ImageSize>& pages,
                                       const std::vector<bool>& presence, const std::string& file) {
  const std::string where = kPackageAtlasTable;
  auto pageCount = atlasTablePageCount(bytes, file);
  if (!pageCount) return pageCount.error();
  if (*pageCount != pages.size()) return Error{file, where, "page count does not match the pages given"};
  const std::uint32_t count = u32At(bytes, 16);
  if (count > presence.size()) {
    return Error{file, where,
                 "absurd rectangle count " + std::to_string(count) + " for " +
                     std::to_string(presence.size() / kViewCount) + " parts"};
  }
  const std::uint64_t expected = kAtlasHeaderBytes + std::uint64_t{count} * kAtlasRectBytes;
  if (bytes.size() != expected) {
    return Error{
        file, where,
        bytes.size() < expected ? "the atlas table is truncated" : "unexpected bytes after the last rectangle"};
  }
  AtlasLayout layout;
  layout.pages = pages;
  layout.rects.assign(presence.size(), {});
  std::vector<bool> pageUsed(pages.size(), false);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t at = kAtlasHeaderBytes + std::size_t{i} * kAtlasRectBytes;
    const std::uint32_t part = u32At(bytes, at), view = u32At(bytes, at + 4), page = u32At(bytes, at + 8);
    const std::uint32_t x = u32At(bytes, at + 12), y = u32At(bytes, at + 16);
    const std::uint32_t w = u32At(bytes, at + 20), h = u32At(bytes, at + 24);
    const std::string rect = "rectangle " + std::to_string(i);
    if (view >= static_cast<std::uint32_t>(kViewCount) || part >= presence.size() / kViewCount) {
      return Error{file, where,
                   rect + " names part " + std::to_string(part) + " view " + std::to_string(view) +
                       ", which the project does not have"};
    }
    const std::string what =
        rect + " (part " + std::to_string(part) + " " + std::string(viewName(viewAt(static_cast<int>(view)))) + ")";
    const std::size_t slot = partViewSlot(part, viewAt(static_cast<int>(view)));
    if (!presence[slot]) return Error{file, where, what + ": the part is absent in that view"};
    if (!layout.rects[slot].empty()) return Error{file, where, what + ": a second rectangle for the same drawing"};
    if (page >= pages.size()) return Error{file, where, what + ": no page " + std::to_string(page)};
    const ImageSize size = pages[page];
    if (w == 0 || h == 0 || std::uint64_t{x} + w > static_cast<std::uint64_t>(size.width) ||
        std::uint64_t{y} + h > static_cast<std::uint64_t>(size.height)) {
      return Error{file, where,
                   what + ": " + std::to_string(w) + "x" + std::to_string(h) + " at (" + std::to_string(x) + ", " +
                       std::to_string(y) + ") is not inside page " + std::to_string(page) + " (" +
                       std::to_string(size.width) + "x" + std::to_string(size.height) + ")"};
    }
    layout.rects[slot] = {static_cast<int>(page), static_cast<int>(x), static_cast<int>(y), static_cast<int>(w),
                          static_cast<int>(h)};
    pageUsed[page] = true;
  }
  for (std::size_t slot = 0; slot < presence.size(); ++slot) {
    if (presence[slot] && layout.rects[slot].empty()) {
      return Error{
          file, where,
          "no rectangle for part " + std::to_string(slotPart(slot)) + " " + std::string(viewName(slotView(slot)))};
    }
  }
  for (std::size_t page = 0; page < pages.size(); ++page) {
    if (!pageUsed[page]) return Error{file, packageAtlasPageName(static_cast<int>(page)), "a page no drawing is on"};
  }
  return layout;
}

namespace {

std::span<const std::uint8_t> byteSpan(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// Version 2: the drawings, cropped from the atlas pages (which are not kept: atlasPage() composes
// them again). Limits first: the table's counts, then every page's size from its PNG header and
// their total, before any page is decoded.
Status loadAtlasDrawings(const std::function<const std::string*(const std::string&)>& entry, const std::string& file,
                         const Project& p, CharacterAsset& asset) {
  const std::string* table = entry(kPackageAtlasTable);
  if (!table) return Error{file, kPackageAtlasTable, "the package has no atlas table"};
  auto pageCount = atlasTablePageCount(*table, file);
  if (!pageCount) return pageCount.error();
  std::vector<const std::string*> pngs(*pageCount);
  std::vector<ImageSize> pages(*pageCount);
  std::uint64_t decodedBytes = 0;
  for (std::uint32_t page = 0; page < *pageCount; ++page) {
    const std::string name = packageAtlasPageName(static_cast<int>(page));
    pngs[page] = entry(name);
    if (!pngs[page]) return Error{file, name, "an atlas page the table counts is not in the package"};
    if (pngs[page]->size() > limits::kMaxImageFileBytes) return Error{file, name, "atlas page file too large"};
    auto size = probePng(byteSpan(*pngs[page]), file + ":" + name);
    if (!size) return size.error();
    pages[page] = *size;
    decodedBytes += std::uint64_t(size->width) * std::uint64_t(size->height) * 4;
    if (decodedBytes > limits::kMaxAtlasDecodedBytes) {
      return Error{file, name,
                   "the atlas pages together are over the limit of " +
                       std::to_string(limits::kMaxAtlasDecodedBytes >> 20) + " MiB decoded"};
    }
  }
  std::vector<bool> presence(partViewSlots(p.parts.size()), false);
  for (std::size_t part = 0; part < p.parts.size(); ++part) {
    for (View view : kAllViews) {
      presence[partViewSlot(part, view)] = !p.parts[part].view(view).absent;
    }
  }
  auto layout = decodeAtlasTable(*table, pages, presence, file);
  if (!layout) return layout.error();
  for (std::uint32_t page = 0; page < *pageCount; ++page) {
    const std::string name = packageAtlasPageName(static_cast<int>(page));
    auto image = decodePng(byteSpan(*pngs[page]), file + ":" + name);
    if (!image) return image.error();
    for (std::size_t slot = 0; slot < layout->rects.size(); ++slot) {
      const AtlasRect& r = layout->rects[slot];
      if (r.page == static_cast<int>(page)) asset.drawings[slot] = crop(*image, {r.x, r.y, r.width, r.height});
    }
  }
  asset.atlas = std::move(*layout);
  return Done{};
}

}  // namespace

Expected<CharacterAsset> loadCharacterPackage(std::string_view bytes, const std::string& file) {
  auto decoded = decodePackage(bytes, file);
  if (!decoded) return decoded.error();
  const std::uint32_t version = decodedVersion(bytes);
  std::map<std::string, const std::string*> entries;
  for (const PackageEntry& e : *decoded) entries[e.name] = &e.bytes;
  auto entry = [&](const std::string& name) -> const std::string* {
    const auto it = entries.find(name);
    return it == entries.end() ? nullptr : it->second;
  };
  const std::string* projectText = entry("project.json");
  if (!projectText) return Error{file, "project.json", "the package has no project"};
  auto project = parseProject(*projectText, file + ":project.json");
  if (!project) return project.error();
  CharacterAsset asset;
  asset.project = std::move(project->project);
  if (const std::uint32_t needed = oldestPackageVersionHolding(asset.project); needed > version) {
    return Error{file, "project.json",
                 "the project needs a package of format " + std::to_string(needed) +
                     " (clips or drawing frames need 3, vertical parallax switched off 4), but the package is of "
                     "format " +
                     std::to_string(version)};
  }
  if (asset.project.hasRing()) {
    return Error{file, "project.json", "the project has an elevation ring, which no package format carries yet"};
  }
  // Drawings and transitions of every expanded part: the parts, then their frame parts.
  FrameExpansion expansion = expandDrawingFrames(asset.project);
  asset.drawingLayout = expansion.layout;
  const Project& p = expansion.project;
  asset.drawings = PerPartView<Image>(p.parts.size());
  asset.transitions = PerPartView<TransitionData>(p.parts.size());
  if (version >= 2) {
    if (auto drawings = loadAtlasDrawings(entry, file, p, asset); !drawings) return drawings.error();
  } else {
    // Version 1: one PNG per drawing. The same budget as the atlas pages, from the PNG headers,
    // before any drawing is decoded.
    std::uint64_t decodedBytes = 0;
    for (const Part& part : p.parts) {
      for (View view : kAllViews) {
        const PartView& pv = part.view(view);
        if (pv.absent) continue;
        const std::string* png = entry(pv.drawing);
        if (!png) return Error{file, pv.drawing, "a drawing the project names is not in the package"};
        auto size = probePng(byteSpan(*png), file + ":" + pv.drawing);
        if (!size) return size.error();
        decodedBytes += std::uint64_t(size->width) * std::uint64_t(size->height) * 4;
        if (decodedBytes > limits::kMaxAtlasDecodedBytes) {
          return Error{file, pv.drawing,
                       "the drawings together are over the limit of " +
                           std::to_string(limits::kMaxAtlasDecodedBytes >> 20) + " MiB decoded"};
        }
      }
    }
  }
  for (std::size_t part = 0; part < p.parts.size(); ++part) {
    for (View view : kAllViews) {
      const PartView& pv = p.parts[part].view(view);
      if (!pv.absent && version < 2) {
        const std::string* png = entry(pv.drawing);
        if (!png) return Error{file, pv.drawing, "a drawing the project names is not in the package"};
        auto image = decodePng(std::span(reinterpret_cast<const std::uint8_t*>(png->data()), png->size()),
                               file + ":" + pv.drawing);
        if (!image) return image.error();
        asset.drawings(part, view) = std::move(*image);
      }
      const std::string name = packageTransitionName(static_cast<int>(part), view);
      const std::string* data = entry(name);
      if (!data) return Error{file, name, "a transition is missing from the package"};
      if (data->size() > limits::kMaxTransitionFileBytes) return Error{file, name, "transition data too large"};
      auto transition = decodeTransition(*data, file + ":" + name);
      if (!transition) return transition.error();
      asset.transitions(part, view) = std::move(*transition);
    }
  }
  // Transitions must match the drawings they were built for.
  for (std::size_t part = 0; part < p.parts.size(); ++part) {
    for (View from : kAllViews) {
      const TransitionData& t = asset.transitions(part, from);
      const Image& s = asset.drawings(part, from);
      const Image& d = asset.drawings(part, nextView(from));
      const bool needSource = t.kind != TransitionKind::FadeIn && t.kind != TransitionKind::Hidden;
      const bool needTarget = t.kind != TransitionKind::FadeOut && t.kind != TransitionKind::Hidden;
      if ((needSource && (s.width != t.sourceWidth || s.height != t.sourceHeight)) ||
          (needTarget && (d.width != t.targetWidth || d.height != t.targetHeight))) {
        return Error{file, packageTransitionName(static_cast<int>(part), from), "built for drawings of another size"};
      }
    }
  }
  if (version < 2) asset.atlas = packAtlas(imageSizes(asset.drawings.slots()));  // version 1: no atlas stored
  asset.prepare();
  return asset;
}

Expected<CharacterAsset> loadCharacter(const std::filesystem::path& file) {
  if (file.extension() == ".json") return loadBuiltCharacter(file);
  auto bytes = readFileBytes(file, kMaxPackageBytes);
  if (!bytes) return bytes.error();
  return loadCharacterPackage(std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()),
                              displayPath(file));
}

}  // namespace standee
