#include "gui/input_feeder.h"

#include <imgui.h>

namespace ceilsim::gui {

void InputFeeder::ConfigureKeyMap(ImGuiIO& io) {
  io.KeyMap[ImGuiKey_Tab] = key::kTab;
  io.KeyMap[ImGuiKey_LeftArrow] = key::kLeft;
  io.KeyMap[ImGuiKey_RightArrow] = key::kRight;
  io.KeyMap[ImGuiKey_UpArrow] = key::kUp;
  io.KeyMap[ImGuiKey_DownArrow] = key::kDown;
  io.KeyMap[ImGuiKey_PageUp] = key::kPageUp;
  io.KeyMap[ImGuiKey_PageDown] = key::kPageDown;
  io.KeyMap[ImGuiKey_Home] = key::kHome;
  io.KeyMap[ImGuiKey_End] = key::kEnd;
  io.KeyMap[ImGuiKey_Insert] = key::kInsert;
  io.KeyMap[ImGuiKey_Delete] = key::kDelete;
  io.KeyMap[ImGuiKey_Backspace] = key::kBackspace;
  io.KeyMap[ImGuiKey_Space] = key::kSpace;
  io.KeyMap[ImGuiKey_Enter] = key::kEnter;
  io.KeyMap[ImGuiKey_Escape] = key::kEscape;
  io.KeyMap[ImGuiKey_KeyPadEnter] = key::kKeypadEnter;
  io.KeyMap[ImGuiKey_A] = 'A';
  io.KeyMap[ImGuiKey_C] = 'C';
  io.KeyMap[ImGuiKey_V] = 'V';
  io.KeyMap[ImGuiKey_X] = 'X';
  io.KeyMap[ImGuiKey_Y] = 'Y';
  io.KeyMap[ImGuiKey_Z] = 'Z';
}

void InputFeeder::Apply(ImGuiIO& io, bool* resized, int* width, int* height, bool* close) {
  bool changed_state = false;
  while (!queue_.empty()) {
    const InputEvent& e = queue_.front();
    // After a press or release nothing more this frame: ImGui must see the button state with
    // the mouse where it was when the change happened.
    if (changed_state) break;
    switch (e.type) {
      case InputEvent::Type::kMouseMove:
        io.MousePos = ImVec2(float(e.x), float(e.y));
        break;
      case InputEvent::Type::kMouseButton:
        if (e.button >= 0 && e.button < 5) io.MouseDown[e.button] = e.down;
        changed_state = true;
        break;
      case InputEvent::Type::kWheel:
        io.MouseWheelH += float(e.x);
        io.MouseWheel += float(e.y);
        break;
      case InputEvent::Type::kKey:
        if (e.key >= 0 && e.key < key::kCount && e.key < int(IM_ARRAYSIZE(io.KeysDown))) {
          io.KeysDown[e.key] = e.down;
          if (e.key == key::kLeftShift || e.key == key::kRightShift) io.KeyShift = e.down;
          else if (e.key == key::kLeftControl || e.key == key::kRightControl) io.KeyCtrl = e.down;
          else if (e.key == key::kLeftAlt || e.key == key::kRightAlt) io.KeyAlt = e.down;
          else if (e.key == key::kLeftSuper || e.key == key::kRightSuper) io.KeySuper = e.down;
          else {
            io.KeyShift = (e.mods & mod::kShift) != 0;
            io.KeyCtrl = (e.mods & mod::kControl) != 0;
            io.KeyAlt = (e.mods & mod::kAlt) != 0;
            io.KeySuper = (e.mods & mod::kSuper) != 0;
          }
        }
        changed_state = true;
        break;
      case InputEvent::Type::kText:
        io.AddInputCharacter(e.codepoint);
        break;
      case InputEvent::Type::kResize:
        *resized = true;
        *width = e.width;
        *height = e.height;
        break;
      case InputEvent::Type::kClose:
        *close = true;
        break;
    }
    queue_.pop_front();
  }
}

}  // namespace ceilsim::gui
