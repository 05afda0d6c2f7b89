// The desktop's file dialogs (ui/src/native_dialog.h) with a stand-in zenity on PATH: which
// program is chosen and when the built-in browser is (under Xvfb, or when asked), the arguments,
// the path read back, a cancel.
#include "native_dialog.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "test_support.h"

namespace standee::ui {
namespace {

// A zenity that records its arguments and answers `answer` (exit `code`).
std::filesystem::path fakeZenity(const test::TempDir& dir, const std::string& answer, int code) {
  const auto bin = dir / "bin";
  std::filesystem::create_directories(bin);
  test::writeText(bin / "zenity", "#!/bin/sh\nfor a in \"$@\"; do echo \"$a\"; done > '" + (dir / "args").string() +
                                      "'\necho '" + answer + "'\nexit " + std::to_string(code) + "\n");
  std::filesystem::permissions(bin / "zenity", std::filesystem::perms::owner_all);
  return bin;
}

std::filesystem::path waitFor(NativeDialog& dialog) {
  for (int i = 0; i < 500; ++i) {
    if (auto chosen = dialog.poll()) return *chosen;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "the dialog never closed";
  return {};
}

struct Environment {  // restores what a test changed
  std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ~Environment() {
    setenv("PATH", path.c_str(), 1);
    unsetenv("XDG_CURRENT_DESKTOP");
    unsetenv("STANDEE_FILE_DIALOG");
  }
};

TEST(NativeDialog, ChosenOnADesktopAndNotUnderXvfbOrWhenTheBuiltInIsAsked) {
  Environment restore;
  test::TempDir dir;
  const auto bin = fakeZenity(dir, "", 0);
  setenv("PATH", (bin.string() + ":" + restore.path).c_str(), 1);
  unsetenv("XDG_CURRENT_DESKTOP");
  unsetenv("WAYLAND_DISPLAY");
  EXPECT_TRUE(nativeDialogProgram().empty()) << "a bare X server (Xvfb) gets the built-in browser";
  setenv("XDG_CURRENT_DESKTOP", "GNOME", 1);
  EXPECT_EQ(nativeDialogProgram(), bin / "zenity");
  setenv("STANDEE_FILE_DIALOG", "builtin", 1);
  EXPECT_TRUE(nativeDialogProgram().empty());
}

TEST(NativeDialog, AsksWithTheFilterAndReadsThePathBack) {
  test::TempDir dir;
  const auto bin = fakeZenity(dir, (dir / "chosen.json").string(), 0);
  NativeDialogRequest request;
  request.save = true;
  request.title = "Save the project as";
  request.filterName = "Standee project";
  request.extensions = {".json"};
  request.start = dir.path();
  NativeDialog dialog;
  ASSERT_TRUE(dialog.start(bin / "zenity", request));
  EXPECT_TRUE(dialog.running());
  EXPECT_EQ(waitFor(dialog), dir / "chosen.json");
  EXPECT_FALSE(dialog.running());
  const std::string args = test::readText(dir / "args");
  for (const char* expected : {"--file-selection\n", "--save\n", "--confirm-overwrite\n",
                               "--title=Save the project as\n", "--file-filter=Standee project | *.json\n"})
    EXPECT_NE(args.find(expected), std::string::npos) << expected << " in\n" << args;
  EXPECT_NE(args.find("--filename=" + dir.path().string() + "/\n"), std::string::npos) << args;
  // kdialog spells it its own way.
  const auto kde = nativeDialogArguments("/usr/bin/kdialog", request);
  ASSERT_GE(kde.size(), 3u);
  EXPECT_EQ(kde[0], "--getsavefilename");
  EXPECT_EQ(kde[2], "*.json|Standee project");
}

TEST(NativeDialog, ACancelGivesAnEmptyPath) {
  test::TempDir dir;
  const auto bin = fakeZenity(dir, "", 1);
  NativeDialog dialog;
  ASSERT_TRUE(dialog.start(bin / "zenity", {}));
  EXPECT_TRUE(waitFor(dialog).empty());
  EXPECT_FALSE(dialog.start(dir / "no-such-program", {})) << "a program that cannot start says so";
}

}  // namespace
}  // namespace standee::ui
