// The editor's character build: runs standee::authoring::buildProject on a worker thread (the UI
// stays live and shows progress; the artist can cancel), then loads the built character for the
// preview. A build of an unchanged project only reads its cache, so it runs on every open.
#pragma once

#include <array>
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "standee/authoring/reports/morph_comparison.h"
#include "standee/runtime/character.h"
#include "standee/runtime/project.h"

namespace standee::ui {

/// Something the last finished build found that the artist should look at, with the drawing it
/// concerns in the document's terms.
struct BuildFinding {
  enum class Kind { Error, Warning, CrossFade };
  Kind kind = Kind::Warning;
  std::string message;
  int part = -1;  ///< The document's part, -1: none.
  View view = View::Front;
  int drawing = 0;  ///< The drawing index (k >= 1: a drawing frame).
};

class BuildJob {
 public:
  BuildJob() = default;
  ~BuildJob() { stop(); }
  BuildJob(const BuildJob&) = delete;
  BuildJob& operator=(const BuildJob&) = delete;

  /// Starts building `project` (saved at `projectFile`); a running build is cancelled first.
  void start(const Project& project, const std::filesystem::path& projectFile);
  /// Cancels and waits for the worker.
  void stop();
  void cancel() { cancel_ = true; }
  [[nodiscard]] bool running() const { return running_; }
  /// Progress of the running build, 0..1.
  [[nodiscard]] float progress() const;
  /// Call once per frame on the UI thread: when the worker has finished, takes the character it
  /// built and loaded (or why there is none). Returns true when a new character became available.
  bool poll();
  /// Blocks until the worker has finished, then poll()s.
  void wait();

  /// Copies what the rig reads every frame and needs no rebuild (ζ, ξ, δ, D, λ, draw order,
  /// overrides, the clips) from `project` into the built character, so the preview follows edits
  /// at once.
  /// Returns false when anything else differs (drawings, masks, pins, absence): then the
  /// built character is stale until the next build.
  bool syncRigParameters(const Project& project);

  [[nodiscard]] const CharacterAsset* character() const { return character_.get(); }
  [[nodiscard]] CharacterInstance* instance() { return instance_.get(); }
  /// An instance of the built character whose joint parts morph with `method` (BDH: instance());
  /// made on first use (ARAP factorizes every transition: a fraction of a second).
  CharacterInstance* instance(authoring::MorphMethod method);
  /// Why there is no character (not built yet, the build failed or was cancelled), else empty.
  [[nodiscard]] const std::string& problem() const { return problem_; }
  /// Transitions that fell back to cross-fades in the last build, and its summary line.
  [[nodiscard]] const std::string& summary() const { return summary_; }
  /// Everything the last finished build reported: its errors, every drawing's region problems,
  /// every transition's warnings, and every cross-fade with its reason.
  [[nodiscard]] const std::vector<BuildFinding>& findings() const { return findings_; }
  /// Changes whenever the findings do (a build finished, or they were cleared).
  [[nodiscard]] int findingsVersion() const { return findingsVersion_; }
  /// Forgets the findings (another document was opened).
  void clearFindings() {
    findings_.clear();
    ++findingsVersion_;
  }

 private:
  std::thread worker_;
  std::atomic<bool> running_{false}, cancel_{false}, finished_{false};
  std::atomic<int> done_{0}, total_{1};
  std::mutex mutex_;  // guards the worker's results below until poll() takes them
  std::string workerProblem_, workerSummary_;
  std::vector<BuildFinding> workerFindings_, findings_;
  int findingsVersion_ = 0;
  std::unique_ptr<CharacterAsset> workerCharacter_;
  std::unique_ptr<CharacterInstance> workerInstance_;
  std::unique_ptr<CharacterAsset> character_;
  std::unique_ptr<CharacterInstance> instance_;
  std::array<std::unique_ptr<CharacterInstance>, 3> comparisons_;  // by authoring::MorphMethod
  std::string problem_ = "not built yet";
  std::string summary_;
};

}  // namespace standee::ui
