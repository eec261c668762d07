// Statistics panel: per-stage timings of the last step, frames per second, point and cell
// counts, memory, map accuracy against the true surface and drift of the estimate; drift and
// step time plotted over the run.
#include <cmath>
#include <fstream>
#include <string>

#include "ceilsim/core/pose.h"
#include "ceilsim/mapping/point_map.h"
#include "gui/ui_app.h"

namespace ceilsim::gui {

namespace {
// Resident set size in MiB from /proc/self/statm (0 when unavailable).
double ResidentMiB() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  if (!(f >> pages >> resident)) return 0.0;
  return double(resident) * 4096.0 / (1024.0 * 1024.0);
}
}  // namespace

void DrawStatisticsPanel(UiApp& app) {
  const Simulation& sim = *app.sim;
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::BeginTable("timings", 2, ImGuiTableFlags_SizingStretchProp)) {
    const auto row = [](const char* name, const char* fmt, double v, bool hide = false) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted(name);
      ImGui::TableSetColumnIndex(1);
      if (hide) ImGui::TextDisabled("- (snapshot)");
      else ImGui::Text(fmt, v);
    };
    const bool hide = app.deterministic;
    const StepTimings t = sim.frames().empty() ? StepTimings{} : sim.frames().back().timings;
    row("render", "%.1f ms", t.render, hide);
    row("back-projection", "%.1f ms", t.backproject, hide);
    row("localization", "%.1f ms", t.localize, hide);
    row("insertion", "%.1f ms", t.insert, hide);
    row("step total", "%.1f ms", t.total, hide);
    row("UI frames/s", "%.1f", io.Framerate);
    row("3D redraw", "%.1f ms", app.last_redraw_ms, hide);
    row("frames", "%.0f", double(sim.frames().size()));
    row("map points", "%.0f", double(sim.map().NumPoints()));
    row("map cells", "%.0f", double(sim.map().NumCells()));
    row("map memory", "%.1f MiB", double(sim.map().Bytes()) / (1024.0 * 1024.0));
    row("process memory", "%.1f MiB", ResidentMiB(), hide);
    const PlanarPose& tp = sim.true_pose();
    const PlanarPose& ep = sim.robot().Estimate();
    row("drift (position)", "%.3f m", std::hypot(tp.x - ep.x, tp.y - ep.y));
    row("drift (yaw)", "%.2f deg", Rad2Deg(std::abs(WrapAngle(tp.yaw - ep.yaw))));
    row("distance", "%.2f m", sim.distance_travelled());
    if (app.score) {
      row("map accuracy (mean)", "%.4f m", app.score->accuracy_mean);
      row("map accuracy (max)", "%.4f m", app.score->accuracy_max);
      row("completeness", "%.3f", app.score->completeness);
    }
    if (!sim.frames().empty() && sim.frames().back().localization.attempted) {
      const LocalizationReport& l = sim.frames().back().localization;
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted("localization");
      ImGui::TableSetColumnIndex(1);
      ImGui::Text("%s fit %.2f rmse %.3f", l.accepted ? "accepted" : "refused", l.fitness, l.rmse);
    }
    ImGui::EndTable();
  }
  if (ImGui::Button(app.score && app.score_version == app.map_version ? "Score map (up to date)" : "Score map")) {
    app.score = sim.ScoreMap();
    app.score_version = app.map_version;
  }
  app.Track("Score map");
  const float w = ImGui::GetContentRegionAvail().x;
  if (!app.drift_history.empty())
    ImGui::PlotLines("##drift", app.drift_history.data(), int(app.drift_history.size()), 0,
                     "drift [m]", 0.0f, FLT_MAX, ImVec2(w, 60));
  if (!app.total_ms_history.empty() && !app.deterministic)
    ImGui::PlotLines("##steptime", app.total_ms_history.data(), int(app.total_ms_history.size()), 0,
                     "step time [ms]", 0.0f, FLT_MAX, ImVec2(w, 60));
}

}  // namespace ceilsim::gui
