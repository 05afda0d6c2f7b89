#include "standee/authoring/import/import_art.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <queue>
#include <set>

#include <nlohmann/json.hpp>

#include "import_canvas_layers.h"
#include "standee/authoring/build/auto_lambda.h"
#include "standee/authoring/document/animation_authoring.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/project_json.h"

namespace standee::authoring {

std::string_view artFormatName(ArtFormat format) {
  switch (format) {
    case ArtFormat::LayerFolder:
      return "layer folder";
    case ArtFormat::GridSheets:
      return "grid sprite sheets";
    case ArtFormat::Atlas:
      return "JSON atlas";
    case ArtFormat::OpenRaster:
      return "OpenRaster";
    case ArtFormat::Psd:
      return "Photoshop document";
  }
  return "?";
}

int ImportedClip::frameCount() const {
  int count = 0;
  for (const Span& span : spans) count = std::max(count, span.count);
  return count;
}

int ArtSet::drawingsFound() const {
  int count = 0;
  for (const PartLayers& part : stack.parts)
    for (const auto& view : part.views) count += view.has_value();
  return count;
}

// ---- Names -------------------------------------------------------------------------------------

namespace {

bool partChar(unsigned char c) { return std::isalnum(c) || c == '_' || c == '-' || c == '.'; }

bool validPartName(std::string_view name) {
  return !name.empty() && name != "." && name != ".." && std::all_of(name.begin(), name.end(), partChar);
}

bool endsWithNoCase(std::string_view text, std::string_view suffix) {
  if (text.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(text[text.size() - suffix.size() + i])) !=
        std::tolower(static_cast<unsigned char>(suffix[i])))
      return false;
  }
  return true;
}

std::optional<View> viewNoCase(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return viewFromName(lower);
}

struct Match {
  std::string part;
  std::optional<View> view;
  std::optional<int> frame;
  std::string clip;
};

// Backtracking match of tokens[t..] against name[at..]. {part} tries the shortest run first, so
// "upper_arm_front_right" under "{part}_{view}" reads part "upper_arm", view "front_right".
bool matchFrom(const std::vector<std::string>& tokens, std::size_t t, std::string_view name, std::size_t at,
               Match& out) {
  if (t == tokens.size()) return at == name.size();
  const std::string& token = tokens[t];
  if (token == "{part}" || token == "{clip}") {
    for (std::size_t end = at + 1; end <= name.size() && partChar(static_cast<unsigned char>(name[end - 1])); ++end) {
      const std::string_view run = name.substr(at, end - at);
      if (!validPartName(run)) continue;
      Match next = out;
      (token == "{part}" ? next.part : next.clip) = std::string(run);
      if (matchFrom(tokens, t + 1, name, end, next)) {
        out = std::move(next);
        return true;
      }
    }
    return false;
  }
  if (token == "{view}") {
    // Longest view name first ("front_right" before "front").
    for (std::size_t end = name.size(); end > at; --end) {
      auto view = viewNoCase(name.substr(at, end - at));
      if (!view) continue;
      Match next = out;
      next.view = view;
      if (matchFrom(tokens, t + 1, name, end, next)) {
        out = std::move(next);
        return true;
      }
    }
    return false;
  }
  if (token == "{frame}") {
    std::size_t end = at;
    while (end < name.size() && end - at < 6 && std::isdigit(static_cast<unsigned char>(name[end]))) ++end;
    for (; end > at; --end) {
      Match next = out;
      next.frame = std::stoi(std::string(name.substr(at, end - at)));
      if (matchFrom(tokens, t + 1, name, end, next)) {
        out = std::move(next);
        return true;
      }
    }
    return false;
  }
  if (token == "{*}") {
    for (std::size_t end = at; end <= name.size(); ++end)
      if (matchFrom(tokens, t + 1, name, end, out)) return true;
    return false;
  }
  if (name.substr(at, token.size()) != token) return false;
  return matchFrom(tokens, t + 1, name, at + token.size(), out);
}

}  // namespace

Expected<std::vector<std::string>> checkNamePattern(std::string_view pattern) {
  std::vector<std::string> tokens;
  std::string literal;
  int parts = 0, views = 0, frames = 0, clips = 0;
  for (std::size_t i = 0; i < pattern.size();) {
    if (pattern[i] == '{') {
      const std::size_t close = pattern.find('}', i);
      if (close == std::string_view::npos)
        return Error{"", "name pattern", "'{' at " + std::to_string(i) + " is not closed"};
      const std::string token(pattern.substr(i, close - i + 1));
      if (token != "{part}" && token != "{view}" && token != "{frame}" && token != "{clip}" && token != "{*}")
        return Error{"", "name pattern",
                     "unknown placeholder " + token + " (use {part}, {view}, {frame}, {clip} or {*})"};
      if (!literal.empty()) tokens.push_back(std::move(literal));
      literal.clear();
      parts += token == "{part}";
      views += token == "{view}";
      frames += token == "{frame}";
      clips += token == "{clip}";
      tokens.push_back(token);
      i = close + 1;
    } else {
      literal += pattern[i++];
    }
  }
  if (!literal.empty()) tokens.push_back(std::move(literal));
  if (parts != 1 || views != 1)
    return Error{"", "name pattern",
                 "'" + std::string(pattern) + "' must hold {part} and {view} exactly once ({frame} at most once)"};
  if (frames > 1 || clips > 1)
    return Error{"", "name pattern", "'" + std::string(pattern) + "' holds {frame} or {clip} more than once"};
  return tokens;
}

std::optional<ArtName> matchArtName(std::string_view pattern, std::string_view name) {
  auto tokens = checkNamePattern(pattern);
  if (!tokens) return std::nullopt;
  if (endsWithNoCase(name, ".png")) name.remove_suffix(4);
  ArtName result;
  // A joint mask: "<drawing name>.joint-<view>".
  if (const std::size_t joint = name.rfind(".joint-"); joint != std::string_view::npos) {
    auto toward = viewNoCase(name.substr(joint + 7));
    if (!toward) return std::nullopt;
    result.jointToward = toward;
    name = name.substr(0, joint);
  }
  Match match;
  if (!matchFrom(*tokens, 0, name, 0, match) || !match.view) return std::nullopt;
  result.part = match.part;
  result.view = *match.view;
  result.frame = match.frame.value_or(0);
  result.clip = match.clip;
  return result;
}

// ---- Canvas layers -> art set ---------------------------------------------------------------------

