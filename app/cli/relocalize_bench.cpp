// ceilsim relocalize-bench: maps a world fully, then kidnaps the robot N times to random free
// poses and lets it relocalize against its own map (engine/relocalization), turning in place
// 36 deg between frames, at most 10 frames. Prints the share relocalized, compute times and
// wrong "found" rate (docs/relocalization.md).
#ifdef CEILSIM_HAS_RELOCALIZATION
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "ceilsim/explore/exploration_run.h"
#include "ceilsim/mapping/point_map.h"
#include "ceilsim/relocalization/relocalizer.h"
#include "ceilsim/sim/simulation.h"
#include "ceilsim/world/world_loader.h"
#include "cli/json.h"
#include "cli/progress.h"
#include "cli/stop_signal.h"
#include "cli/verb.h"

namespace ceilsim::cli {
namespace {

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

// Puts the robot's belief on the true pose (noise-free mapping of a world without a tour).
void AlignEstimate(Simulation& sim) {
  const PlanarPose t = sim.true_pose(), e = sim.robot().Estimate();
  sim.InjectOdometryError(t.x - e.x, t.y - e.y, WrapAngle(t.yaw - e.yaw));
}

// Free cells reachable from the start over the world grid (4-neighbour flood fill).
std::vector<Eigen::Vector2d> ReachableCells(const World& w, const PlanarPose& start) {
  std::vector<uint8_t> seen(size_t(w.cols) * size_t(w.rows), 0);
  std::deque<Eigen::Vector2i> q;
  const Eigen::Vector2i s = w.CellOf(start.x, start.y);
  q.push_back(s);
  seen[size_t(s.y()) * w.cols + s.x()] = 1;
  std::vector<Eigen::Vector2d> out;
  while (!q.empty()) {
    const Eigen::Vector2i c = q.front();
    q.pop_front();
    out.push_back(w.CellMin(c.x(), c.y()));
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& k : d) {
      const int x = c.x() + k[0], y = c.y() + k[1];
      if (w.IsWall(x, y) || seen[size_t(y) * w.cols + x]) continue;
      seen[size_t(y) * w.cols + x] = 1;
      q.push_back({x, y});
    }
  }
  return out;
}

// What the bench runs on: the default scenario, or a scenario file (camera, noise, map,
// robot); --world and --seed given on the command line win over the scenario's.
struct BenchSetup {
  std::string scenario, world, out;
  bool world_given = false, seed_given = false;
};

int Bench(const BenchSetup& setup, int trials, uint64_t seed, int frames_max, double turn_deg,
          const std::string& map_cache, bool verbose, int min_frames) {
  if (trials < 1) throw InputError("--trials = " + std::to_string(trials) + ": must be >= 1");
  if (frames_max < 1)
    throw InputError("--frames = " + std::to_string(frames_max) + ": must be >= 1");
  if (!(std::isfinite(turn_deg) && std::abs(turn_deg) <= 360.0))
    throw InputError("--turn = " + std::to_string(turn_deg) +
                     ": must be a number of degrees in [-360, 360]");
  if (min_frames < 0)
    throw InputError("--min-frames = " + std::to_string(min_frames) +
                     ": must be >= 0 (0: the relocalizer's default)");
  Scenario s = setup.scenario.empty() ? DefaultScenario() : LoadScenario(setup.scenario);
  if (!setup.scenario.empty() && !setup.seed_given) seed = s.seed;
  s.seed = seed;
  s.odometry = OdometryNoise{};  // the map is built with noise-free odometry (see the docs)
  s.localization.mode = LocalizationMode::kOdometry;
  const std::string scenario_world = s.world;
  if (setup.world_given || setup.scenario.empty()) s.world = setup.world;
  if (s.world != "default") s.tour = false;
  // Another world than the scenario's (a building of the corpus, a user's map): the scenario's
  // start belongs to its own world, so start at the freest place (as explore does).
  if (s.world != "default" && (setup.scenario.empty() || s.world != scenario_world))
    s.start = ChooseExploreStart(LoadWorldOrDefault(s.world), s.robot_radius);
  // Ctrl-C / SIGTERM: while the map is built, stop and write nothing; during the trials, stop
  // after the current one and summarize those done (metrics.json says interrupted).
  CatchStopSignals();
  if (!setup.out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(setup.out, ec);
    if (ec || !std::filesystem::is_directory(setup.out))
      throw InputError("--out: cannot create directory '" + setup.out + "'");
  }
  Simulation sim(s);
  const auto t_map = std::chrono::steady_clock::now();
  PointCloud map_cloud;  // with each point's observation count
  if (!map_cache.empty() && std::filesystem::exists(map_cache)) {
    map_cloud = ReadPly(map_cache);
  } else {
    sim.Measure();
    if (s.tour) {
      while (!StopRequested() && sim.StepScript()) {
      }
    } else {  // a sweep: every free cell of a 1 m lattice, eight views each
      const World& w = sim.world();
      for (double y = w.origin.y() + 0.5; y < w.origin.y() + w.Extent().y(); y += 1.0)
        for (double x = w.origin.x() + 0.5; x < w.origin.x() + w.Extent().x() && !StopRequested();
             x += 1.0) {
          try {
            sim.Kidnap({x, y, 0.0});
          } catch (const InputError&) {
            continue;
          }
          AlignEstimate(sim);
          for (int k = 0; k < 8; ++k) {
            sim.Measure();
            sim.Turn(kPi / 4);
          }
        }
    }
    if (StopRequested()) {
      std::fprintf(stderr,
                   "ceilsim relocalize-bench: stopped by %s while building the map; "
                   "nothing written\n",
                   StopSignal() == SIGINT ? "SIGINT" : "SIGTERM");
      return 128 + StopSignal();
    }
    map_cloud = sim.map().ToCloud();
    if (!map_cache.empty()) WritePly(map_cache, map_cloud);
  }
  const std::vector<Eigen::Vector3d>& map_points = map_cloud.points;
  const double map_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_map).count();

