// ceilsim run: runs a scenario headless and writes the map, trajectories and metrics.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "ceilsim/mapping/point_map.h"
#include "ceilsim/sim/simulation.h"
#include "cli/json.h"
#include "cli/run_report.h"
#include "cli/verb.h"

namespace ceilsim::cli {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void MakeDir(const std::string& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(option + ": cannot create directory '" + dir + "' (" + ec.message() + ")");
}

void WriteTumExport(const Simulation& sim, const std::vector<ImageF>& depths,
                    const std::string& dir) {
  MakeDir(dir + "/depth", "--tum");
  std::ofstream list(dir + "/depth.txt");
  if (!list) throw InputError(dir + "/depth.txt: cannot open for writing");
  list
      << "# depth maps\n# ceilsim export, 16-bit PNG, 5000 units per metre\n# timestamp filename\n";
  const auto truth = sim.TrueTrajectory();
  char name[64];
  for (size_t i = 0; i < depths.size(); ++i) {
    std::snprintf(name, sizeof name, "depth/%.6f.png", truth[i].timestamp);
    WritePng16(dir + "/" + name, depths[i]);
    char line[128];
    std::snprintf(line, sizeof line, "%.6f %s\n", truth[i].timestamp, name);
    list << line;
  }
  WriteTum(dir + "/groundtruth.txt", truth);
}

int Run(const std::string& scenario_path, const std::string& out, const std::string& tum) {
  Scenario scenario = scenario_path.empty() ? DefaultScenario() : LoadScenario(scenario_path);
  Simulation sim(scenario);
  MakeDir(out, "--out");
  if (!tum.empty()) MakeDir(tum, "--tum");
  const bool tty = isatty(STDERR_FILENO);
  std::vector<ImageF> depths;
  const size_t total = sim.ScriptLength();
  size_t done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  sim.Measure();  // the first view, before any motion
  if (!tum.empty())
    depths.push_back(RangeToDepth(sim.last_measurement().intrinsics, sim.last_measurement().range));
  while (sim.StepScript()) {
    ++done;
    if (!tum.empty())
      depths.push_back(
          RangeToDepth(sim.last_measurement().intrinsics, sim.last_measurement().range));
    if (tty && (done % 5 == 0 || done == total)) {
      const int width = 40, filled = int(width * double(done) / double(std::max<size_t>(total, 1)));
      std::fprintf(stderr, "\r[%s%s] %zu/%zu frames", std::string(size_t(filled), '#').c_str(),
                   std::string(size_t(width - filled), '.').c_str(), done, total);
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  WritePly(out + "/map.ply", sim.map().ToCloud());
  WriteTum(out + "/trajectory_true.txt", sim.TrueTrajectory());
  WriteTum(out + "/trajectory_odom.txt", sim.OdometryTrajectory());
  WriteTum(out + "/trajectory_est.txt", sim.EstimatedTrajectory());
  if (!tum.empty()) WriteTumExport(sim, depths, tum);

  std::vector<double> render, backproject, localize, insert, total_ms;
  int refused = 0;
  for (const FrameRecord& f : sim.frames()) {
    render.push_back(f.timings.render);
    backproject.push_back(f.timings.backproject);
    localize.push_back(f.timings.localize);
    insert.push_back(f.timings.insert);
    total_ms.push_back(f.timings.total);
    refused += f.localization.attempted && !f.localization.accepted;
  }
  const Simulation::MapScore score = sim.ScoreMap();
  const MapStatistics stats = sim.map().Statistics();
  JsonObject m;
  m.Add("scenario", scenario.source)
      .Add("seed", (long long)scenario.seed)
      .Add("frames", sim.frames().size())
      .Add("distance_m", sim.distance_travelled())
      .Add("bumps", sim.bumps())
      .Add("map.points", stats.points)
      .Add("map.cells", stats.cells)
      .Add("map.bytes", stats.bytes)
      .Add("map.accuracy_mean_m", score.accuracy_mean)
      .Add("map.accuracy_max_m", score.accuracy_max)
      .Add("map.completeness", score.completeness)
      .Add("timing_ms.render", Median(render))
      .Add("timing_ms.backproject", Median(backproject))
      .Add("timing_ms.localize", Median(localize))
      .Add("timing_ms.insert", Median(insert))
      .Add("timing_ms.step", Median(total_ms))
      .Add("localization.mode", ToString(scenario.localization.mode))
      .Add("localization.refused", refused)
      .Add("wall_time_s", wall_s);
  AddRunReport(sim, &m);
  std::ofstream mf(out + "/metrics.json");
  if (!mf) throw InputError(out + "/metrics.json: cannot open for writing");
  mf << m.Dump() << "\n";

  std::printf("ceilsim run: %s\n", scenario.source.c_str());
  std::printf("  frames          %zu (%.1f m travelled, %d bumps) in %.1f s\n", sim.frames().size(),
              sim.distance_travelled(), sim.bumps(), wall_s);
  std::printf("  map             %zu points in %zu cells, %.1f MB\n", stats.points, stats.cells,
              double(stats.bytes) / 1e6);
  std::printf("  map accuracy    mean %.4f m, max %.4f m; completeness %.1f %%\n",
              score.accuracy_mean, score.accuracy_max, 100.0 * score.completeness);
  std::printf(
      "  step (median)   render %.2f ms, back-project %.2f ms, localize %.2f ms, insert %.2f ms\n",
      Median(render), Median(backproject), Median(localize), Median(insert));
  PrintRunReport(sim);
  std::printf(
      "  wrote           %s/{map.ply, trajectory_true.txt, trajectory_odom.txt, "
      "trajectory_est.txt, metrics.json}\n",
      out.c_str());
  if (!tum.empty())
    std::printf("  TUM export      %s (%zu depth images)\n", tum.c_str(), depths.size());
  return 0;
}

const VerbRegistration kRun{
    {"run",
     [](CLI::App& sub) {
       auto scenario = std::make_shared<std::string>();
       auto out = std::make_shared<std::string>("out");
       auto tum = std::make_shared<std::string>();
       sub.add_option("--scenario", *scenario,
                      "Scenario YAML (default: the built-in world and tour)");
       sub.add_option("--out", *out, "Output directory")->capture_default_str();
       sub.add_option("--tum", *tum,
                      "Also export a depth sequence in the TUM RGB-D layout into this directory");
       return [=] { return Run(*scenario, *out, *tum); };
     },
     "Run a scenario headless: map, trajectories and metrics"}};

}  // namespace
}  // namespace ceilsim::cli
