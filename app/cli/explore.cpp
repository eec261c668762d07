// ceilsim explore: autonomous frontier exploration of a world; writes metrics, the coverage
// curve as CSV and as a PNG plot.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/explore/coverage_plot.h"
#include "ceilsim/explore/exploration_run.h"
#include "ceilsim/explore/grid_image.h"
#include "ceilsim/sim/simulation.h"
#include "ceilsim/world/world_loader.h"
#include "cli/json.h"
#include "cli/progress.h"
#include "cli/stop_signal.h"
#include "cli/verb.h"

namespace ceilsim::cli {
namespace {

struct ExploreArgs {
  std::string world;  // empty: the scenario's
  std::string scenario;
  std::string out = "explore_out";
  long long seed = -1;
  int max_steps = 6000;
  std::string camera = "160x120";
  double radius = -1;  // < 0 with no option given: the scenario's
  bool radius_given = false;
  bool progress = false;   // a progress line every 50 steps on stderr even when it is no terminal
  bool relocalize = true;  // --no-relocalize: no lost detection nor relocalization
};

// The scenario when none is given: the default one (Kinect noise, odometry noise, ICP) with the
// ICP prior exploration was measured with (docs/navigation.md): the scan counts as 1/10 of its
// points against the odometry prior and correspondences reach 0.15 m. With the default
// tour's prior (one point) the estimate jumped by 0.7 m during the first spin in place, when
// the narrow camera sees one flat wall and the registration slides along it.
Scenario ExploreScenario() {
  Scenario s = DefaultScenario();
  s.localization.prior_effective_points = 10;
  s.localization.max_correspondence = 0.15;
  // No range smoothing: at the explorer's 160 x 120 it was measured mixed (2026-12-17, seed 1:
  // ring 94.1 % unsmoothed, 94.3 % at 2 px, 91.4 % at 3 px; corridor 78.7 % at 2 px, 94.7 % at
  // 3 px), and the exploration targets were met without it.
  s.localization.smooth_radius_deg = 0.0;
  // The registration settings the exploration figures were measured with (docs/navigation.md,
  // 2026-12-17), not the tour's of 2026-12-21 (5 m range, normal check, noise-aware guard).
  s.localization.max_range = 4.0;
  s.localization.max_normal_angle = 0.0;
  s.localization.rmse_noise_sigmas = 0.0;
  // The odometry gate (docs/navigation.md "Registration against odometry"): a registration that
  // moves the position more than 3 sigma of the motion prior and more than 1.5 cm from the
  // odometry prediction is refused. Measured on the corpus house (seed 1, trace): 73 of 1,123
  // frames moved it more than 1 cm and made 0.95 m of the 1.03 m the error grew (a scan sliding
  // back along a corridor against a 0.1 m drive). Yaw is not gated (the floor is half a turn):
  // the prior's yaw sigma is too confident to gate a turn's own error (gated at 1 deg, the
  // house ran with 3-4 deg of yaw error the scans could not take back).
  s.localization.max_correction_sigmas = 3.0;
  s.localization.correction_floor_rad = kPi;
  // A position the gate refuses no longer takes the scan's yaw with it (docs/navigation.md "The
  // gate and the yaw"): the corridor plan turned in its doorways with 2-4 deg of the odometry's
  // turn error, the scans that would have taken it back moved the position 2.5-5 cm at a prior
  // of 1 mm, and the refused frames drew the map at that yaw (66.9 % -> 96.8 %, seed 1).
  s.localization.gate_keeps_yaw = true;
  return s;
}

int Explore(const ExploreArgs& a) {
  Scenario s = a.scenario.empty() ? ExploreScenario() : LoadScenario(a.scenario);
  if (a.seed >= 0) {
    s.seed = uint64_t(a.seed);
    s.camera.noise.seed = s.seed;
    s.odometry.seed = s.seed;
  }
  if (!a.camera.empty())
    ParseSize(a.camera, "--camera", &s.camera.intrinsics.width, &s.camera.intrinsics.height);
  if (a.radius_given) {
    if (!(a.radius > 0))
      throw InputError("--radius " + std::to_string(a.radius) + ": the robot radius must be > 0 m");
    s.robot_radius = a.radius;
  }
  if (a.max_steps < 0)
    throw InputError("--max-steps " + std::to_string(a.max_steps) + " must be >= 0");
  const std::string world_name = a.world.empty() ? s.world : a.world;
  World world = LoadWorldOrDefault(world_name);  // throws InputError naming the file
  // A scenario's start belongs to its own world; another world gets the tour start (default)
  // or the freest place (ChooseExploreStart).
  const bool scenario_start = !a.scenario.empty() && world_name == s.world;
  s.world = world_name;
  s.tour = false;
  s.motions.clear();
  if (!scenario_start)
    s.start =
        world_name == "default" ? DefaultTourStart() : ChooseExploreStart(world, s.robot_radius);
  Simulation sim(s, std::move(world));

  CatchStopSignals();  // before the out folder: once it exists, a signal stops cleanly
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec || !std::filesystem::is_directory(a.out))
    throw InputError("--out: cannot create directory '" + a.out + "'");

