#include "standee/authoring/build/project_build.h"

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>

#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/mesh/mesh_build.h"
#include "standee/runtime/character.h"
#include "standee/runtime/detail/build_inputs.h"
#include "standee/runtime/detail/json_reader.h"
#include "standee/runtime/detail/transition_io.h"
#include "standee/runtime/file_io.h"
#include "standee/runtime/limits.h"
#include "standee/runtime/project_json.h"

namespace standee::authoring {

namespace {

// Bump when the meshing, correspondence or transition algorithms change what they produce.
constexpr std::string_view kBuildCodeVersion = "transition-build-24";

void hashImage(ContentHash& h, const Image& image) {
  h.add(static_cast<std::int64_t>(image.width)).add(static_cast<std::int64_t>(image.height));
  h.add(image.rgba.data(), image.rgba.size());
}

void hashMeshParams(ContentHash& h, const AlphaMeshParams& p) {
  h.add(static_cast<std::int64_t>(p.contour.alphaThreshold)).add(p.contour.minAreaPx).add(p.contour.maxDeviationPx);
  h.add(static_cast<std::int64_t>(p.contour.mode)).add(p.contour.outwardSpillPx);
  h.add(p.minAngleDeg).add(p.maxEdgePx).add(p.edgesAcross).add(p.minEdgePx);
}

void hashTransitionParams(ContentHash& h, const TransitionBuildParams& p) {
  const BdhBuildParams& b = p.bdh;
  h.add(static_cast<std::int64_t>(b.variant));
  h.add(static_cast<std::int64_t>(b.cage.targetVertices)).add(static_cast<std::int64_t>(b.cage.minVertices));
  h.add(static_cast<std::int64_t>(b.cage.maxVertices));
  h.add(static_cast<std::int64_t>(b.cage.boundByFeatureSize)).add(b.cage.minOffsetFraction);
  h.add(static_cast<std::int64_t>(b.sampleByLocalOffset)).add(b.reproduceInputsBelow);
  for (double f : b.offsetFractions) h.add(f);
  for (int r : b.cageRefinements) h.add(static_cast<std::int64_t>(r));
  h.add(b.regularization).add(b.derivativeWeight).add(static_cast<std::int64_t>(b.regularizationRetries));
  h.add(b.envelopeTolerance).add(static_cast<std::int64_t>(b.repairByLineSearch)).add(b.repairMaxResidual);
  h.add(static_cast<std::int64_t>(b.repairIterations));
  h.add(static_cast<std::int64_t>(b.samplesPerCageEdge)).add(static_cast<std::int64_t>(b.certifySamplesPerCageEdge));
  h.add(b.certify.maxK).add(b.certify.maxArgStep);
  h.add(static_cast<std::int64_t>(b.metricRefinement)).add(static_cast<std::int64_t>(b.metricDegree));
  h.add(b.metricTimeTolerance).add(static_cast<std::int64_t>(b.metricMaxSegments));
  h.add(static_cast<std::int64_t>(b.useRho ? (*b.useRho ? 1 : 0) : 2)).add(b.boundSlack);
  h.add(static_cast<std::int64_t>(b.extraTurns)).add(static_cast<std::int64_t>(b.reproduceInputKeyframes));
  h.add(static_cast<std::int64_t>(p.alignmentSamples))
      .add(p.snapFraction)
      .add(static_cast<std::int64_t>(p.statisticsSteps));
  h.add(p.characterHeightPx).add(p.tiltDeg);
}

// The mesh with the whole drawing as the joint of its region split 0: a vertical transition's
// joint (no mask faces the view from above).
DrawingMesh wholeDrawingJoint(const DrawingMesh& mesh) {
  DrawingMesh whole = mesh;
  RegionSplit& split = whole.regions[0];
  split.hasMask = false;
  split.triangleRegion.assign(mesh.triangles.size(), Region::Joint);
  split.marginCoordinate.assign(mesh.vertices.size(), 0.0);
  split.seamVertex.assign(mesh.vertices.size(), false);
  return whole;
}

// Pins of `part` for the transition from -> to, oriented source -> target.
std::vector<TransitionPin> pinsFor(const Part& part, View from, View to) {
  std::vector<TransitionPin> pins;
  for (const Pin& pin : part.pins) {
    if (pin.views[0] == from && pin.views[1] == to) pins.push_back({pin.points[0], pin.points[1]});
    if (pin.views[0] == to && pin.views[1] == from) pins.push_back({pin.points[1], pin.points[0]});
  }
  return pins;
}

// Character height on the canvas: the union of the drawings' placed rectangles.
double characterHeight(const Project& project, const PartViewDrawings& drawings) {
  double top = std::numeric_limits<double>::infinity(), bottom = -top;
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    for (View view : kAllViews) {
      const auto& d = drawings(p, view);
      if (!d) continue;
      const PartView& pv = project.parts[p].view(view);
      top = std::min(top, pv.placement.y);
      bottom = std::max(bottom, pv.placement.y + d->height);
    }
  }
  return bottom > top ? bottom - top : 0.0;
}

struct CacheEntry {
  std::filesystem::path data, report;
};

CacheEntry cacheEntry(const std::filesystem::path& folder, const std::string& key) {
  return {folder / "transitions" / (key + ".sdt"), folder / "transitions" / (key + ".json")};
}

std::optional<BuiltTransition> loadCached(const std::filesystem::path& folder, const std::string& key) {
  const CacheEntry entry = cacheEntry(folder, key);
  std::error_code ec;
  if (!std::filesystem::exists(entry.data, ec) || !std::filesystem::exists(entry.report, ec)) return std::nullopt;
  auto bytes = readFileBytes(entry.data, limits::kMaxTransitionFileBytes);
  auto text = readFileText(entry.report, limits::kMaxJsonFileBytes);
  if (!bytes || !text) return std::nullopt;
  auto data = decodeTransition(std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()),
                               displayPath(entry.data));
  if (!data) return std::nullopt;  // a damaged cache entry is rebuilt, not trusted
  const auto parsed = json_reader::parse<nlohmann::ordered_json>(*text, "");
  if (!parsed || !parsed->is_object()) return std::nullopt;
  const nlohmann::ordered_json& json = *parsed;
  BuiltTransition built;
  built.key = key;
  built.reused = true;
  built.data = std::move(*data);
  built.report = transitionReportFromJson(json);
  return built;
}

