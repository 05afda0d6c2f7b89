// Import of a character's art from every source product.md §2.1 names: the layer folder
// (DIR/<part>/<view>.png), grid sprite sheets (rows = views, columns = frames), JSON atlases
// with named frame rectangles (TexturePacker / Aseprite "frames" array or object, trimmed
// frames, rotated frames) and OpenRaster files (Krita, GIMP, MyPaint). Reading never writes:
// an ArtSet is what the import *would* bring, for a preview; importArt writes a new project and
// reimport.h merges new art into an existing one. Formats and naming: docs/import.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "standee/authoring/import/import_folder.h"
#include "standee/authoring/import/layers.h"
#include "standee/runtime/expected.h"
#include "standee/runtime/image.h"

namespace standee::authoring {

enum class ArtFormat { LayerFolder, GridSheets, Atlas, OpenRaster, Psd };
std::string_view artFormatName(ArtFormat format);

struct ImportOptions {
  /// How atlas frame names and OpenRaster and PSD layer paths ("group/layer") name a part, a view, a
  /// frame and a clip: placeholders {part} {view} {frame} {clip} and {*} (anything), the rest
  /// literal, e.g. "{part}/{view}" or "{*} ({part}) {view}". Empty: the format's default patterns
  /// are tried and the one that names the most entries wins. A ".joint-<view>" suffix marks a
  /// joint mask.
  std::string namePattern;
  /// Grid sheets: frame columns per sheet. 0: square cells (cell side = sheet height / 8).
  int gridColumns = 0;
  /// Grid sheets from a folder: exactly these sheets (one per part; several files dropped on the
  /// editor at once) instead of every sheet in it. Empty: every .png of the folder.
  std::vector<std::filesystem::path> sheets;
  /// Frames named with a {clip} become clips that step through them at this rate (frames/s).
  double clipFrameRate = 12;
};

/// Parses a name pattern; the error says what is wrong with it.
Expected<std::vector<std::string>> checkNamePattern(std::string_view pattern);

/// What a name (a layer path or an atlas frame name) means under a pattern.
struct ArtName {
  std::string part;
  View view = View::Front;
  int frame = 0;
  std::optional<View> jointToward;  ///< Set: the entry is the joint mask toward this view.
  std::string clip;                 ///< Empty: not part of a named clip.
};
/// Matches `name` (".png" and a ".joint-<view>" suffix removed first) against `pattern`.
std::optional<ArtName> matchArtName(std::string_view pattern, std::string_view name);

/// A clip named by the art: in each part-view, the run of drawing indices it steps through.
struct ImportedClip {
  std::string name;
  struct Span {
    std::string part;
    View view = View::Front;
    int first = 0;  ///< Drawing index of the clip's frame 0 in that part-view.
    int count = 0;
  };
  std::vector<Span> spans;
  /// How long each of the clip's frames shows, seconds, when the art says (Aseprite's per-frame
  /// durations); empty or 0 where it does not: the frames then step at the import's frame rate.
  std::vector<double> frameSeconds;
  [[nodiscard]] int frameCount() const;
};

/// The art an import brings: every drawing of every part in every view, trimmed (frame 0 in
/// `views`, further frames of a frame-by-frame animation in `frames`).
struct ArtSet {
  ArtFormat format = ArtFormat::LayerFolder;
  LayerStack stack;
  std::vector<Warning> warnings;
  std::vector<std::filesystem::path> inputs;  ///< Files read (an import never overwrites them).
  std::string patternUsed;                    ///< Atlases and OpenRaster: the pattern that named the entries.
  /// Drawings beyond each part-view's frame 0 (frames 1, 2, ... of frame-by-frame animations).
  int extraFrames = 0;
  int masksFound = 0;
  /// Clips the names spelled ({clip}); a project import turns each into a clip that steps the
  /// drawing index through its frames.
  std::vector<ImportedClip> clips;
  [[nodiscard]] int drawingsFound() const;
};

/// Which reader a path goes to: a folder with part subfolders (layer folder), a folder of PNGs or
/// a .png (grid sheets), a .json (atlas), a .ora (OpenRaster).
Expected<ArtFormat> detectArtFormat(const std::filesystem::path& source);

/// Reads the art of any supported source, without writing anything.
Expected<ArtSet> readArt(const std::filesystem::path& source, const ImportOptions& options = {});

// The format readers on bytes (what the file-level readers use, and what the fuzzers drive).
Expected<ArtSet> readOpenRasterBytes(std::vector<std::uint8_t> bytes, const std::string& fileName,
                                     const ImportOptions& options = {});
/// A Photoshop document: its layers (groups and names make the paths the pattern reads), 8- or
/// 16-bit RGB, raw, RLE or ZIP channels. PSB, other colour modes and depths, adjustment and fill
/// layers and clipping masks are refused with the file (and layer) named.
Expected<ArtSet> readPsdBytes(std::span<const std::uint8_t> bytes, const std::string& fileName,
                              const ImportOptions& options = {});
/// `loadSheet` resolves the atlas's meta.image (relative to the atlas) to the decoded sheet.
Expected<ArtSet> readAtlasBytes(std::span<const std::uint8_t> json, const std::string& fileName,
                                const std::function<Expected<Image>(const std::string& imageName)>& loadSheet,
                                const ImportOptions& options = {});
/// One grid sheet (rows = the eight views in file order, columns = frames) of the part `partName`;
/// optional mask sheets of the same grid: each cell the mask toward the previous / next view.
Expected<ArtSet> readGridSheet(const Image& sheet, const std::string& partName, const std::string& fileName,
                               const Image* previousMasks, const Image* nextMasks, const ImportOptions& options = {});

/// Reads any source and writes a new project from it (drawings and masks beside the project file,
/// the project last, atomically). Nothing is written when the source has an error.
Expected<FolderImport> importArt(const std::filesystem::path& source, const std::filesystem::path& projectFile,
                                 const ImportOptions& options = {});

}  // namespace standee::authoring