  ExploreOptions o;
  o.max_steps = a.max_steps;
  o.relocalize = a.relocalize;
  o.relocalization.relocalizer.seed = s.seed;  // as ceilsim run's loop
  const bool tty = isatty(STDERR_FILENO);
  // On a terminal a bar redrawn in place; otherwise a plain line at each tenth of the step cap
  // (exploration usually ends before it), or every 50 steps with --progress.
  Progress progress("steps", size_t(std::max(0, a.max_steps)), true);
  const ExploreResult r = RunExploration(
      sim, o, 10,
      [&](const CoverageSample& c) {
        char note[96];
        std::snprintf(note, sizeof note, "coverage %.1f %%  path %.1f m  error %.2f m %.1f deg",
                      100 * c.coverage, c.path_length_m, c.position_error_m, c.yaw_error_deg);
        if (!tty && a.progress) {
          if (c.step % 50 == 0)
            std::fprintf(stderr, "step %5d  %6.1f s  %s\n", c.step, c.time_s, note);
        } else {
          progress.Update(size_t(std::max(0, c.step)), note);
        }
      },
      [&](const Explorer& ex, const CoverageScorer& scorer) {
        WriteExplorerGrid(a.out + "/grid.png", ex, 3);
        WriteCoverageMisses(a.out + "/coverage_miss.png", sim.world(), scorer, ex.grid());
      },
      [] { return StopRequested(); });
  progress.Finish();
  const bool interrupted = StopRequested();
  if (interrupted)
    std::fprintf(stderr, "ceilsim explore: stopped by %s after %d steps; writing what is done\n",
                 StopSignal() == SIGINT ? "SIGINT" : "SIGTERM", r.steps);

