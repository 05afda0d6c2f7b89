// Hard limits shared by every loader in Standee. Inputs over a limit are refused before any
// expensive work (decoding, allocating) is done, with an Error that names the limit.
#pragma once

#include <cstdint>

namespace standee::limits {

/// Largest accepted file on disk for a project JSON.
inline constexpr std::uint64_t kMaxJsonFileBytes = 32ull << 20;
/// Largest accepted image file (compressed bytes).
inline constexpr std::uint64_t kMaxImageFileBytes = 64ull << 20;
/// Largest image side in pixels, either axis.
inline constexpr int kMaxImageSide = 8192;
/// Largest decoded image, RGBA8 bytes (a 8192x8192 image is 256 MiB; we allow 128 MiB).
inline constexpr std::uint64_t kMaxDecodedImageBytes = 128ull << 20;
/// Largest accepted editor recovery file (the project plus its unsaved masks, base64 PNGs).
inline constexpr std::uint64_t kMaxRecoveryFileBytes = 1ull << 30;
/// Deepest JSON nesting accepted (objects and arrays).
inline constexpr int kMaxJsonDepth = 64;
/// Counts in a project.
inline constexpr int kMaxParts = 512;
inline constexpr int kMaxPinsPerPart = 4096;
/// Drawings of one part in one view (frame-by-frame animation), and frame parts in all (each is
/// built and stored like a part: expandDrawingFrames()).
inline constexpr int kMaxDrawingsPerPartView = 64;
inline constexpr int kMaxFrameParts = 2048;
/// Animation clips, and keys per channel of a track.
inline constexpr int kMaxClips = 256;
inline constexpr int kMaxKeysPerChannel = 100000;
/// Longest accepted string in a project (names, paths).
inline constexpr std::size_t kMaxStringBytes = 4096;
/// Canvas side limit (same as images: a drawing cannot be larger than a canvas we could draw).
inline constexpr int kMaxCanvasSide = kMaxImageSide;
/// Build data (transitions): file size, and elements per array (vertices, triangles, entries).
inline constexpr std::uint64_t kMaxTransitionFileBytes = 256ull << 20;
inline constexpr std::uint64_t kMaxTransitionArrayElements = 8ull << 20;
/// Entries of a BDH piece's rho table (BdhTransition::rhoTable; the build writes 65).
inline constexpr long kMaxRhoTableSize = 65536;

/// Character packages: atlas pages (at most one per drawing), and all pages decoded together
/// (checked from their PNG headers before any page is decoded).
inline constexpr int kMaxAtlasPages = kMaxParts * 8;
inline constexpr std::uint64_t kMaxAtlasDecodedBytes = 1ull << 30;

/// Archives (OpenRaster files are zips): file size, entries, and each entry decoded (an entry is
/// an image file or stack.xml, so the image file limit applies). Checked from the central
/// directory before anything is decompressed.
inline constexpr std::uint64_t kMaxArchiveFileBytes = 512ull << 20;
inline constexpr int kMaxArchiveEntries = 4096;
inline constexpr std::uint64_t kMaxArchiveEntryBytes = kMaxImageFileBytes;
/// Sprite sheets and atlases: frames described by one atlas JSON.
inline constexpr int kMaxAtlasFrames = 65536;
/// Layers in one OpenRaster stack, and its nesting depth.
inline constexpr int kMaxStackLayers = 4096;
inline constexpr int kMaxStackDepth = 32;

}  // namespace standee::limits
