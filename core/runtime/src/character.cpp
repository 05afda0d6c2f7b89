#include "standee/runtime/character.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "standee/runtime/detail/build_inputs.h"
#include "standee/runtime/detail/json_reader.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/frame.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/project_json.h"

namespace standee {

namespace {

// Moves the draw data by a clip pose about its pivot: p' = pivot + translation + R S (p - pivot),
// R counter-clockwise on the canvas (y down), and multiplies the layers' opacity. Returns whether
// it changed anything. No allocation.
bool applyPose(const PartPose& pose, TransitionFrame& frame) {
  const bool move = !pose.identityTransform();
  const bool fade = pose.opacity != 1;
  if (move) {
    const double angle = pose.rotationDeg * kRadiansPerDegree;
    const double c = std::cos(angle), s = std::sin(angle);
    for (TransitionVertex& v : frame.vertices) {
      const double dx = (v.x - pose.pivotX) * pose.scaleX, dy = (v.y - pose.pivotY) * pose.scaleY;
      v.x = static_cast<float>(pose.pivotX + pose.x + c * dx + s * dy);
      v.y = static_cast<float>(pose.pivotY + pose.y - s * dx + c * dy);
    }
  }
  if (fade) {
    for (TransitionLayer& layer : frame.layers) layer.opacity *= static_cast<float>(pose.opacity);
  }
  return move || fade;
}

bool isHexKey(const std::string& key) {
  if (key.size() != 16) return false;
  for (char c : key) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

}  // namespace

Expected<CharacterAsset> loadBuiltCharacter(const std::filesystem::path& projectFile) {
  auto loaded = loadProject(projectFile);
  if (!loaded) return loaded.error();
  CharacterAsset asset;
  asset.project = std::move(loaded->project);
  const Project& project = asset.project;
  const std::filesystem::path folder = projectFile.parent_path();
  const std::filesystem::path build = buildFolderOf(projectFile);
  const std::filesystem::path indexFile = build / "index.json";
  const std::string indexName = displayPath(indexFile);
  const std::string rebuild = "; run `standee-cli build " + displayPath(projectFile) + "`";
  std::error_code ec;
  if (!std::filesystem::exists(indexFile, ec)) {
    return Error{displayPath(projectFile), "", "the project has not been built" + rebuild};
  }
  auto text = readFileText(indexFile, limits::kMaxJsonFileBytes);
  if (!text) return text.error();
  auto parsed = json_reader::parse<nlohmann::json>(*text, indexName);
  if (!parsed) return parsed.error();
  const nlohmann::json& index = *parsed;
  if (!index.is_object()) return Error{indexName, "", "not a JSON object"};
  // Fields are read by type (json_reader's tolerant reads): value() would throw on another type.
  const auto format = index.find("format");
  if (format == index.end() || json_reader::stringOr(*format, "name") != kBuildIndexFormat) {
    return Error{indexName, "/format", "not a Standee build index"};
  }
  const auto version = json_reader::integerAt(*format, "version");
  if (!version) return Error{indexName, "/format/version", "missing or not an integer" + rebuild};
  if (*version > kBuildIndexVersion) {
    return Error{indexName, "/format/version",
                 "written by a newer Standee (build index " + std::to_string(*version) + ")" + rebuild};
  }
  // The frames of frame-by-frame animation are parts of their own for the build ("<part>#<k>").
  const FrameExpansion expansion = expandDrawingFrames(project);
  const std::vector<Part>& parts = expansion.project.parts;
  asset.drawingLayout = expansion.layout;
  if (!index.contains("transitions") || !index["transitions"].is_array() ||
      index["transitions"].size() > partViewSlots(parts.size())) {
    return Error{indexName, "/transitions", "missing or too many entries"};
  }
  // (part name, from) -> entry.
  PerPartView<const nlohmann::json*> entries(parts.size(), nullptr);
  for (const auto& entry : index["transitions"]) {
    if (!entry.is_object()) continue;
    const std::string name = json_reader::stringOr(entry, "part");
    const auto from = viewFromName(json_reader::stringOr(entry, "from"));
    if (!from) continue;
    for (std::size_t p = 0; p < parts.size(); ++p) {
      if (parts[p].name == name) entries(p, *from) = &entry;
    }
  }
  asset.drawings = PerPartView<Image>(parts.size());
  asset.transitions = PerPartView<TransitionData>(parts.size());
  // Files whose size and modification time are as the build recorded them are not hashed again.
  FileHashes fileHashes;
  if (const auto files = index.find("files"); files != index.end()) {
    // Stamps taken after this time (older indexes: the index's own time) cannot be racy.
    auto stampedAfter = std::filesystem::last_write_time(indexFile, ec);
    if (const auto ns = json_reader::integerAt(index, kFilesStampedAfterKey, INT64_MIN, INT64_MAX)) {
      stampedAfter = std::min(
          stampedAfter,
          std::filesystem::file_time_type(
              std::chrono::duration_cast<std::filesystem::file_time_type::duration>(std::chrono::nanoseconds(*ns))));
    }
    fileHashes = trustedFileHashes(*files, projectFile, stampedAfter);
  }
  for (std::size_t p = 0; p < parts.size(); ++p) {
    for (View view : kAllViews) {
      const PartView& pv = parts[p].view(view);
      if (pv.absent) continue;
      auto image = loadPng(folder / pv.drawing);
      if (!image) return image.error();
      asset.drawings(p, view) = std::move(*image);
    }
    for (View from : kAllViews) {
      const std::string what =
          parts[p].name + " " + std::string(viewName(from)) + " -> " + std::string(viewName(nextView(from)));
      const nlohmann::json* entry = entries(p, from);
      if (!entry) return Error{indexName, "", "no build data for " + what + rebuild};
      auto inputs = transitionInputsHash(expansion.project, projectFile, static_cast<int>(p), from, &fileHashes);
      if (!inputs) return inputs.error();
      if (json_reader::stringOr(*entry, "inputs") != *inputs) {
        return Error{displayPath(projectFile), what,
                     "the build data is stale (a drawing, mask, placement or pin changed)" + rebuild};
      }
      const std::string key = json_reader::stringOr(*entry, "key");
      if (!isHexKey(key)) return Error{indexName, what, "malformed transition key"};
      const std::filesystem::path dataFile = build / "transitions" / (key + ".sdt");
      auto bytes = readFileBytes(dataFile, limits::kMaxTransitionFileBytes);
      if (!bytes) return bytes.error();
      auto data = decodeTransition(std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()),
                                   displayPath(dataFile));
      if (!data) return data.error();
      // The drawings the transition was built for must be the ones we have.
      const Image& source = asset.drawings(p, from);
      const Image& target = asset.drawings(p, nextView(from));
      const bool needSource = data->kind != TransitionKind::FadeIn && data->kind != TransitionKind::Hidden;
      const bool needTarget = data->kind != TransitionKind::FadeOut && data->kind != TransitionKind::Hidden;
      if ((needSource && (source.width != data->sourceWidth || source.height != data->sourceHeight)) ||
          (needTarget && (target.width != data->targetWidth || target.height != data->targetHeight))) {
        return Error{displayPath(dataFile), what, "built for drawings of another size" + rebuild};
      }
      asset.transitions(p, from) = std::move(*data);
    }
  }
  asset.atlas = packAtlas(imageSizes(asset.drawings.slots()));
  asset.prepare();
  return asset;
}

ViewAngles viewAnglesFrom(double viewerX, double viewerY, double viewerZ, double characterX, double characterY,
                          double characterZ) {
  ViewAngles a;
  a.azimuthDeg = signedAzimuthDeg(viewerX, viewerZ, characterX, characterZ);
  const double ground = std::hypot(viewerX - characterX, viewerZ - characterZ);
  a.elevationDeg = std::atan2(viewerY - characterY, ground) / kRadiansPerDegree;
  return a;
}

CharacterAsset::CharacterAsset(const CharacterAsset& other)
    : project(other.project),
      drawingLayout(other.drawingLayout),
      drawings(other.drawings),
      transitions(other.transitions),
      atlas(other.atlas) {}

bool CharacterAsset::setRigParameters(const Project& parameters) {
  // The built structure with the new rig parameters equals `parameters` exactly when only rig
  // parameters differ (sameStructure), so one merge answers both questions.
  Project updated = withRigParameters(project, parameters);
  if (project.parts.size() != parameters.parts.size() || updated != parameters) return false;
  if (updated == project) return true;
  project = std::move(updated);
  ++rigRevision_;
  return true;
}

CharacterAsset& CharacterAsset::operator=(const CharacterAsset& other) {
  if (this == &other) return *this;
  models = {};  // they read the transitions being replaced
  project = other.project;
  ++rigRevision_;  // instances re-resolve the clips they point into
  drawingLayout = other.drawingLayout;
  drawings = other.drawings;
  transitions = other.transitions;
  atlas = other.atlas;
  return *this;
}

std::size_t CharacterAsset::drawingBytes() const {
  std::size_t total = 0;
  for (const Image& image : drawings) total += image.rgba.capacity();
  return total;
}

CharacterAsset::~CharacterAsset() = default;

void CharacterAsset::prepare() {
  models = PerPartView<std::shared_ptr<const TransitionModel>>(transitions.parts());
  for (std::size_t slot = 0; slot < transitions.size(); ++slot)
    models[slot] = std::make_shared<const TransitionModel>(transitions[slot]);
}

std::size_t CharacterAsset::modelBytes() const {
  std::size_t bytes = models.capacity() * sizeof(models[0]);
  for (const auto& m : models) bytes += sizeof(TransitionModel) + m->bytes();
  return bytes;
}

namespace {

template <class Matrix>
std::size_t matrixBytes(const Matrix& m) {
  return static_cast<std::size_t>(m.size()) * sizeof(typename Matrix::Scalar);
}

std::size_t marginBytes(const MarginLayer& m) {
  return matrixBytes(m.rest) + matrixBytes(m.uv) + matrixBytes(m.cut) + matrixBytes(m.triangles) + matrixBytes(m.glue) +
         matrixBytes(m.anchors) + matrixBytes(m.anchorWeights);
}

std::size_t bdhBytes(const BdhTransition& b) {
  return matrixBytes(b.edges) + matrixBytes(b.edgeDelta) + matrixBytes(b.edgeWeight) + matrixBytes(b.vertexWeight) +
         matrixBytes(b.log0) + matrixBytes(b.log1) + matrixBytes(b.second0) + matrixBytes(b.second1) +
         matrixBytes(b.dlog0) + matrixBytes(b.dlog1) + matrixBytes(b.dsecond0) + matrixBytes(b.dsecond1) +
         matrixBytes(b.logNodes) + matrixBytes(b.dlogNodes) + matrixBytes(b.sampleLogAbs0) +
         matrixBytes(b.sampleLogAbs1) + matrixBytes(b.sampleSecond0) + matrixBytes(b.sampleSecond1) +
         matrixBytes(b.sampleLogAbsNodes) + matrixBytes(b.rhoTable) + matrixBytes(b.keyframe0) +
         matrixBytes(b.keyframe1);
}

std::size_t frameBytes(const TransitionFrame& f) {
  return f.vertices.capacity() * sizeof(TransitionVertex) + f.indices.capacity() * sizeof(std::uint32_t) +
         f.layers.capacity() * sizeof(TransitionLayer);
}

}  // namespace

std::size_t CharacterAsset::transitionBytes() const {
  std::size_t bytes = transitions.capacity() * sizeof(TransitionData);
  for (const TransitionData& d : transitions) {
    bytes += d.reason.capacity() + matrixBytes(d.morphTriangles) + matrixBytes(d.morphUvSource) +
             matrixBytes(d.morphUvTarget) + matrixBytes(d.morphOutline) + marginBytes(d.sourceMargin) +
             marginBytes(d.targetMargin) + marginBytes(d.sourceFade) + marginBytes(d.targetFade) +
             d.pieces.capacity() * sizeof(MorphPiece);
    for (const MorphPiece& piece : d.pieces) bytes += bdhBytes(piece.bdh);
  }
  return bytes;
}

CharacterInstance::CharacterInstance(const CharacterAsset& asset, const MorphFactory& morphFactory) : asset_(asset) {
  if (asset.prepared()) {
    models_ = asset.models;
  } else {
    privateModels_ = true;
    models_ = PerPartView<std::shared_ptr<const TransitionModel>>(asset.transitions.parts());
    for (std::size_t slot = 0; slot < asset.transitions.size(); ++slot)
      models_[slot] = std::make_shared<const TransitionModel>(asset.transitions[slot]);
  }
  if (morphFactory) {
    morphs_ = PerPartView<std::unique_ptr<MeshInterpolator>>(asset.transitions.parts());
    for (std::size_t i = 0; i < asset.transitions.size(); ++i) {
      const TransitionData& data = asset.transitions[i];
      if (data.kind != TransitionKind::Morph) continue;
      morphs_[i] = morphFactory(data);
      STANDEE_ASSERT(!morphs_[i] || morphs_[i]->vertexCount() == data.morphVertexCount(),
                     "standee::CharacterInstance(): a morph interpolator has another vertex count");
    }
  }
  for (const auto& model : models_) model->reserve(scratch_);
  // One frame per part, with room for the largest of its transitions' draw data (over all of its
  // drawings).
  const std::size_t parts = asset.project.parts.size();
  frames_.resize(parts);
  frameSlots_.assign(parts, -1);
  frameTimes_.assign(parts, -1.0);
  posed_.assign(parts, 0);
  for (std::size_t p = 0; p < parts; ++p) {
    std::size_t vertices = 0, indices = 0, layers = 0;
    const int drawings =
        static_cast<std::size_t>(p) < asset.drawingLayout.drawingCount.size() ? asset.drawingLayout.drawingCount[p] : 1;
    for (int d = 0; d < drawings; ++d) {
      const auto shown = static_cast<std::size_t>(asset.drawingLayout.partFor(static_cast<int>(p), d));
      for (int from = 0; from < kViewCount; ++from) {
        const TransitionFrame& t = models_(shown, viewAt(from))->frameTemplate();
        vertices = std::max(vertices, t.vertices.size());
        indices = std::max(indices, t.indices.size());
        layers = std::max(layers, t.layers.size());
      }
    }
    frames_[p].vertices.reserve(vertices);
    frames_[p].indices.reserve(indices);
    frames_[p].layers.reserve(layers);
  }
  frame_.parts.reserve(parts);
  resolveClips();
}

void CharacterInstance::resolveClips() {
  clipsRevision_ = asset_.rigRevision();
  const std::size_t parts = asset_.project.parts.size();
  const auto& clips = asset_.project.clips;
  clipTracks_.assign(clips.size() * parts, nullptr);
  for (std::size_t c = 0; c < clips.size(); ++c) {
    for (std::size_t p = 0; p < parts; ++p)
      clipTracks_[c * parts + p] = clips[c].findPart(asset_.project.parts[p].name);
  }
}

CharacterInstance::~CharacterInstance() = default;

std::size_t CharacterInstance::bytes() const {
  std::size_t bytes = scratch_.bytes() + models_.capacity() * sizeof(models_[0]) +
                      morphs_.capacity() * sizeof(morphs_[0]) + frames_.capacity() * sizeof(TransitionFrame) +
                      frameSlots_.capacity() * sizeof(int) + frameTimes_.capacity() * sizeof(double) +
                      frame_.parts.capacity() * sizeof(PartState) + posed_.capacity() +
                      clipTracks_.capacity() * sizeof(clipTracks_[0]);
  for (const TransitionFrame& f : frames_) bytes += frameBytes(f);
  if (privateModels_) {
    for (const auto& m : models_) bytes += sizeof(TransitionModel) + m->bytes();
  }
  return bytes;
}

const CharacterFrame& CharacterInstance::evaluate(const ViewAngles& angles, const RigOptions& options) {
  if (clipsRevision_ != asset_.rigRevision()) resolveClips();
  const Project& project = asset_.project;
  frame_.angles = angles;
  frame_.parts.clear();
  const double a = wrapAzimuthDegrees(angles.azimuthDeg);
  const bool playing = options.clip >= 0 && static_cast<std::size_t>(options.clip) < project.clips.size() &&
                       (static_cast<std::size_t>(options.clip) + 1) * project.parts.size() <= clipTracks_.size();
  const double clipTime =
      playing ? clipLocalTime(project.clips[static_cast<std::size_t>(options.clip)], options.clipTime) : 0.0;
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    const Part& part = project.parts[p];
    const CharacterSettings settings = effectiveSettings(project, part);
    const double zeta = settings.zeta;
    PartState state;
    state.part = static_cast<int>(p);
    const ZoneSample zone = sampleZone(angles.azimuthDeg, settings.thresholdHalfWidthDeg);
    const View from = options.snap ? zone.view : zone.from;
    const double t = options.snap ? 0.0 : zone.t;
    state.from = from;
    state.t = t;
    state.inZone = !options.snap && zone.inZone;
    const View to = nextView(from);
    // The clip pose of both views at the same clip time, blended by t; the drawing index (which
    // of the part's drawings, hence which transition) is the blend's, so both views swap together.
    PartPose pose;
    if (playing) {
      const PartTracks* tracks = clipTracks_[static_cast<std::size_t>(options.clip) * project.parts.size() + p];
      if (tracks) pose = blendPoses(sampleViewPose(tracks, from, clipTime), sampleViewPose(tracks, to, clipTime), t);
    }
    state.pose = pose;
    state.drawingPart = asset_.drawingLayout.partFor(static_cast<int>(p), pose.drawing);
    const auto shown = static_cast<std::size_t>(state.drawingPart);
    const std::size_t slot = partViewSlot(shown, from);
    TransitionFrame& drawData = frames_[p];
    const TransitionModel& model = *models_[slot];
    const TransitionFrame& empty = model.frameTemplate();
    if (frameSlots_[p] != static_cast<int>(slot)) {
      // Another transition: its template into the part's frame (within the reserved capacity, so
      // no allocation). evaluate() then overwrites everything that varies with t.
      drawData.vertices.assign(empty.vertices.begin(), empty.vertices.end());
      drawData.indices.assign(empty.indices.begin(), empty.indices.end());
      drawData.layers.assign(empty.layers.begin(), empty.layers.end());
      frameSlots_[p] = static_cast<int>(slot);
      frameTimes_[p] = -1.0;
    } else if (posed_[p]) {
      // The last pose changed what evaluate() does not rewrite: quads of fades and cross-fades,
      // and layer opacities.
      if (model.data().kind != TransitionKind::Morph) {
        std::copy(empty.vertices.begin(), empty.vertices.end(), drawData.vertices.begin());
      }
      std::copy(empty.layers.begin(), empty.layers.end(), drawData.layers.begin());
    }
    // The same transition at the same t, not posed since: the draw data is what evaluate() would
    // write again (it is a pure function of t), so a still camera costs nothing.
    if (posed_[p] || frameTimes_[p] != t) {
      model.evaluate(t, scratch_, drawData, morphs_.empty() ? nullptr : morphs_[slot].get());
      frameTimes_[p] = t;
    }
    posed_[p] = applyPose(pose, drawData) ? 1 : 0;
    state.frame = &drawData;
    const Image& source = asset_.drawing(state.drawingPart, from);
    const Image& target = asset_.drawing(state.drawingPart, to);
    state.source = source.empty() ? nullptr : &source;
    state.target = target.empty() ? nullptr : &target;
    // Parallax, stateless: each view's shift at this pose (layerShift), blended by t, so the
    // depth moves through the zone as the drawing does.
    state.tiltDeg = settings.xi * angles.elevationDeg;
    if (options.parallax && zeta > 0) {
      const bool vertical = options.verticalParallax && settings.verticalParallax;
      auto shift = [&](View v) {
        const double depth = (part.view(v).lambda / zeta) * project.depthUnitPx;
        return layerShift(depth, a - viewCentreDegrees(v), vertical ? angles.elevationDeg : 0.0, state.tiltDeg);
      };
      const LayerShift first = shift(from), second = shift(to);
      state.parallaxPx = (1 - t) * first.x + t * second.x;
      state.verticalParallaxPx = (1 - t) * first.y + t * second.y;
    }
    // Draw order of the dominant view (switching at t = 1/2); a view where the part is absent
    // lends the other's.
    const PartView& first = part.view(from);
    const PartView& second = part.view(to);
    const bool useSecond = (t >= 0.5 && !second.absent) || first.absent;
    state.drawOrder = useSecond ? second.drawOrder : first.drawOrder;
    frame_.parts.push_back(state);
  }
  // Back to front; insertion sort is stable and never allocates.
  auto& parts = frame_.parts;
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const PartState item = parts[i];
    std::size_t j = i;
    for (; j > 0 && parts[j - 1].drawOrder > item.drawOrder; --j) parts[j] = parts[j - 1];
    parts[j] = item;
  }
  return frame_;
}

}  // namespace standee
