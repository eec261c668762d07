// ceilsim run: runs a scenario headless and writes the map, trajectories and metrics.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "ceilsim/explore/exploration_run.h"
#include "ceilsim/explore/tour_planner.h"
#include "ceilsim/mapping/point_map.h"
#include "ceilsim/sim/relocalization_loop.h"
#include "ceilsim/sim/simulation.h"
#include "ceilsim/world/world_loader.h"
#include "cli/json.h"
#include "cli/progress.h"
#include "cli/run_report.h"
#include "cli/stop_signal.h"
#include "cli/verb.h"

namespace ceilsim::cli {
namespace {

void MakeDir(const std::string& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(option + ": cannot create directory '" + dir + "' (" + ec.message() + ")");
}

void WriteTumExport(const Simulation& sim, const std::vector<ImageF>& depths,
                    const std::string& dir) {
  MakeDir(dir + "/depth", "--tum");
  AtomicFile list_file(dir + "/depth.txt", false);
  std::ostream& list = list_file.stream();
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
  list_file.Commit();
  WriteTum(dir + "/groundtruth.txt", truth);
}

// A command-line kidnap or "lost": after script step `step` (0 = before the first motion).
struct Injection {
  size_t step = 0;
  bool kidnap = false;  // else: tell the robot it is lost
  PlanarPose pose;
};

size_t ParseStep(const std::string& text, const std::string& option, const std::string& value) {
  size_t used = 0;
  long long v = -1;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
  }
  if (used != text.size() || v < 0)
    throw InputError(option + " '" + value + "': step '" + text + "' is not an integer >= 0");
  return size_t(v);
}

// "--kidnap STEP:X,Y,YAW_DEG", "--lost STEP".
std::vector<Injection> ParseInjections(const std::vector<std::string>& kidnaps,
                                       const std::vector<std::string>& losts) {
  std::vector<Injection> out;
  for (const std::string& k : kidnaps) {
    const size_t colon = k.find(':');
    if (colon == std::string::npos)
      throw InputError("--kidnap '" + k + "': expected STEP:X,Y,YAW_DEG");
    Injection in;
    in.kidnap = true;
    in.step = ParseStep(k.substr(0, colon), "--kidnap", k);
    double v[3];
    const std::string rest = k.substr(colon + 1);
    size_t pos = 0;
    for (int i = 0; i < 3; ++i) {
      const size_t end = i < 2 ? rest.find(',', pos) : rest.size();
      size_t used = 0;
      const std::string part = end == std::string::npos ? "" : rest.substr(pos, end - pos);
      try {
        v[i] = std::stod(part, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (part.empty() || used != part.size() || !std::isfinite(v[i]))
        throw InputError("--kidnap '" + k + "': '" + rest + "' is not three numbers X,Y,YAW_DEG");
      pos = end + 1;
    }
    in.pose = {v[0], v[1], WrapAngle(Deg2Rad(v[2]))};
    out.push_back(in);
  }
  for (const std::string& l : losts) {
    Injection in;
    in.step = ParseStep(l, "--lost", l);
    out.push_back(in);
  }
  return out;
}

void Inject(Simulation& sim, const std::vector<Injection>& injections, size_t step) {
  for (const Injection& in : injections) {
    if (in.step != step) continue;
    if (!in.kidnap) {
      sim.TellLost();
      continue;
    }
    try {
      sim.Kidnap(in.pose);
    } catch (const InputError& e) {
      throw InputError(std::string("--kidnap at step ") + std::to_string(step) + ": " + e.what());
    }
  }
}

int Run(const std::string& scenario_path, const std::string& out, const std::string& tum,
        const std::vector<std::string>& kidnaps, const std::vector<std::string>& losts,
        bool relocalize, const std::string& world_path, const std::string& scoring,
        int scoring_nice) {
  const auto t_start = std::chrono::steady_clock::now();
  if (scoring != "beside" && scoring != "after")
    throw InputError("--scoring '" + scoring + "': expected beside or after");
  if (scoring_nice < 0 || scoring_nice > 19)
    throw InputError("--scoring-nice " + std::to_string(scoring_nice) + ": expected 0..19");
  CatchStopSignals();  // Ctrl-C / SIGTERM from here on: stop after the frame, write what is done
  Scenario scenario = scenario_path.empty() ? DefaultScenario() : LoadScenario(scenario_path);
  const std::vector<Injection> injections = ParseInjections(kidnaps, losts);
  // --world: that world, the scenario's settings, a tour planned on it (docs/navigation.md
  // "Planned tour"); the start is the scenario's when the world is its own, else the freest place.
  World world = LoadWorldOrDefault(world_path.empty() ? scenario.world : world_path);
  if (!world_path.empty()) {
    if (world_path != scenario.world)
      scenario.start = ChooseExploreStart(world, scenario.robot_radius);
    scenario.world = world_path;
    scenario.tour = false;
    scenario.motions.clear();
  }
  PlannedTour planned;
  const bool plan = !scenario.tour && scenario.motions.empty();
  if (plan) {
    planned = PlanTour(world, scenario.start, scenario.robot_radius);
    scenario.motions = planned.motions;
  }
  Simulation sim(scenario, std::move(world));
  sim.OverlapScoring(scoring == "beside", scoring_nice);  // frame k beside step k + 1
  RelocalizationLoopOptions lo;
  lo.relocalizer.seed = scenario.seed;
  RelocalizationLoop loop(lo);
  int recovery_frames = 0;
  for (const Injection& in : injections)
    if (in.step >= sim.ScriptLength())
      throw InputError(std::string(in.kidnap ? "--kidnap" : "--lost") + ": step " +
                       std::to_string(in.step) + " is not before the script's last (" +
                       std::to_string(sim.ScriptLength()) + " steps)");
  MakeDir(out, "--out");
  if (!tum.empty()) MakeDir(tum, "--tum");
  std::vector<ImageF> depths;
  const size_t total = sim.ScriptLength();
  size_t done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const double startup_s = std::chrono::duration<double>(t0 - t_start).count();
  sim.Measure();  // the first view, before any motion
  if (!tum.empty())
    depths.push_back(RangeToDepth(sim.last_measurement().intrinsics, sim.last_measurement().range));
  // Kidnaps / "lost" from the command line act after script step `done`; the loop judges every
  // frame and, when the robot is lost, turns it in place until it has relocalized.
  const auto after_step = [&] {
    if (!relocalize) return;
    loop.Observe(sim);
    while (loop.state() == LoopState::kLost) {
      loop.Recover(sim);
      ++recovery_frames;
      if (!tum.empty())  // the recovery frames are frames of the sequence too
        depths.push_back(
            RangeToDepth(sim.last_measurement().intrinsics, sim.last_measurement().range));
    }
  };
  Inject(sim, injections, 0);
  Progress progress("frames", total);
  for (;;) {
    if (StopRequested()) break;  // Ctrl-C / SIGTERM: write what is done
    if (!sim.StepScript()) break;
    ++done;
    if (!tum.empty())
      depths.push_back(
          RangeToDepth(sim.last_measurement().intrinsics, sim.last_measurement().range));
    after_step();
    Inject(sim, injections, done);
    progress.Update(done);
  }
  sim.FinishScoring();  // the last frames' scoring, and every frame's timings.scoring
  progress.Finish();
  const bool interrupted = StopRequested();
  if (interrupted)
    std::fprintf(stderr,
                 "ceilsim run: stopped by %s after %zu of %zu steps; writing what is done\n",
                 StopSignal() == SIGINT ? "SIGINT" : "SIGTERM", done, total);
  const auto t_end = std::chrono::steady_clock::now();
  const double wall_s = std::chrono::duration<double>(t_end - t0).count();

  // The files on a thread of their own while the map is scored: both only read the finished
  // run (docs/evaluation.md "The end of a run").
  std::future<void> written = std::async(std::launch::async, [&] {
    WritePly(out + "/map.ply", sim.map().ToCloud());
    WriteTum(out + "/trajectory_true.txt", sim.TrueTrajectory());
    WriteTum(out + "/trajectory_odom.txt", sim.OdometryTrajectory());
    WriteTum(out + "/trajectory_est.txt", sim.EstimatedTrajectory());
    if (!tum.empty()) WriteTumExport(sim, depths, tum);
  });
  const RunFigures fig = MeasureRun(sim);
  written.get();  // a write error is thrown here
  const Simulation::MapScore& score = fig.score;
  const MapStatistics& stats = fig.stats;
  JsonObject m = RunMetricsHead(sim, fig, wall_s, interrupted);
  int found = 0;
  double reloc_ms = 0.0;
  for (const RelocalizationEvent& e : loop.events()) {
    found += e.found;
    reloc_ms += e.compute_ms;
  }
  m.Add("relocalization.enabled", relocalize)
      .Add("relocalization.lost_events", loop.events().size())
      .Add("relocalization.found", found)
      .Add("relocalization.recovery_frames", recovery_frames)
      .Add("relocalization.compute_ms", reloc_ms)
      .Add("relocalization.state", std::string(ToString(loop.state())));
  if (plan)  // only then: a scripted run's keys stay those of Python's metrics()
    m.Add("tour.planned", true)
        .Add("tour.waypoints", planned.waypoints.size())
        .Add("tour.length_m", planned.length_m)
        .Add("tour.turned_deg", Rad2Deg(planned.turned_rad))
        .Add("tour.reachable_m2", planned.reachable_m2)
        .Add("tour.free_m2", planned.free_m2);
  AddRunReport(sim, &m);
  // Last, and whole or not at all: a metrics.json is the proof that a run finished writing.
  WriteFileAtomically(out + "/metrics.json", m.Dump() + "\n");

  std::printf("ceilsim run: %s\n", scenario.source.c_str());
  if (plan)
    std::printf(
        "  tour            planned on the true map: %zu waypoints, %.1f m, %.0f deg of turns "
        "(%.1f m^2 of %.1f m^2 free floor reachable)\n",
        planned.waypoints.size(), planned.length_m, Rad2Deg(planned.turned_rad),
        planned.reachable_m2, planned.free_m2);
  std::printf("  frames          %zu (%.1f m travelled, %d bumps) in %.1f s\n", sim.frames().size(),
              sim.distance_travelled(), sim.bumps(), wall_s);
  std::printf("  map             %zu points in %zu cells, %.1f MB\n", stats.points, stats.cells,
              double(stats.bytes) / 1e6);
  if (stats.points > 0 && scenario.map.method == MapMethod::kFused)
    std::printf(
        "                  %.1f bytes a point (%.1f without the %.1f MB per-frame scratch; "
        "%zu unconfirmed surfels held)\n",
        double(stats.bytes) / double(stats.points),
        double(stats.bytes - stats.scratch_bytes) / double(stats.points),
        double(stats.scratch_bytes) / 1e6, stats.unconfirmed);
  std::printf("  map accuracy    mean %.4f m, max %.4f m; completeness %.1f %%\n",
              score.accuracy_mean, score.accuracy_max, 100.0 * score.completeness);
  std::printf("                  p95 %.4f m, p99 %.4f m (map.method %s)\n", score.accuracy_p95,
              score.accuracy_p99, ToString(scenario.map.method));
  for (const Simulation::MapScore::Band& b : score.bands)
    std::printf("    range %g-%g m  mean %.4f m, p95 %.4f m, %zu points\n", b.lo, b.hi, b.mean,
                b.p95, b.points);
  if (score.unbanded)
    std::printf(
        "    no range       %zu points (no measurement recorded in or beside their voxel)\n",
        score.unbanded);
  std::printf(
      "  step (median)   render %.2f ms, back-project %.2f ms, localize %.2f ms, insert %.2f ms\n",
      fig.render_ms, fig.backproject_ms, fig.localize_ms, fig.insert_ms);
  std::printf(
      "                  of insert the map %.2f ms, the ICP target %.2f ms; scoring %.2f ms "
      "(%s)\n",
      fig.map_insert_ms, fig.target_ms, fig.scoring_ms,
      sim.overlapped_scoring() ? "beside the next step" : "after the step");
  {
    // Where a frame's wall time goes (docs/evaluation.md "The run's own time"): the step's
    // mean, the scoring's (on its own thread beside the next step) and the rest of the loop.
    double step_ms = 0.0, scoring_ms = 0.0;
    for (const FrameRecord& f : sim.frames()) {
      step_ms += f.timings.total;
      scoring_ms += f.timings.scoring;
    }
    const double n = double(std::max<size_t>(1, sim.frames().size()));
    const double frame_ms = 1000.0 * wall_s / n;
    std::printf(
        "  loop (mean)     %.2f ms a frame: the step %.2f ms, scoring %s %.2f ms, the "
        "rest %.2f ms; start-up %.2f s, end %.2f s\n",
        frame_ms, step_ms / n, sim.overlapped_scoring() ? "beside it" : "after it (in the rest)",
        scoring_ms / n, frame_ms - step_ms / n, startup_s,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_end).count());
  }
  PrintRunReport(sim);
  for (const RelocalizationEvent& e : loop.events())
    std::printf(
        "  lost            at frame %d (%s): %s after %d updates, %.0f ms; pose %.3f %.3f m "
        "%.1f deg\n",
        e.frame, e.cause.c_str(), e.found ? "relocalized" : "NOT relocalized", e.frames,
        e.compute_ms, e.pose.x, e.pose.y, Rad2Deg(e.pose.yaw));
  std::printf(
      "  wrote           %s/{map.ply, trajectory_true.txt, trajectory_odom.txt, "
      "trajectory_est.txt, metrics.json}\n",
      out.c_str());
  if (!tum.empty())
    std::printf("  TUM export      %s (%zu depth images)\n", tum.c_str(), depths.size());
  return interrupted ? 128 + StopSignal() : 0;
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
       auto kidnaps = std::make_shared<std::vector<std::string>>();
       auto losts = std::make_shared<std::vector<std::string>>();
       auto no_reloc = std::make_shared<bool>(false);
       auto world = std::make_shared<std::string>();
       sub.add_option("--world", *world,
                      "World YAML or 'default': run the scenario's settings there on a tour "
                      "planned through its reachable floor (docs/navigation.md)");
       sub.add_option("--kidnap", *kidnaps,
                      "STEP:X,Y,YAW_DEG: after script step STEP move the true pose there without "
                      "telling the robot (repeatable)");
       sub.add_option("--lost", *losts, "STEP: after script step STEP tell the robot it is lost");
       sub.add_flag("--no-relocalize", *no_reloc,
                    "Do not detect being lost nor relocalize (docs/relocalization.md)");
       auto scoring = std::make_shared<std::string>("beside");
       sub.add_option("--scoring", *scoring,
                      "beside: each frame's ground-truth scoring on a thread of its own beside "
                      "the next step; after: after each step (the same scores either way; "
                      "docs/evaluation.md)")
           ->capture_default_str();
       auto scoring_nice = std::make_shared<int>(0);
       sub.add_option("--scoring-nice", *scoring_nice,
                      "0..19: the scoring thread's nice value above the process's (with "
                      "--scoring beside; the step's threads then take a core first)")
           ->capture_default_str();
       return [=] {
         return Run(*scenario, *out, *tum, *kidnaps, *losts, !*no_reloc, *world, *scoring,
                    *scoring_nice);
       };
     },
     "Run a scenario headless: map, trajectories and metrics"}};

}  // namespace
}  // namespace ceilsim::cli
