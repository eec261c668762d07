#include "web/sim_session.h"

#include <cmath>
#include <cstdio>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/mapping/point_map.h"
#include "gui/ui_app.h"

namespace ceilsim::web {

namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string PoseJson(const PlanarPose& p) {
  return "{\"x\": " + Num(p.x) + ", \"y\": " + Num(p.y) + ", \"yaw_deg\": " + Num(Rad2Deg(p.yaw)) + "}";
}

class SimSession : public WebSession {
 public:
  SimSession(const Scenario& scenario, const gui::FileAccess& files) : app_(scenario) {
    app_.files = files;
  }

  void Widgets() override { app_.Draw(); }
  bool Busy() const override { return app_.Busy() || app_.playing || app_.continuous; }

  std::string StateJson() override {
    const Simulation& sim = *app_.sim;
    std::string s = "{\"ui\": \"sim\", \"true\": " + PoseJson(sim.true_pose()) +
                    ", \"estimate\": " + PoseJson(sim.robot().Estimate());
    s += ", \"sensor\": {\"height\": " + Num(sim.robot().SensorHeight()) +
         ", \"pitch_deg\": " + Num(Rad2Deg(sim.robot().SensorPitch())) + "}";
    s += ", \"counts\": {\"measurements\": " + std::to_string(sim.frames().size()) +
         ", \"map_points\": " + std::to_string(sim.map().NumPoints()) +
         ", \"map_cells\": " + std::to_string(sim.map().NumCells()) + ", \"bumps\": " + std::to_string(sim.bumps()) +
         ", \"script_position\": " + std::to_string(sim.ScriptPosition()) +
         ", \"script_length\": " + std::to_string(sim.ScriptLength()) + ", \"queued_motions\": " +
         std::to_string(app_.motions.size()) + "}";
    s += ", \"distance_travelled\": " + Num(sim.distance_travelled());
    if (!sim.frames().empty()) {
      const StepTimings& t = sim.frames().back().timings;
      s += ", \"timings_ms\": {\"render\": " + Num(t.render) + ", \"backproject\": " + Num(t.backproject) +
           ", \"localize\": " + Num(t.localize) + ", \"insert\": " + Num(t.insert) + ", \"total\": " + Num(t.total) +
           "}";
    } else {
      s += ", \"timings_ms\": null";
    }
    s += ", \"ui_frame_ms\": " + Num(app_.ui_frame_ms);
    s += ", \"playing\": " + std::string(app_.playing ? "true" : "false");
    s += ", \"continuous\": " + std::string(app_.continuous ? "true" : "false");
    s += ", \"world\": " + JsonQuote(sim.world().source);
    s += ", \"status\": " + JsonQuote(app_.status) + ", \"status_is_error\": " +
         (app_.status_is_error ? "true" : "false") + "}";
    return s;
  }

  void Command(const JsonValue& command) override {
    const auto& members = command.AsObject("command");
    if (members.size() != 1)
      throw InputError("command: expected exactly one of drive, turn, measure, reset, load_world; got " +
                       std::to_string(members.size()) + " members");
    const auto& [name, value] = *members.begin();
    if (name == "drive") {
      const double m = value.AsNumber("drive");
      if (std::fabs(m) > 100.0) throw InputError("drive: " + Num(m) + " m is beyond +-100 m");
      app_.QueueMotion(Motion::Kind::kDrive, m);
    } else if (name == "turn") {
      const double deg = value.AsNumber("turn");
      if (std::fabs(deg) > 3600.0) throw InputError("turn: " + Num(deg) + " deg is beyond +-3600 deg");
      app_.QueueMotion(Motion::Kind::kTurn, Deg2Rad(deg));
    } else if (name == "measure") {
      if (!value.AsBool("measure")) throw InputError("measure: only true is meaningful");
      app_.Measure();
    } else if (name == "reset") {
      const std::string& what = value.AsString("reset");
      if (what == "map") app_.ResetMap();
      else if (what == "robot") app_.ResetRobot();
      else throw InputError("reset: '" + what + "' is not map or robot");
    } else if (name == "load_world") {
      const std::string& given = value.AsString("load_world");
      if (given.empty() || given.size() > 4096)
        throw InputError("load_world: expected a world name (1..4096 characters)");
      app_.files.World(given);  // a path or an unknown name: AccessDenied (403), nothing read
      if (!app_.LoadWorld(given)) throw InputError("load_world: " + app_.status);
    } else {
      throw InputError("command: unknown command \"" + name + "\" (drive, turn, measure, reset, load_world)");
    }
  }
  bool CommandPending() const override { return !app_.motions.empty(); }

  std::string WidgetsJson() const override {
    std::string s = "{";
    for (const auto& [name, r] : app_.widgets) {
      if (s.size() > 1) s += ", ";
      s += JsonQuote(name) + ": [" + Num(r.min.x) + ", " + Num(r.min.y) + ", " + Num(r.max.x) + ", " +
           Num(r.max.y) + "]";
    }
    return s + "}";
  }

  ImageF Range() override { return app_.sim->last_measurement().range; }
  PointCloud Map() override { return app_.sim->map().ToCloud(); }

 private:
  gui::UiApp app_;
};

}  // namespace

std::unique_ptr<WebSession> MakeSimSession(const Scenario& scenario, const gui::FileAccess& files) {
  return std::make_unique<SimSession>(scenario, files);
}

}  // namespace ceilsim::web
