#include "build_job.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <tuple>

#include "standee/authoring/build/project_build.h"
#include "standee/runtime/character.h"

namespace standee::ui {
namespace {

/// The build's errors and issues and its cross-fades, located in the document's parts (the build
/// sees a drawing frame as a part of its own, "<part>#<k>", which shows the part's drawing 0 in
/// views with fewer drawings: what it reports there again is listed once).
std::vector<BuildFinding> findingsOf(const authoring::ProjectBuild& build, const Project& project) {
  const DrawingLayout layout = expandDrawingFrames(project).layout;
  std::vector<std::pair<int, int>> documentPart;  // expanded part -> (part, frame index k)
  for (std::size_t p = 0; p < project.parts.size(); ++p) documentPart.emplace_back(static_cast<int>(p), 0);
  for (std::size_t p = 0; p < layout.firstFramePart.size(); ++p) {
    if (layout.firstFramePart[p] < 0) continue;
    for (int k = 1; k < layout.drawingCount[p]; ++k) {
      const auto expanded = static_cast<std::size_t>(layout.firstFramePart[p] + k - 1);
      if (documentPart.size() <= expanded) documentPart.resize(expanded + 1, {-1, 0});
      documentPart[expanded] = {static_cast<int>(p), k};
    }
  }
  std::vector<BuildFinding> findings;
  for (const Error& e : build.errors) findings.push_back({BuildFinding::Kind::Error, e.message()});
  std::set<std::tuple<int, int, int, std::string, std::string>> listed;  // part, view, drawing, where, what
  const auto add = [&](BuildFinding::Kind kind, const authoring::BuildIssue& issue) {
    BuildFinding finding{kind, issue.message()};
    if (issue.part >= 0 && static_cast<std::size_t>(issue.part) < documentPart.size()) {
      const auto [part, k] = documentPart[static_cast<std::size_t>(issue.part)];
      if (part >= 0) {
        finding.part = part;
        finding.view = issue.view;
        finding.drawing =
            std::min(k, project.parts[static_cast<std::size_t>(part)].view(issue.view).drawingCount() - 1);
        if (!listed.emplace(part, viewIndex(issue.view), finding.drawing, issue.where, issue.what).second) return;
      }
    }
    findings.push_back(std::move(finding));
  };
  for (const auto& fallback : authoring::buildFallbacks(build)) add(BuildFinding::Kind::CrossFade, fallback);
  for (const auto& issue : build.issues) add(BuildFinding::Kind::Warning, issue);
  return findings;
}

}  // namespace

void BuildJob::start(const Project& project, const std::filesystem::path& projectFile) {
  stop();
  cancel_ = false;
  finished_ = false;
  done_ = 0;
  total_ = 1;
  running_ = true;
  problem_ = "building";
  worker_ = std::thread([this, project, projectFile] {
    const auto build = authoring::buildProject(project, projectFile, {}, [this](int done, int total) {
      done_ = done;
      total_ = std::max(1, total);
      return !cancel_;
    });
    int morphs = 0, fallbacks = 0;
    for (const auto& t : build.transitions) {
      morphs += t.report.kind == TransitionKind::Morph;
      fallbacks += t.report.kind == TransitionKind::CrossFade;
    }
    char line[256];
    std::snprintf(line, sizeof line, "%zu transitions: %d morphs, %d cross-fades; %d rebuilt, %d reused, %.1f s",
                  build.transitions.size(), morphs, fallbacks, build.rebuilt, build.reused, build.milliseconds / 1000);
    std::string problem = build.cancelled         ? "the build was cancelled"
                          : !build.errors.empty() ? build.errors.front().message()
                                                  : "";
    // Loading and precomputing the rig (decoding the drawings, factorizing every transition)
    // also happens here, off the UI thread.
    std::unique_ptr<CharacterAsset> character;
    std::unique_ptr<CharacterInstance> instance;
    if (problem.empty()) {
      auto loaded = loadBuiltCharacter(projectFile);
      if (loaded) {
        character = std::make_unique<CharacterAsset>(std::move(*loaded));
        instance = std::make_unique<CharacterInstance>(*character);
      } else {
        problem = loaded.error().message();
      }
    }
    {
      std::lock_guard lock(mutex_);
      workerSummary_ = line;
      workerProblem_ = std::move(problem);
      workerFindings_ = findingsOf(build, project);
      workerCharacter_ = std::move(character);
      workerInstance_ = std::move(instance);
    }
    finished_ = true;
  });
}

void BuildJob::stop() {
  cancel_ = true;
  if (worker_.joinable()) worker_.join();
  running_ = false;
}

float BuildJob::progress() const { return static_cast<float>(done_) / static_cast<float>(std::max(1, total_.load())); }

bool BuildJob::poll() {
  if (!running_ || !finished_) return false;
  worker_.join();
  running_ = false;
  std::lock_guard lock(mutex_);
  summary_ = workerSummary_;
  problem_ = workerProblem_;
  findings_ = std::move(workerFindings_);
  ++findingsVersion_;
  if (!problem_.empty()) return false;
  for (auto& c : comparisons_) c.reset();  // instances go before the asset they point to
  instance_ = std::move(workerInstance_);
  character_ = std::move(workerCharacter_);
  return true;
}

CharacterInstance* BuildJob::instance(authoring::MorphMethod method) {
  if ((method != authoring::MorphMethod::Arap && method != authoring::MorphMethod::Linear) || !character_) {
    return instance_.get();
  }
  auto& slot = comparisons_[static_cast<std::size_t>(method)];
  if (!slot) slot = std::make_unique<CharacterInstance>(*character_, authoring::morphFactoryFor(method));
  return slot.get();
}

bool BuildJob::syncRigParameters(const Project& project) { return character_ && character_->setRigParameters(project); }

void BuildJob::wait() {
  if (worker_.joinable()) {
    while (!finished_) std::this_thread::yield();
  }
  poll();
}

}  // namespace standee::ui
