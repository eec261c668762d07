#pragma once
// Coverage against the ground truth (scoring only; the explorer never sees it). The reachable
// free floor is every free world cell a disc of the robot's radius can touch when its centre
// moves from the start through positions where the disc is free (8-connected flood fill of
// the centre cells, then dilated by the radius). Coverage is the share of those cells whose
// centre lies in a cell the robot's grid marks kFree.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ceilsim/navigation/occupancy_grid.h"
#include "ceilsim/robot/robot.h"
#include "ceilsim/world/world.h"

namespace ceilsim {

class CoverageScorer {
 public:
  // Throws InputError when the radius is not positive or the start is not free for the disc.
  CoverageScorer(const World& world, const PlanarPose& start, double robot_radius);

  double Score(const OccupancyGrid& grid) const;
  // How the reachable cells are labelled in the grid (the misses split into never seen and
  // marked occupied: exploration left them out, or the estimate's drift moved a wall there).
  struct Breakdown {
    size_t free = 0, occupied = 0, unknown = 0;
  };
  Breakdown Classify(const OccupancyGrid& grid) const;
  size_t reachable_cells() const { return cells_.size(); }
  double reachable_area() const { return double(cells_.size()) * scale_ * scale_; }
  // Row-major world cells (iy * cols + ix), 1 = reachable free floor.
  const std::vector<uint8_t>& reachable() const { return reachable_; }

 private:
  std::vector<uint8_t> reachable_;
  std::vector<Eigen::Vector2d> cells_;  // centres of the reachable floor cells
  double scale_ = 0;
};

}  // namespace ceilsim
