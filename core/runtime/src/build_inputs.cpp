#include "standee/runtime/detail/build_inputs.h"

#include <chrono>

#include "standee/runtime/detail/json_reader.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"

namespace standee {
namespace {

// Adds a file's content hash (or a marker when it is not set) to the hash; `cache` avoids
// reading a file again for the next transition that uses it.
Status hashFile(ContentHash& h, const std::filesystem::path& folder, const std::string& relative, FileHashes* cache) {
  if (relative.empty()) {
    h.addString("none");
    return Done{};
  }
  FileHashes local;
  auto hash = inputFileHash(folder, relative, cache ? *cache : local);
  if (!hash) return hash.error();
  h.addString(*hash);
  return Done{};
}

}  // namespace

Expected<std::string> inputFileHash(const std::filesystem::path& folder, const std::string& relative,
                                    FileHashes& hashes) {
  if (const auto it = hashes.find(relative); it != hashes.end()) return it->second.hash;
  // The stamp before the read: a change after it gives the file a newer stamp than recorded.
  std::error_code sizeError, timeError;
  const auto size = std::filesystem::file_size(folder / relative, sizeError);
  const auto modified = std::filesystem::last_write_time(folder / relative, timeError);
  auto bytes = readFileBytes(folder / relative, limits::kMaxImageFileBytes);
  if (!bytes) return bytes.error();
  ContentHash file;
  file.add(static_cast<std::int64_t>(bytes->size()));
  file.add(bytes->data(), bytes->size());
  // Stamped only when the stat and the read agree on the size (else it changed meanwhile).
  const bool stamped = !sizeError && !timeError && size == bytes->size();
  hashes[relative] = HashedFile{file.hex(), stamped ? size : 0, stamped ? fileTimeNs(modified) : 0};
  return file.hex();
}

std::filesystem::path buildFolderOf(const std::filesystem::path& projectFile) {
  return projectFile.parent_path() / (projectFile.stem().string() + ".build");
}

namespace {

// One drawing a transition reads: its bytes, placement and both masks, which shape its mesh.
Status hashDrawingInputs(ContentHash& h, const std::filesystem::path& folder, const Part& p, View view,
                         FileHashes* fileHashes) {
  const PartView& pv = p.view(view);
  if (pv.absent) {
    h.addString("absent");
    return Done{};
  }
  if (Status s = hashFile(h, folder, pv.drawing, fileHashes); !s) return s.error();
  h.add(pv.placement.x).add(pv.placement.y);
  // Both masks shape the drawing's mesh: a painted one by its pixels, an automatic one (the
  // whole drawing, PartView::jointMaskPainted) only by whether the neighbour is drawn.
  for (std::size_t slot = 0; slot < 2; ++slot) {
    if (pv.jointMaskPainted(0, static_cast<int>(slot))) {
      if (Status s = hashFile(h, folder, pv.jointMasks[slot], fileHashes); !s) return s.error();
    } else {
      const View neighbour = slot == 0 ? previousView(view) : nextView(view);
      h.addString(p.view(neighbour).absent ? "automatic, no neighbour" : "automatic");
    }
  }
  return Done{};
}

}  // namespace

Expected<std::string> verticalInputsHash(const Project& project, const std::filesystem::path& projectFile, int part,
                                         int ringPart, View view, FileHashes* fileHashes) {
  const std::filesystem::path folder = projectFile.parent_path();
  ContentHash h;
  h.addString("vertical-inputs-1");
  for (const int p : {part, ringPart}) {
    if (Status s = hashDrawingInputs(h, folder, project.parts[static_cast<std::size_t>(p)], view, fileHashes); !s)
      return s.error();
  }
  return h.hex();
}

Expected<std::string> transitionInputsHash(const Project& project, const std::filesystem::path& projectFile, int part,
                                           View from, FileHashes* fileHashes) {
  const std::filesystem::path folder = projectFile.parent_path();
  const Part& p = project.parts[static_cast<std::size_t>(part)];
  ContentHash h;
  h.addString("transition-inputs-3");
  for (View view : {from, nextView(from)}) {
    if (Status s = hashDrawingInputs(h, folder, p, view, fileHashes); !s) return s.error();
  }
  for (const Pin& pin : p.pins) {
    const bool forward = pin.views[0] == from && pin.views[1] == nextView(from);
    const bool backward = pin.views[1] == from && pin.views[0] == nextView(from);
    if (!forward && !backward) continue;
    const Vec2 s = forward ? pin.points[0] : pin.points[1], t = forward ? pin.points[1] : pin.points[0];
    h.add(s.x).add(s.y).add(t.x).add(t.y);
  }
  return h.hex();
}

nlohmann::ordered_json fileStampsJson(const FileHashes& hashes) {
  nlohmann::ordered_json files = nlohmann::ordered_json::object();
  for (const auto& [relative, file] : hashes) {
    if (file.modifiedNs == 0) continue;  // not stamped: hashed on every load
    files[relative] = {{"bytes", file.bytes}, {"modifiedNs", file.modifiedNs}, {"hash", file.hash}};
  }
  return files;
}

std::int64_t fileTimeNs(std::filesystem::file_time_type time) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch()).count();
}

FileHashes trustedFileHashes(const nlohmann::json& files, const std::filesystem::path& projectFile,
                             std::filesystem::file_time_type stampedAfter) {
  FileHashes trusted;
  if (!files.is_object()) return trusted;
  const std::filesystem::path folder = projectFile.parent_path();
  for (const auto& [relative, stamp] : files.items()) {
    const auto bytes = json_reader::integerAt(stamp, "bytes", 0, INT64_MAX);
    const auto modifiedNs = json_reader::integerAt(stamp, "modifiedNs", INT64_MIN, INT64_MAX);
    const std::string hash = json_reader::stringOr(stamp, "hash");
    if (!bytes || !modifiedNs || hash.size() != 16) continue;
    std::error_code ec;
    const auto size = std::filesystem::file_size(folder / relative, ec);
    if (ec || size != static_cast<std::uintmax_t>(*bytes)) continue;
    const auto modified = std::filesystem::last_write_time(folder / relative, ec);
    if (ec || fileTimeNs(modified) != *modifiedNs || modified >= stampedAfter) continue;
    trusted[relative] = HashedFile{hash, size, *modifiedNs};
  }
  return trusted;
}

}  // namespace standee
