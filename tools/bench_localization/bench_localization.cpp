// bench_localization: the default tour (or --scenario FILE) under the localization modes named
// by --modes, with sensor noise off and/or on (--noise off,on), printing one Markdown table row
// per run: ATE of the estimate and of odometry alone, the worst frame, frames refused, and the
// median step time per stage. --frames N stops after N frames; --trace FILE writes the per-frame
// error (frame, truth x y yaw, estimate error dx dy dyaw, accepted, fitness, rmse) for one run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/eval/trajectory_error.h"
#include "ceilsim/sim/scenario.h"
#include "ceilsim/sim/simulation.h"

namespace {

using namespace ceilsim;

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  size_t b = 0;
  while (b <= s.size()) {
    const size_t e = s.find(',', b);
    out.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return out;
}

void RunOne(const Scenario& base, const std::string& mode, bool noise, long frames,
            const std::string& trace) {
  Scenario s = base;
  if (!noise) s.camera.noise = SensorNoise{};
  if (mode == "odometry")
    s.localization.mode = LocalizationMode::kOdometry;
  else if (mode == "icp")
    s.localization.mode = LocalizationMode::kIcp;
  else if (mode == "landmarks")
    s.localization.mode = LocalizationMode::kLandmarks;
  else if (mode == "both")
    s.localization.mode = LocalizationMode::kBoth;
  else
    throw InputError("--modes: '" + mode + "' is not odometry, icp, landmarks or both");
  Simulation sim(s);
  sim.Measure();
  while ((frames <= 0 || long(sim.frames().size()) < frames) && sim.StepScript()) {
  }
  const auto truth = sim.TrueTrajectory();
  const double ate =
      eval::ComputeAte(truth, sim.EstimatedTrajectory(), eval::Alignment::kSe3).translation.rmse;
  const double ate_raw =
      eval::ComputeAte(truth, sim.EstimatedTrajectory(), eval::Alignment::kNone).translation.rmse;
  const double ate_online =
      eval::ComputeAte(truth, sim.OnlineTrajectory(), eval::Alignment::kSe3).translation.rmse;
  const double ate_odo =
      eval::ComputeAte(truth, sim.OdometryTrajectory(), eval::Alignment::kSe3).translation.rmse;
  std::vector<double> render, localize, insert, total;
  size_t attempted = 0, refused = 0;
  double worst = 0.0;
  int worst_frame = 0;
  FILE* f = trace.empty() ? nullptr : std::fopen(trace.c_str(), "w");
  if (!trace.empty() && !f) throw InputError("--trace: cannot write '" + trace + "'");
  if (f)
    std::fprintf(
        f,
        "frame x y yaw_deg dx dy dyaw_deg attempted accepted fitness rmse info_min degenerate "
        "sigma_m sigma_yaw_deg yaw_drift_deg_per_m\n");
  for (const FrameRecord& r : sim.frames()) {
    render.push_back(r.timings.render);
    localize.push_back(r.timings.localize);
    insert.push_back(r.timings.insert);
    total.push_back(r.timings.total);
    attempted += r.localization.attempted;
    refused += r.localization.attempted && !r.localization.accepted;
    const Eigen::Vector3d d = r.estimate.position - r.truth.position;
    if (d.head<2>().norm() > worst) worst = d.head<2>().norm(), worst_frame = r.index;
    if (f)
      std::fprintf(f, "%d %.4f %.4f %.3f %.5f %.5f %.4f %d %d %.4f %.5f %.1f %d %.5f %.3f %.4f\n",
                   r.index, r.truth.position.x(), r.truth.position.y(), Rad2Deg(r.truth.yaw), d.x(),
                   d.y(), Rad2Deg(WrapAngle(r.estimate.yaw - r.truth.yaw)),
                   r.localization.attempted, r.localization.accepted, r.localization.fitness,
                   r.localization.rmse, r.localization.information_min, r.localization.degenerate,
                   r.localization.position_sigma, Rad2Deg(r.localization.yaw_sigma),
                   Rad2Deg(r.localization.yaw_drift));
  }
  if (f) std::fclose(f);
  std::printf(
      "| %-9s | %-3s | %5zu | %8.4f | %8.4f | %8.4f | %8.4f | %6.3f (%d) | %4zu/%zu | %zu / %d | "
      "%6.2f | %6.2f | %6.2f | %6.2f |\n",
      mode.c_str(), noise ? "on" : "off", sim.frames().size(), ate_odo, ate, ate_online, ate_raw,
      worst, worst_frame, refused, attempted, sim.keyframes(), sim.loop_closures(), Median(render),
      Median(localize), Median(insert), Median(total));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string scenario_path, modes = "odometry,icp,landmarks,both", noise = "off,on", trace;
    long frames = 0;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw InputError(a + ": needs a value");
        return argv[++i];
      };
      if (a == "--scenario")
        scenario_path = value();
      else if (a == "--modes")
        modes = value();
      else if (a == "--noise")
        noise = value();
      else if (a == "--frames")
        frames = std::stol(value());
      else if (a == "--trace")
        trace = value();
      else
        throw InputError("unknown option '" + a +
                         "' (--scenario --modes --noise --frames --trace)");
    }
    const Scenario base = scenario_path.empty() ? DefaultScenario() : LoadScenario(scenario_path);
    std::printf(
        "| mode | noise | frames | ATE odometry m | ATE estimate m | ATE online m | unaligned m | "
        "worst m (frame) | refused | keyframes / loops | render ms | localize ms | insert ms | "
        "step ms |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& n : Split(noise)) {
      if (n != "on" && n != "off") throw InputError("--noise: '" + n + "' is not on or off");
      for (const std::string& m : Split(modes)) RunOne(base, m, n == "on", frames, trace);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_localization: %s\n", e.what());
    return 2;
  }
}