Status CanvasLayers::add(const ArtName& name, Image layer, const std::string& source, double seconds) {
  if (layer.width != canvasWidth_ || layer.height != canvasHeight_) {
    return Error{source, "",
                 "layer is " + std::to_string(layer.width) + "x" + std::to_string(layer.height) +
                     " but the canvas is " + std::to_string(canvasWidth_) + "x" + std::to_string(canvasHeight_)};
  }
  if (name.jointToward && *name.jointToward != previousView(name.view) && *name.jointToward != nextView(name.view)) {
    return Error{source, "",
                 "joint mask toward '" + std::string(viewName(*name.jointToward)) + "' but '" +
                     std::string(viewName(name.view)) + "' only has joints toward its neighbours '" +
                     std::string(viewName(previousView(name.view))) + "' and '" +
                     std::string(viewName(nextView(name.view))) + "'"};
  }
  Entry& entry = entries_[{name.part, viewIndex(name.view), name.clip, name.frame}];
  if (entries_.size() > static_cast<std::size_t>(limits::kMaxParts) * kViewCount * 64)
    return Error{source, "", "too many drawings in one import"};
  if (!partOrder_.count(name.part)) partOrder_[name.part] = static_cast<int>(partOrder_.size());
  std::optional<Image>& target =
      name.jointToward ? entry.masks[static_cast<std::size_t>(jointSlotToward(name.view, *name.jointToward))]
                       : entry.drawing;
  std::string& from = name.jointToward
                          ? entry.maskSources[static_cast<std::size_t>(jointSlotToward(name.view, *name.jointToward))]
                          : entry.drawingSource;
  if (target) {
    return Error{source, "",
                 "names the same " + std::string(name.jointToward ? "joint mask" : "drawing") + " as " + from +
                     " (part '" + name.part + "', view '" + std::string(viewName(name.view)) + "', " +
                     (name.clip.empty() ? "" : "clip '" + name.clip + "', ") + "frame " + std::to_string(name.frame) +
                     ")"};
  }
  target = std::move(layer);
  from = source;
  if (!name.jointToward && seconds > 0) entry.seconds = seconds;
  return Done{};
}

Expected<LayerStack> CanvasLayers::finish(bool partsInAddOrder, std::vector<Warning>& warnings, int& extraFrames,
                                          int& masksFound, std::vector<ImportedClip>* clips) const {
  std::map<std::string, std::vector<ImportedClip::Span>> spans;
  std::map<std::string, std::vector<double>> clipSeconds;  // per clip frame: the first duration named
  LayerStack stack;
  stack.canvasWidth = canvasWidth_;
  stack.canvasHeight = canvasHeight_;
  std::vector<std::string> names;
  for (const auto& [name, order] : partOrder_) names.push_back(name);
  if (partsInAddOrder) {
    std::sort(names.begin(), names.end(),
              [&](const std::string& a, const std::string& b) { return partOrder_.at(a) < partOrder_.at(b); });
  }
  if (names.size() > static_cast<std::size_t>(limits::kMaxParts))
    return Error{sourceName_, "", "more than " + std::to_string(limits::kMaxParts) + " parts"};
  for (const std::string& partName : names) {
    PartLayers layers{partName, {}, {}, {}};
    for (View view : kAllViews) {
      // The drawings of this part-view in order: the unnamed frames, then each named clip's,
      // each run numbered 0..n-1 without a gap. A clip's run becomes its span of drawing indices.
      std::vector<const Entry*> ordered;
      auto it = entries_.lower_bound({partName, viewIndex(view), std::string(), 0});
      std::string runClip;
      int runLength = 0;
      for (; it != entries_.end() && std::get<0>(it->first) == partName && std::get<1>(it->first) == viewIndex(view);
           ++it) {
        const std::string& clip = std::get<2>(it->first);
        const int frame = std::get<3>(it->first);
        if (ordered.empty() || clip != runClip) {
          if (clips && runLength > (runClip.empty() ? 1 : 0))
            spans[runClip].push_back({partName, view, static_cast<int>(ordered.size()) - runLength, runLength});
          runClip = clip;
          runLength = 0;
        }
        if (frame != runLength) {
          return Error{
              sourceName_, partName + "/" + std::string(viewName(view)) + (clip.empty() ? "" : " clip " + clip),
              "frame " + std::to_string(runLength) + " is missing (frames must be numbered from 0 without gaps)"};
        }
        if (!it->second.drawing) {
          const std::string& maskSource =
              it->second.maskSources[0].empty() ? it->second.maskSources[1] : it->second.maskSources[0];
          return Error{maskSource, "", "joint mask without a drawing of its part in that view and frame"};
        }
        if (clips && !clip.empty() && it->second.seconds > 0) {
          std::vector<double>& seconds = clipSeconds[clip];
          if (seconds.size() <= static_cast<std::size_t>(frame))
            seconds.resize(static_cast<std::size_t>(frame) + 1, 0.0);
          double& known = seconds[static_cast<std::size_t>(frame)];
          if (known == 0) {
            known = it->second.seconds;
          } else if (std::abs(known - it->second.seconds) > 1e-6) {
            warnings.push_back({it->second.drawingSource, "",
                                "lasts " + std::to_string(std::lround(it->second.seconds * 1000)) + " ms but frame " +
                                    std::to_string(frame) + " of clip '" + clip + "' lasts " +
                                    std::to_string(std::lround(known * 1000)) + " ms in another view or part; " +
                                    "the clip uses the first"});
          }
        }
        ordered.push_back(&it->second);
        ++runLength;
      }
      // The unnamed frames of a part-view, when there are several, are a cycle too: the clip with
      // no name, which readArt names after the source.
      if (clips && runLength > (runClip.empty() ? 1 : 0))
        spans[runClip].push_back({partName, view, static_cast<int>(ordered.size()) - runLength, runLength});
      const int frameCount = static_cast<int>(ordered.size());
      if (frameCount == 0) {
        if (folderLayout_) {
          warnings.push_back(
              {sourceName_ + "/" + partName + "/" + std::string(viewName(view)) + ".png", "",
               "no drawing for view '" + std::string(viewName(view)) + "': the part is marked absent there"});
        } else {
          warnings.push_back({sourceName_, partName + "/" + std::string(viewName(view)),
                              "no drawing for this view: the part is marked absent there"});
        }
        continue;
      }
      extraFrames += frameCount - 1;
      const Entry& first = *ordered.front();
      std::array<int, 2> lost{};
      auto layer = trimLayer(*first.drawing, first.masks, &lost);
      if (!layer) {
        if (frameCount > 1)
          return Error{first.drawingSource, "", "frame 0 is fully transparent but later frames are drawn"};
        warnings.push_back({first.drawingSource, "", "drawing is fully transparent: the part is marked absent there"});
        continue;
      }
      auto countMasks = [&](const Entry& entry, const std::array<int, 2>& dropped) {
        for (std::size_t slot = 0; slot < 2; ++slot) {
          masksFound += entry.masks[slot].has_value();
          if (dropped[slot] > 0) {
            warnings.push_back(
                {entry.maskSources[slot], "",
                 std::to_string(dropped[slot]) + " mask pixels lie outside the drawing and were dropped"});
          }
        }
      };
      countMasks(first, lost);
      // Frames 1..n-1: the drawings a clip's drawing track swaps to (docs/animation.md).
      for (int frame = 1; frame < frameCount; ++frame) {
        const Entry& entry = *ordered[static_cast<std::size_t>(frame)];
        std::array<int, 2> frameLost{};
        auto trimmed = trimLayer(*entry.drawing, entry.masks, &frameLost);
        if (!trimmed) return Error{entry.drawingSource, "", "frame " + std::to_string(frame) + " is fully transparent"};
        countMasks(entry, frameLost);
        layers.frames[static_cast<std::size_t>(viewIndex(view))].push_back(std::move(*trimmed));
      }
      layers.views[static_cast<std::size_t>(viewIndex(view))] = std::move(layer);
    }
    if (std::none_of(layers.views.begin(), layers.views.end(), [](const auto& v) { return v.has_value(); })) {
      warnings.push_back({sourceName_, partName, "part has no visible drawing in any view and was left out"});
      continue;
    }
    stack.parts.push_back(std::move(layers));
  }
  if (stack.parts.empty()) return Error{sourceName_, "", "no drawing was found"};
  if (clips) {
    for (auto& [name, clipSpans] : spans) clips->push_back({name, std::move(clipSpans), clipSeconds[name]});
  }
  return stack;
}

