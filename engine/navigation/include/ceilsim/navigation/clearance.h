#pragma once
// Clearance: for every cell, the distance from its centre to the nearest occupied cell (the
// nearest point of that cell's square), capped at max_distance. Inflating obstacles by a radius
// r is then "clearance <= r".
#include <vector>

#include "ceilsim/navigation/occupancy_grid.h"

namespace ceilsim {

class Clearance {
 public:
  Clearance() = default;
  // Stamps a disc of max_distance around each occupied cell (exact Euclidean distance within
  // the cap). Throws InputError for max_distance <= 0.
  static Clearance Compute(const OccupancyGrid& grid, double max_distance);

  double At(GridCell c) const {
    return c.x >= 0 && c.y >= 0 && c.x < cols_ && c.y < rows_ ? double(d_[size_t(c.y) * cols_ + c.x]) : 0.0;
  }
  double max_distance() const { return max_; }

 private:
  int cols_ = 0, rows_ = 0;
  double max_ = 0;
  std::vector<float> d_;
};

}  // namespace ceilsim
