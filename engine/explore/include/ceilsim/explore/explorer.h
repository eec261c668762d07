#pragma once
// Frontier exploration (docs/navigation.md): the robot builds an occupancy grid from its own
// map and measurements, picks the frontier with the best trade-off of path length and size,
// plans with A* and follows the path in small steps (one measurement after each so that ICP
// stays locked), re-planning as the map grows, until no reachable frontier is left.
//
// It decides from what the robot knows only: robot().Estimate(), map(), last_points_world(),
// the bump count. It never reads true_pose() or world().
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "ceilsim/core/pose.h"
#include "ceilsim/navigation/astar.h"
#include "ceilsim/navigation/clearance.h"
#include "ceilsim/navigation/frontier.h"
#include "ceilsim/navigation/occupancy_grid.h"
#include "ceilsim/navigation/ray_vote.h"
#include "ceilsim/robot/robot.h"
#include "ceilsim/sim/relocalization_loop.h"

namespace ceilsim {

class Simulation;

struct ExploreOptions {
  // The grid grows with what the robot sees (no fixed extent: a building of any size).
  OccupancyGridOptions grid = [] {
    OccupancyGridOptions g;
    g.grow = true;
    return g;
  }();
  PlannerOptions planner;                   // robot_radius is replaced by the scenario's
  double drive_margin = 0.02;               // m: a drive step keeps clearance > radius + this
  double step_distance = 0.1;               // m, <= 0.1
  double step_turn = Deg2Rad(10.0);         // rad, <= 10 deg
  double heading_tolerance = Deg2Rad(6.0);  // turn in place first when the heading is off more
  double lookahead = 0.25;                  // m along the path
  // Line-of-sight pursuit: the robot heads for the farthest path cell up to this far that a
  // straight line over traversable cells reaches, so it turns at the path's corners only (an
  // A* path on 8 neighbours zig-zags, and every turn adds odometry yaw error).
  double max_lookahead = 1.5;             // m, >= lookahead
  double face_tolerance = Deg2Rad(20.0);  // on arrival, turn until the frontier is this near ahead
  double turn_weight = 0.2;               // m of path traded for 1 rad of turn towards a goal
  double goal_tolerance = 0.12;           // m
  double view_distance = 0.8;             // m: goal cells are within this of the frontier
  double visited_radius = 0.3;            // m: no new goal this near a goal already reached
  int min_frontier_cells = 4;
  double gain_weight = 1.0;  // m of path traded for 1 m of frontier
  double gain_cap = 3.0;     // m of frontier counted at most
  int replan_every = 10;     // steps
  // The last few frames' obstacle points (in the band), kept apart from the grid: they lie where
  // the current estimate puts them, however far it has drifted since the frames that built the
  // grid, so a drive that would bring the disc within drive_margin of one (seen in at least
  // recent_min_count frames) is refused and its cell becomes an obstacle of the grid.
  int recent_frames = 20;
  int recent_min_count = 2;
  // Such a cell blocks only when the rays of the same frames do not outvote it (ray_vote.h):
  // more than recent_pass_ratio times as many rays crossed it (ending at least
  // recent_pass_beyond m past it) as points stood in it. The sensor's lateral noise puts a
  // door jamb's range on neighbouring rays, a few cm into the opening; learnt for good, those
  // points closed a 0.6 m door behind the robot (docs/navigation.md, 2026-12-22: 200-500 rays
  // a point there). A cell holding a real corner has rays through its free part too (1.6-5.4
  // a point measured; at the grid's ratio 1 two of them were outvoted and bumped): hence 10.
  bool recent_vote = true;
  double recent_pass_beyond = 0.1;  // m
  double recent_pass_ratio = 10.0;
  int max_steps = 6000;
  // No stall (docs/navigation.md "No stall"): a goal whose remaining path has not shortened by
  // progress_distance in progress_steps steps is abandoned (dropped like a reached one), and
  // exploration stops with "stuck" after stuck_turns turns in a row with no safe drive.
  int progress_steps = 150;
  double progress_distance = 0.1;  // m
  int stuck_turns = 36;
  // On arrival the robot faces the frontier cell its goal was chosen to see; when that part of
  // the frontier is gone (seen on the way) it does not turn at all.
  bool face_only_open = true;
  // A frontier cell still open after the robot has stood at a goal and faced it this many times
  // cannot be resolved by looking (a wall's foot the camera does not see, a slit in a wall): it
  // is dropped from the frontiers. Without this the robot zig-zags along a long corridor to the
  // same wall-side remnants from every goal within view_distance of them.
  int max_frontier_tries = 2;
  bool initial_spin = true;  // one full turn in place before the first plan
  // Also mark the map's points in the band as obstacles at each re-plan. Off by default: map
  // points carry no ray, so each wall face on a cell border would also block the free cell in
  // front of it (about 2.5 % of the default world's floor); the measured points are the same
  // surfaces, with their rays.
  bool obstacles_from_map = false;
  // Being lost (docs/navigation.md "Lost while exploring"): after every frame the explorer's
  // RelocalizationLoop judges it (weak registration whose scan contradicts the map, 3 collapsed
  // registrations in a row, or told lost). While lost the robot does not plan nor drive: the
  // frame that made it lost and every frame of the search stay out of the grid (and, paused by
  // the loop, out of the map), it turns in place and relocalizes against the map it built so
  // far; once found it drops its goal, its recent obstacle points (placed at the wrong
  // estimate) and re-plans from the found pose. A search that finds nothing (the map is
  // partial) resumes from the estimate; the max_unrelocalized-th such episode stops
  // exploration with stop_reason "lost". Off: the explorer never checks (as before).
  bool relocalize = true;
  // The loop's options; one search of 20 frames (not 3) an episode: the searches that failed
  // while exploring failed on what the partial map lacks, which another seed does not change.
  // ceilsim explore sets relocalizer.seed to its --seed.
  RelocalizationLoopOptions relocalization = [] {
    RelocalizationLoopOptions o;
    o.max_searches = 1;
    return o;
  }();
  int max_unrelocalized = 3;
  // Throws InputError naming `what`, the field and the value.
  void Validate(const std::string& what = "explore") const;
};

// What the explorer's motions were: drives, and turns by why it turned.
struct ExploreMotions {
  int drives = 0;
  // Turn steps: the first spin, facing a frontier on arrival, turning onto the path, no safe move.
  int spin = 0, face = 0, pursuit = 0, stuck = 0;
  double turned = 0.0;  // rad, the sum of |turn|
  int turns() const { return spin + face + pursuit + stuck + relocalize; }
  int goals = 0;                      // goals chosen
  int goals_abandoned = 0;            // given up: blocked, or no progress (progress_steps)
  int faces_skipped = 0;              // arrivals whose frontier was already seen: no facing turn
  size_t frontier_cells_dropped = 0;  // at the last plan: cells tried max_frontier_tries times
  int relocalize = 0;                 // recovery turns in place while lost
};

// One time the explorer was lost: the step it became lost at (its frame stayed out of the grid),
// why, and how the search went.
struct ExploreLostEpisode {
  int step = 0;        // explorer step whose frame made it lost
  std::string cause;   // the loop's reason ("scan contradicts the map: ...", "told lost", ...)
  int frames = 0;      // recovery frames (turns in place plus measurement) of the search
  bool found = false;  // relocalized
  // Not relocalized: exploration resumed from the estimate (neither found nor resumed: it
  // stopped with "lost", the max_unrelocalized-th such episode).
  bool resumed = false;
  int found_step = -1;
  PlanarPose found_pose;  // the estimate after relocalizing
};

class Explorer {
 public:
  // Measures once (the first view). Throws InputError on bad options. With
  // options.relocalize the explorer judges every frame with `loop` (the caller's, e.g. the UI's,
  // which then must not run Recover itself while the explorer steps) or, when null, its own.
  Explorer(Simulation& sim, const ExploreOptions& options, RelocalizationLoop* loop = nullptr);
  ~Explorer();