Expected<ArtSet> composeLayeredArt(ArtSet art, const std::vector<PathLayer>& layers, int canvasWidth, int canvasHeight,
                                   const std::string& fileName, const std::string& where, const ImportOptions& options,
                                   const std::function<Expected<Image>(std::size_t)>& pixels) {
  if (layers.empty()) return Error{fileName, where, "has no layers"};
  std::vector<std::string> patterns;
  if (!options.namePattern.empty()) {
    if (auto ok = checkNamePattern(options.namePattern); !ok) return Error{fileName, "", ok.error().what};
    patterns = {options.namePattern};
  } else {
    patterns = {"{part}/{view}", "{view}/{part}", "{part}/{view}/{frame}", "{part}_{view}",
                "{part} {view}", "{part}-{view}", "{part}.{view}"};
  }
  std::size_t bestCount = 0;
  for (const std::string& pattern : patterns) {
    std::size_t count = 0;
    for (const PathLayer& layer : layers) count += matchArtName(pattern, layer.path).has_value();
    if (count > bestCount) {
      bestCount = count;
      art.patternUsed = pattern;
    }
  }
  if (bestCount == 0) {
    return Error{fileName, where,
                 "no layer path says a part and a view (e.g. \"" + layers.front().path +
                     "\"); name layers \"<part>/<view>\" (a group per part) or give a name pattern"};
  }
  std::vector<std::string> hidden, blended;  // reported once each, with a few examples
  CanvasLayers canvas(canvasWidth, canvasHeight, fileName);
  // Bottom-most first: a part's first layer fixes its initial draw order.
  for (std::size_t i = layers.size(); i-- > 0;) {
    const PathLayer& layer = layers[i];
    auto name = matchArtName(art.patternUsed, layer.path);
    if (!name) {
      art.warnings.push_back(
          {fileName, "layer \"" + layer.path + "\"", "does not match " + art.patternUsed + ", ignored"});
      continue;
    }
    auto image = pixels(i);
    if (!image) return image.error();
    if (layer.hidden) hidden.push_back(layer.path);
    if (!layer.blendMode.empty()) blended.push_back(layer.path + " (" + layer.blendMode + ")");
    // Place it on the canvas, clipped; opacity scales alpha.
    Image placed(canvasWidth, canvasHeight);
    const int alphaScale = static_cast<int>(std::lround(std::clamp(layer.opacity, 0.0, 1.0) * 255));
    for (int y = std::max(0, -layer.y); y < image->height && layer.y + y < canvasHeight; ++y) {
      for (int x = std::max(0, -layer.x); x < image->width && layer.x + x < canvasWidth; ++x) {
        std::uint8_t* to = placed.pixel(layer.x + x, layer.y + y);
        const std::uint8_t* from = image->pixel(x, y);
        std::copy_n(from, 4, to);
        to[3] = static_cast<std::uint8_t>((from[3] * alphaScale + 127) / 255);
      }
    }
    if (Status s = canvas.add(*name, std::move(placed), fileName + ": layer \"" + layer.path + "\""); !s)
      return s.error();
  }
  auto examples = [](const std::vector<std::string>& names) {
    std::string text;
    for (std::size_t i = 0; i < std::min<std::size_t>(names.size(), 3); ++i)
      text += (i ? ", \"" : "\"") + names[i] + "\"";
    return names.size() > 3 ? text + "..." : text;
  };
  if (!hidden.empty())
    art.warnings.push_back(
        {fileName, "", std::to_string(hidden.size()) + " hidden layers imported anyway: " + examples(hidden)});
  if (!blended.empty())
    art.warnings.push_back(
        {fileName, "",
         std::to_string(blended.size()) + " layers with a blend mode imported as normal: " + examples(blended)});
  auto stack = canvas.finish(true, art.warnings, art.extraFrames, art.masksFound, &art.clips);
  if (!stack) return stack.error();
  art.stack = std::move(*stack);
  return art;
}

// ---- Layer folder --------------------------------------------------------------------------------

