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
  // Brings it up to date after the cells in [lo, hi] changed (OccupancyGrid::TakeDirty): only
  // the cells within max_distance of the box are recomputed, from the occupied cells within
  // max_distance of those. A grid of another size (it grew) is computed whole.
  void Update(const OccupancyGrid& grid, GridCell lo, GridCell hi);

  double At(GridCell c) const {
    return c.x >= 0 && c.y >= 0 && c.x < cols_ && c.y < rows_
               ? double(d_[size_t(c.y) * cols_ + c.x])
               : 0.0;
  }
  double max_distance() const { return max_; }

 private:
  // Stamps the occupied cells in [lo, hi] onto the cells in [tlo, thi].
  void Stamp(const OccupancyGrid& grid, GridCell lo, GridCell hi, GridCell tlo, GridCell thi);
  int cols_ = 0, rows_ = 0;
  double max_ = 0;
  std::vector<float> d_;
};

}  // namespace ceilsim