  relocalization::RelocalizerOptions ro;
  ro.robot_radius = s.robot_radius;
  ro.seed = seed;
  if (min_frames > 0) ro.min_frames = min_frames;
  relocalization::Relocalizer reloc(map_cloud, sim.robot().SensorHeight(),
                                    sim.robot().SensorPitch(), ro);

  // Trials: the robot moves with the default odometry noise from here on.
  sim.SetOdometryNoise(OdometryNoise::Default(seed + 17));
  const std::vector<Eigen::Vector2d> cells = ReachableCells(sim.world(), s.start);
  Rng rng(seed, 0xB3C4);
  int ok = 0, wrong = 0, found_any = 0;
  std::vector<double> compute_ms, frames_used, errors;
  std::vector<double> pre_icp_errors, pre_icp_turns, post_icp_errors, post_icp_turns;
  relocalization::ScanAgreement truth_beams;  // the search's beams placed at the true pose
  std::printf("ceilsim relocalize-bench: %s, %d trials, seed %llu\n", sim.world().source.c_str(),
              trials, (unsigned long long)seed);
  std::printf(
      "  map: %zu points (%.1f s to build), free area %.1f m^2 from the map, relocalizer built in "
      "%.0f ms\n",
      map_points.size(), map_s, reloc.free_area(), reloc.build_ms());
  Progress progress("trials", size_t(trials));
  int done = 0;
  for (int t = 0; t < trials && !StopRequested(); ++t) {
    PlanarPose target;
    for (;;) {
      const Eigen::Vector2d c =
          cells[std::min(cells.size() - 1, size_t(rng.Uniform() * double(cells.size())))];
      target = {c.x() + rng.Uniform() * sim.world().scale,
                c.y() + rng.Uniform() * sim.world().scale, (2 * rng.Uniform() - 1) * kPi};
      try {
        sim.Kidnap(target);
        break;
      } catch (const InputError&) {
      }
    }
    sim.ResetMap();  // the sim keeps inserting frames; the relocalizer holds its own copy
    reloc.Reset(seed * 1000003u + uint64_t(t));
    double ms = 0.0;
    int used = 0;
    relocalization::RelocalizationStep step;
    PlanarPose before = sim.robot().Estimate();
    for (int f = 0; f < frames_max; ++f) {
      OdometryReading odo;
      if (f > 0) {
        sim.Turn(Deg2Rad(turn_deg));
        const PlanarPose after = sim.robot().Estimate();
        odo.turn = WrapAngle(after.yaw - before.yaw);
        odo.distance = std::cos(before.yaw) * (after.x - before.x) +
                       std::sin(before.yaw) * (after.y - before.y);
        before = after;
      }
      sim.Measure();
      step = reloc.Update(sim.last_measurement(), odo);
      ms += step.compute_ms;
      used = f + 1;
      if (verbose) {  // per frame: the best hypothesis against the truth
        const PlanarPose tp = sim.true_pose(), bp = step.estimate;
        const relocalization::ScanAgreement at = reloc.AgreementOfSearch(tp);
        double mass = 0.0;  // the particles' weight near the truth
        for (const relocalization::Particle& q : reloc.hypotheses())
          if (std::hypot(q.x - tp.x, q.y - tp.y) < 0.3 &&
              std::abs(WrapAngle(q.yaw - tp.yaw)) < Deg2Rad(10.0))
            mass += q.weight;
        int rank = -1;  // the first kept hypothesis near the truth
        for (size_t k = 0; k < reloc.tracked().size() && rank < 0; ++k) {
          const PlanarPose& h = reloc.tracked()[k];
          if (std::hypot(h.x - tp.x, h.y - tp.y) < 0.3 &&
              std::abs(WrapAngle(h.yaw - tp.yaw)) < Deg2Rad(10.0))
            rank = int(k);
        }
        std::printf(
            "    mass near the truth %.3f, kept hypothesis near it: %d of %zu; obstacle %.2f m "
            "away\n",
            mass, rank, reloc.tracked().size(), reloc.field().Distance(tp.x, tp.y));
        std::printf(
            "    frame %2d  best %6.2f %6.2f %7.1f (err %.2f m %5.1f deg) mass %.3f score %.3f "
            "runner-up "
            "%.3f  truth score %.3f  %s\n",
            f + 1, bp.x, bp.y, Rad2Deg(bp.yaw), std::hypot(bp.x - tp.x, bp.y - tp.y),
            Rad2Deg(std::abs(WrapAngle(bp.yaw - tp.yaw))), step.cluster_mass, step.best_score,
            step.runner_up_score,
            at.explained_share() - ro.contradiction_weight * at.contradicted_share(),
            relocalization::ToString(step.status));
        {  // this frame alone at the truth (the dense scan the agreement uses)
          relocalization::ScanBeamOptions bo = ro.beams;
          bo.max_beams = ro.verify_beams;
          const std::vector<Eigen::Vector2d> b = relocalization::SpreadOverBearing(
              relocalization::ScanBeams(sim.last_measurement(), sim.robot().SensorPitch(), bo),
              ro.verify_beams);
          const relocalization::ScanAgreement one =
              relocalization::CheckScan(reloc.explain_field(), reloc.solid(), b, tp, ro.agreement);
          std::printf(
              "    this frame at the truth: %zu beams, explained %.1f %%, contradicted %.1f %%; "
              "runner-up %6.2f %6.2f %7.1f\n",
              one.beams, 100 * one.explained_share(), 100 * one.contradicted_share(),
              step.runner_up.x, step.runner_up.y, Rad2Deg(step.runner_up.yaw));
        }
        std::printf("    %.0f deg seen; ms: filter %.0f, hypotheses %.0f, ICP %.0f, total %.0f\n",
                    Rad2Deg(step.view), step.filter_ms, step.hypotheses_ms, step.icp_ms,
                    step.compute_ms);
      }
      if (reloc.found()) break;
    }
    const PlanarPose truth = sim.true_pose(), est = reloc.best();
    const double e = std::hypot(est.x - truth.x, est.y - truth.y);
    const double ey = Rad2Deg(std::abs(WrapAngle(est.yaw - truth.yaw)));
    const bool found = reloc.found();
    if (verbose && step.icp_run)
      std::printf("    refined error %.3f m %.2f deg, ICP error %.3f m %.2f deg\n",
                  std::hypot(step.refined.x - truth.x, step.refined.y - truth.y),
                  Rad2Deg(std::abs(WrapAngle(step.refined.yaw - truth.yaw))),
                  std::hypot(step.icp_pose.x - truth.x, step.icp_pose.y - truth.y),
                  Rad2Deg(std::abs(WrapAngle(step.icp_pose.yaw - truth.yaw))));
    if (found) {  // before ICP
      pre_icp_errors.push_back(std::hypot(step.refined.x - truth.x, step.refined.y - truth.y));
      pre_icp_turns.push_back(Rad2Deg(std::abs(WrapAngle(step.refined.yaw - truth.yaw))));
      post_icp_errors.push_back(e);
      post_icp_turns.push_back(ey);
    }
    if (verbose) {
      std::printf("    truth in free space: %s; per frame at the truth / at the estimate:",
                  reloc.InFreeSpace(truth.x, truth.y) ? "yes" : "no");
      const auto a = reloc.AgreementPerFrame(truth), b = reloc.AgreementPerFrame(est);
      for (size_t k = 0; k < a.size(); ++k)
        std::printf(" [%zu: %zu %zu %zu / %zu %zu %zu]", k + 1, a[k].beams, a[k].explained,
                    a[k].contradicted, b[k].beams, b[k].explained, b[k].contradicted);
      std::printf("\n");
      if (step.runner_up_score > -1) {
        const auto r = reloc.AgreementPerFrame(step.runner_up);
        std::printf("    runner-up %.2f %.2f %.1f per frame:", step.runner_up.x, step.runner_up.y,
                    Rad2Deg(step.runner_up.yaw));
        for (size_t k = 0; k < r.size(); ++k)
          std::printf(" [%zu: %zu %zu %zu]", k + 1, r[k].beams, r[k].explained, r[k].contradicted);
        std::printf("\n");
      }
    }
    const relocalization::ScanAgreement at_truth = reloc.AgreementOfSearch(truth);
    truth_beams += at_truth;
    found_any += found;
    ok += found && e < 0.1 && ey < 3.0;
    wrong += found && e > 0.5;
    compute_ms.push_back(ms);
    frames_used.push_back(used);
    errors.push_back(e);
    ++done;
    {
      char note[48];
      std::snprintf(note, sizeof note, "%d relocalized, %d wrong", ok, wrong);
      progress.Update(size_t(done), note);
    }
    std::printf(
        "  trial %3d  true %6.2f %6.2f %7.1f  est %6.2f %6.2f %7.1f  err %.3f m %5.2f deg  %-9s "
        "%2d frames %7.0f ms  "
        "(at the truth: explained %.1f %%, contradicted %.1f %%)  %s\n",
        t, truth.x, truth.y, Rad2Deg(truth.yaw), est.x, est.y, Rad2Deg(est.yaw), e, ey,
        found ? "found" : "not found", used, ms, 100 * at_truth.explained_share(),
        100 * at_truth.contradicted_share(), step.message.c_str());
    std::fflush(stdout);  // a log or a pipe shows each trial as it ends
  }
  progress.Finish();
  const bool interrupted = StopRequested();
  if (interrupted) {
    std::fprintf(
        stderr, "ceilsim relocalize-bench: stopped by %s after %d of %d trials; summary of those\n",
        StopSignal() == SIGINT ? "SIGINT" : "SIGTERM", done, trials);
    if (done == 0) return 128 + StopSignal();
  }
  trials = done;
  std::printf("\n  | metric                                   | value   | target  |\n");
  std::printf("  |------------------------------------------|---------|---------|\n");
  std::printf("  | relocalized within %2d frames (<0.1 m, <3 deg) | %5.1f %% | >= 95 %% |\n",
              frames_max, 100.0 * ok / trials);
  std::printf("  | found at all                             | %5.1f %% |         |\n",
              100.0 * found_any / trials);
  std::printf("  | wrong found (error > 0.5 m)              | %5.1f %% | <= 1 %%  |\n",
              100.0 * wrong / trials);
  std::printf("  | compute per trial, median                | %5.0f ms | <= 1000 |\n",
              Percentile(compute_ms, 0.5));
  std::printf("  | compute per trial, p90                   | %5.0f ms |         |\n",
              Percentile(compute_ms, 0.9));
  std::printf("  | error when found, median / p90 (m, deg)  | %.3f / %.3f, %.2f / %.2f |\n",
              Percentile(post_icp_errors, 0.5), Percentile(post_icp_errors, 0.9),
              Percentile(post_icp_turns, 0.5), Percentile(post_icp_turns, 0.9));
  std::printf("  | same before ICP                          | %.3f / %.3f, %.2f / %.2f |\n",
              Percentile(pre_icp_errors, 0.5), Percentile(pre_icp_errors, 0.9),
              Percentile(pre_icp_turns, 0.5), Percentile(pre_icp_turns, 0.9));
  std::printf("  | beams at the true pose: explained         | %5.1f %% |         |\n",
              100 * truth_beams.explained_share());
  std::printf("  | beams at the true pose: contradicted     | %5.1f %% |         |\n",
              100 * truth_beams.contradicted_share());
  std::printf("  | frames used, median / p90                | %.0f / %.0f   |         |\n",
              Percentile(frames_used, 0.5), Percentile(frames_used, 0.9));
  if (!setup.out.empty()) {
    JsonObject m;
    m.Add("world", s.world)
        .Add("seed", (long long)seed)
        .Add("trials", trials)
        .Add("frames_max", frames_max)
        .Add("map_points", map_points.size())
        .Add("relocalized", double(ok) / trials)
        .Add("found", double(found_any) / trials)
        .Add("wrong_found", double(wrong) / trials)
        .Add("error_found_median_m", Percentile(post_icp_errors, 0.5))
        .Add("error_found_p90_m", Percentile(post_icp_errors, 0.9))
        .Add("yaw_error_found_median_deg", Percentile(post_icp_turns, 0.5))
        .Add("frames_used_median", Percentile(frames_used, 0.5))
        .Add("frames_used_p90", Percentile(frames_used, 0.9))
        .Add("timing_ms.compute_median", Percentile(compute_ms, 0.5))
        .Add("timing_ms.compute_p90", Percentile(compute_ms, 0.9))
        .Add("interrupted", interrupted);
    WriteFileAtomically(setup.out + "/metrics.json", m.Dump() + "\n");
    std::printf("  wrote           %s/metrics.json\n", setup.out.c_str());
  }
  return interrupted ? 128 + StopSignal() : 0;
}

