// What a built project's data depends on, as the build writes it and the loader checks it: the
// build folder, the index format, the hash of one transition's inputs, and the file stamps that
// let a load trust the recorded hash of a file whose size and modification time are unchanged
// instead of reading and hashing it again.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "standee/runtime/expected.h"
#include "standee/runtime/project.h"

namespace standee {

/// The build folder index (`<stem>.build/index.json`) that ties a project to its transitions.
inline constexpr const char* kBuildIndexFormat = "standee-build";
inline constexpr int kBuildIndexVersion = 1;

/// `<folder>/<stem>.build` of a project file.
std::filesystem::path buildFolderOf(const std::filesystem::path& projectFile);

/// One input file's content hash and its stamp (size, modification time) when it was read.
struct HashedFile {
  std::string hash;
  std::uint64_t bytes = 0;
  std::int64_t modifiedNs = 0;
};
/// Input files by their path relative to the project file.
using FileHashes = std::map<std::string, HashedFile>;

/// The content hash of the input file `relative` (to `folder`), read and stamped once: later calls
/// with the same `hashes` take it from there. Errors name an unreadable file.
Expected<std::string> inputFileHash(const std::filesystem::path& folder, const std::string& relative,
                                    FileHashes& hashes);

/// Hash of the files and fields one transition depends on that the runtime can check: the bytes
/// of both drawings and of their masks facing each other, placements and pins. The build records
/// it in the index; a mismatch means the build data is stale. Errors name unreadable files.
/// `fileHashes` (may be null) remembers each file's hash across calls, so hashing every transition
/// of a character reads each file once; hashes already in it are trusted.
Expected<std::string> transitionInputsHash(const Project& project, const std::filesystem::path& projectFile, int part,
                                           View from, FileHashes* fileHashes = nullptr);
/// The same for a vertical transition: `part`'s view `view` toward `ringPart`'s (the elevation
/// ring's part in expandDrawingFrames()).
Expected<std::string> verticalInputsHash(const Project& project, const std::filesystem::path& projectFile, int part,
                                         int ringPart, View view, FileHashes* fileHashes = nullptr);

/// The index's "files": per input file its size, modification time and hash (the stamp taken
/// before the file was read).
nlohmann::ordered_json fileStampsJson(const FileHashes& hashes);
/// The index's "filesStampedAfterNs": a time before the first of those stamps and reads.
inline constexpr const char* kFilesStampedAfterKey = "filesStampedAfterNs";
std::int64_t fileTimeNs(std::filesystem::file_time_type time);

/// The recorded hashes (an index's "files") of the files that still have the recorded size and
/// modification time and were last modified before `stampedAfter`, the time the build began to
/// stamp and read them (a file changed within the clock tick of its reading could keep its stamp:
/// it is hashed again, as git does for racy entries). Anything malformed is left out (then hashed).
FileHashes trustedFileHashes(const nlohmann::json& files, const std::filesystem::path& projectFile,
                             std::filesystem::file_time_type stampedAfter);

}  // namespace standee