// A drawing's region problems, cached by its drawing key and label so that a build that reuses
// every transition of the drawing still reports them.
std::filesystem::path drawingIssuesFile(const std::filesystem::path& folder, const std::string& key) {
  return folder / "drawings" / (key + ".json");
}

std::string drawingIssuesJson(const std::vector<Warning>& issues) {
  nlohmann::ordered_json json;
  json["issues"] = nlohmann::ordered_json::array();
  for (const Warning& w : issues) json["issues"].push_back({{"file", w.file}, {"where", w.where}, {"what", w.what}});
  return json.dump(2) + "\n";
}

std::optional<std::vector<Warning>> loadDrawingIssues(const std::filesystem::path& folder, const std::string& key) {
  const std::filesystem::path file = drawingIssuesFile(folder, key);
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return std::nullopt;
  auto text = readFileText(file, limits::kMaxJsonFileBytes);
  if (!text) return std::nullopt;
  const auto parsed = json_reader::parse<nlohmann::ordered_json>(*text, "");
  if (!parsed || !parsed->is_object() || !parsed->contains("issues") || !(*parsed)["issues"].is_array())
    return std::nullopt;
  const nlohmann::ordered_json& json = *parsed;
  std::vector<Warning> issues;
  for (const auto& w : json["issues"]) {
    if (!w.is_object()) return std::nullopt;  // damaged: the drawing is meshed again
    const auto field = [&](const char* name) {
      return w.contains(name) && w[name].is_string() ? w[name].get<std::string>() : std::string();
    };
    issues.push_back({field("file"), field("where"), field("what")});
  }
  return issues;
}

}  // namespace

std::filesystem::path buildFolderFor(const std::filesystem::path& projectFile) {
  return projectFile.parent_path() / (projectFile.stem().string() + ".build");
}

