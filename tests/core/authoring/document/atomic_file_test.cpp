#include "standee/authoring/document/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_support.h"

namespace standee::authoring {
namespace {

// The id of a process that has exited (and been reaped), so no process has it for now.
pid_t deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST(AtomicWrite, TheNextSaveRemovesLeftoversOfKilledSavesOnly) {
  test::TempDir dir;
  ASSERT_TRUE(writeFileAtomic(dir / "p.json", std::string_view("old")).ok());
  const std::string dead = std::to_string(deadPid());
  // A process that is still running: a child waiting to be killed.
  const pid_t alive = ::fork();
  if (alive == 0) {
    ::pause();
    ::_exit(0);
  }
  const std::string live = std::to_string(alive);
  const std::vector<std::string> stale = {".p.json.tmp-" + dead + "-12345", ".p.json.bak-pending-" + dead};
  const std::vector<std::string> kept = {".p.json.tmp-" + live + "-777",        // a save of a running process
                                         ".p.json.bak-pending-" + live,         // its pending backup
                                         ".q.json.tmp-" + dead + "-1",          // another file's
                                         ".p.json.tmp-notapid",                 // not ours
                                         ".p.json.bak-pending-" + dead + "-x",  // not the pattern
                                         "p.json.bak1"};
  for (const auto& name : stale) test::writeText(dir / name, "stale copy");
  for (const auto& name : kept) test::writeText(dir / name, "keep");
  ASSERT_TRUE(writeFileAtomic(dir / "p.json", std::string_view("new")).ok());
  ::kill(alive, SIGKILL);
  ::waitpid(alive, nullptr, 0);
  for (const auto& name : stale) EXPECT_FALSE(std::filesystem::exists(dir / name)) << name << " should be removed";
  for (const auto& name : kept) EXPECT_EQ(test::readText(dir / name), "keep") << name << " should be kept";
  EXPECT_EQ(test::readText(dir / "p.json"), "new");
}

TEST(AtomicWrite, WritesAndReplaces) {
  test::TempDir dir;
  ASSERT_TRUE(writeFileAtomic(dir / "a.json", std::string_view("one")).ok());
  EXPECT_EQ(test::readText(dir / "a.json"), "one");
  ASSERT_TRUE(writeFileAtomic(dir / "a.json", std::string_view("two")).ok());
  EXPECT_EQ(test::readText(dir / "a.json"), "two");
  // No temporary or backup files are left behind when no backups are asked for.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(AtomicWrite, RotatesBackupsNewestFirst) {
  test::TempDir dir;
  const AtomicWriteOptions options{.keepBackups = 3};
  for (const char* version : {"v1", "v2", "v3", "v4", "v5"}) {
    ASSERT_TRUE(writeFileAtomic(dir / "p.json", std::string_view(version), options).ok());
  }
  EXPECT_EQ(test::readText(dir / "p.json"), "v5");
  EXPECT_EQ(test::readText(dir / "p.json.bak1"), "v4");
  EXPECT_EQ(test::readText(dir / "p.json.bak2"), "v3");
  EXPECT_EQ(test::readText(dir / "p.json.bak3"), "v2");
  EXPECT_FALSE(std::filesystem::exists(dir / "p.json.bak4"));
}

TEST(AtomicWrite, FailureNamesTheFileAndLeavesTheOldContent) {
  test::TempDir dir;
  // The target is a non-empty folder: the final rename must fail, and nothing may change.
  std::filesystem::create_directories(dir / "busy" / "inside");
  auto result = writeFileAtomic(dir / "busy", std::string_view("new"));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().file, (dir / "busy").generic_string());
  EXPECT_NE(result.error().what.find("rename"), std::string::npos) << result.error().message();
  EXPECT_TRUE(std::filesystem::is_directory(dir / "busy" / "inside"));
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1) << "the temporary file must be removed";
}

TEST(AtomicWrite, MissingFolderIsAnError) {
  test::TempDir dir;
  auto result = writeFileAtomic(dir / "no" / "such" / "file.json", std::string_view("x"));
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().what.find("temporary file"), std::string::npos) << result.error().message();
}

}  // namespace
}  // namespace standee::authoring
