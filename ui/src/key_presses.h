// Key presses of the current frame, as GLFW reported them. Dear ImGui 1.86 samples key state
// once per frame, so a tap shorter than a frame (fast typists, slow frames, xdotool) is lost;
// the editor's shortcuts read this queue instead, which keeps every press and its modifiers.
#pragma once

struct GLFWwindow;

namespace standee::ui::keys {

/// Chains a key callback in front of Dear ImGui's (call after ImGui_ImplGlfw_InitForOpenGL).
void install(GLFWwindow* window);
/// Whether `key` (GLFW_KEY_*) was pressed (or auto-repeated) since the last endFrame(), with
/// exactly these modifiers.
bool pressed(int key, bool ctrl = false, bool shift = false);
/// Pressed with any modifiers.
bool pressedAny(int key);
/// Pressed with any modifiers; the press is consumed, so a dialog that opens later in the same
/// frame (a message after Enter confirmed another one) does not see it too.
bool take(int key);
/// Forgets this frame's presses.
void endFrame();

}  // namespace standee::ui::keys