namespace {

Expected<ArtSet> readLayerFolder(const std::filesystem::path& folder) {
  ArtSet art;
  art.format = ArtFormat::LayerFolder;
  std::error_code ec;
  std::vector<std::filesystem::path> partFolders;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_directory()) {
      partFolders.push_back(entry.path());
    } else {
      art.warnings.push_back({displayPath(entry.path()), "", "not a part folder, ignored"});
    }
  }
  if (ec) return Error{displayPath(folder), "", "cannot list the folder: " + ec.message()};
  std::sort(partFolders.begin(), partFolders.end());
  if (partFolders.empty())
    return Error{displayPath(folder), "", "no part folders found (expected DIR/<part>/<view>.png)"};
  if (partFolders.size() > static_cast<std::size_t>(limits::kMaxParts))
    return Error{displayPath(folder), "", "more than " + std::to_string(limits::kMaxParts) + " part folders"};

  std::optional<CanvasLayers> layers;
  for (const auto& partFolder : partFolders) {
    const std::string partName = partFolder.filename().string();
    if (!validPartName(partName))
      return Error{displayPath(partFolder), "", "part folder name must use only letters, digits, '_', '-' and '.'"};
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(partFolder, ec)) files.push_back(entry.path());
    if (ec) return Error{displayPath(partFolder), "", "cannot list the folder: " + ec.message()};
    std::sort(files.begin(), files.end());
    bool anyView = false;
    // (file, what it is): <view>.png and its masks, and DIR/<part>/<view>/<n>.png frames.
    std::vector<std::pair<std::filesystem::path, ArtName>> named;
    for (const auto& file : files) {
      const std::string fileName = file.filename().string();
      if (std::filesystem::is_directory(file, ec)) {
        const auto view = viewNoCase(fileName);
        if (!view) {
          art.warnings.push_back({displayPath(file), "", "not a view folder, ignored"});
          continue;
        }
        // Frames: PNGs whose names end in their number ("0.png", "walk_001.png"), numbered from
        // 0 or 1; "<n>.joint-<view>.png" are their masks.
        std::vector<std::pair<std::filesystem::path, ArtName>> frames;
        int lowest = 1 << 30;
        for (const auto& entry : std::filesystem::directory_iterator(file, ec)) {
          std::string stem = entry.path().filename().string();
          std::optional<View> toward;
          if (!endsWithNoCase(stem, ".png") || !entry.is_regular_file()) {
            art.warnings.push_back({displayPath(entry.path()), "", "not a frame drawing, ignored"});
            continue;
          }
          stem.resize(stem.size() - 4);
          if (const auto joint = stem.rfind(".joint-"); joint != std::string::npos) {
            toward = viewNoCase(stem.substr(joint + 7));
            stem.resize(joint);
          }
          std::size_t digits = stem.size();
          while (digits > 0 && std::isdigit(static_cast<unsigned char>(stem[digits - 1]))) --digits;
          if (digits == stem.size() || stem.size() - digits > 6 ||
              (stem.find(".joint-") != std::string::npos && !toward)) {
            art.warnings.push_back({displayPath(entry.path()), "", "not a frame drawing (no frame number), ignored"});
            continue;
          }
          const int number = std::stoi(stem.substr(digits));
          lowest = std::min(lowest, number);
          frames.push_back({entry.path(), ArtName{partName, *view, number, toward, {}}});
        }
        if (ec) return Error{displayPath(file), "", "cannot list the folder: " + ec.message()};
        for (auto& [path, name] : frames) {
          if (lowest == 1) name.frame -= 1;  // numbered from 1
          named.emplace_back(path, name);
        }
        continue;
      }
      auto name = std::filesystem::is_regular_file(file, ec) ? matchArtName("{part}/{view}", partName + "/" + fileName)
                                                             : std::nullopt;
      if (!name || !endsWithNoCase(fileName, ".png")) {
        art.warnings.push_back({displayPath(file), "", "not a view drawing or joint mask, ignored"});
        continue;
      }
      named.emplace_back(file, *name);
    }
    for (const auto& [file, name] : named) {
      auto image = loadPng(file);
      if (!image) return image.error();
      if (!layers) {
        layers.emplace(image->width, image->height, displayPath(folder));
        layers->nameMissingViewsAsFolderFiles();
      }
      if (image->width != layers->canvasWidth() || image->height != layers->canvasHeight()) {
        return Error{displayPath(file), "",
                     "layer is " + std::to_string(image->width) + "x" + std::to_string(image->height) + " but " +
                         displayPath(art.inputs.front()) + " is " + std::to_string(layers->canvasWidth()) + "x" +
                         std::to_string(layers->canvasHeight()) + "; every layer must share one canvas size"};
      }
      if (Status added = layers->add(name, std::move(*image), displayPath(file)); !added) return added.error();
      art.inputs.push_back(file);
      anyView = anyView || !name.jointToward;
    }
    if (!anyView) return Error{displayPath(partFolder), "", "part has no drawing in any view"};
  }
  auto stack = layers->finish(false, art.warnings, art.extraFrames, art.masksFound, &art.clips);
  if (!stack) return stack.error();
  art.stack = std::move(*stack);
  return art;
}

// ---- Grid sheets ---------------------------------------------------------------------------------

Image cropCell(const Image& sheet, int column, int row, int cellWidth, int cellHeight) {
  return crop(sheet, PixelRect{column * cellWidth, row * cellHeight, cellWidth, cellHeight});
}

bool transparent(const Image& image) {
  for (std::size_t i = 3; i < image.rgba.size(); i += 4)
    if (image.rgba[i] != 0) return false;
  return true;
}

struct GridShape {
  int columns = 0, cellWidth = 0, cellHeight = 0;
};

Expected<GridShape> gridShape(const Image& sheet, const std::string& fileName, const ImportOptions& options) {
  if (sheet.height % kViewCount != 0) {
    return Error{fileName, "",
                 "sheet is " + std::to_string(sheet.height) + " pixels high, not a multiple of 8 (one row per view)"};
  }
  GridShape shape;
  shape.cellHeight = sheet.height / kViewCount;
  if (options.gridColumns > 0) {
    if (sheet.width % options.gridColumns != 0) {
      return Error{fileName, "",
                   "sheet is " + std::to_string(sheet.width) + " pixels wide, not a multiple of the " +
                       std::to_string(options.gridColumns) + " columns asked for"};
    }
    shape.columns = options.gridColumns;
  } else {
    if (shape.cellHeight == 0 || sheet.width % shape.cellHeight != 0) {
      return Error{fileName, "",
                   "sheet width " + std::to_string(sheet.width) + " is not a whole number of square cells of side " +
                       std::to_string(shape.cellHeight) + "; give the number of columns (--grid COLUMNS)"};
    }
    shape.columns = sheet.width / shape.cellHeight;
  }
  shape.cellWidth = sheet.width / shape.columns;
  return shape;
}

}  // namespace

Expected<ArtSet> readGridSheet(const Image& sheet, const std::string& partName, const std::string& fileName,
                               const Image* previousMasks, const Image* nextMasks, const ImportOptions& options) {
  if (!validPartName(partName))
    return Error{fileName, "", "the part name '" + partName + "' must use only letters, digits, '_', '-' and '.'"};
  auto shape = gridShape(sheet, fileName, options);
  if (!shape) return shape.error();
  for (const Image* masks : {previousMasks, nextMasks}) {
    if (masks && (masks->width != sheet.width || masks->height != sheet.height))
      return Error{fileName, "", "its mask sheet has a different size than the sheet"};
  }
  ArtSet art;
  art.format = ArtFormat::GridSheets;
  CanvasLayers layers(shape->cellWidth, shape->cellHeight, fileName);
  for (View view : kAllViews) {
    const int row = viewIndex(view);
    int lastFrame = -1;
    for (int column = 0; column < shape->columns; ++column)
      if (!transparent(cropCell(sheet, column, row, shape->cellWidth, shape->cellHeight))) lastFrame = column;
    for (int column = 0; column <= lastFrame; ++column) {
      ArtName name{partName, view, column, std::nullopt, {}};
      Image cell = cropCell(sheet, column, row, shape->cellWidth, shape->cellHeight);
      const std::string where = fileName + " (row " + std::to_string(row + 1) + " " + std::string(viewName(view)) +
                                ", column " + std::to_string(column + 1) + ")";
      if (transparent(cell))
        return Error{fileName, where, "empty cell between frames: frame " + std::to_string(column) + " is missing"};
      if (Status s = layers.add(name, std::move(cell), where); !s) return s.error();
      const Image* maskSheets[2] = {previousMasks, nextMasks};
      for (int slot = 0; slot < 2; ++slot) {
        if (!maskSheets[slot]) continue;
        Image mask = cropCell(*maskSheets[slot], column, row, shape->cellWidth, shape->cellHeight);
        if (transparent(mask)) continue;
        name.jointToward = slot == 0 ? previousView(view) : nextView(view);
        if (Status s = layers.add(name, std::move(mask), where + " mask"); !s) return s.error();
      }
    }
  }
  auto stack = layers.finish(false, art.warnings, art.extraFrames, art.masksFound, &art.clips);
  if (!stack) return stack.error();
  art.stack = std::move(*stack);
  return art;
}

