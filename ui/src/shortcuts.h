// The editor's keyboard shortcuts, each written once: its keys and its line in the help window.
// Menus show a shortcut's label, the editor and the panels ask whether it was pressed, and the
// help window lists the table, all by id.
#pragma once

#include <span>
#include <string>

namespace standee::ui {

enum class ShortcutId {
  kNew,
  kOpen,
  kImport,
  kReimport,
  kSave,
  kSaveAs,
  kExport,
  kUndo,
  kRedo,
  kRebuild,
  kPlayOrbit,
  kPlayClip,
  kPreviousView,
  kNextView,
  kPreviousPart,
  kNextPart,
  kBrush,
  kEraser,
  kFill,
  kPin,
  kSmallerBrush,
  kLargerBrush,
  kPreviousDrawing,
  kNextDrawing,
  kFrameOnionSkin,
  kFitCanvas,
  kCancelPin,
  kDeleteKey,
  kHelp,
  kQuit,
};

/// A key (GLFW_KEY_*) with exactly these modifiers.
struct KeyChord {
  int key = 0;
  bool ctrl = false;
  bool shift = false;
};

struct Shortcut {
  ShortcutId id;
  KeyChord chords[2];  ///< The first is the one menus show; a second (if key != 0) works too.
  const char* help;    ///< What it does, for the help window.
};

/// Every shortcut, in the help window's order.
std::span<const Shortcut> shortcuts();
const Shortcut& shortcut(ShortcutId id);
/// "Ctrl+Shift+S"; with `all`, every chord ("Ctrl+Shift+Z, Ctrl+Y").
std::string shortcutLabel(ShortcutId id, bool all = false);
/// Whether one of its chords was pressed this frame (keys::pressed).
bool shortcutPressed(ShortcutId id);

}  // namespace standee::ui
