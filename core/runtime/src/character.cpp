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

namespace {

// The transition file `key` names in the build folder, checked against the drawings it was built
// for: they must be the ones we have.
Expected<TransitionData> readBuiltTransition(const std::filesystem::path& build, const std::string& key,
                                             const std::string& indexName, const std::string& what, const Image& source,
                                             const Image& target, const std::string& rebuild) {
  if (!isHexKey(key)) return Error{indexName, what, "malformed transition key"};
  const std::filesystem::path dataFile = build / "transitions" / (key + ".sdt");
  auto bytes = readFileBytes(dataFile, limits::kMaxTransitionFileBytes);
  if (!bytes) return bytes.error();
  auto data = decodeTransition(std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()),
                               displayPath(dataFile));
  if (!data) return data.error();
  const bool needSource = data->kind != TransitionKind::FadeIn && data->kind != TransitionKind::Hidden;
  const bool needTarget = data->kind != TransitionKind::FadeOut && data->kind != TransitionKind::Hidden;
  if ((needSource && (source.width != data->sourceWidth || source.height != data->sourceHeight)) ||
      (needTarget && (target.width != data->targetWidth || target.height != data->targetHeight))) {
    return Error{displayPath(dataFile), what, "built for drawings of another size" + rebuild};
  }
  return data;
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
      auto data = readBuiltTransition(build, json_reader::stringOr(*entry, "key"), indexName, what,
                                      asset.drawings(p, from), asset.drawings(p, nextView(from)), rebuild);
      if (!data) return data.error();
      asset.transitions(p, from) = std::move(*data);
    }
  }
  // The elevation ring: each view of a part with a ring toward the same view from above.
  asset.verticalTransitions = PerPartView<TransitionData>(project.parts.size());
  if (project.hasRing()) {
    const auto vertical = index.find("verticalTransitions");
    if (vertical == index.end() || !vertical->is_array() || vertical->size() > partViewSlots(project.parts.size()))
      return Error{indexName, "/verticalTransitions", "missing or too many entries" + rebuild};
    PerPartView<const nlohmann::json*> verticalEntries(project.parts.size(), nullptr);
    for (const auto& entry : *vertical) {
      if (!entry.is_object()) continue;
      const std::string name = json_reader::stringOr(entry, "part");
      const auto view = viewFromName(json_reader::stringOr(entry, "from"));
      if (!view) continue;
      for (std::size_t p = 0; p < project.parts.size(); ++p) {
        if (project.parts[p].name == name) verticalEntries(p, *view) = &entry;
      }
    }
    for (std::size_t p = 0; p < project.parts.size(); ++p) {
      const int ring = asset.drawingLayout.ringPart[p];
      if (ring < 0) continue;
      for (View view : kAllViews) {
        const std::string what = parts[p].name + " " + std::string(viewName(view)) + " -> the same view from above";
        const nlohmann::json* entry = verticalEntries(p, view);
        if (!entry) return Error{indexName, "", "no build data for " + what + rebuild};
        auto inputs = verticalInputsHash(expansion.project, projectFile, static_cast<int>(p), ring, view, &fileHashes);
        if (!inputs) return inputs.error();
        if (json_reader::stringOr(*entry, "inputs") != *inputs) {
          return Error{displayPath(projectFile), what,
                       "the build data is stale (a drawing, mask or placement changed)" + rebuild};
        }
        auto data =
            readBuiltTransition(build, json_reader::stringOr(*entry, "key"), indexName, what, asset.drawings(p, view),
                                asset.drawings(static_cast<std::size_t>(ring), view), rebuild);
        if (!data) return data.error();
        asset.verticalTransitions(p, view) = std::move(*data);
      }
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
      atlas(other.atlas),
      verticalTransitions(other.verticalTransitions) {}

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
  verticalModels = {};
  verticalTransitions = other.verticalTransitions;
  return *this;
}

std::size_t CharacterAsset::drawingBytes() const {
  std::size_t total = 0;
  for (const Image& image : drawings) total += image.rgba.capacity();
  return total;
}

CharacterAsset::~CharacterAsset() = default;

namespace {

// The models of a character's vertical transitions: for the parts with a ring, null elsewhere.
PerPartView<std::shared_ptr<const TransitionModel>> verticalModelsOf(const CharacterAsset& asset) {
  PerPartView<std::shared_ptr<const TransitionModel>> out(asset.verticalTransitions.parts());
  for (std::size_t p = 0; p < asset.verticalTransitions.parts(); ++p) {
    if (p >= asset.drawingLayout.ringPart.size() || asset.drawingLayout.ringPart[p] < 0) continue;
    for (View v : kAllViews) out(p, v) = std::make_shared<const TransitionModel>(asset.verticalTransitions(p, v));
  }
  return out;
}

}  // namespace

void CharacterAsset::prepare() {
  models = PerPartView<std::shared_ptr<const TransitionModel>>(transitions.parts());
  for (std::size_t slot = 0; slot < transitions.size(); ++slot)
    models[slot] = std::make_shared<const TransitionModel>(transitions[slot]);
  verticalModels = verticalModelsOf(*this);
}

std::size_t CharacterAsset::modelBytes() const {
  std::size_t bytes = models.capacity() * sizeof(models[0]) + verticalModels.capacity() * sizeof(models[0]);
  for (const auto& m : models) bytes += sizeof(TransitionModel) + m->bytes();
  for (const auto& m : verticalModels) {
    if (m) bytes += sizeof(TransitionModel) + m->bytes();
  }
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
  verticalModels_ = asset.verticalModels.parts() == asset.verticalTransitions.parts() ? asset.verticalModels
                                                                                      : verticalModelsOf(asset);
  for (const auto& model : models_) model->reserve(scratch_);
  for (const auto& model : verticalModels_) {
    if (model) model->reserve(scratch_);
  }
  // Per part one draw buffer, four with an elevation ring (the corners of the two zones), each
  // with room for the largest of its transitions' draw data (over all of its drawings).
  const std::size_t parts = asset.project.parts.size();
  drawsPerPart_ = asset.hasRing() ? 4 : 1;
  const std::size_t buffers = parts * drawsPerPart_;
  frames_.resize(buffers);
  frameSlots_.assign(buffers, -1);
  frameTimes_.assign(buffers, -1.0);
  posed_.assign(buffers, 0);
  for (std::size_t p = 0; p < parts; ++p) {
    std::size_t vertices = 0, indices = 0, layers = 0;
    auto fit = [&](const TransitionModel& model) {
      const TransitionFrame& t = model.frameTemplate();
      vertices = std::max(vertices, t.vertices.size());
      indices = std::max(indices, t.indices.size());
      layers = std::max(layers, t.layers.size());
    };
    const int drawings =
        static_cast<std::size_t>(p) < asset.drawingLayout.drawingCount.size() ? asset.drawingLayout.drawingCount[p] : 1;
    for (int d = 0; d < drawings; ++d) {
      const auto shown = static_cast<std::size_t>(asset.drawingLayout.partFor(static_cast<int>(p), d));
      for (int from = 0; from < kViewCount; ++from) fit(*models_(shown, viewAt(from)));
    }
    const int ring = p < asset.drawingLayout.ringPart.size() ? asset.drawingLayout.ringPart[p] : -1;
    if (ring >= 0) {
      for (View v : kAllViews) {
        fit(*models_(static_cast<std::size_t>(ring), v));
        fit(*verticalModels_(p, v));
      }
    }
    for (std::size_t k = 0; k < drawsPerPart_; ++k) {
      TransitionFrame& f = frames_[p * drawsPerPart_ + k];
      f.vertices.reserve(vertices);
      f.indices.reserve(indices);
      f.layers.reserve(layers);
    }
  }
  frame_.parts.reserve(buffers);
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

void CharacterInstance::drawInto(std::size_t buffer, int key, const TransitionModel& model, double t,
                                 const PartPose& pose, float opacity, PartState& state) {
  TransitionFrame& drawData = frames_[buffer];
  const TransitionFrame& empty = model.frameTemplate();
  if (frameSlots_[buffer] != key) {
    // Another transition: its template into the buffer (within the reserved capacity, so no
    // allocation). evaluate() then overwrites everything that varies with t.
    drawData.vertices.assign(empty.vertices.begin(), empty.vertices.end());
    drawData.indices.assign(empty.indices.begin(), empty.indices.end());
    drawData.layers.assign(empty.layers.begin(), empty.layers.end());
    frameSlots_[buffer] = key;
    frameTimes_[buffer] = -1.0;
  } else if (posed_[buffer]) {
    // The last pose or opacity share changed what evaluate() does not rewrite: quads of fades and
    // cross-fades, and layer opacities.
    if (model.data().kind != TransitionKind::Morph) {
      std::copy(empty.vertices.begin(), empty.vertices.end(), drawData.vertices.begin());
    }
    std::copy(empty.layers.begin(), empty.layers.end(), drawData.layers.begin());
  }
  // The same transition at the same t, not posed since: the draw data is what evaluate() would
  // write again (it is a pure function of t), so a still camera costs nothing.
  if (posed_[buffer] || frameTimes_[buffer] != t) {
    const std::size_t slot = static_cast<std::size_t>(key);
    model.evaluate(t, scratch_, drawData, morphs_.empty() || slot >= morphs_.size() ? nullptr : morphs_[slot].get());
    frameTimes_[buffer] = t;
  }
  bool changed = applyPose(pose, drawData);
  if (opacity < 1) {
    for (TransitionLayer& layer : drawData.layers) layer.opacity *= opacity;
    changed = true;
  }
  posed_[buffer] = changed ? 1 : 0;
  state.frame = &drawData;
  state.opacity = opacity;
  const Image& source = asset_.drawing(state.drawingPart, state.from);
  const Image& target = asset_.drawing(state.targetPart, state.to);
  state.source = source.empty() ? nullptr : &source;
  state.target = target.empty() ? nullptr : &target;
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
  // Where the camera is between the level views and the ring: 0 below its zone, 1 above.
  const double ringCentre = 0.5 * project.settings.ringElevationDeg;
  const double ringHalfWidth = project.settings.ringZoneHalfWidthDeg;
  const double ringT =
      options.snap ? (angles.elevationDeg >= ringCentre ? 1.0 : 0.0)
                   : std::clamp((angles.elevationDeg - (ringCentre - ringHalfWidth)) / (2 * ringHalfWidth), 0.0, 1.0);
  const std::size_t verticalKeys = asset_.transitions.size();  // vertical transitions' keys come after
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
    state.to = to;
    // The clip pose of both views at the same clip time, blended by t; the drawing index (which
    // of the part's drawings, hence which transition) is the blend's, so both views swap together.
    PartPose pose;
    const PartTracks* tracks =
        playing ? clipTracks_[static_cast<std::size_t>(options.clip) * project.parts.size() + p] : nullptr;
    if (tracks) pose = blendPoses(sampleViewPose(tracks, from, clipTime), sampleViewPose(tracks, to, clipTime), t);
    state.pose = pose;
    // The parallax, stateless: each view's shift at this pose (layerShift), blended by t, so the
    // depth moves through the zone as the drawing does. A drawing from above (`above` = 1, the
    // ring; between 0 and 1 during a tilt, whose drawing blends the two) is foreshortened: the
    // renderers stretch it back (verticalScale) and its shift allows for its lift
    // (docs/transitions.md, "Elevation ring"); λ blends from the level view's toward the ring's.
    const bool vertical = options.verticalParallax && settings.verticalParallax;
    auto placeLayers = [&](PartState& s, double above) {
      const double ringElevation = project.settings.ringElevationDeg;
      s.tiltDeg = settings.xi * angles.elevationDeg;
      s.verticalScale = above == 0 ? 1.0 : drawingVerticalScale(above, ringElevation);
      if (!options.parallax || zeta <= 0) return;
      auto at = [&](View v) {
        const double lambda = (1 - above) * part.view(v).lambda + above * part.ringView(v).lambda;
        const LayerShift shift = layerShift((lambda / zeta) * project.depthUnitPx, a - viewCentreDegrees(v),
                                            angles.elevationDeg, s.tiltDeg, above, ringElevation);
        return LayerShift{shift.x, vertical ? shift.y : 0.0};
      };
      const LayerShift first = at(s.from), second = at(s.to);
      const double w = s.vertical ? 0.0 : s.t;
      s.parallaxPx = (1 - w) * first.x + w * second.x;
      s.verticalParallaxPx = (1 - w) * first.y + w * second.y;
    };
    // Draw order of the dominant drawing (switching at t = 1/2); an absent one lends the other's.
    auto orderOf = [](const PartView& first, const PartView& second, double w) {
      const bool useSecond = (w >= 0.5 && !second.absent) || first.absent;
      return useSecond ? second.drawOrder : first.drawOrder;
    };
    const int ring = p < asset_.drawingLayout.ringPart.size() ? asset_.drawingLayout.ringPart[p] : -1;
    const std::size_t firstBuffer = p * drawsPerPart_;
    // The turn from view `start` of the level views (above = 0) or of the ring (above = 1) at tTurn.
    auto turnFrom = [&](std::size_t buffer, View start, double tTurn, double above, float opacity) {
      PartState s = state;
      const bool ringShown = above > 0.5 && ring >= 0;
      s.from = start;
      s.to = nextView(start);
      s.t = tTurn;
      s.drawingPart = ringShown ? ring : asset_.drawingLayout.partFor(static_cast<int>(p), pose.drawing);
      s.targetPart = s.drawingPart;
      const std::size_t slot = partViewSlot(static_cast<std::size_t>(s.drawingPart), start);
      drawInto(buffer, static_cast<int>(slot), *models_[slot], tTurn, pose, opacity, s);
      placeLayers(s, ringShown ? 1.0 : 0.0);
      s.drawOrder = ringShown ? orderOf(part.ringView(s.from), part.ringView(s.to), tTurn)
                              : orderOf(part.view(s.from), part.view(s.to), tTurn);
      frame_.parts.push_back(s);
    };
    auto turn = [&](std::size_t buffer, double above, float opacity) { turnFrom(buffer, from, t, above, opacity); };
    // View v to the same view from above at ringT. Where one of the two is absent the part fades
    // as the other's own drawing on its own mesh (what the zone's edges show), not as a quad.
    auto tilt = [&](std::size_t buffer, View v, float opacity) {
      switch (verticalModels_[partViewSlot(p, v)]->data().kind) {
        case TransitionKind::Hidden:
          return;
        case TransitionKind::FadeOut:
          if (const auto share = static_cast<float>(opacity * (1 - ringT)); share > 0) turnFrom(buffer, v, 0, 0, share);
          return;
        case TransitionKind::FadeIn:
          if (const auto share = static_cast<float>(opacity * ringT); share > 0) turnFrom(buffer, v, 0, 1, share);
          return;
        default:
          break;
      }
      PartState s = state;
      s.from = v;
      s.to = v;
      s.t = ringT;
      s.vertical = true;
      s.inZone = true;
      s.drawingPart = static_cast<int>(p);
      s.targetPart = ring;
      // The clip's pose of the view, moving the drawing 0 the ring is built for (a ring part holds
      // no other drawing).
      s.pose = tracks ? sampleViewPose(tracks, v, clipTime) : PartPose{};
      s.pose.drawing = 0;
      const std::size_t slot = partViewSlot(p, v);
      drawInto(buffer, static_cast<int>(verticalKeys + slot), *verticalModels_[slot], ringT, s.pose, opacity, s);
      placeLayers(s, ringT);
      s.drawOrder = orderOf(part.view(v), part.ringView(v), ringT);
      frame_.parts.push_back(s);
    };
    if (ring < 0 || ringT <= 0.0 || ringT >= 1.0) {
      turn(firstBuffer, ring >= 0 ? ringT : 0.0, 1.0f);
    } else if (!state.inZone) {
      tilt(firstBuffer, from, 1.0f);
    } else {
      // In both zones: the turns of the two rings and the tilts of the two views, weighted so that
      // the tilts alone remain on the edges of the azimuth zone and the turns alone on the edges of
      // the elevation zone (phi(t) = t (1 - t) vanishes there), so nothing jumps.
      const double phiTurn = t * (1 - t), phiTilt = ringT * (1 - ringT);
      const double w = phiTurn / (phiTurn + phiTilt);
      const std::array<double, 4> shares = {w * (1 - ringT), w * ringT, (1 - w) * (1 - t), (1 - w) * t};
      for (std::size_t k = 0; k < 4; ++k) {
        const auto opacity = static_cast<float>(shares[k]);
        if (opacity <= 0) continue;
        if (k < 2) {
          turn(firstBuffer + k, k == 0 ? 0.0 : 1.0, opacity);
        } else {
          tilt(firstBuffer + k, k == 2 ? from : to, opacity);
        }
      }
    }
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