namespace {

Expected<ArtSet> readGridSheets(const std::filesystem::path& source, const ImportOptions& options) {
  std::vector<std::filesystem::path> sheets;
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(source, ec);
  if (folder && !options.sheets.empty()) {
    for (const auto& sheet : options.sheets) {
      if (!endsWithNoCase(sheet.filename().string(), ".png") || !std::filesystem::is_regular_file(sheet, ec))
        return Error{displayPath(sheet), "", "not a sprite sheet (.png)"};
      sheets.push_back(sheet);
    }
  } else if (folder) {
    for (const auto& entry : std::filesystem::directory_iterator(source, ec)) {
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file() && endsWithNoCase(name, ".png") && name.find(".joint-") == std::string::npos)
        sheets.push_back(entry.path());
    }
    if (ec) return Error{displayPath(source), "", "cannot list the folder: " + ec.message()};
  } else {
    sheets.push_back(source);
  }
  std::sort(sheets.begin(), sheets.end());
  if (sheets.empty()) return Error{displayPath(source), "", "no sheet (.png) found"};
  if (sheets.size() > static_cast<std::size_t>(limits::kMaxParts))
    return Error{displayPath(source), "", "more than " + std::to_string(limits::kMaxParts) + " sheets"};
  ArtSet all;
  all.format = ArtFormat::GridSheets;
  for (const auto& file : sheets) {
    auto sheet = loadPng(file);
    if (!sheet) return sheet.error();
    all.inputs.push_back(file);
    std::array<std::optional<Image>, 2> masks;
    const std::string stem = file.stem().string();
    const char* maskSuffixes[2] = {".joint-prev.png", ".joint-next.png"};
    for (int slot = 0; slot < 2; ++slot) {
      const auto maskFile = file.parent_path() / (stem + maskSuffixes[slot]);
      if (!std::filesystem::exists(maskFile, ec)) continue;
      auto mask = loadPng(maskFile);
      if (!mask) return mask.error();
      masks[static_cast<std::size_t>(slot)] = std::move(*mask);
      all.inputs.push_back(maskFile);
    }
    auto art = readGridSheet(*sheet, stem, displayPath(file), masks[0] ? &*masks[0] : nullptr,
                             masks[1] ? &*masks[1] : nullptr, options);
    if (!art) return art.error();
    if (!all.stack.parts.empty() &&
        (art->stack.canvasWidth != all.stack.canvasWidth || art->stack.canvasHeight != all.stack.canvasHeight)) {
      return Error{displayPath(file), "",
                   "cells are " + std::to_string(art->stack.canvasWidth) + "x" +
                       std::to_string(art->stack.canvasHeight) + " but " + displayPath(sheets.front()) + " has " +
                       std::to_string(all.stack.canvasWidth) + "x" + std::to_string(all.stack.canvasHeight) +
                       "; every sheet must use one cell size"};
    }
    all.stack.canvasWidth = art->stack.canvasWidth;
    all.stack.canvasHeight = art->stack.canvasHeight;
    for (auto& part : art->stack.parts) all.stack.parts.push_back(std::move(part));
    for (auto& w : art->warnings) all.warnings.push_back(std::move(w));
    all.extraFrames += art->extraFrames;
    all.masksFound += art->masksFound;
  }
  return all;
}

// ---- JSON atlases ----------------------------------------------------------------------------------

struct AtlasRect {
  int x = 0, y = 0, w = 0, h = 0;
  auto operator<=>(const AtlasRect&) const = default;
};

Expected<AtlasRect> rectField(const nlohmann::json& frame, const char* key, bool needsPosition, const Error& where) {
  if (!frame.contains(key) || !frame[key].is_object())
    return Error{where.file, where.where, std::string("has no '") + key + "' object"};
  const auto& r = frame[key];
  AtlasRect rect;
  auto field = [&](const char* name, int& out, bool required) -> Status {
    if (!r.contains(name)) {
      if (required) return Error{where.file, where.where + "/" + key, std::string("has no '") + name + "'"};
      return Done{};
    }
    if (!r[name].is_number_integer() || r[name].get<std::int64_t>() < 0 || r[name].get<std::int64_t>() > 1 << 20)
      return Error{where.file, where.where + "/" + key + "/" + name, "must be a whole number of pixels"};
    out = r[name].get<int>();
    return Done{};
  };
  for (auto [name, out, required] : {std::tuple{"x", &rect.x, needsPosition}, std::tuple{"y", &rect.y, needsPosition},
                                     std::tuple{"w", &rect.w, true}, std::tuple{"h", &rect.h, true}}) {
    if (Status s = field(name, *out, required); !s) return s.error();
  }
  return rect;
}

}  // namespace

