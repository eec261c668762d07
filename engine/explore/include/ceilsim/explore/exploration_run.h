#pragma once
// Runs an Explorer on a Simulation to the end, scoring coverage against the ground truth
// every few steps (CoverageScorer), and a start pose for worlds without one.
#include <functional>
#include <string>
#include <vector>

#include "ceilsim/explore/coverage.h"
#include "ceilsim/explore/explorer.h"

namespace ceilsim {

class Simulation;

struct CoverageSample {
  int step = 0;
  double path_length_m = 0.0;                          // true distance driven
  double coverage = 0.0;                               // 0 .. 1
  double time_s = 0.0;                                 // wall time since the start
  double position_error_m = 0.0, yaw_error_deg = 0.0;  // |estimate - truth| (scoring only)
};

struct ExploreResult {
  double coverage = 0.0;
  int bumps = 0;
  double path_length_m = 0.0;
  int steps = 0;
  int replans = 0;
  ExploreMotions motions;
  double time_s = 0.0;
  std::string stop_reason;
  // At the stop: the frontiers the explorer still knew (none reachable when it stopped with "no
  // reachable frontier": behind gaps narrower than the robot, or seen where it cannot stand).
  int frontiers_left = 0;
  size_t frontier_cells_left = 0;
  // The explorer's grid at the end: cells a side, its extent in metres and how often it grew.
  int grid_cols = 0, grid_rows = 0, grid_growths = 0;
  double reachable_area_m2 = 0.0;
  double final_position_error_m = 0.0;  // |estimate - truth| at the end (scoring only)
  double worst_position_error_m = 0.0;  // the largest |estimate - truth| after any step
  // Lost while exploring (Explorer::lost_episodes), with the true error when it became lost
  // and after it relocalized (scoring only).
  struct Lost {
    ExploreLostEpisode episode;
    double error_at_lost_m = 0.0;
    double error_after_m = -1.0, yaw_error_after_deg = -1.0;  // -1: not relocalized
  };
  std::vector<Lost> lost_log;
  int lost_episodes() const { return int(lost_log.size()); }
  int relocalized() const;
  int resumed() const;  // episodes not relocalized after which exploration resumed
  // The reachable floor the grid misses at the end: never seen, or marked occupied.
  double missed_unknown_m2 = 0.0, missed_occupied_m2 = 0.0;
  // Where each bump happened: the step, the true pose and the estimate then (scoring only).
  struct Bump {
    int step = 0;
    PlanarPose truth, estimate;
  };
  std::vector<Bump> bump_log;
  std::vector<CoverageSample> samples;  // every sample_every steps and at the end
};

// Explores until the explorer stops, or `stop` (asked before each step) says so: then
// stop_reason is "interrupted". at_end sees the explorer and the scorer last. Throws
// InputError on bad options.
ExploreResult RunExploration(
    Simulation& sim, const ExploreOptions& options, int sample_every = 10,
    const std::function<void(const CoverageSample&)>& progress = {},
    const std::function<void(const Explorer&, const CoverageScorer&)>& at_end = {},
    const std::function<bool()>& stop = {});

// A start for a world without one (setup, not a decision of the robot): the free cell with the
// largest clearance, nearest the world's centre among equals. Throws InputError when no cell
// fits a disc of the radius.
PlanarPose ChooseExploreStart(const World& world, double robot_radius);

}  // namespace ceilsim
