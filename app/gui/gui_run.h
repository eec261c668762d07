#pragma once
// The two ways the window runs from the command line: `ceilsim gui` (desktop, GLFW) and
// `ceilsim snapshot` (off-screen, OSMesa, deterministic). Both build the same UiApp.
#include <optional>
#include <string>

#include "ceilsim/sim/scenario.h"
#include "gui/ui_app.h"

namespace ceilsim::gui {

struct RunOptions {
  Scenario scenario;
  int width = 1280, height = 800;
  int steps = 0;             // tour steps before the first frame
  std::string script;        // path, empty = none
  PanelMode panel = PanelMode::kAll;
  int frames = -1;           // gui: exit after this many frames (-1 = until closed)
  std::string out;           // snapshot: PNG path
  bool print_state = false;  // print the final state as one JSON line on stdout
};

// One line of JSON: true and estimated pose, counts, frame count.
std::string StateJson(const UiApp& app, int frames);

int RunSnapshot(const RunOptions& options);
int RunDesktop(const RunOptions& options);

}  // namespace ceilsim::gui
