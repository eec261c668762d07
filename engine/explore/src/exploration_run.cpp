#include "ceilsim/explore/exploration_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ceilsim/core/error.h"
#include "ceilsim/sim/simulation.h"

namespace ceilsim {

int ExploreResult::relocalized() const {
  int n = 0;
  for (const Lost& l : lost_log) n += l.episode.found ? 1 : 0;
  return n;
}

int ExploreResult::resumed() const {
  int n = 0;
  for (const Lost& l : lost_log) n += l.episode.resumed ? 1 : 0;
  return n;
}

ExploreResult RunExploration(
    Simulation& sim, const ExploreOptions& options, int sample_every,
    const std::function<void(const CoverageSample&)>& progress,
    const std::function<void(const Explorer&, const CoverageScorer&)>& at_end,
    const std::function<bool()>& stop) {
  if (sample_every < 1)
    throw InputError("explore: sample_every = " + std::to_string(sample_every) + " must be >= 1");
  const auto t0 = std::chrono::steady_clock::now();
  const CoverageScorer scorer(sim.world(), sim.true_pose(), sim.scenario().robot_radius);
  Explorer ex(sim, options);
  ExploreResult r;
  r.reachable_area_m2 = scorer.reachable_area();
  auto sample = [&] {
    CoverageSample s;
    s.step = ex.steps();
    s.path_length_m = sim.distance_travelled();
    s.coverage = scorer.Score(ex.grid());
    s.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const PlanarPose e = sim.robot().Estimate(), t = sim.true_pose();
    s.position_error_m = std::hypot(e.x - t.x, e.y - t.y);
    s.yaw_error_deg = std::abs(Rad2Deg(WrapAngle(e.yaw - t.yaw)));
    r.samples.push_back(s);
    if (progress) progress(s);
  };
  const auto error = [&] {
    const PlanarPose e = sim.robot().Estimate(), t = sim.true_pose();
    return std::hypot(e.x - t.x, e.y - t.y);
  };
  // The explorer's lost episodes as they happen, with the true errors then.
  const auto follow_lost = [&] {
    const std::vector<ExploreLostEpisode>& eps = ex.lost_episodes();
    for (size_t i = r.lost_log.size(); i < eps.size(); ++i)
      r.lost_log.push_back({eps[i], error(), -1.0, -1.0});
    for (size_t i = 0; i < eps.size(); ++i) {
      ExploreResult::Lost& l = r.lost_log[i];
      if (eps[i].found && !l.episode.found) {
        l.error_after_m = error();
        l.yaw_error_after_deg =
            std::abs(Rad2Deg(WrapAngle(sim.robot().Estimate().yaw - sim.true_pose().yaw)));
      }
      l.episode = eps[i];
    }
  };
  sample();
  follow_lost();
  r.worst_position_error_m = error();
  int bumps = sim.bumps();
  bool interrupted = false;
  // CEILSIM_EXPLORE_TRACE: besides the explorer's motion lines, one line a step with the true
  // error and the frame's registration (scoring side: the explorer never sees it).
  const bool trace = std::getenv("CEILSIM_EXPLORE_TRACE") != nullptr;
  while (!(interrupted = stop && stop()) && ex.Step()) {
    follow_lost();
    r.worst_position_error_m = std::max(r.worst_position_error_m, error());
    if (trace && !sim.frames().empty()) {
      const PlanarPose e = sim.robot().Estimate(), t = sim.true_pose();
      const LocalizationReport& l = sim.frames().back().localization;
      std::fprintf(stderr,
                   "truth %d error %.3f m %.2f deg: fitness %.2f rmse %.4f degenerate %d "
                   "info %.1f sigma %.3f m %.2f deg correction %.3f m %.2f deg %.1f sigma%s%s\n",
                   ex.steps(), error(), Rad2Deg(WrapAngle(e.yaw - t.yaw)), l.fitness, l.rmse,
                   l.degenerate, l.information_min, l.position_sigma, Rad2Deg(l.yaw_sigma),
                   l.correction_m, Rad2Deg(l.correction_yaw), l.correction_sigmas,
                   l.accepted && !l.gated ? "" : " refused: ",
                   l.accepted && !l.gated ? "" : l.message.c_str());
    }
    if (sim.bumps() != bumps) {
      bumps = sim.bumps();
      r.bump_log.push_back({ex.steps(), sim.true_pose(), sim.robot().Estimate()});
    }
    if (ex.steps() % sample_every == 0) sample();
  }
  follow_lost();  // a search that gave up ends the run
  if (r.samples.back().step != ex.steps()) sample();
  r.coverage = r.samples.back().coverage;
  r.bumps = sim.bumps();
  r.path_length_m = sim.distance_travelled();
  r.steps = ex.steps();
  r.replans = ex.replans();
  r.motions = ex.motions();
  r.stop_reason = interrupted ? "interrupted" : ex.stop_reason();
  r.frontiers_left = ex.frontiers_left();
  r.frontier_cells_left = ex.frontier_cells_left();
  r.grid_cols = ex.grid().cols();
  r.grid_rows = ex.grid().rows();
  r.grid_growths = ex.grid().growths();
  r.time_s = r.samples.back().time_s;
  const PlanarPose e = sim.robot().Estimate(), t = sim.true_pose();
  r.final_position_error_m = std::hypot(e.x - t.x, e.y - t.y);
  const CoverageScorer::Breakdown b = scorer.Classify(ex.grid());
  const double cell = sim.world().scale * sim.world().scale;
  r.missed_unknown_m2 = double(b.unknown) * cell;
  r.missed_occupied_m2 = double(b.occupied) * cell;
  if (at_end) at_end(ex, scorer);
  return r;
}

PlanarPose ChooseExploreStart(const World& w, double radius) {
  if (!(radius > 0))
    throw InputError("explore: robot radius " + std::to_string(radius) + " m must be > 0");
  int best = -1;
  double best_d = 0;
  PlanarPose p;
  const Eigen::Vector2d mid = w.origin + w.Extent() / 2;
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      const int c = w.clearance[size_t(iy) * w.cols + ix];
      const Eigen::Vector2d x = w.CellMin(ix, iy) + Eigen::Vector2d::Constant(w.scale / 2);
      const double d = (x - mid).norm();
      if (c > best || (c == best && d < best_d)) {
        best = c;
        best_d = d;
        p = {x.x(), x.y(), 0.0};
      }
    }
  // Chebyshev clearance c cells: the nearest wall square is at least (c - 1/2) cells away.
  if (best < 0 || (best - 0.5) * w.scale < radius)
    throw InputError(w.source + ": no free place for a robot of radius " + std::to_string(radius) +
                     " m");
  return p;
}

}  // namespace ceilsim
