#pragma once
// Frontier exploration (docs/navigation.md): the robot builds an occupancy grid from its own
// map and measurements, picks the frontier with the best trade-off of path length and size,
// plans with A* and follows the path in small steps (one measurement after each so that ICP
// stays locked), re-planning as the map grows, until no reachable frontier is left.
//
// It decides from what the robot knows only: robot().Estimate(), map(), last_points_world(),
// the bump count. It never reads true_pose() or world().
#include <string>
#include <vector>

#include "ceilsim/core/pose.h"
#include "ceilsim/navigation/astar.h"
#include "ceilsim/navigation/clearance.h"
#include "ceilsim/navigation/frontier.h"
#include "ceilsim/navigation/occupancy_grid.h"
#include "ceilsim/robot/robot.h"

namespace ceilsim {

class Simulation;

struct ExploreOptions {
  OccupancyGridOptions grid;
  PlannerOptions planner;                   // robot_radius is replaced by the scenario's
  double drive_margin = 0.02;               // m: a drive step keeps clearance > radius + this
  double step_distance = 0.1;               // m, <= 0.1
  double step_turn = Deg2Rad(10.0);         // rad, <= 10 deg
  double heading_tolerance = Deg2Rad(6.0);  // turn in place first when the heading is off more
  double lookahead = 0.25;                  // m along the path
  double goal_tolerance = 0.12;             // m
  double view_distance = 0.8;               // m: goal cells are within this of the frontier
  double visited_radius = 0.3;              // m: no new goal this near a goal already reached
  int min_frontier_cells = 4;
  double gain_weight = 1.0;                 // m of path traded for 1 m of frontier
  double gain_cap = 3.0;                    // m of frontier counted at most
  int replan_every = 10;                    // steps
  int max_steps = 6000;
  bool initial_spin = true;                 // one full turn in place before the first plan
  // Also mark the map's points in the band as obstacles at each re-plan. Off by default: map
  // points carry no ray, so each wall face on a cell border would also block the free cell in
  // front of it (about 2.5 % of the default world's floor); the measured points are the same
  // surfaces, with their rays.
  bool obstacles_from_map = false;
  // Throws InputError naming `what`, the field and the value.
  void Validate(const std::string& what = "explore") const;
};

class Explorer {
 public:
  // Measures once (the first view). Throws InputError on bad options.
  Explorer(Simulation& sim, const ExploreOptions& options);

  // Plans if needed and applies one motion (followed by a measurement). Returns false when
  // exploration has finished (no reachable frontier, or max_steps) without moving.
  bool Step();
  bool finished() const { return finished_; }
  const std::string& stop_reason() const { return stop_reason_; }
  int steps() const { return steps_; }
  int replans() const { return replans_; }

  const OccupancyGrid& grid() const { return grid_; }
  const Clearance& clearance() const { return clearance_; }
  const std::vector<Frontier>& frontiers() const { return frontiers_; }
  const Path& plan() const { return path_; }
  bool has_goal() const { return has_goal_; }
  GridCell goal() const { return goal_; }
  const ExploreOptions& options() const { return options_; }

 private:
  void Observe();
  void RebuildObstacles();
  bool Replan(bool keep_goal);
  bool ChooseGoal(GridCell start);
  bool SafeDrive(const PlanarPose& from, double distance) const;
  bool TurnToward(double heading);
  bool NearVisited(const Eigen::Vector2d& p) const;
  void Move(bool drive, double amount);

  Simulation& sim_;
  ExploreOptions options_;
  OccupancyGrid grid_;
  Clearance clearance_;
  std::vector<Frontier> frontiers_;
  // Goals reached (or given up): no goal is chosen within visited_radius of one again, so a
  // frontier that cannot be seen from there is tried from elsewhere or dropped.
  std::vector<Eigen::Vector2d> visited_;
  Path path_;
  size_t path_pos_ = 0;
  bool has_goal_ = false, facing_ = false;
  GridCell goal_{};
  Eigen::Vector2d goal_look_ = Eigen::Vector2d::Zero();  // where to look on arrival
  int spin_left_ = 0;
  int steps_ = 0, since_plan_ = 0, replans_ = 0, blocked_ = 0;
  bool finished_ = false;
  std::string stop_reason_;
};

}  // namespace ceilsim