  // Plans if needed and applies one motion (followed by a measurement). Returns false when
  // exploration has finished (no reachable frontier, or max_steps) without moving.
  bool Step();
  // After motions or measurements the explorer did not make (the UI's buttons): adds the last
  // measurement to the grid and re-plans at the next step.
  void Resync();
  bool finished() const { return finished_; }
  const std::string& stop_reason() const { return stop_reason_; }
  int steps() const { return steps_; }
  int replans() const { return replans_; }
  const ExploreMotions& motions() const { return motions_; }
  // At the stop: the frontiers left (none reachable when the stop reason is "no reachable
  // frontier") and their cells.
  int frontiers_left() const { return int(frontiers_.size()); }
  size_t frontier_cells_left() const;

  const OccupancyGrid& grid() const { return grid_; }
  const Clearance& clearance() const { return clearance_; }
  const std::vector<Frontier>& frontiers() const { return frontiers_; }
  const Path& plan() const { return path_; }
  bool has_goal() const { return has_goal_; }
  GridCell goal() const { return goal_; }
  const ExploreOptions& options() const { return options_; }
  // Lost while exploring: every episode so far, and whether it is lost now (relocalizing).
  const std::vector<ExploreLostEpisode>& lost_episodes() const { return lost_; }
  bool relocalizing() const { return loop_ && loop_->state() == LoopState::kLost; }
  const RelocalizationLoop* relocalization_loop() const { return loop_; }

