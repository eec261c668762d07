#include "gui/gui_run.h"

#include <cstdio>
#include <iostream>
#include <memory>

#include "ceilsim/core/pose.h"
#include "ceilsim/mapping/point_map.h"
#include "gui/gui_context.h"
#include "gui/platform_glfw.h"
#include "gui/platform_osmesa.h"
#include "gui/ui_script.h"

namespace ceilsim::gui {

std::string StateJson(const UiApp& app, int frames) {
  const PlanarPose& t = app.sim->true_pose();
  const PlanarPose& e = app.sim->robot().Estimate();
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "{\"true\": [%.6f, %.6f, %.6f], \"estimate\": [%.6f, %.6f, %.6f], \"sensor_pitch_deg\": %.4f, "
                "\"measurements\": %zu, \"map_points\": %zu, \"ui_frames\": %d, \"status\": \"%s\"}",
                t.x, t.y, Rad2Deg(t.yaw), e.x, e.y, Rad2Deg(e.yaw), Rad2Deg(app.sim->robot().SensorPitch()),
                app.sim->frames().size(), app.sim->map().NumPoints(), frames, app.status_is_error ? "error" : "ok");
  return buf;
}

int RunSnapshot(const RunOptions& o) {
  std::optional<ScriptRunner> runner;
  if (!o.script.empty()) runner.emplace(LoadScript(o.script));  // bad script: exit 2 before rendering
  PlatformOsmesa platform(o.width, o.height);
  GuiContext context(platform, 1.0 / 30.0);
  UiApp app(o.scenario);
  app.panel_mode = o.panel;
  app.deterministic = true;
  for (int i = 0; i < o.steps && !app.sim->ScriptDone(); ++i) app.StepTour();
  const auto frame = [&](RgbaImage* capture = nullptr) { context.Frame([&] { app.Draw(); }, capture); };
  frame();  // lays out the widgets so that the script can find them
  if (runner) {
    const int limit = 100000;
    for (int i = 0; i < limit && runner->Advance(app, context.feeder()) && !runner->quit_requested(); ++i) frame();
  }
  // Two frames: ImGui settles sizes on the first; the second is the picture.
  frame();
  RgbaImage image;
  frame(&image);
  WritePng(o.out, image);
  if (o.print_state) std::cout << StateJson(app, context.frame_count()) << std::endl;
  return 0;
}

int RunDesktop(const RunOptions& o) {
  std::optional<ScriptRunner> runner;
  if (!o.script.empty()) runner.emplace(LoadScript(o.script));
  PlatformGlfw platform(o.width, o.height, "ceilsim");
  GuiContext context(platform, 0.0);
  UiApp app(o.scenario);
  app.panel_mode = o.panel;
  for (int i = 0; i < o.steps && !app.sim->ScriptDone(); ++i) app.StepTour();
  bool running = true;
  while (running) {
    if (runner && !runner->Advance(app, context.feeder())) runner.reset();
    if (runner && runner->quit_requested()) break;
    running = context.Frame([&] { app.Draw(); });
    if (o.frames >= 0 && context.frame_count() >= o.frames) break;
  }
  if (o.print_state) std::cout << StateJson(app, context.frame_count()) << std::endl;
  return 0;
}

}  // namespace ceilsim::gui
