#pragma once
// Path planning on the occupancy grid: A* (Hart, Nilsson & Raphael 1968), 8-connected, with the
// octile distance as the (admissible, consistent) heuristic; and the same costs as a Dijkstra
// field from one start for choosing among many goals.
//
// A cell is traversable when it is known free and its clearance exceeds robot_radius +
// safety_margin (the hard inflation). Cells with clearance below robot_radius +
// inflation_margin cost more (the soft inflation keeps the path off the walls):
//   cost(step) = length * (1 + inflation_cost * (r_soft - clearance) / (r_soft - r_hard)).
// Diagonal steps may not cut the corner of a non-traversable cell.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ceilsim/navigation/clearance.h"
#include "ceilsim/navigation/occupancy_grid.h"

namespace ceilsim {

struct PlannerOptions {
  double robot_radius = 0.2;      // m
  double safety_margin = 0.05;    // m: hard inflation = robot_radius + safety_margin
  double inflation_margin = 0.2;  // m: soft inflation up to robot_radius + inflation_margin
  double inflation_cost = 4.0;    // extra cost factor at the hard inflation's edge
  // Throws InputError naming `what`, the field and the value.
  void Validate(const std::string& what = "planner") const;
  double HardRadius() const { return robot_radius + safety_margin; }
  double SoftRadius() const { return robot_radius + inflation_margin; }
  // The clearance cap needed for these options.
  double ClearanceCap() const { return SoftRadius() + 0.05; }
};

struct Path {
  bool found = false;
  std::vector<GridCell> cells;  // start .. goal
  double length = 0.0;          // metres, geometric (octile steps)
  double cost = 0.0;            // with the inflation penalty
};

bool Traversable(const OccupancyGrid& grid, const Clearance& clearance, const PlannerOptions& o,
                 GridCell c);

// Plans from start to goal. The start may be non-traversable (the robot is where it is); the
// goal must be traversable: a goal outside the grid, in an occupied cell or within the robot's
// inflated radius of one throws InputError naming the cell. Returns found = false when no path.
Path PlanPath(const OccupancyGrid& grid, const Clearance& clearance, GridCell start, GridCell goal,
              const PlannerOptions& options);

// Path cost from start to every cell (infinity where unreachable), same rules as PlanPath;
// `parent` (optional) receives each reached cell's predecessor index (or -1).
std::vector<double> PathCosts(const OccupancyGrid& grid, const Clearance& clearance, GridCell start,
                              const PlannerOptions& options,
                              std::vector<long long>* parent = nullptr,
                              std::vector<double>* lengths = nullptr);

// The same Dijkstra, calling settled(index, cost) for every cell it settles, in order of cost,
// and stopping as soon as that returns true (a search bounded by what the caller needs; the
// explorer stops once no frontier can beat the best one found). Costs of cells not settled are
// not final. Outputs are optional.
void PathCostsUntil(const OccupancyGrid& grid, const Clearance& clearance, GridCell start,
                    const PlannerOptions& options,
                    const std::function<bool(size_t, double)>& settled, std::vector<double>* costs,
                    std::vector<long long>* parent = nullptr,
                    std::vector<double>* lengths = nullptr);
// The path to a settled cell from a search's parents (found = false when it was not reached).
Path PathTo(const OccupancyGrid& grid, GridCell goal, const std::vector<double>& costs,
            const std::vector<long long>& parent, const std::vector<double>& lengths);

// Octile distance in cells: max + (sqrt 2 - 1) min of |dx|, |dy|.
double OctileDistance(GridCell a, GridCell b);

}  // namespace ceilsim
