// The project being edited: its data, its decoded images, its history, saving and recovery.
// The editor's panels read it and change it only through commands (document_commands.h).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "standee/authoring/document/history.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"
#include "standee/runtime/project.h"

namespace standee::authoring {

/// Version of the recovery file EditDocument::writeRecovery writes (newer ones are refused).
/// 2: a mask entry may name the frame it belongs to ("drawing"); files without one stay 1.
inline constexpr int kRecoveryFormatVersion = 2;

/// The images of one drawing of a part in one view: drawing 0 (the view's own) or frame k >= 1.
struct DrawingImages {
  std::optional<Image> drawing;                    ///< nullopt: absent, or failed (see error).
  std::array<std::optional<Image>, 2> jointMasks;  ///< [0] toward k-1, [1] toward k+1; nullopt: not painted.
  std::array<std::uint64_t, 2> maskRevision{};     ///< Bumped on every change (textures, saving).
  std::uint64_t drawingRevision = 0;               ///< Bumped when the drawing is replaced.
  std::string error;                               ///< Why a file of this drawing failed to load.
  /// The project's file names these images are of. A command that renames them without setting
  /// the images (a re-import's frames, an undo) makes the document load the files it now names.
  std::string drawingFile;
  std::array<std::string, 2> maskFiles;
};

class EditDocument {
 public:
  /// An empty, untitled project.
  EditDocument();
  /// Loads the project JSON (fatal errors returned) and every image it refers to (per-file
  /// problems collected in problems() so the rest stays usable).
  static Expected<EditDocument> load(const std::filesystem::path& path);

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }  ///< Empty: untitled.
  [[nodiscard]] const Project& project() const { return project_; }
  /// The images of drawing `drawing` of a part in a view (an empty set past its drawings).
  [[nodiscard]] const DrawingImages& images(std::size_t part, View view, int drawing = 0) const;
  [[nodiscard]] const std::vector<Error>& problems() const { return problems_; }
  [[nodiscard]] const std::vector<Warning>& warnings() const { return warnings_; }

  // ---- Changes: through commands only ------------------------------------------------------
  // After each, the images follow the file names the project now gives (reconcileImages).
  void apply(std::unique_ptr<Command> command);
  bool undo();
  bool redo();
  [[nodiscard]] History& history() { return history_; }
  [[nodiscard]] const History& history() const { return history_; }
  /// Unsaved changes: the content differs from what was loaded or last saved.
  [[nodiscard]] bool dirty() const { return history_.version() != savedVersion_; }
  /// The mask differs from the one last loaded or saved (it exists only in memory).
  [[nodiscard]] bool maskUnsaved(std::size_t part, View view, int slotIndex, int drawing = 0) const;
  /// Bumped on every change of the project data (not the masks): preview parameters, rebuilds.
  [[nodiscard]] std::uint64_t projectRevision() const { return projectRevision_; }

  // ---- Files ---------------------------------------------------------------------------------
  /// Writes the changed masks, then the project (atomically, with backups). To a new folder
  /// (Save As), the drawings are copied too; an existing different file there is refused.
  Status save();
  Status saveAs(const std::filesystem::path& path);
  /// The recovery file of this document: `<project>.recovery.json`, or for an untitled one
  /// `untitled.recovery.json` in `fallbackFolder`.
  [[nodiscard]] std::filesystem::path recoveryPath(const std::filesystem::path& fallbackFolder) const;
  /// Writes the whole unsaved state (project and every painted mask) to one file, atomically.
  Status writeRecovery(const std::filesystem::path& file) const;
  /// The document as a recovery file left it: the project file's images with the recovered
  /// project and masks on top, dirty. The recovery file names its project.
  static Expected<EditDocument> loadRecovery(const std::filesystem::path& file);
  /// loadRecovery on the text of a recovery file already read (`file` names it in messages).
  static Expected<EditDocument> parseRecovery(std::string_view text, const std::filesystem::path& file);

  // ---- For commands --------------------------------------------------------------------------
  Project& mutableProject() {
    ++projectRevision_;
    return project_;
  }
  /// Replaces a mask of drawing `drawing` (nullopt removes it); bumps its revision. The mask is
  /// of the file the project names for it now.
  void setMask(std::size_t part, View view, int slotIndex, std::optional<Image> mask, int drawing = 0);
  DrawingImages& mutableImages(std::size_t part, View view, int drawing = 0);
  /// Replaces drawing 0 (its file is already on disk, named by the project); bumps its revision.
  void setDrawing(std::size_t part, View view, std::optional<Image> drawing);
  /// Fits the image slots to the project's parts and drawings after a command changed them.
  void syncImageSlots() { resizeImages(); }
  /// Loads the files the project names where they differ from the images held (frames a
  /// re-import replaced, masks an undo renamed); an image painted in memory that a rename drops
  /// is kept aside, by file name, for an undo that names it again. Called after every command.
  void reconcileImages();

 private:
  static std::size_t slot(std::size_t part, View view) { return partViewSlot(part, view); }
  void resizeImages();
  Status writeTo(const std::filesystem::path& path, bool copyDrawings);
  /// A mask's last saved state: its revision and file (a mask is written again when either differs).
  struct SavedMask {
    std::uint64_t revision = 0;
    std::string file;
  };

  std::filesystem::path path_;
  Project project_;
  PerPartView<std::vector<DrawingImages>> images_;                 // (part, view), then drawing index
  PerPartView<std::vector<std::array<SavedMask, 2>>> savedMasks_;  // same shape
  std::map<std::string, Image> setAside_;  // unsaved masks a command's rename dropped, by file name
  std::vector<Error> problems_;
  std::vector<Warning> warnings_;
  History history_;
  std::uint64_t savedVersion_ = 0;
  std::uint64_t projectRevision_ = 0;
};

}  // namespace standee::authoring