Expected<ArtSet> readAtlasBytes(std::span<const std::uint8_t> json, const std::string& fileName,
                                const std::function<Expected<Image>(const std::string& imageName)>& loadSheet,
                                const ImportOptions& options) {
  nlohmann::json root = nlohmann::json::parse(json.begin(), json.end(), nullptr, false);
  if (root.is_discarded() || !root.is_object()) return Error{fileName, "", "not an atlas (malformed JSON)"};
  if (!root.contains("frames") || !(root["frames"].is_array() || root["frames"].is_object()))
    return Error{fileName, "/frames", "missing: an atlas lists its frames in a \"frames\" array or object"};
  if (!root.contains("meta") || !root["meta"].is_object() || !root["meta"].contains("image") ||
      !root["meta"]["image"].is_string())
    return Error{fileName, "/meta/image", "missing: the atlas must name its sheet image"};
  const std::string imageName = root["meta"]["image"].get<std::string>();
  if (imageName.empty() || imageName.front() == '/' || imageName.find("..") != std::string::npos ||
      imageName.find('\\') != std::string::npos)
    return Error{fileName, "/meta/image", "'" + imageName + "' must be a file beside or below the atlas"};

  struct Named {
    std::string name, pointer;
    const nlohmann::json* frame;
  };
  std::vector<Named> frames;
  const auto& list = root["frames"];
  if (list.size() > static_cast<std::size_t>(limits::kMaxAtlasFrames))
    return Error{fileName, "/frames", "more than " + std::to_string(limits::kMaxAtlasFrames) + " frames"};
  if (list.is_array()) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string pointer = "/frames/" + std::to_string(i);
      if (!list[i].is_object() || !list[i].contains("filename") || !list[i]["filename"].is_string())
        return Error{fileName, pointer, "frame has no \"filename\""};
      frames.push_back({list[i]["filename"].get<std::string>(), pointer, &list[i]});
    }
  } else {
    for (auto it = list.begin(); it != list.end(); ++it) {
      if (!it.value().is_object()) return Error{fileName, "/frames/" + it.key(), "frame must be an object"};
      frames.push_back({it.key(), "/frames/" + it.key(), &it.value()});
    }
  }
  if (frames.empty()) return Error{fileName, "/frames", "the atlas has no frames"};

  // Which pattern names the frames: the one that matches the most.
  std::vector<std::string> patterns;
  if (!options.namePattern.empty()) {
    if (auto ok = checkNamePattern(options.namePattern); !ok) return Error{fileName, "", ok.error().what};
    patterns = {options.namePattern};
  } else {
    patterns = {"{part}/{view}/{clip}/{frame}",
                "{part}/{view}/{frame}",
                "{part}/{view}",
                "{part}_{view}_{frame}",
                "{part}_{view}",
                "{part}-{view}-{frame}",
                "{part}-{view}"};
  }
  std::string best;
  std::size_t bestCount = 0;
  for (const std::string& pattern : patterns) {
    std::size_t count = 0;
    for (const Named& f : frames) count += matchArtName(pattern, f.name).has_value();
    if (count > bestCount) {
      best = pattern;
      bestCount = count;
    }
  }
  if (bestCount == 0) {
    return Error{fileName, "/frames",
                 "no frame name says a part and a view (e.g. \"" + frames.front().name +
                     "\"); give a name pattern such as \"{part}/{view}\""};
  }

  auto sheet = loadSheet(imageName);
  if (!sheet) return sheet.error();
  ArtSet art;
  art.format = ArtFormat::Atlas;
  art.patternUsed = best;

  // Geometry of every frame first: in the sheet, and one source canvas for all.
  struct Placed {
    const Named* named;
    ArtName name;
    AtlasRect rect;    // in the sheet
    AtlasRect sprite;  // where it sits in the source canvas (w, h = unrotated size)
    bool rotated = false;
    double seconds = 0;  // Aseprite's "duration" (milliseconds in the file), 0 when absent
  };
  std::vector<Placed> placed;
  int canvasWidth = 0, canvasHeight = 0;
  const Named* canvasFrom = nullptr;
  for (const Named& f : frames) {
    auto name = matchArtName(best, f.name);
    if (!name) {
      art.warnings.push_back({fileName, f.pointer, "frame \"" + f.name + "\" does not match " + best + ", ignored"});
      continue;
    }
    const Error where{fileName, f.pointer, ""};
    auto rect = rectField(*f.frame, "frame", true, where);
    if (!rect) return rect.error();
    // json::value() throws on a field of another type: checked by hand (a fuzzed "rotated": 1).
    bool rotated = false;
    if (const auto it = f.frame->find("rotated"); it != f.frame->end()) {
      if (!it->is_boolean()) return Error{fileName, f.pointer + "/rotated", "must be true or false"};
      rotated = it->get<bool>();
    }
    // TexturePacker stores a rotated frame turned 90° clockwise: its rectangle in the sheet is
    // h wide and w high, where w x h is the sprite's own size.
    const AtlasRect inSheet = rotated ? AtlasRect{rect->x, rect->y, rect->h, rect->w} : *rect;
    if (inSheet.w == 0 || inSheet.h == 0) return Error{fileName, f.pointer + "/frame", "frame is empty"};
    if (inSheet.x + inSheet.w > sheet->width || inSheet.y + inSheet.h > sheet->height) {
      return Error{fileName, f.pointer + "/frame",
                   "frame \"" + f.name + "\" (" + std::to_string(inSheet.x) + "," + std::to_string(inSheet.y) + " " +
                       std::to_string(inSheet.w) + "x" + std::to_string(inSheet.h) + ") lies outside the " +
                       std::to_string(sheet->width) + "x" + std::to_string(sheet->height) + " sheet " + imageName};
    }
    AtlasRect sprite{0, 0, rect->w, rect->h};
    int sourceW = rect->w, sourceH = rect->h;
    if (f.frame->contains("spriteSourceSize")) {
      auto s = rectField(*f.frame, "spriteSourceSize", true, where);
      if (!s) return s.error();
      sprite = {s->x, s->y, rect->w, rect->h};
    }
    if (f.frame->contains("sourceSize")) {
      auto s = rectField(*f.frame, "sourceSize", false, where);
      if (!s) return s.error();
      sourceW = s->w;
      sourceH = s->h;
    }
    if (sprite.x + sprite.w > sourceW || sprite.y + sprite.h > sourceH) {
      return Error{fileName, f.pointer + "/spriteSourceSize",
                   "the trimmed frame does not fit in its sourceSize " + std::to_string(sourceW) + "x" +
                       std::to_string(sourceH)};
    }
    if (sourceW > limits::kMaxCanvasSide || sourceH > limits::kMaxCanvasSide)
      return Error{fileName, f.pointer + "/sourceSize",
                   "canvas is larger than " + std::to_string(limits::kMaxCanvasSide)};
    if (!canvasFrom) {
      canvasWidth = sourceW;
      canvasHeight = sourceH;
      canvasFrom = &f;
    } else if (sourceW != canvasWidth || sourceH != canvasHeight) {
      return Error{fileName, f.pointer,
                   "frame \"" + f.name + "\" comes from a " + std::to_string(sourceW) + "x" + std::to_string(sourceH) +
                       " canvas but \"" + canvasFrom->name + "\" from " + std::to_string(canvasWidth) + "x" +
                       std::to_string(canvasHeight) +
                       "; export every layer from one canvas (with trimming, sourceSize keeps it)"};
    }
    // Aseprite gives each frame its duration in milliseconds; a clip made of these frames keeps it.
    double seconds = 0;
    if (const auto duration = f.frame->find("duration"); duration != f.frame->end()) {
      const double ms = duration->is_number() ? duration->get<double>() : -1.0;
      if (!(ms > 0 && ms <= 600000)) {
        return Error{
            fileName, f.pointer + "/duration",
            "frame \"" + f.name + "\": the duration must be a positive number of milliseconds (at most 600000)"};
      }
      seconds = ms / 1000.0;
    }
    placed.push_back({&f, *name, inSheet, sprite, rotated, seconds});
  }

  // Frames may share a rectangle (packers alias identical sprites) but must not partly overlap.
  // Sweep over x with the active rectangles ordered by y: while the active set is overlap-free,
  // its rectangles all span the sweep line, so their y ranges are disjoint and a new one can only
  // overlap its neighbours in y.
  {
    std::map<AtlasRect, const Named*> unique;
    for (const Placed& p : placed) unique.emplace(p.rect, p.named);
    std::vector<std::pair<AtlasRect, const Named*>> rects(unique.begin(), unique.end());
    std::sort(rects.begin(), rects.end(), [](const auto& a, const auto& b) { return a.first.x < b.first.x; });
    using Active = std::multimap<int, std::pair<AtlasRect, const Named*>>;  // by y
    Active active;
    // Right edges of the active rectangles, smallest first, to retire them in O(log n) each.
    auto later = [](const std::pair<int, Active::iterator>& a, const std::pair<int, Active::iterator>& b) {
      return a.first > b.first;
    };
    std::priority_queue<std::pair<int, Active::iterator>, std::vector<std::pair<int, Active::iterator>>,
                        decltype(later)>
        retiring(later);
    for (const auto& entry : rects) {
      const AtlasRect& rect = entry.first;  // (not a structured binding: clang 14 cannot capture those)
      const Named* named = entry.second;
      while (!retiring.empty() && retiring.top().first <= rect.x) {
        active.erase(retiring.top().second);
        retiring.pop();
      }
      auto after = active.lower_bound(rect.y);
      auto overlapsY = [&](const AtlasRect& o) { return o.y < rect.y + rect.h && rect.y < o.y + o.h; };
      const Named* other = nullptr;
      if (after != active.end() && overlapsY(after->second.first)) other = after->second.second;
      if (!other && after != active.begin() && overlapsY(std::prev(after)->second.first))
        other = std::prev(after)->second.second;
      if (other) {
        return Error{fileName, named->pointer,
                     "frame \"" + named->name + "\" overlaps frame \"" + other->name + "\" in the sheet"};
      }
      retiring.emplace(rect.x + rect.w, active.emplace(rect.y, std::pair{rect, named}));
    }
  }

  CanvasLayers layers(canvasWidth, canvasHeight, fileName);
  for (const Placed& p : placed) {
    Image canvas(canvasWidth, canvasHeight);
    for (int sy = 0; sy < p.sprite.h; ++sy) {
      for (int sx = 0; sx < p.sprite.w; ++sx) {
        // Unrotate: sprite pixel (sx, sy) was turned clockwise to (h - 1 - sy, sx).
        const int ix = p.rotated ? p.rect.x + (p.sprite.h - 1 - sy) : p.rect.x + sx;
        const int iy = p.rotated ? p.rect.y + sx : p.rect.y + sy;
        std::copy_n(sheet->pixel(ix, iy), 4, canvas.pixel(p.sprite.x + sx, p.sprite.y + sy));
      }
    }
    if (Status s = layers.add(p.name, std::move(canvas), fileName + " frame \"" + p.named->name + "\"", p.seconds); !s)
      return s.error();
  }
  auto stack = layers.finish(false, art.warnings, art.extraFrames, art.masksFound, &art.clips);
  if (!stack) return stack.error();
  art.stack = std::move(*stack);
  return art;
}

