#include "ceilsim/explore/coverage.h"

#include <algorithm>
#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim {

CoverageScorer::CoverageScorer(const World& w, const PlanarPose& start, double radius)
    : scale_(w.scale) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw InputError("coverage: robot radius " + std::to_string(radius) + " m must be > 0");
  const int cols = w.cols, rows = w.rows;
  const size_t n = size_t(cols) * rows;
  // 1. Centre cells where the disc hits a wall cell's square, an object's box or the grid edge.
  std::vector<uint8_t> blocked(n, 0);
  const int reach = int(std::ceil(radius / w.scale)) + 1;
  auto stamp_box = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2i lo = w.CellOf(a.x() - radius, a.y() - radius),
                          hi = w.CellOf(b.x() + radius, b.y() + radius);
    for (int iy = std::max(0, lo.y()); iy <= std::min(rows - 1, hi.y()); ++iy)
      for (int ix = std::max(0, lo.x()); ix <= std::min(cols - 1, hi.x()); ++ix) {
        const Eigen::Vector2d c = w.CellMin(ix, iy) + Eigen::Vector2d::Constant(w.scale / 2);
        const double ex = std::max({a.x() - c.x(), 0.0, c.x() - b.x()});
        const double ey = std::max({a.y() - c.y(), 0.0, c.y() - b.y()});
        if (ex * ex + ey * ey < radius * radius) blocked[size_t(iy) * cols + ix] = 1;
      }
  };
  for (int iy = 0; iy < rows; ++iy)
    for (int ix = 0; ix < cols; ++ix) {
      if (!w.IsWall(ix, iy)) continue;
      const bool border = !w.IsWall(ix + 1, iy) || !w.IsWall(ix - 1, iy) || !w.IsWall(ix, iy + 1) ||
                          !w.IsWall(ix, iy - 1);
      if (border)
        stamp_box(w.CellMin(ix, iy), w.CellMin(ix, iy) + Eigen::Vector2d(w.scale, w.scale));
      else
        blocked[size_t(iy) * cols + ix] = 1;
    }
  for (const VoxelObject& o : w.objects) stamp_box(o.position.head<2>(), o.Max().head<2>());
  for (int iy = 0; iy < rows; ++iy)
    for (int ix = 0; ix < cols; ++ix) {
      const Eigen::Vector2d c =
          w.CellMin(ix, iy) + Eigen::Vector2d::Constant(w.scale / 2) - w.origin;
      const Eigen::Vector2d e = w.Extent();
      if (std::min({c.x(), c.y(), e.x() - c.x(), e.y() - c.y()}) < radius)
        blocked[size_t(iy) * cols + ix] = 1;
    }
  // 2. Flood fill of the centre cells from the start.
  const Eigen::Vector2i s = w.CellOf(start.x, start.y);
  if (!w.InGrid(s.x(), s.y()) || blocked[size_t(s.y()) * cols + s.x()])
    throw InputError("coverage: start " + std::to_string(start.x) + "," + std::to_string(start.y) +
                     " is not free for a robot of radius " + std::to_string(radius) + " m");
  std::vector<uint8_t> centre(n, 0);
  std::vector<Eigen::Vector2i> stack{s};
  centre[size_t(s.y()) * cols + s.x()] = 1;
  while (!stack.empty()) {
    const Eigen::Vector2i c = stack.back();
    stack.pop_back();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = c.x() + dx, y = c.y() + dy;
        if (x < 0 || y < 0 || x >= cols || y >= rows) continue;
        const size_t i = size_t(y) * cols + x;
        if (blocked[i] || centre[i]) continue;
        centre[i] = 1;
        stack.push_back({x, y});
      }
  }
  // 3. Dilate by the radius (centre distance), keeping free cells.
  reachable_.assign(n, 0);
  for (int iy = 0; iy < rows; ++iy)
    for (int ix = 0; ix < cols; ++ix) {
      if (!centre[size_t(iy) * cols + ix]) continue;
      const bool edge = ix == 0 || iy == 0 || ix == cols - 1 || iy == rows - 1 ||
                        !centre[size_t(iy) * cols + ix + 1] ||
                        !centre[size_t(iy) * cols + ix - 1] ||
                        !centre[size_t(iy + 1) * cols + ix] || !centre[size_t(iy - 1) * cols + ix];
      if (!edge) {
        reachable_[size_t(iy) * cols + ix] = 1;
        continue;
      }
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const int x = ix + dx, y = iy + dy;
          if (!w.InGrid(x, y) || w.IsWall(x, y)) continue;
          if (double(dx * dx + dy * dy) * w.scale * w.scale > radius * radius) continue;
          reachable_[size_t(y) * cols + x] = 1;
        }
    }
  for (int iy = 0; iy < rows; ++iy)
    for (int ix = 0; ix < cols; ++ix)
      if (reachable_[size_t(iy) * cols + ix])
        cells_.push_back(w.CellMin(ix, iy) + Eigen::Vector2d::Constant(w.scale / 2));
}

double CoverageScorer::Score(const OccupancyGrid& grid) const {
  if (cells_.empty()) return 0.0;
  size_t known = 0;
  for (const Eigen::Vector2d& c : cells_) known += grid.StateAt(c.x(), c.y()) == CellState::kFree;
  return double(known) / double(cells_.size());
}

CoverageScorer::Breakdown CoverageScorer::Classify(const OccupancyGrid& grid) const {
  Breakdown b;
  for (const Eigen::Vector2d& c : cells_) {
    const CellState s = grid.StateAt(c.x(), c.y());
    (s == CellState::kFree ? b.free : s == CellState::kOccupied ? b.occupied : b.unknown)++;
  }
  return b;
}

}  // namespace ceilsim
