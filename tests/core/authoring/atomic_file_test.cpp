#include "standee/authoring/atomic_file.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace standee::authoring {
namespace {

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