 private:
  void Observe();
  void RebuildObstacles();
  bool Replan(bool keep_goal);
  bool ChooseGoal(GridCell start);
  // A drive of `distance` from `from` is safe when the disc of radius + drive_margin, swept
  // along it, comes no nearer than that to an occupied cell or a recent obstacle point (or, if it
  // starts nearer, does not come any nearer), and its centre stays on known cells. When a
  // recent point blocks it and `learn` is set, its cell becomes an obstacle of the grid.
  bool SafeDrive(const PlanarPose& from, double distance, bool learn = false);
  bool TurnToward(double heading, int ExploreMotions::*reason, double tolerance);
  // Every cell along the segment (sampled every half cell) is traversable.
  bool LineTraversable(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  bool NearVisited(const Eigen::Vector2d& p) const;
  void AddVisited(const Eigen::Vector2d& p);
  void Move(bool drive, double amount, int ExploreMotions::*reason = nullptr);
  // After the grid grew: moves every stored cell index by the grid's shift.
  void FollowGridShift();
  void Abandon();
  // The loop's verdict on the frame just measured: false when it made the robot lost (the frame
  // must not enter the grid).
  bool JudgeFrame();
  // Follows the loop's episodes (new ones, found, given up) into lost_.
  void SyncLost();
  void OnLost();
  void OnRelocalized();
  void Relocalize();  // one recovery frame

  // Band points of the last recent_frames frames, in cells of kRecentCell: how many frames saw
  // each cell.
  static constexpr double kRecentCell = 0.025;  // m
  std::unordered_map<uint64_t, int> recent_;
  std::deque<std::vector<uint64_t>> recent_frames_;
  std::deque<RayFrame> recent_rays_;             // the same frames' rays (recent_vote)
  std::unordered_map<uint64_t, bool> outvoted_;  // RecentOutvoted's answers since the last frame
  int RecentCount(int ix, int iy) const;
  bool RecentOutvoted(int ix, int iy);
  void ClearRecent();
  void OnBump();

  Simulation& sim_;
  ExploreOptions options_;
  OccupancyGrid grid_;
  Clearance clearance_;
  std::vector<Frontier> frontiers_;
  // Goals reached (or given up): no goal is chosen within visited_radius of one again, so a
  // frontier that cannot be seen from there is tried from elsewhere or dropped.
  std::vector<Eigen::Vector2d> visited_;
  std::unordered_map<uint64_t, std::vector<Eigen::Vector2d>> visited_buckets_;
  // Frontier cells (world cells of the grid's resolution) looked at on arrival and still open.
  std::unordered_map<uint64_t, int> tried_;
  uint64_t WorldKey(GridCell c) const;
  void MarkTried();
  void DropTriedFrontiers();
  Path path_;
  size_t path_pos_ = 0;
  bool has_goal_ = false, facing_ = false;
  GridCell goal_{};
  Eigen::Vector2d goal_look_ = Eigen::Vector2d::Zero();  // where to look on arrival
  GridCell look_cell_{};                                 // the frontier cell it is to see
  GridCell shift_seen_{0, 0};                            // the grid's total_shift() we follow
  int goal_steps_ = 0;                                   // steps since the goal last progressed
  double goal_best_length_ = 0.0;                        // the shortest remaining path, m
  int stuck_in_row_ = 0;
  int spin_left_ = 0;
  int steps_ = 0, since_plan_ = 0, replans_ = 0, blocked_ = 0;
  bool finished_ = false;
  std::string stop_reason_;
  ExploreMotions motions_;
  bool trace_ = false;
  std::unique_ptr<RelocalizationLoop> own_loop_;
  RelocalizationLoop* loop_ = nullptr;
  std::vector<ExploreLostEpisode> lost_;
  size_t events_base_ = 0;  // the loop's episodes from before this explorer
  bool measure_after_found_ = false;
};

}  // namespace ceilsim
