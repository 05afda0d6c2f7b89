// Issue 10, item 1: saving cannot lose work. The real save routine (writeFileAtomic, as used by
// saveProject) is SIGKILLed at random moments of a large save, and made to fail with injected I/O
// errors (strace fault injection). docs/reliability.md describes both and keeps the last figures.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "large_project.h"
#include "standee/authoring/document/atomic_file.h"
#include "standee/authoring/document/project_files.h"
#include "test_support.h"

namespace standee::authoring {
namespace {

const char* const kTorture = STANDEE_SAVE_TORTURE;
constexpr int kTrials = 300;
const std::string kTarget = "project.json";

// The two versions of the large project, built once for the whole suite.
struct Versions {
  test::TempDir dir;  // a.json and b.json, outside the folders the saves run in
  std::array<std::string, 2> text;
  std::filesystem::path a() const { return dir / "a.json"; }
  std::filesystem::path b() const { return dir / "b.json"; }
};

const Versions& versions() {
  static const Versions* built = [] {
    auto* v = new Versions;
    auto sample = loadProject(test::mannequinProject());
    EXPECT_TRUE(sample.ok());
    for (int variant = 0; variant < 2; ++variant) {
      v->text[static_cast<std::size_t>(variant)] = projectToJson(test::largeProject(sample->project, variant));
    }
    test::writeText(v->a(), v->text[0]);
    test::writeText(v->b(), v->text[1]);
    return v;
  }();
  return *built;
}

// Names in a folder, sorted.
std::vector<std::string> listing(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// 0 for version A, 1 for version B, -1 for anything else (torn, mixed, missing).
int whichVersion(const std::string& content) {
  if (content == versions().text[0]) return 0;
  if (content == versions().text[1]) return 1;
  return -1;
}

TEST(SaveReliability, TheVersionsAreLargeDistinctAndLoad) {
  const Versions& v = versions();
  EXPECT_GT(v.text[0].size(), 2000000u) << "the torture project should be a few MB";
  EXPECT_NE(v.text[0], v.text[1]);
  EXPECT_TRUE(loadProject(v.a()).ok());
  EXPECT_TRUE(loadProject(v.b()).ok());
  // save_torture's loop writes these bytes with writeFileAtomic + kProjectBackups; saveProject must
  // write exactly the same, so the trials exercise what the editor does.
  test::TempDir dir;
  auto loaded = loadProject(v.b());
  ASSERT_TRUE(loaded.ok());
  ASSERT_TRUE(saveProject(dir / kTarget, loaded->project).ok());
  EXPECT_EQ(test::readWholeFile(dir / kTarget), v.text[1]);
}

// Starts `save_torture loop` on `target`; returns its pid, the read end of its marker pipe in `fd`.
pid_t startLoop(const std::filesystem::path& target, int& fd) {
  int pipeFds[2];
  if (::pipe2(pipeFds, O_CLOEXEC) != 0) return -1;
  const std::string t = target.string(), a = versions().a().string(), b = versions().b().string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipeFds[1], STDOUT_FILENO);
    ::execl(kTorture, kTorture, "loop", t.c_str(), a.c_str(), b.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipeFds[1]);
  fd = pipeFds[0];
  return pid;
}

TEST(SaveReliability, SigkillDuringSavesNeverLosesTheFile) {
  const Versions& v = versions();
  // How long one save takes here (fsync included): the kill moments are spread over that.
  double medianMs = 0;
  {
    test::TempDir scratch;
    const auto measured = test::run(std::string(kTorture) + " measure " + test::quoted(scratch / kTarget) + " " +
                                    test::quoted(v.a()) + " " + test::quoted(v.b()) + " 12");
    ASSERT_EQ(measured.exitCode, 0) << measured.output;
    std::istringstream in(measured.output);
    std::string word;
    while (in >> word) {
      if (word == "median_ms") in >> medianMs;
    }
    ASSERT_GT(medianMs, 0) << measured.output;
  }
  // Kill at a uniform moment in [0, 1.25 x the median save] after the save starts: most kills land
  // inside the save (create, write, fsync, link, rename, folder fsync, rotation), some just after.
  const double windowUs = 1250.0 * medianMs;

  test::TempDir dir;
  const std::filesystem::path target = dir / kTarget;
  ASSERT_TRUE(writeFileAtomic(target, v.text[0], AtomicWriteOptions{.keepBackups = kProjectBackups}).ok());

  std::mt19937 random(20261213);
  std::uniform_real_distribution<double> delayUs(0.0, windowUs);
  // After each kill the target and its backups are hard-linked into `snapshots` (the very files the
  // kill left, frozen), and checked by a worker while the next trial runs: compared byte for byte
  // with the two versions and the target loaded with loadProject.
  test::TempDir snapshots;
  struct Checked {
    double delay = 0;
    int after = -1;  // 0 = A, 1 = B, -1 = torn
    int backups = 0;
    std::vector<std::string> problems;
    double loadSeconds = 0;
  };
  auto check = [&](int trial, double delay, std::vector<std::filesystem::path> files) {
    Checked result;
    result.delay = delay;
    result.after = whichVersion(test::readWholeFile(files[0]));
    if (result.after < 0) {
      result.problems.push_back("trial " + std::to_string(trial) + ": the file is neither version");
    }
    const auto loadStart = std::chrono::steady_clock::now();
    auto loaded = loadProject(files[0]);
    result.loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loadStart).count();
    if (!loaded.ok()) result.problems.push_back("trial " + std::to_string(trial) + ": " + loaded.error().message());
    for (std::size_t i = 1; i < files.size(); ++i) {
      ++result.backups;
      if (whichVersion(test::readWholeFile(files[i])) < 0) {
        result.problems.push_back("trial " + std::to_string(trial) + ": backup " + files[i].filename().string() +
                                  " is incomplete");
      }
    }
    for (const auto& file : files) std::filesystem::remove(file);
    return result;
  };
  std::vector<Checked> results;
  std::deque<std::future<Checked>> inFlight;  // at most two checks run beside the trials
  double startupSeconds = 0;
  int tempLeft = 0, pendingLeft = 0, unexpected = 0, insideSave = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int trial = 0; trial < kTrials; ++trial) {
    int fd = -1;
    const auto spawned = std::chrono::steady_clock::now();
    const pid_t pid = startLoop(target, fd);
    ASSERT_GT(pid, 0);
    char marker = 0;
    ASSERT_EQ(::read(fd, &marker, 1), 1) << "save_torture did not start";
    startupSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - spawned).count();
    const double delay = delayUs(random);
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(delay)));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    // Whatever else it wrote: an 'e' means the first save had finished when the kill came.
    char rest[64];
    bool firstSaveDone = false;
    for (ssize_t n = 0; (n = ::read(fd, rest, sizeof rest)) > 0;) firstSaveDone |= std::memchr(rest, 'e', n) != nullptr;
    insideSave += firstSaveDone ? 0 : 1;
    ::close(fd);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "save_torture ended by itself (status " << status << ") in trial " << trial;

    std::vector<std::filesystem::path> files;
    for (int i = 0; i <= kProjectBackups; ++i) {
      const std::string name = i == 0 ? kTarget : kTarget + ".bak" + std::to_string(i);
      const std::filesystem::path snapshot = snapshots / (std::to_string(trial) + "-" + name);
      if (::link((dir / name).c_str(), snapshot.c_str()) == 0) {
        files.push_back(snapshot);
      } else if (i == 0) {
        files.push_back(snapshot);  // missing target: the check reports it
      }
    }
    // A kill leaves the temporary file (killed before the rename) or the pending backup link
    // (between link and rotation) behind; count and clear them. Anything else is a failure.
    for (const std::string& name : listing(dir.path())) {
      if (name == kTarget || name.starts_with(kTarget + ".bak")) continue;
      if (name.starts_with("." + kTarget + ".tmp-")) {
        ++tempLeft;
      } else if (name.starts_with("." + kTarget + ".bak-pending-")) {
        ++pendingLeft;
      } else {
        ++unexpected;
        ADD_FAILURE() << "unexpected file " << name;
      }
      std::filesystem::remove(dir / name);
    }
    while (inFlight.size() >= 2) {
      results.push_back(inFlight.front().get());
      inFlight.pop_front();
    }
    inFlight.push_back(std::async(std::launch::async, check, trial, delay, std::move(files)));
  }
  for (auto& pending : inFlight) results.push_back(pending.get());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  constexpr int kBins = 10;
  std::array<std::array<int, 2>, kBins> byBin{};  // per tenth of the window: [old kept, new visible]
  int oldKept = 0, newVisible = 0, backupsChecked = 0, failures = unexpected, failedTrials = 0;
  double loadSeconds = 0;
  int before = 0;  // the target held version A before the first trial
  for (const Checked& result : results) {
    for (const std::string& problem : result.problems) ADD_FAILURE() << problem;
    failures += static_cast<int>(result.problems.size());
    failedTrials += result.problems.empty() ? 0 : 1;
    backupsChecked += result.backups;
    loadSeconds += result.loadSeconds;
    if (result.after < 0) continue;
    const bool kept = result.after == before;
    ++(kept ? oldKept : newVisible);
    const int bin = std::min(kBins - 1, static_cast<int>(result.delay / windowUs * kBins));
    ++byBin[static_cast<std::size_t>(bin)][kept ? 0 : 1];
    before = result.after;
  }

  std::ostringstream bins;
  for (int bin = 0; bin < kBins; ++bin) {
    bins << " " << byBin[static_cast<std::size_t>(bin)][0] << "/" << byBin[static_cast<std::size_t>(bin)][1];
  }
  std::printf(
      "[kill trials] %d trials, %zu-byte project, median save %.1f ms, kill window %.1f ms, %.1f s\n"
      "[kill trials] starting save_torture %.1f s; loadProject checks %.1f s, summed over 2 checker threads\n"
      "[kill trials] kills inside the first save %d, after it %d\n"
      "[kill trials] old version kept %d, new version visible %d, failed trials %d (problems %d)\n"
      "[kill trials] temp files left by a kill %d, pending backup links left %d, backups checked %d\n"
      "[kill trials] old/new per tenth of the window:%s\n",
      kTrials, v.text[0].size(), medianMs, windowUs / 1000.0, seconds, startupSeconds, loadSeconds, insideSave,
      kTrials - insideSave, oldKept, newVisible, failedTrials, failures, tempLeft, pendingLeft, backupsChecked,
      bins.str().c_str());
  RecordProperty("trials", kTrials);
  RecordProperty("inside_save", insideSave);
  RecordProperty("old_kept", oldKept);
  RecordProperty("new_visible", newVisible);
  RecordProperty("failures", failures);
  EXPECT_EQ(failures, 0);
  // The kills must really land on both sides of the rename, or the test proves nothing.
  EXPECT_GT(oldKept, kTrials / 10);
  EXPECT_GT(newVisible, kTrials / 10);
  EXPECT_GT(tempLeft, 0) << "no kill landed while the temporary file existed";
  EXPECT_GT(insideSave, kTrials / 2) << "most kills must land inside a save";
}

