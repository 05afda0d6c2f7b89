#include "shortcuts.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>

#include "key_presses.h"

namespace standee::ui {
namespace {

constexpr KeyChord ctrl(int key) { return {key, true, false}; }
constexpr KeyChord ctrlShift(int key) { return {key, true, true}; }
constexpr KeyChord plain(int key) { return {key, false, false}; }

using enum ShortcutId;
constexpr std::array kShortcuts = {
    Shortcut{kNew, {ctrl(GLFW_KEY_N)}, "new project"},
    Shortcut{kOpen, {ctrl(GLFW_KEY_O)}, "open a project"},
    Shortcut{kImport, {ctrl(GLFW_KEY_I)}, "import art: layer folder, sprite sheets, atlas, .ora, .psd (or drop it)"},
    Shortcut{kReimport, {ctrlShift(GLFW_KEY_I)}, "re-import changed art, keeping masks, pins and settings"},
    Shortcut{kSave, {ctrl(GLFW_KEY_S)}, "save"},
    Shortcut{kSaveAs, {ctrlShift(GLFW_KEY_S)}, "save as"},
    Shortcut{kExport, {ctrl(GLFW_KEY_E)}, "export the character package"},
    Shortcut{kUndo, {ctrl(GLFW_KEY_Z)}, "undo"},
    Shortcut{kRedo, {ctrlShift(GLFW_KEY_Z), ctrl(GLFW_KEY_Y)}, "redo"},
    Shortcut{kRebuild, {plain(GLFW_KEY_F5)}, "rebuild the transitions"},
    Shortcut{kPlayOrbit, {plain(GLFW_KEY_SPACE)}, "play / pause the orbit"},
    Shortcut{kPlayClip, {plain(GLFW_KEY_K)}, "play / pause the clip chosen in the timeline"},
    Shortcut{kPreviousView, {plain(GLFW_KEY_LEFT)}, "previous view"},
    Shortcut{kNextView, {plain(GLFW_KEY_RIGHT)}, "next view"},
    Shortcut{kPreviousPart, {plain(GLFW_KEY_UP)}, "previous part"},
    Shortcut{kNextPart, {plain(GLFW_KEY_DOWN)}, "next part"},
    Shortcut{kBrush, {plain(GLFW_KEY_B)}, "brush (canvas)"},
    Shortcut{kEraser, {plain(GLFW_KEY_E)}, "eraser (canvas)"},
    Shortcut{kFill, {plain(GLFW_KEY_F)}, "fill (canvas)"},
    Shortcut{kPin, {plain(GLFW_KEY_P)}, "pins between the two views (canvas)"},
    Shortcut{kSmallerBrush, {plain(GLFW_KEY_LEFT_BRACKET)}, "smaller brush"},
    Shortcut{kLargerBrush, {plain(GLFW_KEY_RIGHT_BRACKET)}, "larger brush"},
    Shortcut{kPreviousDrawing, {plain(GLFW_KEY_COMMA)}, "previous drawing of a frame-by-frame view"},
    Shortcut{kNextDrawing, {plain(GLFW_KEY_PERIOD)}, "next drawing of a frame-by-frame view"},
    Shortcut{kFrameOnionSkin, {plain(GLFW_KEY_O)}, "frame onion skin on / off"},
    Shortcut{kFitCanvas, {plain(GLFW_KEY_HOME)}, "fit the canvas (over it)"},
    Shortcut{kCancelPin, {plain(GLFW_KEY_ESCAPE)}, "drop a pin's first point"},
    Shortcut{kDeleteKey, {plain(GLFW_KEY_DELETE), plain(GLFW_KEY_BACKSPACE)}, "delete the selected clip key"},
    Shortcut{kHelp, {plain(GLFW_KEY_F1)}, "this window"},
    Shortcut{kQuit, {ctrl(GLFW_KEY_Q)}, "quit"},
};

std::string keyName(int key) {
  if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z) return std::string(1, static_cast<char>('A' + (key - GLFW_KEY_A)));
  if (key >= GLFW_KEY_F1 && key <= GLFW_KEY_F12) return "F" + std::to_string(key - GLFW_KEY_F1 + 1);
  switch (key) {
    case GLFW_KEY_SPACE:
      return "Space";
    case GLFW_KEY_LEFT:
      return "Left";
    case GLFW_KEY_RIGHT:
      return "Right";
    case GLFW_KEY_UP:
      return "Up";
    case GLFW_KEY_DOWN:
      return "Down";
    case GLFW_KEY_LEFT_BRACKET:
      return "[";
    case GLFW_KEY_RIGHT_BRACKET:
      return "]";
    case GLFW_KEY_COMMA:
      return ",";
    case GLFW_KEY_PERIOD:
      return ".";
    case GLFW_KEY_HOME:
      return "Home";
    case GLFW_KEY_ESCAPE:
      return "Esc";
    case GLFW_KEY_DELETE:
      return "Del";
    case GLFW_KEY_BACKSPACE:
      return "Backspace";
    default:
      return "?";
  }
}

std::string chordLabel(const KeyChord& chord) {
  return std::string(chord.ctrl ? "Ctrl+" : "") + (chord.shift ? "Shift+" : "") + keyName(chord.key);
}

}  // namespace

std::span<const Shortcut> shortcuts() { return kShortcuts; }

const Shortcut& shortcut(ShortcutId id) {
  const auto it = std::find_if(kShortcuts.begin(), kShortcuts.end(), [&](const Shortcut& s) { return s.id == id; });
  return it != kShortcuts.end() ? *it : kShortcuts.front();
}

std::string shortcutLabel(ShortcutId id, bool all) {
  const Shortcut& s = shortcut(id);
  std::string label = chordLabel(s.chords[0]);
  if (all && s.chords[1].key != 0) label += ", " + chordLabel(s.chords[1]);
  return label;
}

bool shortcutPressed(ShortcutId id) {
  for (const KeyChord& chord : shortcut(id).chords) {
    if (chord.key != 0 && keys::pressed(chord.key, chord.ctrl, chord.shift)) return true;
  }
  return false;
}

}  // namespace standee::ui
