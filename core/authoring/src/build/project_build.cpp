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
constexpr std::string_view kBuildCodeVersion = "transition-build-21";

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
  h.add(p.characterHeightPx);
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
  try {
    built.report = transitionReportFromJson(json);
  } catch (const nlohmann::ordered_json::exception&) {
    return std::nullopt;  // a field of the wrong type: rebuilt as well
  }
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
  const PartViewDrawings drawings = loadDrawings(project, projectFile, out.errors);
  TransitionBuildParams transitionParams = params.transition;
  if (transitionParams.characterHeightPx <= 0) transitionParams.characterHeightPx = characterHeight(project, drawings);

  // Drawing keys: the pixels of the drawing and of what decides its masks, and the mesh parameters.
  const std::size_t parts = project.parts.size();
  const std::size_t slots = partViewSlots(parts);
  PerPartView<std::string> drawingKey(parts);
  // Each input file is read and hashed once: for the drawing keys here and the index at the end.
  FileHashes fileHashes;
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
  };
  std::vector<Job> jobs;
  std::map<std::string, std::size_t> queuedByKey;               // key -> index of its job's transition
  std::vector<std::pair<std::size_t, std::size_t>> duplicates;  // (transition, the transition it copies)
  std::set<std::size_t> neededMeshes;
  for (std::size_t p = 0; p < project.parts.size(); ++p) {
    for (View from : kAllViews) {
      const View to = nextView(from);
      BuiltTransition built;
      built.part = static_cast<int>(p);
      built.from = from;
      built.to = to;
      ContentHash h;
      h.addString(kBuildCodeVersion).add(static_cast<std::int64_t>(kTransitionFormatVersion));
      h.addString(drawingKey(built.part, from)).addString(drawingKey(built.part, to));
      for (const TransitionPin& pin : pinsFor(project.parts[p], from, to)) {
        h.add(pin.source.x).add(pin.source.y).add(pin.target.x).add(pin.target.y);
      }
      hashTransitionParams(h, transitionParams);
      built.key = h.hex();
      if (params.useCache) {
        if (auto cached = loadCached(folder, built.key)) {
          cached->part = built.part;
          cached->from = from;
          cached->to = to;
          cached->report.part = project.parts[p].name;
          cached->report.from = from;
          cached->report.to = to;
          out.transitions.push_back(std::move(*cached));
          ++out.reused;
          continue;
        }
      }
      // A transition with the inputs of one already queued (a frame part between two views that
      // show drawing 0, like its original) is built once and copied.
      // (Frame parts only: a project without frames builds exactly as before.)
      const bool framePart = p >= original.parts.size();
      if (const auto queued = queuedByKey.find(built.key); framePart && queued != queuedByKey.end()) {
        duplicates.emplace_back(out.transitions.size(), queued->second);
        out.transitions.push_back(std::move(built));
        continue;
      }
      queuedByKey.emplace(built.key, out.transitions.size());
      jobs.push_back({out.transitions.size(), built.part, from, to});
      for (View v : {from, to}) {
        if (drawings(built.part, v)) neededMeshes.insert(partViewSlot(built.part, v));
      }
      out.transitions.push_back(std::move(built));
    }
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
    TransitionSide sides[2];
    for (int s = 0; s < 2; ++s) {
      const View view = s == 0 ? job.from : job.to;
      TransitionSide& side = sides[s];
      side.slot = s == 0 ? 1 : 0;  // the source's mask toward the next view, the target's toward the previous
      side.placement = part.view(view).placement;
      side.label = part.name + "/" + std::string(viewName(view));
      if (const auto& drawing = drawings(job.part, view)) {
        side.width = drawing->width;
        side.height = drawing->height;
      }
      if (const auto& mesh = meshes(job.part, view)) side.mesh = &mesh->result.mesh;
    }
    BuiltTransition& built = out.transitions[job.index];
    const bool unmeshable[2] = {drawings(job.part, job.from) && !sides[0].mesh,
                                drawings(job.part, job.to) && !sides[1].mesh};
    if (unmeshable[0] || unmeshable[1]) {
      // A drawing that exists but cannot be meshed: cross-fade (or fade) with the reason.
      TransitionBuild fallback = buildTransition(unmeshable[0] ? TransitionSide{} : sides[0],
                                                 unmeshable[1] ? TransitionSide{} : sides[1], {}, transitionParams);
      built.data = std::move(fallback.data);
      built.report = std::move(fallback.report);
      const std::size_t bad = partViewSlot(job.part, unmeshable[0] ? job.from : job.to);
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
      TransitionBuild result = buildTransition(sides[0], sides[1], pinsFor(part, job.from, job.to), transitionParams);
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
        auto inputs = transitionInputsHash(project, projectFile, b.part, b.from, &fileHashes);
        if (!inputs) continue;  // an unreadable input: reported above, and the runtime refuses it
        index["transitions"].push_back({{"part", project.parts[static_cast<std::size_t>(b.part)].name},
                                        {"from", std::string(viewName(b.from))},
                                        {"to", std::string(viewName(b.to))},
                                        {"kind", std::string(transitionKindName(b.data.kind))},
                                        {"key", b.key},
                                        {"inputs", *inputs}});
      }
      index["files"] = fileStampsJson(fileHashes);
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
  out.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::vector<BuildIssue> buildFallbacks(const ProjectBuild& build) {
  std::vector<BuildIssue> fallbacks;
  for (const BuiltTransition& b : build.transitions) {
    if (b.report.kind != TransitionKind::CrossFade) continue;
    BuildIssue issue;
    issue.file = b.report.part + "/" + std::string(viewName(b.from));
    issue.where = "transition to " + std::string(viewName(b.to));
    issue.what = "no certified morph, a cross-fade: " + (b.report.reason.empty() ? "no reason given" : b.report.reason);
    issue.part = b.part;
    issue.view = b.from;
    fallbacks.push_back(std::move(issue));
  }
  return fallbacks;
}

// [SECTION] Reports -----------------------------------------------------------------------------

namespace {

nlohmann::ordered_json statsJson(const DistortionStats& s) {
  nlohmann::ordered_json j;
  j["count"] = s.count;
  j["flipped"] = s.flipped;
  j["maxK"] = s.maxK;
  j["maxSigma1"] = s.maxSigma1;
  j["minSigma2"] = std::isfinite(s.minSigma2) ? nlohmann::ordered_json(s.minSigma2) : nlohmann::ordered_json();
  return j;
}

DistortionStats statsFromJson(const nlohmann::ordered_json& j) {
  DistortionStats s;
  if (!j.is_object()) return s;
  // Integers by type: value() converts an out-of-range double to int with undefined behaviour.
  s.count = static_cast<int>(json_reader::integerAt(j, "count").value_or(0));
  s.flipped = static_cast<int>(json_reader::integerAt(j, "flipped").value_or(0));
  s.maxK = j.value("maxK", 0.0);
  s.maxSigma1 = j.value("maxSigma1", 0.0);
  if (j.contains("minSigma2") && j["minSigma2"].is_number()) s.minSigma2 = j["minSigma2"].get<double>();
  return s;
}

}  // namespace

nlohmann::ordered_json transitionReportJson(const TransitionReport& r) {
  nlohmann::ordered_json j;
  j["part"] = r.part;
  j["from"] = std::string(viewName(r.from));
  j["to"] = std::string(viewName(r.to));
  j["kind"] = std::string(transitionKindName(r.kind));
  j["certified"] = r.certified;
  if (!r.reason.empty()) j["reason"] = r.reason;
  if (!r.warnings.empty()) {
    j["warnings"] = nlohmann::ordered_json::array();
    for (const Warning& w : r.warnings) j["warnings"].push_back(w.message());
  }
  j["morphVertices"] = r.morphVertices;
  j["morphTriangles"] = r.morphTriangles;
  j["marginVertices"] = r.marginVertices;
  if (!r.pieces.empty() || r.fadingPieces > 0) {
    j["pieces"] = nlohmann::ordered_json::array();
    for (const PieceReport& p : r.pieces) {
      j["pieces"].push_back({{"vertices", p.vertices},
                             {"triangles", p.triangles},
                             {"keyframe", p.keyframe},
                             {"interpolation", p.interpolation},
                             {"certified", p.certified},
                             {"milliseconds", p.milliseconds}});
    }
    j["fadingPieces"] = r.fadingPieces;
  }
  j["fitResidual"] = {{"max", r.residual.max}, {"rms", r.residual.rms}};
  j["keyframeEnvelope"] = statsJson(r.envelope);
  j["meshEnvelope"] = statsJson(r.meshEnvelope);
  j["sampled"] = statsJson(r.sampled);
  j["flippedTriangles"] = r.flippedTriangles;
  j["flippedFrames"] = r.flippedFrames;
  j["envelopeExcess"] = r.envelopeExcess;
  j["seamGapPx"] = r.seamGapPx;
  j["seamGap1024Px"] = r.seamGap1024Px;
  j["milliseconds"] = r.milliseconds;
  return j;
}

TransitionReport transitionReportFromJson(const nlohmann::ordered_json& j) {
  TransitionReport r;
  if (!j.is_object()) return r;
  r.part = j.value("part", "");
  if (auto v = viewFromName(j.value("from", ""))) r.from = *v;
  if (auto v = viewFromName(j.value("to", ""))) r.to = *v;
  const std::string kind = j.value("kind", "");
  for (auto k : {TransitionKind::Morph, TransitionKind::CrossFade, TransitionKind::FadeOut, TransitionKind::FadeIn,
                 TransitionKind::Hidden}) {
    if (transitionKindName(k) == kind) r.kind = k;
  }
  r.certified = j.value("certified", false);
  r.reason = j.value("reason", "");
  if (j.contains("warnings") && j["warnings"].is_array()) {
    for (const auto& w : j["warnings"]) {
      if (w.is_string()) r.warnings.push_back({"", "", w.get<std::string>()});
    }
  }
  r.morphVertices = j.value("morphVertices", 0);
  r.morphTriangles = j.value("morphTriangles", 0);
  r.marginVertices = j.value("marginVertices", 0);
  if (j.contains("pieces") && j["pieces"].is_array()) {
    for (const auto& p : j["pieces"]) {
      if (!p.is_object()) continue;
      r.pieces.push_back({p.value("vertices", 0), p.value("triangles", 0), p.value("keyframe", ""),
                          p.value("interpolation", ""), p.value("certified", false), p.value("milliseconds", 0.0)});
    }
    r.morphPieces = static_cast<int>(r.pieces.size());
    r.fadingPieces = j.value("fadingPieces", 0);
  }
  if (j.contains("fitResidual") && j["fitResidual"].is_object()) {
    r.residual.max = j["fitResidual"].value("max", 0.0);
    r.residual.rms = j["fitResidual"].value("rms", 0.0);
  }
  if (j.contains("keyframeEnvelope")) r.envelope = statsFromJson(j["keyframeEnvelope"]);
  if (j.contains("meshEnvelope")) r.meshEnvelope = statsFromJson(j["meshEnvelope"]);
  if (j.contains("sampled")) r.sampled = statsFromJson(j["sampled"]);
  r.flippedTriangles = j.value("flippedTriangles", 0);
  r.flippedFrames = j.value("flippedFrames", 0);
  r.envelopeExcess = j.value("envelopeExcess", 0.0);
  r.seamGapPx = j.value("seamGapPx", 0.0);
  r.seamGap1024Px = j.value("seamGap1024Px", 0.0);
  r.milliseconds = j.value("milliseconds", 0.0);
  return r;
}

}  // namespace standee::authoring