// ---- Injected I/O failures (strace fault injection) --------------------------------------------

// LeakSanitizer stops threads with ptrace at exit, which fails under strace: off for traced runs
// (the ASan build's other checks stay on).
const std::string kStrace = "ASAN_OPTIONS=\"${ASAN_OPTIONS:-}:detect_leaks=0\" strace";

bool straceWorks() {
  return test::run(kStrace + " -qq -o /dev/null -e inject=write:error=ENOSPC:when=1000 true").exitCode == 0;
}

struct Injection {
  const char* name;
  std::string inject;  // strace -e inject=...
  const char* step;    // what the error message must name
  bool saveSucceeds;   // only a failed backup link is not an error
  bool newVersionInPlace;
};

TEST(SaveReliability, InjectedIoFailuresKeepTheOldFileAndReportTheStep) {
  if (!straceWorks()) GTEST_SKIP() << "strace fault injection is not available here (scripts/deps.sh installs it)";
  const Versions& v = versions();
  const char* const traced = "write,fsync,close,rename,renameat,renameat2,link,linkat,unlink,unlinkat,openat";

  // Which call of a kind is the save's first on its temporary file: found by a clean traced run
  // (-y names each descriptor's file), then failed by number. Counting instead of failing the
  // first call of a kind matters under AddressSanitizer, whose runtime makes writes of its own
  // (it probes memory through a pipe) before main.
  const auto firstCallOnTheTemporaryFile = [&](const char* call) {
    test::TempDir dir;
    test::TempDir traceDir;
    EXPECT_TRUE(writeFileAtomic(dir / kTarget, v.text[0]).ok());
    const auto run = test::run(kStrace + " -qq -y -o " + test::quoted(traceDir / "trace") + " -e trace=" + call + " " +
                               kTorture + " once " + test::quoted(dir / kTarget) + " " + test::quoted(v.b()));
    EXPECT_EQ(run.exitCode, 0) << run.output;
    std::istringstream trace(test::readWholeFile(traceDir / "trace"));
    std::string line;
    for (int n = 1; std::getline(trace, line);) {
      if (!line.starts_with(std::string(call) + "(")) continue;  // strace's own notes
      if (line.find(".tmp-") != std::string::npos) return n;
      ++n;
    }
    ADD_FAILURE() << "no " << call << " on the temporary file";
    return 0;
  };
  std::map<std::string, int> first;
  for (const char* call : {"openat", "write", "fsync", "close"}) first[call] = firstCallOnTheTemporaryFile(call);
  const auto on = [&](const char* call, const char* error) {
    return std::string(call) + ":error=" + error + ":when=" + std::to_string(first[call]);
  };

  const std::vector<Injection> cases = {
      {"create temp ENOSPC", on("openat", "ENOSPC"), "creating a temporary file", false, false},
      {"create temp EACCES", on("openat", "EACCES"), "creating a temporary file", false, false},
      {"write ENOSPC", on("write", "ENOSPC"), "writing failed: No space left", false, false},
      {"write EIO", on("write", "EIO"), "writing failed: Input/output error", false, false},
      {"write EDQUOT", on("write", "EDQUOT"), "writing failed", false, false},
      {"fsync EIO", on("fsync", "EIO"), "fsync", false, false},
      {"fsync ENOSPC", on("fsync", "ENOSPC"), "fsync", false, false},
      {"close EIO", on("close", "EIO"), "closing", false, false},
      {"rename EIO", "rename,renameat,renameat2:error=EIO:when=1", "rename", false, false},
      {"rename ENOSPC", "rename,renameat,renameat2:error=ENOSPC:when=1", "rename", false, false},
      {"rename EROFS", "rename,renameat,renameat2:error=EROFS:when=1", "rename", false, false},
      // After the rename nothing can be undone: the new version is in place, the error says so.
      {"folder fsync EIO", "fsync:error=EIO:when=" + std::to_string(first["fsync"] + 1), "syncing its folder", false,
       true},
      // Backups are best effort: a failed link costs the rotation, never the save.
      {"backup link EIO", "link,linkat:error=EIO:when=1", "", true, true},
  };

  int injected = 0;
  for (const Injection& c : cases) {
    SCOPED_TRACE(c.name);
    test::TempDir dir;
    test::TempDir traceDir;
    const std::filesystem::path target = dir / kTarget;
    // The folder before the save: project.json = A, .bak1 = B, .bak2 = A.
    const AtomicWriteOptions backups{.keepBackups = kProjectBackups};
    for (int version : {0, 1, 0}) {
      ASSERT_TRUE(writeFileAtomic(target, v.text[static_cast<std::size_t>(version)], backups).ok());
    }
    const std::vector<std::string> namesBefore = listing(dir.path());
    std::map<std::string, std::string> before;
    for (const std::string& name : namesBefore) before[name] = test::readWholeFile(dir / name);

    const auto run = test::run(kStrace + " -f -qq -o " + test::quoted(traceDir / "trace") + " -e trace=" + traced +
                               " -e inject=" + c.inject + " " + kTorture + " once " + test::quoted(target) + " " +
                               test::quoted(v.b()));
    const std::string trace = test::readWholeFile(traceDir / "trace");
    ASSERT_NE(trace.find("(INJECTED)"), std::string::npos) << "the fault was not injected:\n" << run.output;
    ++injected;

    if (c.saveSucceeds) {
      EXPECT_EQ(run.exitCode, 0) << run.output;
    } else {
      EXPECT_EQ(run.exitCode, 1) << run.output;
      EXPECT_NE(run.output.find(target.generic_string()), std::string::npos)
          << "the error must name the file: " << run.output;
      EXPECT_NE(run.output.find(c.step), std::string::npos) << "the error must name the step: " << run.output;
    }
    const int now = whichVersion(test::readWholeFile(target));
    EXPECT_EQ(now, c.newVersionInPlace ? 1 : 0);
    EXPECT_TRUE(loadProject(target).ok());
    if (!c.newVersionInPlace) {
      // The old file and its backups are untouched, and no temporary file is left.
      EXPECT_EQ(listing(dir.path()), namesBefore);
      for (const auto& [name, content] : before) EXPECT_EQ(test::readWholeFile(dir / name), content) << name;
    } else {
      for (const std::string& name : listing(dir.path())) {
        EXPECT_TRUE(name == kTarget || name.starts_with(kTarget + ".bak")) << "left behind: " << name;
      }
    }
    std::printf("[injected] %-18s exit %d  %s", c.name, run.exitCode,
                run.output.empty() ? "(saved)\n" : run.output.c_str());
  }
  std::printf("[injected] %d failures injected, %zu cases\n", injected, cases.size());
  RecordProperty("injected", injected);
}

}  // namespace
}  // namespace standee::authoring
