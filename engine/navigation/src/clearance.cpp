#include "ceilsim/navigation/clearance.h"

#include <algorithm>
#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim {

Clearance Clearance::Compute(const OccupancyGrid& grid, double max_distance) {
  if (!(max_distance > 0) || !std::isfinite(max_distance))
    throw InputError("clearance: max_distance = " + std::to_string(max_distance) +
                     " m must be > 0");
  Clearance c;
  c.cols_ = grid.cols();
  c.rows_ = grid.rows();
  c.max_ = max_distance;
  c.d_.assign(size_t(c.cols_) * c.rows_, float(max_distance));
  c.Stamp(grid, grid.touched_lo(), grid.touched_hi(), {0, 0}, {c.cols_ - 1, c.rows_ - 1});
  return c;
}

void Clearance::Stamp(const OccupancyGrid& grid, GridCell lo, GridCell hi, GridCell tlo,
                      GridCell thi) {
  const double res = grid.resolution();
  const int reach = int(std::ceil(max_ / res)) + 1;
  lo = {std::max(lo.x, 0), std::max(lo.y, 0)};
  hi = {std::min(hi.x, cols_ - 1), std::min(hi.y, rows_ - 1)};
  tlo = {std::max(tlo.x, 0), std::max(tlo.y, 0)};
  thi = {std::min(thi.x, cols_ - 1), std::min(thi.y, rows_ - 1)};
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) {
      if (grid.State({x, y}) != CellState::kOccupied) continue;
      for (int dy = -reach; dy <= reach; ++dy) {
        const int ty = y + dy;
        if (ty < tlo.y || ty > thi.y) continue;
        // Distance from a cell centre to the occupied square: (|d| - 1/2) cells per axis, >= 0.
        const double ey = std::max(0.0, std::abs(dy) - 0.5) * res;
        for (int dx = -reach; dx <= reach; ++dx) {
          const int tx = x + dx;
          if (tx < tlo.x || tx > thi.x) continue;
          const double ex = std::max(0.0, std::abs(dx) - 0.5) * res;
          float& d = d_[size_t(ty) * cols_ + tx];
          const float v = float(std::sqrt(ex * ex + ey * ey));
          if (v < d) d = v;
        }
      }
    }
}

void Clearance::Update(const OccupancyGrid& grid, GridCell lo, GridCell hi) {
  if (cols_ != grid.cols() || rows_ != grid.rows()) {
    *this = Compute(grid, max_);
    return;
  }
  if (lo.x > hi.x || lo.y > hi.y) return;
  // A cell's clearance depends on the occupied cells within reach of it only.
  const int reach = int(std::ceil(max_ / grid.resolution())) + 1;
  const GridCell tlo{std::max(0, lo.x - reach), std::max(0, lo.y - reach)};
  const GridCell thi{std::min(cols_ - 1, hi.x + reach), std::min(rows_ - 1, hi.y + reach)};
  for (int y = tlo.y; y <= thi.y; ++y)
    std::fill(d_.begin() + std::ptrdiff_t(size_t(y) * cols_ + tlo.x),
              d_.begin() + std::ptrdiff_t(size_t(y) * cols_ + thi.x + 1), float(max_));
  Stamp(grid, {tlo.x - reach, tlo.y - reach}, {thi.x + reach, thi.y + reach}, tlo, thi);
}

}  // namespace ceilsim