// ---- Detection and the file-level entry points -----------------------------------------------------

Expected<ArtFormat> detectArtFormat(const std::filesystem::path& source) {
  std::error_code ec;
  const std::string name = source.filename().string();
  if (std::filesystem::is_directory(source, ec)) {
    bool subfolders = false, pngs = false;
    for (const auto& entry : std::filesystem::directory_iterator(source, ec)) {
      subfolders = subfolders || entry.is_directory();
      pngs = pngs || (entry.is_regular_file() && endsWithNoCase(entry.path().filename().string(), ".png"));
    }
    if (ec) return Error{displayPath(source), "", "cannot list the folder: " + ec.message()};
    if (subfolders) return ArtFormat::LayerFolder;
    if (pngs) return ArtFormat::GridSheets;
    return Error{displayPath(source), "",
                 "holds neither part folders (DIR/<part>/<view>.png) nor sprite sheets (DIR/<part>.png)"};
  }
  if (!std::filesystem::exists(source, ec)) return Error{displayPath(source), "", "no such file or folder"};
  if (endsWithNoCase(name, ".ora")) return ArtFormat::OpenRaster;
  if (endsWithNoCase(name, ".psd") || endsWithNoCase(name, ".psb")) return ArtFormat::Psd;
  if (endsWithNoCase(name, ".json")) return ArtFormat::Atlas;
  if (endsWithNoCase(name, ".png")) return ArtFormat::GridSheets;
  return Error{displayPath(source), "",
               "not an importable source: use a layer folder, a sprite sheet (.png), an atlas (.json), an "
               "OpenRaster file (.ora) or a Photoshop document (.psd)"};
}

