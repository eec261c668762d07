#pragma once
// Feeds platform events into Dear ImGui 1.86, which has no input queue: it samples
// io.MouseDown / io.KeysDown once a frame, so a press and a release inside one frame would be
// lost. The feeder applies events in order and stops right after the first state change
// (button or key) of a frame; the rest waits for the following frames. Mouse moves, wheel and
// text before that point are applied at once.
#include <deque>

#include "gui/platform.h"

struct ImGuiIO;

namespace ceilsim::gui {

class InputFeeder {
 public:
  // Sets io.KeyMap for the key:: codes.
  static void ConfigureKeyMap(ImGuiIO& io);

  void Push(const InputEvent& e) { queue_.push_back(e); }
  void Push(const std::vector<InputEvent>& events) { queue_.insert(queue_.end(), events.begin(), events.end()); }
  // Applies this frame's share of the queue to `io` (call before ImGui::NewFrame). Resize and
  // close events are returned to the caller through the flags.
  void Apply(ImGuiIO& io, bool* resized, int* width, int* height, bool* close);
  bool Idle() const { return queue_.empty(); }
  size_t Pending() const { return queue_.size(); }

 private:
  std::deque<InputEvent> queue_;
};

}  // namespace ceilsim::gui
