#include "key_presses.h"

#include <GLFW/glfw3.h>
#include <imgui_impl_glfw.h>

#include <vector>

namespace standee::ui::keys {
namespace {

struct Press {
  int key;
  int mods;
};

std::vector<Press>& queue() {
  static std::vector<Press> presses;
  return presses;
}

void onKey(GLFWwindow* window, int key, int scancode, int action, int mods) {
  ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
  if (action == GLFW_PRESS || action == GLFW_REPEAT) queue().push_back({key, mods});
}

}  // namespace

void install(GLFWwindow* window) {
  queue().reserve(64);
  glfwSetKeyCallback(window, onKey);
}

bool pressed(int key, bool ctrl, bool shift) {
  for (const Press& p : queue()) {
    if (p.key == key && ((p.mods & GLFW_MOD_CONTROL) != 0) == ctrl && ((p.mods & GLFW_MOD_SHIFT) != 0) == shift)
      return true;
  }
  return false;
}

bool pressedAny(int key) {
  for (const Press& p : queue())
    if (p.key == key) return true;
  return false;
}

bool take(int key) {
  auto& presses = queue();
  const auto before = presses.size();
  std::erase_if(presses, [&](const Press& p) { return p.key == key; });
  return presses.size() != before;
}

void endFrame() { queue().clear(); }

}  // namespace standee::ui::keys
