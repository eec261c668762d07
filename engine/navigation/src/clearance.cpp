#include "ceilsim/navigation/clearance.h"

#include <algorithm>
#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim {

Clearance Clearance::Compute(const OccupancyGrid& grid, double max_distance) {
  if (!(max_distance > 0) || !std::isfinite(max_distance))
    throw InputError("clearance: max_distance = " + std::to_string(max_distance) + " m must be > 0");
  Clearance c;
  c.cols_ = grid.cols();
  c.rows_ = grid.rows();
  c.max_ = max_distance;
  c.d_.assign(size_t(c.cols_) * c.rows_, float(max_distance));
  const double res = grid.resolution();
  const int reach = int(std::ceil(max_distance / res)) + 1;
  const GridCell lo = grid.touched_lo(), hi = grid.touched_hi();
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) {
      if (grid.State({x, y}) != CellState::kOccupied) continue;
      for (int dy = -reach; dy <= reach; ++dy) {
        const int ty = y + dy;
        if (ty < 0 || ty >= c.rows_) continue;
        // Distance from a cell centre to the occupied square: (|d| - 1/2) cells per axis, >= 0.
        const double ey = std::max(0.0, std::abs(dy) - 0.5) * res;
        for (int dx = -reach; dx <= reach; ++dx) {
          const int tx = x + dx;
          if (tx < 0 || tx >= c.cols_) continue;
          const double ex = std::max(0.0, std::abs(dx) - 0.5) * res;
          float& d = c.d_[size_t(ty) * c.cols_ + tx];
          const float v = float(std::sqrt(ex * ex + ey * ey));
          if (v < d) d = v;
        }
      }
    }
  return c;
}

}  // namespace ceilsim
