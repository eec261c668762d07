#pragma once
// Frontiers (Yamauchi 1997, "A frontier-based approach for autonomous exploration"): free cells
// with an unknown 4-neighbour, grouped into 8-connected frontiers.
#include <Eigen/Core>
#include <vector>

#include "ceilsim/navigation/occupancy_grid.h"

namespace ceilsim {

struct Frontier {
  std::vector<GridCell> cells;                        // in grid scan order of discovery
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // world x, y, mean of the cell centres
  double Length(double resolution) const { return double(cells.size()) * resolution; }
};

bool IsFrontierCell(const OccupancyGrid& grid, GridCell c);

// Every frontier with at least min_cells cells, ordered by their first cell in row-major scan
// (south row first, west to east): deterministic.
std::vector<Frontier> FindFrontiers(const OccupancyGrid& grid, int min_cells = 1);

}  // namespace ceilsim
