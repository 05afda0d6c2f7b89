#include "standee/authoring/document/edit_document.h"

#include <nlohmann/json.hpp>
#include <system_error>

#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "standee/runtime/detail/json_reader.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/project_json.h"

namespace standee::authoring {
namespace {

constexpr const char* kRecoveryFormat = "standee-recovery";
constexpr int kRecoveryVersion = kRecoveryFormatVersion;

// A counter shared by every document: a revision number is never reused, even after undo.
std::uint64_t nextRevision() {
  static std::uint64_t counter = 0;
  return ++counter;
}

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64Encode(const std::vector<std::uint8_t>& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t a = bytes[i];
    const std::uint32_t b = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const std::uint32_t c = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const std::uint32_t triple = (a << 16) | (b << 8) | c;
    out += kBase64[(triple >> 18) & 63];
    out += kBase64[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kBase64[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kBase64[triple & 63] : '=';
  }
  return out;
}

std::optional<std::vector<std::uint8_t>> base64Decode(std::string_view text) {
  if (text.size() % 4 != 0) return std::nullopt;
  std::vector<std::uint8_t> out;
  out.reserve(text.size() / 4 * 3);
  auto value = [](char ch) -> int {
    if (ch >= 'A' && ch <= 'Z') return ch - 'A';
    if (ch >= 'a' && ch <= 'z') return ch - 'a' + 26;
    if (ch >= '0' && ch <= '9') return ch - '0' + 52;
    if (ch == '+') return 62;
    if (ch == '/') return 63;
    return -1;
  };
  for (std::size_t i = 0; i < text.size(); i += 4) {
    int v[4];
    int padding = 0;
    for (int k = 0; k < 4; ++k) {
      const char ch = text[i + static_cast<std::size_t>(k)];
      if (ch == '=' && i + 4 == text.size() && k >= 2) {
        v[k] = 0;
        ++padding;
      } else if (padding > 0 || (v[k] = value(ch)) < 0) {
        return std::nullopt;
      }
    }
    const std::uint32_t triple = (static_cast<std::uint32_t>(v[0]) << 18) | (static_cast<std::uint32_t>(v[1]) << 12) |
                                 (static_cast<std::uint32_t>(v[2]) << 6) | static_cast<std::uint32_t>(v[3]);
    out.push_back(static_cast<std::uint8_t>(triple >> 16));
    if (padding < 2) out.push_back(static_cast<std::uint8_t>((triple >> 8) & 255));
    if (padding < 1) out.push_back(static_cast<std::uint8_t>(triple & 255));
  }
  return out;
}

bool sameFolder(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  const auto fa = std::filesystem::weakly_canonical(a.parent_path().empty() ? "." : a.parent_path(), ec);
  const auto fb = std::filesystem::weakly_canonical(b.parent_path().empty() ? "." : b.parent_path(), ec);
  return fa == fb;
}

}  // namespace

EditDocument::EditDocument() {
  project_.name = "untitled";
  project_.canvasWidth = 512;
  project_.canvasHeight = 768;
  project_.anchor = {256, 740};
}

void EditDocument::resizeImages() {
  images_.resizeParts(project_.parts.size());
  savedMasks_.resizeParts(project_.parts.size());
  for (std::size_t p = 0; p < project_.parts.size(); ++p) {
    for (View view : kAllViews) {
      const std::size_t i = partViewSlot(p, view);
      const PartView& pv = project_.parts[p].view(view);
      // One slot per drawing the view lists, also while it is absent (undoing the absence shows
      // them again); a view with fewer drawings sets the unsaved masks of the dropped ones aside
      // for an undo.
      const std::size_t count = 1 + pv.frames.size();
      for (std::size_t k = count; k < images_[i].size(); ++k) {
        for (std::size_t s = 0; s < 2; ++s) {
          const DrawingImages& d = images_[i][k];
          if (d.jointMasks[s] && !d.maskFiles[s].empty() &&
              maskUnsaved(p, view, static_cast<int>(s), static_cast<int>(k)))
            setAside_[d.maskFiles[s]] = *d.jointMasks[s];
        }
      }
      images_[i].resize(count);
      savedMasks_[i].resize(count);
    }
  }
}

const DrawingImages& EditDocument::images(std::size_t part, View view, int drawing) const {
  static const DrawingImages kNone;
  const std::size_t i = partViewSlot(part, view);
  if (i >= images_.size() || drawing < 0 || static_cast<std::size_t>(drawing) >= images_[i].size()) return kNone;
  return images_[i][static_cast<std::size_t>(drawing)];
}

DrawingImages& EditDocument::mutableImages(std::size_t part, View view, int drawing) {
  return images_(part, view).at(static_cast<std::size_t>(drawing));
}

bool EditDocument::maskUnsaved(std::size_t part, View view, int slotIndex, int drawing) const {
  const std::size_t i = partViewSlot(part, view);
  if (i >= images_.size() || drawing < 0 || static_cast<std::size_t>(drawing) >= images_[i].size()) return false;
  const auto k = static_cast<std::size_t>(drawing), s = static_cast<std::size_t>(slotIndex);
  const DrawingImages& d = images_[i][k];
  const SavedMask& saved = savedMasks_[i][k][s];
  return d.maskRevision[s] != saved.revision || (d.jointMasks[s] && d.maskFiles[s] != saved.file);
}

Expected<EditDocument> EditDocument::load(const std::filesystem::path& path) {
  auto loaded = openProject(path);
  if (!loaded) return loaded.error();
  EditDocument document;
  document.path_ = path;
  document.project_ = std::move(loaded->project);
  document.warnings_ = std::move(loaded->warnings);
  document.reconcileImages();  // reads every image; a file that fails is named in problems()
  return document;
}

void EditDocument::reconcileImages() {
  resizeImages();
  const std::filesystem::path folder = path_.parent_path();
  auto read = [&](const std::string& file, DrawingImages& d) -> std::optional<Image> {
    if (path_.empty() || file.empty()) return std::nullopt;
    auto image = loadPng(folder / file);
    if (image) return std::move(*image);
    d.error = image.error().message();
    problems_.push_back(image.error());
    return std::nullopt;
  };
  for (std::size_t p = 0; p < project_.parts.size(); ++p) {
    for (View view : kAllViews) {
      const PartView& pv = project_.parts[p].view(view);
      if (pv.absent) continue;
      const std::size_t i = partViewSlot(p, view);
      for (int k = 0; k < pv.drawingCount(); ++k) {
        DrawingImages& d = images_[i][static_cast<std::size_t>(k)];
        if (d.drawingFile != pv.drawingFile(k) || (!d.drawing && d.error.empty())) {
          d.drawingFile = pv.drawingFile(k);
          d.error.clear();
          d.drawing = read(d.drawingFile, d);
          d.drawingRevision = nextRevision();
          if (!d.drawing) continue;  // its masks stay unread: nothing to paint them on
        }
        for (std::size_t s = 0; s < 2; ++s) {
          const std::string& name = pv.jointMasksOf(k)[s];
          if (d.maskFiles[s] == name) continue;
          if (d.jointMasks[s] && !d.maskFiles[s].empty() && maskUnsaved(p, view, static_cast<int>(s), k))
            setAside_[d.maskFiles[s]] = *d.jointMasks[s];
          d.maskFiles[s] = name;
          d.jointMasks[s].reset();
          d.maskRevision[s] = nextRevision();
          if (name.empty()) continue;
          if (auto kept = setAside_.find(name); kept != setAside_.end()) {
            d.jointMasks[s] = std::move(kept->second);  // unsaved: its revision is new
            setAside_.erase(kept);
          } else if ((d.jointMasks[s] = read(name, d))) {
            savedMasks_[i][static_cast<std::size_t>(k)][s] = {d.maskRevision[s], name};  // as on disk
          }
        }
      }
    }
  }
}

void EditDocument::apply(std::unique_ptr<Command> command) {
  history_.apply(*this, std::move(command));
  reconcileImages();
}

bool EditDocument::undo() {
  const bool undone = history_.undo(*this);
  if (undone) reconcileImages();
  return undone;
}

bool EditDocument::redo() {
  const bool redone = history_.redo(*this);
  if (redone) reconcileImages();
  return redone;
}

void EditDocument::setMask(std::size_t part, View view, int slotIndex, std::optional<Image> mask, int drawing) {
  DrawingImages& files = mutableImages(part, view, drawing);
  const auto s = static_cast<std::size_t>(slotIndex);
  files.jointMasks[s] = std::move(mask);
  files.maskRevision[s] = nextRevision();
  const PartView& pv = project_.parts[part].view(view);
  files.maskFiles[s] = static_cast<std::size_t>(drawing) <= pv.frames.size() ? pv.jointMasksOf(drawing)[s] : "";
}

void EditDocument::setDrawing(std::size_t part, View view, std::optional<Image> drawing) {
  DrawingImages& files = mutableImages(part, view);
  files.drawing = std::move(drawing);
  files.error.clear();
  files.drawingRevision = nextRevision();
  files.drawingFile = project_.parts[part].view(view).drawing;
}

Status EditDocument::save() {
  if (path_.empty()) return Error{"", "save", "the project has no file yet: use Save As"};
  return writeTo(path_, false);
}

Status EditDocument::saveAs(const std::filesystem::path& path) {
  const bool newFolder = path_.empty() || !sameFolder(path_, path);
  return writeTo(path, newFolder);
}

Status EditDocument::writeTo(const std::filesystem::path& path, bool copyFiles) {
  const std::filesystem::path folder = path.parent_path();
  const std::filesystem::path oldFolder = path_.parent_path();
  std::error_code ec;
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  if (ec) return Error{displayPath(folder), "", "cannot create folder: " + ec.message()};
  // Drawings first (Save As to a new folder), then masks, then the project that refers to them:
  // a crash in between leaves the old project pointing at complete files.
  if (copyFiles && !path_.empty()) {
    for (const Part& part : project_.parts) {
      for (const PartView& pv : part.views) {
        // Every drawing the view lists, also while it is absent (undoing the absence shows it).
        for (int k = 0; k <= static_cast<int>(pv.frames.size()); ++k) {
          const std::string& file = pv.drawingFile(k);
          if (file.empty()) continue;
          auto bytes = readFileBytes(oldFolder / file, limits::kMaxImageFileBytes);
          if (!bytes && pv.absent) continue;  // an absent view's drawing may never have existed
          if (!bytes) return bytes.error();
          const auto target = folder / file;
          if (std::filesystem::exists(target, ec)) {  // non-throwing: the name comes from the file
            auto existing = readFileBytes(target, limits::kMaxImageFileBytes);
            if (existing && *existing == *bytes) continue;
            return Error{displayPath(target), "", "a different file is already there; choose an empty folder"};
          }
          std::filesystem::create_directories(target.parent_path(), ec);
          if (Status s = writeFileAtomic(target, *bytes); !s) return s;
        }
      }
    }
  }
  // The masks and the project as one save (writeFilesAtomic): a crash at any point leaves the
  // project with the masks of one save, old or new.
  std::vector<SavedFile> masks;
  for (std::size_t p = 0; p < project_.parts.size(); ++p) {
    for (View view : kAllViews) {
      // Every mask the project names, also in an absent view (undoing the absence shows it).
      const PartView& pv = project_.parts[p].view(view);
      const auto& held = images_(p, view);
      for (int k = 0; k <= static_cast<int>(pv.frames.size()) && k < static_cast<int>(held.size()); ++k) {
        const DrawingImages& files = images_(p, view)[static_cast<std::size_t>(k)];
        for (std::size_t s = 0; s < 2; ++s) {
          const std::string& name = pv.jointMasksOf(k)[s];
          if (name.empty() || !files.jointMasks[s]) continue;
          if (!copyFiles && !maskUnsaved(p, view, static_cast<int>(s), k)) continue;
          const auto target = folder / name;
          std::filesystem::create_directories(target.parent_path(), ec);
          masks.push_back({target, encodePng(*files.jointMasks[s])});
        }
      }
    }
  }
  if (Status s = writeFilesAtomic(masks, path, projectToJson(project_), {kProjectBackups}); !s) return s;
  path_ = path;
  savedVersion_ = history_.version();
  for (std::size_t i = 0; i < images_.size(); ++i) {
    for (std::size_t k = 0; k < images_[i].size(); ++k) {
      for (std::size_t s = 0; s < 2; ++s)
        savedMasks_[i][k][s] = {images_[i][k].maskRevision[s], images_[i][k].maskFiles[s]};
    }
  }
  return Done{};
}

std::filesystem::path EditDocument::recoveryPath(const std::filesystem::path& fallbackFolder) const {
  if (path_.empty()) return fallbackFolder / "untitled.recovery.json";
  auto file = path_;
  file += ".recovery.json";
  return file;
}

Status EditDocument::writeRecovery(const std::filesystem::path& file) const {
  nlohmann::json root;
  root["format"] = {{"name", kRecoveryFormat}, {"version", kRecoveryVersion}};
  std::error_code ec;
  root["projectFile"] = path_.empty() ? std::string() : std::filesystem::absolute(path_, ec).string();
  root["project"] = projectToJson(project_);
  nlohmann::json masks = nlohmann::json::array();
  bool frameMasks = false;
  for (std::size_t p = 0; p < project_.parts.size(); ++p) {
    for (View view : kAllViews) {
      const auto& drawings = images_(p, view);
      for (std::size_t k = 0; k < drawings.size(); ++k) {
        for (std::size_t s = 0; s < 2; ++s) {
          if (!drawings[k].jointMasks[s] || !maskUnsaved(p, view, static_cast<int>(s), static_cast<int>(k))) continue;
          nlohmann::json entry = {{"part", project_.parts[p].name}, {"view", viewName(view)}, {"slot", s}};
          // Version 2 names the drawing of a frame's mask; a file without frame masks stays version 1.
          if (k > 0) entry["drawing"] = k;
          frameMasks = frameMasks || k > 0;
          entry["png"] = base64Encode(encodePng(*drawings[k].jointMasks[s]));
          masks.push_back(std::move(entry));
        }
      }
    }
  }
  root["format"]["version"] = frameMasks ? kRecoveryVersion : 1;
  root["masks"] = std::move(masks);
  std::filesystem::create_directories(file.parent_path(), ec);
  return writeFileAtomic(file, root.dump() + "\n");
}

Expected<EditDocument> EditDocument::loadRecovery(const std::filesystem::path& file) {
  auto text = readFileText(file, limits::kMaxRecoveryFileBytes);
  if (!text) return text.error();
  return parseRecovery(*text, file);
}

Expected<EditDocument> EditDocument::parseRecovery(std::string_view text, const std::filesystem::path& file) {
  const std::string name = displayPath(file);
  if (text.size() > limits::kMaxRecoveryFileBytes) return Error{name, "", "the recovery file is too large"};
  auto parsed = json_reader::parse<nlohmann::json>(text, name, limits::kMaxRecoveryFileBytes);
  if (!parsed) return parsed.error();
  nlohmann::json& root = *parsed;
  if (!root.is_object()) return Error{name, "", "not a recovery file (expected a JSON object)"};
  // Every field is read by type (json_reader's tolerant reads): value() would throw on another type.
  const auto format = root.find("format");
  if (format == root.end() || json_reader::stringOr(*format, "name") != kRecoveryFormat)
    return Error{name, "/format", "not a Standee recovery file"};
  const auto version = json_reader::integerAt(*format, "version");
  if (!version || *version < 1) return Error{name, "/format/version", "missing or not a positive integer"};
  if (*version > kRecoveryVersion)
    return Error{name, "/format/version", "written by a newer Standee; update to restore it"};
  if (!root.contains("project") || !root["project"].is_string() || !root.contains("masks") || !root["masks"].is_array())
    return Error{name, "", "the recovery file is incomplete"};
  const std::string projectFile = json_reader::stringOr(root, "projectFile");
  // The images on disk first (the recovered project may refer to masks it painted).
  EditDocument document;
  // The non-throwing overload: a hostile name (too long, say) must not throw out of the loader.
  std::error_code ec;
  if (!projectFile.empty() && std::filesystem::exists(projectFile, ec)) {
    auto onDisk = load(projectFile);
    if (onDisk) document = std::move(*onDisk);
  }
  auto recovered = parseProject(root["project"].get<std::string>(), name);
  if (!recovered) return recovered.error();
  EditDocument out;
  out.path_ = projectFile;
  out.project_ = std::move(recovered->project);
  out.resizeImages();
  // The images of the project on disk where the recovered project names the same drawing; the
  // rest is read from the files the recovered project names.
  for (std::size_t p = 0; p < out.project_.parts.size(); ++p) {
    const Part& part = out.project_.parts[p];
    const Part* before = document.project_.findPart(part.name);
    if (!before) continue;
    const auto beforeIndex = static_cast<std::size_t>(before - document.project_.parts.data());
    for (View view : kAllViews) {
      const PartView& pv = part.view(view);
      if (pv.absent || before->view(view).absent || before->view(view).drawing != pv.drawing) continue;
      const auto& onDisk = document.images_(beforeIndex, view);
      auto& files = out.images_(p, view);
      for (std::size_t k = 0; k < files.size() && k < onDisk.size(); ++k) {
        files[k] = onDisk[k];
        out.savedMasks_(p, view)[k] = document.savedMasks_(beforeIndex, view)[k];
      }
    }
  }
  out.reconcileImages();
  for (const auto& entry : root["masks"]) {
    const Part* part = out.project_.findPart(json_reader::stringOr(entry, "part"));
    const auto view = viewFromName(json_reader::stringOr(entry, "view"));
    const int s = static_cast<int>(json_reader::integerAt(entry, "slot").value_or(-1));
    const auto k = json_reader::integerAt(entry, "drawing").value_or(0);
    const auto bytes = base64Decode(json_reader::stringOr(entry, "png"));
    if (!part || !view || (s != 0 && s != 1) || !bytes || k < 0 ||
        k > static_cast<std::int64_t>(part->view(*view).frames.size()))
      return Error{name, "/masks", "a mask entry is malformed"};
    auto mask = decodePng(*bytes, name);
    if (!mask) return mask.error();
    const auto p = static_cast<std::size_t>(part - out.project_.parts.data());
    const int drawingIndex = static_cast<int>(k);
    // A mask covers its drawing pixel for pixel (the editor paints both with one brush).
    const auto& drawing = out.images(p, *view, drawingIndex).drawing;
    if (drawing && (drawing->width != mask->width || drawing->height != mask->height)) {
      return Error{name, "/masks",
                   "the mask of " + part->name + " " + std::string(viewName(*view)) +
                       (drawingIndex > 0 ? " drawing " + std::to_string(drawingIndex) : std::string()) + " is " +
                       std::to_string(mask->width) + "x" + std::to_string(mask->height) + ", its drawing " +
                       std::to_string(drawing->width) + "x" + std::to_string(drawing->height)};
    }
    out.setMask(p, *view, s, std::move(*mask), drawingIndex);
  }
  // Not saved: the recovered masks have new revisions and the version differs.
  out.savedVersion_ = ~std::uint64_t{0};
  return out;
}

}  // namespace standee::authoring