namespace {

/// The art of `source` as its format's reader gives it.
Expected<ArtSet> readArtOf(const std::filesystem::path& source, const ImportOptions& options) {
  auto format = detectArtFormat(source);
  if (!format) return format.error();
  switch (*format) {
    case ArtFormat::LayerFolder:
      return readLayerFolder(source);
    case ArtFormat::GridSheets:
      return readGridSheets(source, options);
    case ArtFormat::Atlas: {
      auto bytes = readFileBytes(source, limits::kMaxJsonFileBytes);
      if (!bytes) return bytes.error();
      std::vector<std::filesystem::path> inputs{source};
      auto art = readAtlasBytes(
          *bytes, displayPath(source),
          [&](const std::string& imageName) -> Expected<Image> {
            inputs.push_back(source.parent_path() / imageName);
            return loadPng(source.parent_path() / imageName);
          },
          options);
      if (art) art->inputs = std::move(inputs);
      return art;
    }
    case ArtFormat::OpenRaster: {
      auto bytes = readFileBytes(source, limits::kMaxArchiveFileBytes);
      if (!bytes) return bytes.error();
      auto art = readOpenRasterBytes(std::move(*bytes), displayPath(source), options);
      if (art) art->inputs = {source};
      return art;
    }
    case ArtFormat::Psd: {
      auto bytes = readFileBytes(source, limits::kMaxArchiveFileBytes);
      if (!bytes) return bytes.error();
      auto art = readPsdBytes(*bytes, displayPath(source), options);
      if (art) art->inputs = {source};
      return art;
    }
  }
  return Error{displayPath(source), "", "unknown format"};
}

/// The clip of frames named without a clip (a run cycle saved as part/view/frame): named after
/// the source, in the characters clip names allow, and unlike the clips the names spelled.
void nameUnnamedClip(ArtSet& art, const std::filesystem::path& source) {
  for (ImportedClip& clip : art.clips) {
    if (!clip.name.empty()) continue;
    std::filesystem::path named = source;
    if (!named.has_filename()) named = named.parent_path();  // "DIR/"
    std::string name = named.stem().string();
    for (char& c : name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
    if (name.empty() || name == "." || name == "..") name = "frames";
    const auto taken = [&](const std::string& candidate) {
      return std::any_of(art.clips.begin(), art.clips.end(),
                         [&](const ImportedClip& other) { return &other != &clip && other.name == candidate; });
    };
    const std::string base = name;
    for (int n = 2; taken(name); ++n) name = base + "-" + std::to_string(n);
    clip.name = name;
  }
}

}  // namespace

Expected<ArtSet> readArt(const std::filesystem::path& source, const ImportOptions& options) {
  auto art = readArtOf(source, options);
  if (art) nameUnnamedClip(*art, source);
  return art;
}

namespace {

/// Each clip the names spelled: looping, stepping the drawing index of every part-view it covers
/// through its span (a part-view with fewer frames holds its last). Frame i starts at i /
/// `frameRate`, or, when the art gave every frame a duration, where the durations before it end
/// (the clip then has no frame grid unless they are all equal).
Status addImportedClips(Project& project, const std::vector<ImportedClip>& clips, double frameRate) {
  if (!(frameRate > 0 && frameRate <= 240)) return Error{"", "clip frame rate", "must be in (0, 240] frames/s"};
  for (const ImportedClip& imported : clips) {
    const int frames = imported.frameCount();
    const bool timed = frames > 0 && imported.frameSeconds.size() >= static_cast<std::size_t>(frames) &&
                       std::all_of(imported.frameSeconds.begin(), imported.frameSeconds.begin() + frames,
                                   [](double s) { return s > 0; });
    std::vector<double> start(static_cast<std::size_t>(frames) + 1, 0.0);
    bool even = true;
    for (int i = 0; i < frames; ++i) {
      const double length = timed ? imported.frameSeconds[static_cast<std::size_t>(i)] : 1.0 / frameRate;
      start[static_cast<std::size_t>(i) + 1] = start[static_cast<std::size_t>(i)] + length;
      even = even && std::abs(length - (timed ? imported.frameSeconds[0] : 1.0 / frameRate)) <= 1e-9;
    }
    auto clip = addClip(project, imported.name, start.back(), ClipMode::Loop);
    if (!clip) return clip.error();
    (*clip)->frameRate = !timed ? frameRate : even ? 1.0 / imported.frameSeconds[0] : 0.0;
    for (const ImportedClip::Span& span : imported.spans) {
      auto track = trackFor(project, **clip, span.part, span.view);
      if (!track) return track.error();
      for (int i = 0; i < span.count; ++i) {
        const Key key{start[static_cast<std::size_t>(i)], static_cast<double>(span.first + i), KeyInterpolation::Step};
        if (Status set = setKey(**clip, **track, Channel::Drawing, key); !set) return set.error();
      }
    }
  }
  return Done{};
}

/// The automatic λ of freshly imported art, written into every part view (none is overridden yet).
std::vector<Warning> applyAutomaticLambdaOfArt(Project& project, const LayerStack& stack) {
  PartViewDrawings drawings(project.parts.size());
  for (const PartLayers& layers : stack.parts) {
    const Part* part = project.findPart(layers.name);
    if (!part) continue;
    const auto index = static_cast<std::size_t>(part - project.parts.data());
    for (View view : kAllViews) {
      const auto& layer = layers.views[static_cast<std::size_t>(viewIndex(view))];
      if (layer) drawings(index, view) = layer->drawing;
    }
  }
  AutoLambda automatic = computeAutoLambda(project, drawings);
  applyAutoLambda(project, automatic);
  return std::move(automatic.warnings);
}

Expected<FolderImport> writeNewProject(Expected<ArtSet> art, const std::filesystem::path& projectFile,
                                       double clipFrameRate = 12) {
  if (!art) return art.error();
  std::error_code ec;
  if (std::filesystem::exists(projectFile, ec)) {
    for (const auto& input : art->inputs) {
      if (std::filesystem::equivalent(input, projectFile, ec))
        return Error{displayPath(projectFile), "", "is one of the inputs; choose another output"};
    }
  }
  const std::filesystem::path projectFolder = projectFile.parent_path().empty() ? "." : projectFile.parent_path();
  std::filesystem::create_directories(projectFolder, ec);
  auto project = writeLayerStack(art->stack, projectFolder, projectFile.stem().string(), art->inputs);
  if (!project) return project.error();
  const LayerStack& stack = art->stack;
  // Defaults an artist will tune: origin at the bottom centre of the front view's figure.
  project->anchor = {stack.canvasWidth * 0.5, static_cast<double>(stack.canvasHeight)};
  int bottom = -1;
  for (const PartLayers& layers : stack.parts) {
    const auto& front = layers.views[0];
    if (front) bottom = std::max(bottom, front->rect.y + front->rect.height);
  }
  if (bottom > 0) project->anchor.y = bottom;
  project->pixelsPerUnit = stack.canvasHeight / 2.0;
  project->depthUnitPx = stack.canvasHeight / 40.0;
  if (Status made = addImportedClips(*project, art->clips, clipFrameRate); !made) return made.error();
  // Depth from the start: automatic λ and draw order from the drawings (`lambda` re-runs it).
  std::vector<Warning> lambdaWarnings = applyAutomaticLambdaOfArt(*project, stack);
  if (Status saved = writeFileAtomic(projectFile, projectToJson(*project)); !saved) return saved.error();
  FolderImport result;
  result.project = std::move(*project);
  result.warnings = std::move(art->warnings);
  result.warnings.insert(result.warnings.end(), lambdaWarnings.begin(), lambdaWarnings.end());
  return result;
}

}  // namespace

Expected<FolderImport> importArt(const std::filesystem::path& source, const std::filesystem::path& projectFile,
                                 const ImportOptions& options) {
  return writeNewProject(readArt(source, options), projectFile, options.clipFrameRate);
}

Expected<FolderImport> importFolder(const std::filesystem::path& folder, const std::filesystem::path& projectFile) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) return Error{displayPath(folder), "", "not a folder"};
  return writeNewProject(readLayerFolder(folder), projectFile);
}

}  // namespace standee::authoring