ProjectBuild buildProject(const Project& original, const std::filesystem::path& projectFile,
                          const ProjectBuildParams& params, const std::function<bool(int, int)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  // Drawing frames are built as parts of their own ("<part>#<k>", expandDrawingFrames): one
  // transition per pair of drawings with the same index, cached like the rest.
  const FrameExpansion expansion = expandDrawingFrames(original);
  const Project& project = expansion.project;
  ProjectBuild out;
  const std::filesystem::path folder = buildFolderFor(projectFile);
  const std::filesystem::path projectFolder = projectFile.parent_path();
  // Each input file is stamped and hashed once, before it is decoded or meshed, for the drawing
  // keys here and the index at the end: a file changed during the build then no longer matches
  // its recorded hash (stale, rebuilt), never the other way round. The stamps count as taken after
  // `stampedAfter` (the loader's racy-entry rule).
  const auto stampedAfter = std::filesystem::file_time_type::clock::now();
  FileHashes fileHashes;
  for (const Part& part : project.parts) {
    for (View view : kAllViews) {
      const PartView& pv = part.view(view);
      if (pv.absent) continue;
      (void)inputFileHash(projectFolder, pv.drawing, fileHashes);  // unreadable: loadDrawings says so
      for (std::size_t s = 0; s < 2; ++s) {
        if (pv.jointMaskPainted(0, static_cast<int>(s)))
          (void)inputFileHash(projectFolder, pv.jointMasks[s], fileHashes);
      }
    }
  }
  const PartViewDrawings drawings = loadDrawings(project, projectFile, out.errors);
  TransitionBuildParams transitionParams = params.transition;
  if (transitionParams.characterHeightPx <= 0) transitionParams.characterHeightPx = characterHeight(project, drawings);

  // Drawing keys: the pixels of the drawing and of what decides its masks, and the mesh parameters.
  const std::size_t parts = project.parts.size();
  const std::size_t slots = partViewSlots(parts);
  PerPartView<std::string> drawingKey(parts);
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    const Part& part = project.parts[p];
    for (View view : kAllViews) {
      if (!drawings(p, view)) continue;
      const PartView& pv = part.view(view);
      ContentHash h;
      h.addString(kBuildCodeVersion);
      hashImage(h, *drawings(p, view));
      h.add(pv.placement.x).add(pv.placement.y);
      hashMeshParams(h, params.mesh);
      for (std::size_t s = 0; s < 2; ++s) {
        if (pv.jointMaskPainted(0, static_cast<int>(s))) {
          const auto mask = inputFileHash(projectFolder, pv.jointMasks[s], fileHashes);
          h.addString(mask ? *mask : std::string("unreadable"));
        } else {
          // The automatic joint is the whole drawing; only whether the neighbour is drawn matters.
          const View neighbour = s == 0 ? previousView(view) : nextView(view);
          h.addString(drawings(p, neighbour) ? "automatic" : "automatic, no neighbour");
        }
      }
      drawingKey(p, view) = h.hex();
    }
  }

  // Transition keys; cached ones are loaded, the rest queued.
  struct Job {
    std::size_t index;
    int part;
    View from, to;
    int targetPart;  // the part `to` is drawn by: `part` for a turn, its ring part for a tilt
  };
  std::vector<Job> jobs;
  std::map<std::string, std::size_t> queuedByKey;               // key -> index of its job's transition
  std::vector<std::pair<std::size_t, std::size_t>> duplicates;  // (transition, the transition it copies)
  std::set<std::size_t> neededMeshes;
  // Vertical transitions (the elevation ring) have their own piece-matching prior.
  TransitionBuildParams tiltParams = transitionParams;
  tiltParams.tiltDeg = original.settings.ringElevationDeg;
  auto enqueue = [&](int p, View from, int targetPart, View to) {
    const bool tilt = targetPart != p;
    BuiltTransition built;
    built.part = p;
    built.from = from;
    built.to = to;
    built.targetPart = tilt ? targetPart : -1;
    const std::vector<TransitionPin> pins =
        tilt ? std::vector<TransitionPin>{} : pinsFor(project.parts[static_cast<std::size_t>(p)], from, to);
    ContentHash h;
    h.addString(kBuildCodeVersion).add(static_cast<std::int64_t>(kTransitionFormatVersion));
    h.addString(drawingKey(p, from)).addString(drawingKey(targetPart, to));
    for (const TransitionPin& pin : pins) h.add(pin.source.x).add(pin.source.y).add(pin.target.x).add(pin.target.y);
    hashTransitionParams(h, tilt ? tiltParams : transitionParams);
    built.key = h.hex();
    if (params.useCache) {
      if (auto cached = loadCached(folder, built.key)) {
        cached->part = built.part;
        cached->from = from;
        cached->to = to;
        cached->targetPart = built.targetPart;
        cached->report.part = project.parts[static_cast<std::size_t>(p)].name;
        cached->report.from = from;
        cached->report.to = to;
        out.transitions.push_back(std::move(*cached));
        ++out.reused;
        return;
      }
    }
    // A transition with the inputs of one already queued (a frame part between two views that
    // show drawing 0, like its original) is built once and copied.
    // (Frame parts only: a project without frames builds exactly as before.)
    const bool framePart = static_cast<std::size_t>(p) >= original.parts.size();
    if (const auto queued = queuedByKey.find(built.key); framePart && queued != queuedByKey.end()) {
      duplicates.emplace_back(out.transitions.size(), queued->second);
      out.transitions.push_back(std::move(built));
      return;
    }
    queuedByKey.emplace(built.key, out.transitions.size());
    jobs.push_back({out.transitions.size(), p, from, to, targetPart});
    if (drawings(p, from)) neededMeshes.insert(partViewSlot(p, from));
    if (drawings(targetPart, to)) neededMeshes.insert(partViewSlot(targetPart, to));
    out.transitions.push_back(std::move(built));
  };
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    for (View from : kAllViews) enqueue(static_cast<int>(p), from, static_cast<int>(p), nextView(from));
  }
  // Each view of a part with a ring toward the same view from above.
  for (std::size_t p = 0; p < original.parts.size(); ++p) {
    const int ring = expansion.layout.ringPart[p];
    if (ring < 0) continue;
    for (View view : kAllViews) enqueue(static_cast<int>(p), view, ring, view);
  }

  // Drawings whose transitions are all reused: their region problems from the cache, or meshed
  // again for them. Keyed by the drawing and its label too (the problems name the part). A frame
  // part's view that shows drawing 0 again reports nothing of its own.
  PerPartView<char> repeatsDrawing0(parts, 0);
  for (std::size_t p = 0; p < original.parts.size(); ++p) {
    for (int k = 1; k < expansion.layout.drawingCount[p]; ++k) {
      const int frame = expansion.layout.firstFramePart[p] + k - 1;
      for (View view : kAllViews) {
        repeatsDrawing0(frame, view) = drawingKey(frame, view) == drawingKey(p, view);
      }
    }
  }
  PerPartView<std::string> issuesKey(parts);
  PerPartView<std::optional<std::vector<Warning>>> cachedIssues(parts);
  for (std::size_t slot = 0; slot < slots; ++slot) {
    if (drawingKey[slot].empty() || repeatsDrawing0[slot]) continue;
    const std::string label = project.parts[slotPart(slot)].name + "/" + std::string(viewName(slotView(slot)));
    issuesKey[slot] = ContentHash().addString(drawingKey[slot]).addString(label).hex();
    if (neededMeshes.count(slot)) continue;
    if (params.useCache) cachedIssues[slot] = loadDrawingIssues(folder, issuesKey[slot]);
    if (!cachedIssues[slot]) neededMeshes.insert(slot);
  }

  // Work: meshes first, then transitions, on `threads` workers; progress from this thread.
  PerPartView<std::optional<PartViewMesh>> meshes(parts);
  PerPartView<std::optional<Error>> meshErrors(parts);
  const std::vector<std::size_t> meshList(neededMeshes.begin(), neededMeshes.end());
  const int total = static_cast<int>(meshList.size() + jobs.size());
  std::atomic<int> done{0};
  std::atomic<bool> cancel{false};
  auto runParallel = [&](std::size_t count, const std::function<void(std::size_t)>& work) {
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t i; !cancel && (i = next++) < count;) {
        work(i);
        ++done;
      }
    };
    std::vector<std::thread> threads;
    const int extra = std::max(0, std::min(params.threads, static_cast<int>(count)) - 1);
    for (int i = 0; i < extra; ++i) threads.emplace_back(worker);
    // This thread works too, and reports progress between items.
    for (std::size_t i; !cancel && (i = next++) < count;) {
      work(i);
      ++done;
      if (progress && !progress(done, total)) cancel = true;
    }
    for (auto& t : threads) t.join();
    if (progress && !cancel && !progress(done, total)) cancel = true;
  };
  runParallel(meshList.size(), [&](std::size_t i) {
    const std::size_t slot = meshList[i];
    const int part = static_cast<int>(slotPart(slot));
    const View view = slotView(slot);
    auto meshed = meshPartView(project, projectFile, part, view, drawings, params.mesh);
    if (meshed) {
      meshes[slot] = std::move(*meshed);
    } else {
      meshErrors[slot] = meshed.error();
    }
  });
  for (std::size_t slot = 0; slot < slots; ++slot) {
    const std::vector<Warning>* issues = meshes[slot]         ? &meshes[slot]->result.issues
                                         : cachedIssues[slot] ? &*cachedIssues[slot]
                                                              : nullptr;
    if (issues && !repeatsDrawing0[slot]) {
      for (const Warning& issue : *issues)
        out.issues.push_back({issue, static_cast<int>(slotPart(slot)), slotView(slot)});
    }
    if (meshErrors[slot]) out.errors.push_back(*meshErrors[slot]);
  }
  std::vector<bool> finished(out.transitions.size(), true);
  for (const Job& job : jobs) finished[job.index] = false;
  runParallel(jobs.size(), [&](std::size_t i) {
    const Job& job = jobs[i];
    const Part& part = project.parts[static_cast<std::size_t>(job.part)];
    const bool tilt = job.targetPart != job.part;
    TransitionSide sides[2];
    std::array<DrawingMesh, 2> wholeJoints;  // a tilt's sides: the whole drawing is the joint
    for (int s = 0; s < 2; ++s) {
      const View view = s == 0 ? job.from : job.to;
      const int sidePart = s == 0 ? job.part : job.targetPart;
      const Part& shown = project.parts[static_cast<std::size_t>(sidePart)];
      TransitionSide& side = sides[s];
      side.slot = s == 0 ? 1 : 0;  // the source's mask toward the next view, the target's toward the previous
      side.placement = shown.view(view).placement;
      side.label = shown.name + "/" + std::string(viewName(view));
      if (const auto& drawing = drawings(sidePart, view)) {
        side.width = drawing->width;
        side.height = drawing->height;
      }
      if (const auto& mesh = meshes(sidePart, view)) side.mesh = &mesh->result.mesh;
      if (tilt && side.mesh) {
        wholeJoints[static_cast<std::size_t>(s)] = wholeDrawingJoint(*side.mesh);
        side.mesh = &wholeJoints[static_cast<std::size_t>(s)];
        side.slot = 0;
      }
    }
    BuiltTransition& built = out.transitions[job.index];
    const bool unmeshable[2] = {drawings(job.part, job.from) && !sides[0].mesh,
                                drawings(job.targetPart, job.to) && !sides[1].mesh};
    if (unmeshable[0] || unmeshable[1]) {
      // A drawing that exists but cannot be meshed: cross-fade (or fade) with the reason.
      TransitionBuild fallback =
          buildTransition(unmeshable[0] ? TransitionSide{} : sides[0], unmeshable[1] ? TransitionSide{} : sides[1], {},
                          tilt ? tiltParams : transitionParams);
      built.data = std::move(fallback.data);
      built.report = std::move(fallback.report);
      const std::size_t bad = unmeshable[0] ? partViewSlot(job.part, job.from) : partViewSlot(job.targetPart, job.to);
      const std::string why = meshErrors[bad] ? meshErrors[bad]->message() : "the drawing could not be meshed";
      if (!unmeshable[0] || !unmeshable[1]) {
        if (sides[0].width > 0 && sides[1].width > 0) {
          built.data.kind = TransitionKind::CrossFade;
          built.report.kind = TransitionKind::CrossFade;
        }
      }
      built.data.reason = why;
      built.report.reason = why;
    } else {
      TransitionBuild result =
          tilt ? buildTransition(sides[0], sides[1], {}, tiltParams)
               : buildTransition(sides[0], sides[1], pinsFor(part, job.from, job.to), transitionParams);
      built.data = std::move(result.data);
      built.report = std::move(result.report);
    }
    built.report.part = part.name;
    built.report.from = job.from;
    built.report.to = job.to;
    finished[job.index] = true;
  });
  for (const Job& job : jobs) {
    if (finished[job.index]) ++out.rebuilt;
  }
  for (const auto& [index, copied] : duplicates) {
    finished[index] = finished[copied];
    if (!finished[index]) continue;
    BuiltTransition& copy = out.transitions[index];
    const BuiltTransition& source = out.transitions[copied];
    copy.data = source.data;
    copy.report = source.report;
    copy.report.part = project.parts[static_cast<std::size_t>(copy.part)].name;
    copy.reused = true;  // its cache entry is the original's
    ++out.reused;
  }
  out.cancelled = cancel;
  if (out.cancelled) {
    // Keep only what was finished (reused or built).
    std::vector<BuiltTransition> kept;
    for (std::size_t i = 0; i < out.transitions.size(); ++i) {
      if (finished[i]) kept.push_back(std::move(out.transitions[i]));
    }
    out.transitions = std::move(kept);
  }
  for (const BuiltTransition& b : out.transitions) {
    for (const Warning& w : b.report.warnings) out.issues.push_back({w, b.part, b.from});
  }

  if (params.writeCache) {
    std::error_code ec;
    std::filesystem::create_directories(folder / "transitions", ec);
    std::set<std::string> live;
    for (const BuiltTransition& b : out.transitions) {
      const CacheEntry entry = cacheEntry(folder, b.key);
      live.insert(entry.data.filename().string());
      live.insert(entry.report.filename().string());
      if (b.reused) continue;
      if (Status s = writeFileAtomic(entry.data, encodeTransition(b.data)); !s) {
        out.errors.push_back(s.error());
        continue;
      }
      if (Status s = writeFileAtomic(entry.report, transitionReportJson(b.report).dump(2) + "\n"); !s) {
        out.errors.push_back(s.error());
      }
    }
    std::filesystem::create_directories(folder / "drawings", ec);
    std::set<std::string> liveDrawings;
    for (std::size_t slot = 0; slot < slots; ++slot) {
      if (issuesKey[slot].empty()) continue;
      const std::filesystem::path file = drawingIssuesFile(folder, issuesKey[slot]);
      liveDrawings.insert(file.filename().string());
      if (!meshes[slot]) continue;
      if (Status s = writeFileAtomic(file, drawingIssuesJson(meshes[slot]->result.issues)); !s)
        out.errors.push_back(s.error());
    }
    // The index the runtime reads: which file holds each transition, and the hash of the inputs
    // the runtime can check for staleness. Written last, and only for a complete build.
    if (!out.cancelled) {
      nlohmann::ordered_json index;
      index["format"] = {{"name", kBuildIndexFormat}, {"version", kBuildIndexVersion}};
      index["project"] = projectFile.filename().generic_string();
      index["transitions"] = nlohmann::ordered_json::array();
      for (const BuiltTransition& b : out.transitions) {
        const bool tilt = b.targetPart >= 0;
        auto inputs = tilt ? verticalInputsHash(project, projectFile, b.part, b.targetPart, b.from, &fileHashes)
                           : transitionInputsHash(project, projectFile, b.part, b.from, &fileHashes);
        if (!inputs) continue;  // an unreadable input: reported above, and the runtime refuses it
        if (tilt && !index.contains("verticalTransitions"))
          index["verticalTransitions"] = nlohmann::ordered_json::array();
        index[tilt ? "verticalTransitions" : "transitions"].push_back(
            {{"part", project.parts[static_cast<std::size_t>(b.part)].name},
             {"from", std::string(viewName(b.from))},
             {"to", std::string(viewName(b.to))},
             {"kind", std::string(transitionKindName(b.data.kind))},
             {"key", b.key},
             {"inputs", *inputs}});
      }
      index["files"] = fileStampsJson(fileHashes);
      index[kFilesStampedAfterKey] = fileTimeNs(stampedAfter);
      if (Status s = writeFileAtomic(folder / "index.json", index.dump(2) + "\n"); !s) out.errors.push_back(s.error());
    }
    // Drop entries no transition uses any more (only after a complete build).
    if (!out.cancelled) {
      for (const auto& file : std::filesystem::directory_iterator(folder / "transitions", ec)) {
        const std::string name = file.path().filename().string();
        const bool ours = name.ends_with(".sdt") || name.ends_with(".json");
        if (ours && !live.count(name)) std::filesystem::remove(file.path(), ec);
      }
      for (const auto& file : std::filesystem::directory_iterator(folder / "drawings", ec)) {
        const std::string name = file.path().filename().string();
        if (name.ends_with(".json") && !liveDrawings.count(name)) std::filesystem::remove(file.path(), ec);
      }
    }
  }
  // The vertical transitions apart: `transitions` keeps one per (part, from) toward the next view.
  const auto vertical = std::stable_partition(out.transitions.begin(), out.transitions.end(),
                                              [](const BuiltTransition& b) { return b.targetPart < 0; });
  out.verticalTransitions.assign(std::make_move_iterator(vertical), std::make_move_iterator(out.transitions.end()));
  out.transitions.erase(vertical, out.transitions.end());
  out.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::vector<BuildIssue> buildFallbacks(const ProjectBuild& build) {
  std::vector<BuildIssue> fallbacks;
  std::vector<const BuiltTransition*> all;
  for (const BuiltTransition& b : build.transitions) all.push_back(&b);
  for (const BuiltTransition& b : build.verticalTransitions) all.push_back(&b);
  for (const BuiltTransition* built : all) {
    const BuiltTransition& b = *built;
    if (b.report.kind != TransitionKind::CrossFade) continue;
    BuildIssue issue;
    issue.file = b.report.part + "/" + std::string(viewName(b.from));
    issue.where =
        b.targetPart >= 0 ? "transition to the same view from above" : "transition to " + std::string(viewName(b.to));
    issue.what = "no certified morph, a cross-fade: " + (b.report.reason.empty() ? "no reason given" : b.report.reason);
    issue.part = b.part;
    issue.view = b.from;
    fallbacks.push_back(std::move(issue));
  }
  return fallbacks;
}

