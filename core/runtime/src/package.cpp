#include "standee/runtime/package.h"

#include <cstring>
#include <map>

#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/project_json.h"
#include "standee/runtime/transition_io.h"

namespace standee {

namespace {

constexpr char kMagic[8] = {'S', 'T', 'D', 'P', 'K', 'G', '\0', '\1'};
constexpr std::uint32_t kMaxEntries = 16384;
constexpr std::uint64_t kMaxPackageBytes = 1ull << 30;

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

std::string encodePackage(const std::vector<PackageEntry>& entries) {
  std::string out(kMagic, sizeof kMagic);
  put<std::uint32_t>(out, kPackageFormatVersion);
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
  if (version < 1) return Error{file, "header", "unknown package format version 0"};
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

Expected<CharacterAsset> loadCharacterPackage(std::string_view bytes, const std::string& file) {
  auto decoded = decodePackage(bytes, file);
  if (!decoded) return decoded.error();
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
  const Project& p = asset.project;
  asset.drawings.resize(p.parts.size() * kViewCount);
  asset.transitions.resize(p.parts.size() * kViewCount);
  for (std::size_t part = 0; part < p.parts.size(); ++part) {
    for (View view : kAllViews) {
      const PartView& pv = p.parts[part].view(view);
      const std::size_t slot = part * kViewCount + static_cast<std::size_t>(viewIndex(view));
      if (!pv.absent) {
        const std::string* png = entry(pv.drawing);
        if (!png) return Error{file, pv.drawing, "a drawing the project names is not in the package"};
        auto image = decodePng(std::span(reinterpret_cast<const std::uint8_t*>(png->data()), png->size()),
                               file + ":" + pv.drawing);
        if (!image) return image.error();
        asset.drawings[slot] = std::move(*image);
      }
      const std::string name = packageTransitionName(static_cast<int>(part), view);
      const std::string* data = entry(name);
      if (!data) return Error{file, name, "a transition is missing from the package"};
      if (data->size() > limits::kMaxTransitionFileBytes) return Error{file, name, "transition data too large"};
      auto transition = decodeTransition(*data, file + ":" + name);
      if (!transition) return transition.error();
      asset.transitions[slot] = std::move(*transition);
    }
  }
  // Transitions must match the drawings they were built for.
  for (std::size_t part = 0; part < p.parts.size(); ++part) {
    for (View from : kAllViews) {
      const TransitionData& t = asset.transitions[part * kViewCount + static_cast<std::size_t>(viewIndex(from))];
      const Image& s = asset.drawings[part * kViewCount + static_cast<std::size_t>(viewIndex(from))];
      const Image& d = asset.drawings[part * kViewCount + static_cast<std::size_t>(viewIndex(nextView(from)))];
      const bool needSource = t.kind != TransitionKind::FadeIn && t.kind != TransitionKind::Hidden;
      const bool needTarget = t.kind != TransitionKind::FadeOut && t.kind != TransitionKind::Hidden;
      if ((needSource && (s.width != t.sourceWidth || s.height != t.sourceHeight)) ||
          (needTarget && (d.width != t.targetWidth || d.height != t.targetHeight))) {
        return Error{file, packageTransitionName(static_cast<int>(part), from), "built for drawings of another size"};
      }
    }
  }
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