  AtomicFile csv_file(a.out + "/coverage.csv", false);
  std::ostream& csv = csv_file.stream();
  csv << "step,path_length_m,coverage,time_s,position_error_m,yaw_error_deg\n";
  for (const CoverageSample& c : r.samples) {
    char line[160];
    std::snprintf(line, sizeof line, "%d,%.4f,%.6f,%.3f,%.4f,%.3f\n", c.step, c.path_length_m,
                  c.coverage, c.time_s, c.position_error_m, c.yaw_error_deg);
    csv << line;
  }
  csv_file.Commit();
  WriteCoveragePlot(a.out + "/coverage.png", r.samples,
                    "coverage of the reachable free floor: " + world_name);
  JsonObject m;
  m.Add("world", world_name)
      .Add("seed", (long long)s.seed)
      .Add("camera", std::to_string(s.camera.intrinsics.width) + "x" +
                         std::to_string(s.camera.intrinsics.height))
      .Add("localization.mode", ToString(s.localization.mode))
      .Add("robot_radius_m", s.robot_radius)
      .Add("coverage", r.coverage)
      .Add("reachable_area_m2", r.reachable_area_m2)
      .Add("missed_unknown_m2", r.missed_unknown_m2)
      .Add("missed_occupied_m2", r.missed_occupied_m2)
      .Add("bumps", r.bumps)
      .Add("path_length_m", r.path_length_m)
      .Add("steps", r.steps)
      .Add("replans", r.replans)
      .Add("drives", r.motions.drives)
      .Add("turns", r.motions.turns())
      .Add("turned_deg", Rad2Deg(r.motions.turned))
      .Add("time", r.time_s)
      .Add("time_s", r.time_s)
      .Add("stop_reason", r.stop_reason)
      .Add("frontiers_left", r.frontiers_left)
      .Add("frontier_cells_left", (long long)r.frontier_cells_left)
      .Add("goals", r.motions.goals)
      .Add("goals_abandoned", r.motions.goals_abandoned)
      .Add("faces_skipped", r.motions.faces_skipped)
      .Add("frontier_cells_dropped", r.motions.frontier_cells_dropped)
      .Add("grid_cells", std::to_string(r.grid_cols) + "x" + std::to_string(r.grid_rows))
      .Add("grid_growths", r.grid_growths)
      .Add("final_position_error_m", r.final_position_error_m)
      .Add("worst_position_error_m", r.worst_position_error_m)
      .Add("relocalization.enabled", a.relocalize)
      .Add("relocalization.lost_episodes", r.lost_episodes())
      .Add("relocalization.relocalized", r.relocalized())
      .Add("relocalization.resumed", r.resumed())
      .Add("relocalization.recovery_turns", r.motions.relocalize)
      .Add("interrupted", interrupted);
  WriteFileAtomically(a.out + "/metrics.json", m.Dump() + "\n");  // last: the proof it finished
  std::printf("ceilsim explore: %s (seed %llu, camera %dx%d, %s localization)\n",
              world_name.c_str(), (unsigned long long)s.seed, s.camera.intrinsics.width,
              s.camera.intrinsics.height, ToString(s.localization.mode));
  std::printf(
      "  coverage        %.1f %% of %.2f m^2 reachable free floor (missed: %.2f m^2 unknown, %.2f "
      "m^2 occupied)\n",
      100 * r.coverage, r.reachable_area_m2, r.missed_unknown_m2, r.missed_occupied_m2);
  std::printf("  path            %.1f m in %d steps (%d re-plans), %d bumps\n", r.path_length_m,
              r.steps, r.replans, r.bumps);
  const ExploreMotions& mo = r.motions;
  std::printf(
      "  motions         %d drives, %d turns (%.0f deg: spin %d, facing %d, onto the path %d, "
      "stuck %d)\n",
      mo.drives, mo.turns(), Rad2Deg(mo.turned), mo.spin, mo.face, mo.pursuit, mo.stuck);
  for (const ExploreResult::Bump& b : r.bump_log)
    std::printf(
        "  bump            step %d at %.3f, %.3f m, %.1f deg (estimate %.3f, %.3f m, %.1f deg)\n",
        b.step, b.truth.x, b.truth.y, Rad2Deg(b.truth.yaw), b.estimate.x, b.estimate.y,
        Rad2Deg(b.estimate.yaw));
  if (!a.relocalize)
    std::printf("  lost            not checked (--no-relocalize)\n");
  else if (r.lost_log.empty())
    std::printf("  lost            never\n");
  for (const ExploreResult::Lost& l : r.lost_log) {
    const ExploreLostEpisode& e = l.episode;
    if (e.found)
      std::printf(
          "  lost            step %d (%s; true error %.3f m): relocalized at step %d after %d "
          "frames to %.3f, %.3f m, %.1f deg (true error %.3f m, %.1f deg)\n",
          e.step, e.cause.c_str(), l.error_at_lost_m, e.found_step, e.frames, e.found_pose.x,
          e.found_pose.y, Rad2Deg(e.found_pose.yaw), l.error_after_m, l.yaw_error_after_deg);
    else
      std::printf(
          "  lost            step %d (%s; true error %.3f m): NOT relocalized (%d frames)%s\n",
          e.step, e.cause.c_str(), l.error_at_lost_m, e.frames,
          e.resumed ? "; resumed from the estimate" : "; stopped");
  }
  std::printf(
      "  goals           %d chosen, %d abandoned, %d reached already seen (no facing turn)\n",
      mo.goals, mo.goals_abandoned, mo.faces_skipped);
  std::printf("  grid            %d x %d cells (grew %d times)\n", r.grid_cols, r.grid_rows,
              r.grid_growths);
  std::printf(
      "  stopped         %s after %.1f s (%d frontiers, %zu cells left unreached); final "
      "position error %.3f m (worst %.3f m)\n",
      r.stop_reason.c_str(), r.time_s, r.frontiers_left, r.frontier_cells_left,
      r.final_position_error_m, r.worst_position_error_m);
  std::printf(
      "  wrote           %s/{metrics.json, coverage.csv, coverage.png, grid.png, "
      "coverage_miss.png}\n",
      a.out.c_str());
  return interrupted ? 128 + StopSignal() : 0;
}

const VerbRegistration kExplore{
    {"explore",
     [](CLI::App& sub) {
       auto a = std::make_shared<ExploreArgs>();
       sub.add_option("--world", a->world,
                      "World YAML or 'default' (default: the scenario's world)");
       sub.add_option("--scenario", a->scenario,
                      "Scenario YAML (camera, noise, odometry, localization, radius)");
       sub.add_option("--seed", a->seed,
                      "Seed for sensor and odometry noise (default: the scenario's)");
       sub.add_option("--out", a->out, "Output directory")->capture_default_str();
       sub.add_option("--max-steps", a->max_steps, "Stop after this many motions")
           ->capture_default_str();
       sub.add_option("--camera", a->camera, "Camera size WxH used for exploration")
           ->capture_default_str();
       sub.add_flag("--progress", a->progress, "Print a progress line every 50 steps on stderr");
       sub.add_flag_callback(
           "--no-relocalize", [a] { a->relocalize = false; },
           "Do not detect being lost nor relocalize (docs/navigation.md)");
       sub.add_option_function<double>(
           "--radius", [a](double r) { a->radius = r, a->radius_given = true; },
           "Robot radius in metres");
       return [a] { return Explore(*a); };
     },
     "Explore a world autonomously (frontiers, A*): coverage, bumps, path length"}};

}  // namespace
}  // namespace ceilsim::cli
