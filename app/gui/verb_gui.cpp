// `ceilsim gui`: the desktop window.
#include <memory>

#include "ceilsim/core/error.h"
#include "ceilsim/sim/scenario.h"
#include "cli/verb.h"
#include "gui/gui_run.h"

namespace ceilsim::cli {
namespace {

VerbRegistration gui_verb({"gui",
                           [](CLI::App& sub) -> std::function<int()> {
                             auto scenario = std::make_shared<std::string>();
                             auto size = std::make_shared<std::string>("1280x800");
                             auto o = std::make_shared<gui::RunOptions>();
                             auto panel = std::make_shared<std::string>("all");
                             sub.add_option("--scenario", *scenario, "Scenario YAML (default: the built-in one)");
                             sub.add_option("--size", *size, "Window size WIDTHxHEIGHT");
                             sub.add_option("--steps", o->steps, "Tour steps to run before the window opens");
                             sub.add_option("--script", o->script, "UI script to run (docs/gui.md)");
                             sub.add_option("--frames", o->frames, "Close after this many frames");
                             sub.add_option("--panel", *panel, "all|environment|range|map3d");
                             sub.add_flag("--print-state", o->print_state, "Print the final state as JSON");
                             return [=]() {
                               gui::RunOptions r = *o;
                               ParseSize(*size, "--size", &r.width, &r.height);
                               r.scenario = scenario->empty() ? DefaultScenario() : LoadScenario(*scenario);
                               r.panel = gui::ParsePanelMode(*panel, "--panel");
                               if (r.steps < 0) throw InputError("--steps: must be >= 0");
                               return gui::RunDesktop(r);
                             };
                           },
                           "Open the ceilsim window (OpenGL 3.3, GLFW)"});

}  // namespace
}  // namespace ceilsim::cli
