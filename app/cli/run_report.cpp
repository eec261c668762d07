#include "cli/run_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/eval/trajectory_error.h"

namespace ceilsim::cli {
namespace {

struct Scores {
  eval::AteResult ate_odom, ate_est, ate_est_unaligned, ate_online;
  eval::RpeResult rpe_odom, rpe_est;
  int attempted = 0, accepted = 0, degenerate = 0;
  double last_position_sigma = 0.0, last_yaw_drift_deg = 0.0;  // of the last registered frame
  double fitness_mean = 0, rmse_mean = 0, iterations_mean = 0;
};

Scores Compute(const Simulation& sim) {
  Scores s;
  const auto truth = sim.TrueTrajectory();
  s.ate_odom = eval::ComputeAte(truth, sim.OdometryTrajectory(), eval::Alignment::kSe3);
  s.ate_est = eval::ComputeAte(truth, sim.EstimatedTrajectory(), eval::Alignment::kSe3);
  s.ate_est_unaligned = eval::ComputeAte(truth, sim.EstimatedTrajectory(), eval::Alignment::kNone);
  s.ate_online = eval::ComputeAte(truth, sim.OnlineTrajectory(), eval::Alignment::kSe3);
  // RPE needs a path of at least delta (1 m); shorter runs report it as null.
  s.rpe_odom.translation_per_metre = s.rpe_est.translation_per_metre = NAN;
  s.rpe_est.rotation_per_metre = NAN;
  if (sim.distance_travelled() >= 1.0) {
    try {
      s.rpe_odom = eval::ComputeRpe(truth, sim.OdometryTrajectory());
      s.rpe_est = eval::ComputeRpe(truth, sim.EstimatedTrajectory());
    } catch (const InputError&) {
    }
  }
  for (const FrameRecord& f : sim.frames()) {
    if (!f.localization.attempted) continue;
    ++s.attempted;
    s.degenerate += f.localization.degenerate > 0;
    s.last_position_sigma = f.localization.position_sigma;
    s.last_yaw_drift_deg = Rad2Deg(f.localization.yaw_drift);
    if (!f.localization.accepted) continue;
    ++s.accepted;
    s.fitness_mean += f.localization.fitness;
    s.rmse_mean += f.localization.rmse;
    s.iterations_mean += f.localization.iterations;
  }
  if (s.accepted) {
    s.fitness_mean /= s.accepted;
    s.rmse_mean /= s.accepted;
    s.iterations_mean /= s.accepted;
  }
  return s;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

RunFigures MeasureRun(const Simulation& sim) {
  std::vector<double> render, backproject, localize, insert, total_ms, target, scoring, map_insert;
  RunFigures f;
  for (const FrameRecord& r : sim.frames()) {
    render.push_back(r.timings.render);
    backproject.push_back(r.timings.backproject);
    localize.push_back(r.timings.localize);
    insert.push_back(r.timings.insert);
    map_insert.push_back(r.timings.map_insert);
    total_ms.push_back(r.timings.total);
    target.push_back(r.timings.target);
    scoring.push_back(r.timings.scoring);
    f.refused += r.localization.attempted && !r.localization.accepted;
  }
  f.render_ms = Median(render);
  f.backproject_ms = Median(backproject);
  f.localize_ms = Median(localize);
  f.insert_ms = Median(insert);
  f.map_insert_ms = Median(map_insert);
  f.step_ms = Median(total_ms);
  f.target_ms = Median(target);
  f.scoring_ms = Median(scoring);
  // The map's statistics beside its score (both only read the map).
  std::future<MapStatistics> stats =
      std::async(std::launch::async, [&sim] { return sim.map().Statistics(); });
  f.score = sim.ScoreMap();
  f.stats = stats.get();
  return f;
}

JsonObject RunMetricsHead(const Simulation& sim, const RunFigures& f, double wall_s,
                          bool interrupted) {
  const Scenario& scenario = sim.scenario();
  JsonObject m;
  m.Add("scenario", scenario.source)
      .Add("seed", (long long)scenario.seed)
      .Add("frames", sim.frames().size())
      .Add("distance_m", sim.distance_travelled())
      .Add("bumps", sim.bumps())
      .Add("map.points", f.stats.points)
      .Add("map.cells", f.stats.cells)
      .Add("map.bytes", f.stats.bytes)
      .Add("map.bytes_per_point",
           f.stats.points ? double(f.stats.bytes) / double(f.stats.points) : 0.0)
      .Add("map.bytes_scratch", f.stats.scratch_bytes)
      .Add("map.unconfirmed", f.stats.unconfirmed)
      .Add("map.accuracy_mean_m", f.score.accuracy_mean)
      .Add("map.accuracy_max_m", f.score.accuracy_max)
      .Add("map.accuracy_p95_m", f.score.accuracy_p95)
      .Add("map.accuracy_p99_m", f.score.accuracy_p99)
      .Add("map.method", ToString(scenario.map.method))
      .Add("map.completeness", f.score.completeness)
      .Add("timing_ms.render", f.render_ms)
      .Add("timing_ms.backproject", f.backproject_ms)
      .Add("timing_ms.localize", f.localize_ms)
      .Add("timing_ms.insert", f.insert_ms)
      .Add("timing_ms.map_insert", f.map_insert_ms)
      .Add("timing_ms.step", f.step_ms)
      .Add("timing_ms.target", f.target_ms)
      .Add("timing_ms.scoring", f.scoring_ms)
      .Add("localization.mode", ToString(scenario.localization.mode))
      .Add("localization.refused", f.refused)
      .Add("wall_time_s", wall_s)
      .Add("interrupted", interrupted);
  for (const Simulation::MapScore::Band& b : f.score.bands) {
    const std::string band = std::to_string(int(b.lo)) + "_" + std::to_string(int(b.hi));
    m.Add("map.accuracy_band_" + band + "_m", b.mean)
        .Add("map.accuracy_p95_band_" + band + "_m", b.p95)
        .Add("map.points_band_" + band, b.points);
  }
  if (sim.scenario().map.method == MapMethod::kReport)
    m.Add("map.points_unbanded", f.score.unbanded);
  return m;
}

void AddRunReport(const Simulation& sim, JsonObject* m) {
  if (sim.frames().size() < 2) return;
  const Scores s = Compute(sim);
  m->Add("ate.odometry_m", s.ate_odom.translation.rmse)
      .Add("ate.estimate_m", s.ate_est.translation.rmse)
      .Add("ate.estimate_unaligned_m", s.ate_est_unaligned.translation.rmse)
      .Add("ate.estimate_max_m", s.ate_est.translation.max)
      .Add("ate.online_m", s.ate_online.translation.rmse)
      .Add("rpe.translation_per_m", s.rpe_est.translation_per_metre)
      .Add("rpe.rotation_deg_per_m", s.rpe_est.rotation_per_metre)
      .Add("rpe.odometry_translation_per_m", s.rpe_odom.translation_per_metre)
      .Add("landmarks.precision", sim.landmark_totals().precision())
      .Add("landmarks.recall", sim.landmark_totals().recall())
      .Add("landmarks.scored_frames", sim.landmark_totals().frames)
      .Add("landmarks.detections", sim.landmark_totals().detections)
      .Add("registration.attempted", s.attempted)
      .Add("registration.accepted", s.accepted)
      .Add("registration.fitness_mean", s.fitness_mean)
      .Add("registration.rmse_mean_m", s.rmse_mean)
      .Add("registration.iterations_mean", s.iterations_mean)
      .Add("registration.degenerate_frames", s.degenerate)
      .Add("registration.position_sigma_m", s.last_position_sigma)
      .Add("registration.yaw_drift_deg_per_m", s.last_yaw_drift_deg)
      .Add("pose_graph.keyframes", sim.keyframes())
      .Add("pose_graph.loop_closures", sim.loop_closures());
}

void PrintRunReport(const Simulation& sim) {
  if (sim.frames().size() < 2) return;
  const Scores s = Compute(sim);
  std::printf("  ATE (SE3)       odometry %.4f m, estimate %.4f m (unaligned %.4f m, max %.4f m)\n",
              s.ate_odom.translation.rmse, s.ate_est.translation.rmse,
              s.ate_est_unaligned.translation.rmse, s.ate_est.translation.max);
  std::printf("  RPE             odometry %.4f m/m, estimate %.4f m/m, %.4f deg/m\n",
              s.rpe_odom.translation_per_metre, s.rpe_est.translation_per_metre,
              s.rpe_est.rotation_per_metre);
  const LandmarkTotals& lm = sim.landmark_totals();
  std::printf(
      "  landmarks       precision %.3f, recall %.3f (%zu detections in %zu scored frames)\n",
      lm.precision(), lm.recall(), lm.detections, lm.frames);
  std::printf("  registration    %d of %d accepted (fitness %.3f, rmse %.4f m, %.1f iterations)\n",
              s.accepted, s.attempted, s.fitness_mean, s.rmse_mean, s.iterations_mean);
}

}  // namespace ceilsim::cli
