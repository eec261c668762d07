#pragma once
// UI scripts (docs/gui.md "Scripts"): timed actions that drive the window for docs, tests and
// demos. Input actions (key, click, drag, type, mouse) go through the same InputFeeder as real
// input; the rest call the same UiApp actions as the buttons. One action starts when the
// previous one has finished: its events were all applied and the motions it queued have run.
#include <string>
#include <vector>

#include "gui/input_feeder.h"
#include "gui/ui_app.h"

namespace ceilsim::gui {

struct ScriptAction {
  std::string verb;
  std::vector<std::string> args;
  int line = 0;
};

struct Script {
  std::string source = "<script>";
  std::vector<ScriptAction> actions;
};

// Parses script text; throws InputError "<name>:<line>: ..." for an unknown verb or bad
// arguments (widget names are checked when the action runs).
Script ParseScript(const std::string& text, const std::string& name);
Script LoadScript(const std::string& path);

class ScriptRunner {
 public:
  explicit ScriptRunner(Script script) : script_(std::move(script)) {}
  // Call once a frame before the frame is built. Returns false once every action has finished.
  // Throws InputError when an action cannot run (unknown widget or parameter).
  bool Advance(UiApp& app, InputFeeder& feeder);
  bool quit_requested() const { return quit_; }
  bool done() const { return next_ >= script_.actions.size() && wait_ == 0; }

 private:
  void Start(const ScriptAction& a, UiApp& app, InputFeeder& feeder);
  Script script_;
  size_t next_ = 0;
  int wait_ = 0;
  bool quit_ = false;
  std::vector<InputEvent> delayed_;  // events released one frame at a time (drag, key hold)
  std::vector<int> delayed_frames_;
};

}  // namespace ceilsim::gui