// [SECTION] Reports -----------------------------------------------------------------------------

namespace {

using Json = nlohmann::ordered_json;

// The report's JSON is written once: visitReport lists the fields, a writer and a reader walk
// them. The reader reads every field by type (json_reader's tolerant reads: a damaged cache entry
// gives zeros, never an exception or an out-of-range conversion).
struct ReportWriter {
  Json& json;
  template <class T>
  void field(const char* key, const T& value) {
    json[key] = value;
  }
  // Not finite (a collapsed triangle's k): null, read back as infinite.
  void field(const char* key, const double& value) { json[key] = std::isfinite(value) ? Json(value) : Json(); }
  void field(const char* key, const View& view) { json[key] = std::string(viewName(view)); }
  void field(const char* key, const TransitionKind& kind) { json[key] = std::string(transitionKindName(kind)); }
  void omittedWhenEmpty(const char* key, const std::string& text) {
    if (!text.empty()) json[key] = text;
  }
  template <class T>
  void writtenWhen(bool written, const char* key, const T& value) {
    if (written) field(key, value);
  }
  void finiteOrNull(const char* key, const double& value) { json[key] = std::isfinite(value) ? Json(value) : Json(); }
  void messages(const char* key, const std::vector<Warning>& warnings) {
    if (warnings.empty()) return;
    json[key] = Json::array();
    for (const Warning& w : warnings) json[key].push_back(w.message());
  }
  template <class Body>
  void object(const char* key, Body&& body) {
    ReportWriter inner{json[key] = Json::object()};
    body(inner);
  }
  /// An array of objects, written only when `written`.
  template <class T, class Body>
  void objects(const char* key, const std::vector<T>& items, bool written, Body&& body) {
    if (!written) return;
    json[key] = Json::array();
    for (const T& item : items) {
      Json entry = Json::object();
      ReportWriter inner{entry};
      body(inner, item);
      json[key].push_back(std::move(entry));
    }
  }
};

struct ReportReader {
  const Json& json;
  void field(const char* key, std::string& value) { value = json_reader::stringOr(json, key); }
  void field(const char* key, int& value) { value = static_cast<int>(json_reader::integerAt(json, key).value_or(0)); }
  void field(const char* key, bool& value) {
    const auto it = json.find(key);
    value = it != json.end() && it->is_boolean() && it->get<bool>();
  }
  void field(const char* key, double& value) {
    const auto it = json.find(key);
    value = it == json.end()  ? 0.0
            : it->is_number() ? it->get<double>()
            : it->is_null()   ? std::numeric_limits<double>::infinity()
                              : 0.0;
  }
  void field(const char* key, View& view) {
    if (const auto v = viewFromName(json_reader::stringOr(json, key))) view = *v;
  }
  void field(const char* key, TransitionKind& kind) {
    const std::string name = json_reader::stringOr(json, key);
    for (auto k : {TransitionKind::Morph, TransitionKind::CrossFade, TransitionKind::FadeOut, TransitionKind::FadeIn,
                   TransitionKind::Hidden}) {
      if (transitionKindName(k) == name) kind = k;
    }
  }
  void omittedWhenEmpty(const char* key, std::string& text) { field(key, text); }
  template <class T>
  void writtenWhen(bool /*written*/, const char* key, T& value) {
    field(key, value);
  }
  void finiteOrNull(const char* key, double& value) {
    const auto it = json.find(key);
    if (it != json.end() && it->is_number()) value = it->get<double>();
  }
  void messages(const char* key, std::vector<Warning>& warnings) {
    const auto it = json.find(key);
    if (it == json.end() || !it->is_array()) return;
    for (const auto& w : *it) {
      if (w.is_string()) warnings.push_back({"", "", w.get<std::string>()});
    }
  }
  template <class Body>
  void object(const char* key, Body&& body) {
    const auto it = json.find(key);
    if (it == json.end() || !it->is_object()) return;
    ReportReader inner{*it};
    body(inner);
  }
  template <class T, class Body>
  void objects(const char* key, std::vector<T>& items, bool /*written*/, Body&& body) {
    const auto it = json.find(key);
    if (it == json.end() || !it->is_array()) return;
    for (const auto& entry : *it) {
      if (!entry.is_object()) continue;
      ReportReader inner{entry};
      body(inner, items.emplace_back());
    }
  }
};

template <class IO, class Stats>
void visitStats(IO& io, Stats& s) {
  io.field("count", s.count);
  io.field("flipped", s.flipped);
  io.field("maxK", s.maxK);
  io.field("maxSigma1", s.maxSigma1);
  io.finiteOrNull("minSigma2", s.minSigma2);
}

template <class IO, class Report>
void visitReport(IO& io, Report& r) {
  io.field("part", r.part);
  io.field("from", r.from);
  io.field("to", r.to);
  io.field("kind", r.kind);
  io.field("certified", r.certified);
  io.omittedWhenEmpty("reason", r.reason);
  io.messages("warnings", r.warnings);
  io.field("morphVertices", r.morphVertices);
  io.field("morphTriangles", r.morphTriangles);
  io.field("marginVertices", r.marginVertices);
  const bool pieces = !r.pieces.empty() || r.fadingPieces > 0;
  io.objects("pieces", r.pieces, pieces, [](auto& piece, auto& p) {
    piece.field("vertices", p.vertices);
    piece.field("triangles", p.triangles);
    piece.field("keyframe", p.keyframe);
    piece.field("interpolation", p.interpolation);
    piece.field("certified", p.certified);
    piece.omittedWhenEmpty("certificate", p.certificate);
    const bool frames = p.certificate == "frames";
    piece.writtenWhen(frames, "certifiedMinSigma2", p.certifiedMinSigma2);
    piece.writtenWhen(frames, "certifiedMaxK", p.certifiedMaxK);
    piece.field("milliseconds", p.milliseconds);
  });
  io.writtenWhen(pieces, "fadingPieces", r.fadingPieces);
  io.object("fitResidual", [&](auto& o) {
    o.field("max", r.residual.max);
    o.field("rms", r.residual.rms);
  });
  io.object("keyframeEnvelope", [&](auto& o) { visitStats(o, r.envelope); });
  io.object("meshEnvelope", [&](auto& o) { visitStats(o, r.meshEnvelope); });
  io.object("sampled", [&](auto& o) { visitStats(o, r.sampled); });
  io.field("flippedTriangles", r.flippedTriangles);
  io.field("flippedFrames", r.flippedFrames);
  io.field("envelopeExcess", r.envelopeExcess);
  io.field("seamGapPx", r.seamGapPx);
  io.field("seamGap1024Px", r.seamGap1024Px);
  io.field("milliseconds", r.milliseconds);
}

}  // namespace

nlohmann::ordered_json transitionReportJson(const TransitionReport& r) {
  Json j = Json::object();
  ReportWriter writer{j};
  visitReport(writer, r);
  return j;
}

TransitionReport transitionReportFromJson(const nlohmann::ordered_json& j) {
  TransitionReport r;
  if (!j.is_object()) return r;
  ReportReader reader{j};
  visitReport(reader, r);
  // The fading pieces are read only beside the pieces, as they are written.
  if (!j.contains("pieces") || !j["pieces"].is_array()) r.fadingPieces = 0;
  r.morphPieces = static_cast<int>(r.pieces.size());
  return r;
}

}  // namespace standee::authoring