const VerbRegistration kRelocalizeBench{
    {"relocalize-bench",
     [](CLI::App& sub) {
       auto setup = std::make_shared<BenchSetup>();
       setup->world = "default";
       auto trials = std::make_shared<int>(100);
       auto seed = std::make_shared<uint64_t>(1);
       auto frames = std::make_shared<int>(10);
       auto turn = std::make_shared<double>(36.0);
       auto cache = std::make_shared<std::string>();
       auto verbose = std::make_shared<bool>(false);
       auto min_frames = std::make_shared<int>(0);
       sub.add_option_function<std::string>(
           "--world",
           [setup](const std::string& w) { setup->world = w, setup->world_given = true; },
           "World YAML, or 'default' (mapped by its tour); default: the scenario's, else default");
       sub.add_option("--scenario", setup->scenario,
                      "Scenario YAML: camera, noise, map, robot, world and seed (default: the "
                      "default scenario)");
       sub.add_option("--out", setup->out, "Write metrics.json into this directory");
       sub.add_option("--trials", *trials, "Number of seeded random kidnaps")
           ->capture_default_str();
       sub.add_option_function<uint64_t>(
           "--seed", [setup, seed](uint64_t v) { *seed = v, setup->seed_given = true; },
           "Seed of the kidnaps and of the particle filter (default: the scenario's, else 1)");
       sub.add_option("--frames", *frames, "Frames allowed per trial")->capture_default_str();
       sub.add_option("--turn", *turn, "Degrees turned in place between frames")
           ->capture_default_str();
       sub.add_option("--map-cache", *cache,
                      "PLY file: read the mapped world from it if it exists, else write it");
       sub.add_flag("--verbose", *verbose, "Print every frame's best hypothesis against the truth");
       sub.add_option("--min-frames", *min_frames,
                      "Frames before 'found' may be declared (0: the relocalizer's default)");
       return [=] {
         return Bench(*setup, *trials, *seed, *frames, *turn, *cache, *verbose, *min_frames);
       };
     },
     "Kidnap the robot on a fully mapped world and measure global relocalization"}};

}  // namespace
}  // namespace ceilsim::cli
#endif  // CEILSIM_HAS_RELOCALIZATION
