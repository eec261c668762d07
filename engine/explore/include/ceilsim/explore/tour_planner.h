#pragma once
// A tour through a world's reachable free floor, planned on the TRUE map (docs/navigation.md
// "Planned tour"): the experimenter's script, like a scenario's motions, not the robot's
// knowledge. `ceilsim run --world FILE` drives it so that localization and mapping can be scored
// on any building without writing motions.
//
// 1. The world (walls and object footprints) is drawn into an OccupancyGrid of `resolution`;
//    a cell is traversable when its clearance exceeds radius + safety_margin.
// 2. Waypoints: the floor is cut into squares of `spacing`; every piece of reachable floor in a
//    square (a connected component of its traversable cells: two rooms on either side of a wall
//    are two pieces) gets one waypoint, its cell of largest clearance. So every room or region
//    the robot can reach is visited, however small.
// 3. Order: from the start, always on to the nearest unvisited waypoint by path cost (Dijkstra
//    with the planner's soft inflation, stopped at the first waypoint it settles), then back to
//    the start.
// 4. Motions: each cell path is cut into straight segments whose every point keeps the hard
//    clearance (line of sight); per segment a turn onto it and a drive along it.
#include <string>
#include <vector>

#include "ceilsim/navigation/astar.h"
#include "ceilsim/robot/robot.h"
#include "ceilsim/sim/scenario.h"
#include "ceilsim/world/world.h"

namespace ceilsim {

struct TourOptions {
  double resolution = 0.05;  // m, the planning grid
  double spacing = 4.0;      // m, the side of the waypoint squares (half the camera's 8 m range)
  // Cells nearer a wall than radius + safety_margin are not driven through; paths keep off the
  // walls up to radius + inflation_margin (PlannerOptions). More than the explorer's margins:
  // the tour has the whole map and can afford the middle of a corridor.
  double safety_margin = 0.1;     // m
  double inflation_margin = 0.4;  // m
  // Throws InputError naming `what`, the field and the value.
  void Validate(const std::string& what = "tour") const;
};

struct PlannedTour {
  std::vector<Motion> motions;        // turns and drives, not yet split into steps
  std::vector<PlanarPose> waypoints;  // in the order visited (the start not included)
  double length_m = 0.0;              // driven
  double turned_rad = 0.0;            // sum of |turn|
  double reachable_m2 = 0.0;          // traversable cells reachable from the start, m^2
  double free_m2 = 0.0;               // free cells of the planning grid, m^2
};

// Plans the tour from `start` for a robot of `robot_radius`. Throws InputError when the start is
// inside a wall or too near one (naming the pose) or when the options are bad.
PlannedTour PlanTour(const World& world, const PlanarPose& start, double robot_radius,
                     const TourOptions& options = {});

}  // namespace ceilsim
