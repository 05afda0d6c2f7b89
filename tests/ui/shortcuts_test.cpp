// The editor's shortcut table (ui/src/shortcuts.h): the menus, the key handling and the help
// window read it, so what it holds is what the user gets.
#include "shortcuts.h"

#include <gtest/gtest.h>

#include <set>
#include <tuple>

namespace standee::ui {
namespace {

TEST(Shortcuts, EveryShortcutIsListedOnceWithItsKeysAndHelp) {
  std::set<ShortcutId> seen;
  std::set<std::tuple<int, bool, bool>> chords;
  for (const Shortcut& s : shortcuts()) {
    EXPECT_TRUE(seen.insert(s.id).second) << "listed twice: " << shortcutLabel(s.id);
    ASSERT_NE(s.help, nullptr);
    EXPECT_NE(std::string(s.help), "");
    for (const KeyChord& chord : s.chords) {
      if (chord.key == 0) continue;
      EXPECT_TRUE(chords.insert({chord.key, chord.ctrl, chord.shift}).second)
          << shortcutLabel(s.id, true) << " is bound to another shortcut too";
    }
    EXPECT_EQ(shortcutLabel(s.id, true).find('?'), std::string::npos) << s.help;
  }
  // Every id (kNew ... kQuit) is in the table: the help window shows them all (it missed P once).
  for (int id = static_cast<int>(ShortcutId::kNew); id <= static_cast<int>(ShortcutId::kQuit); ++id) {
    EXPECT_TRUE(seen.count(static_cast<ShortcutId>(id))) << "shortcut " << id << " is not in the table";
  }
}

TEST(Shortcuts, LabelsAreWhatTheMenusAndTheHelpShow) {
  EXPECT_EQ(shortcutLabel(ShortcutId::kSaveAs), "Ctrl+Shift+S");
  EXPECT_EQ(shortcutLabel(ShortcutId::kRedo), "Ctrl+Shift+Z");
  EXPECT_EQ(shortcutLabel(ShortcutId::kRedo, true), "Ctrl+Shift+Z, Ctrl+Y");
  EXPECT_EQ(shortcutLabel(ShortcutId::kPin), "P");
  EXPECT_EQ(shortcutLabel(ShortcutId::kRebuild), "F5");
  EXPECT_EQ(shortcutLabel(ShortcutId::kSmallerBrush), "[");
}

}  // namespace
}  // namespace standee::ui
