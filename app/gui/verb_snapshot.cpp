// `ceilsim snapshot`: the window rendered off-screen (OSMesa) into a PNG.
#include <memory>

#include "ceilsim/core/error.h"
#include "ceilsim/sim/scenario.h"
#include "cli/verb.h"
#include "gui/gui_run.h"

namespace ceilsim::cli {
namespace {

VerbRegistration snapshot_verb(
    {"snapshot",
     [](CLI::App& sub) -> std::function<int()> {
       auto scenario = std::make_shared<std::string>();
       auto size = std::make_shared<std::string>("1280x800");
       auto panel = std::make_shared<std::string>("all");
       auto o = std::make_shared<gui::RunOptions>();
       sub.add_option("--scenario", *scenario, "Scenario YAML (default: the built-in one)");
       sub.add_option("--size", *size, "Image size WIDTHxHEIGHT");
       sub.add_option("--steps", o->steps, "Tour steps to run first");
       sub.add_option("--script", o->script, "UI script to run before the picture (docs/gui.md)");
       sub.add_option("--panel", *panel, "all|environment|range|map3d");
       sub.add_option("--out", o->out, "PNG to write")->required();
       sub.add_flag("--print-state", o->print_state, "Print the final state as JSON");
       return [=]() {
         gui::RunOptions r = *o;
         ParseSize(*size, "--size", &r.width, &r.height);
         r.scenario = scenario->empty() ? DefaultScenario() : LoadScenario(*scenario);
         r.panel = gui::ParsePanelMode(*panel, "--panel");
         if (r.steps < 0) throw InputError("--steps: must be >= 0");
         return gui::RunSnapshot(r);
       };
     },
     "Render the window off-screen into a PNG (deterministic)"});

}  // namespace
}  // namespace ceilsim::cli
