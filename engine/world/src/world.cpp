#include "ceilsim/world/world.h"

#include <algorithm>
#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim {

void World::Finalize() {
  const size_t n = size_t(cols) * size_t(rows);
  if (cols <= 0 || rows <= 0 || wall.size() != n)
    throw InputError(source + ": wall grid is empty or has the wrong size");
  if (!floor_offset.empty() && floor_offset.size() != n)
    throw InputError(source + ": floor height map has the wrong size");
  // Chebyshev distance transform, two passes (Rosenfeld & Pfaltz 1966), outside = wall.
  clearance.assign(n, 0);
  const uint16_t kMax = 65535;
  auto at = [&](int ix, int iy) -> uint16_t {
    return InGrid(ix, iy) ? clearance[size_t(iy) * cols + ix] : 0;
  };
  for (int iy = 0; iy < rows; ++iy) {
    for (int ix = 0; ix < cols; ++ix) {
      if (wall[size_t(iy) * cols + ix]) continue;
      int d = kMax;
      d = std::min<int>(d, at(ix - 1, iy) + 1);
      d = std::min<int>(d, at(ix - 1, iy - 1) + 1);
      d = std::min<int>(d, at(ix, iy - 1) + 1);
      d = std::min<int>(d, at(ix + 1, iy - 1) + 1);
      clearance[size_t(iy) * cols + ix] = uint16_t(std::min(d, int(kMax)));
    }
  }
  for (int iy = rows - 1; iy >= 0; --iy) {
    for (int ix = cols - 1; ix >= 0; --ix) {
      if (wall[size_t(iy) * cols + ix]) continue;
      int d = clearance[size_t(iy) * cols + ix];
      d = std::min<int>(d, at(ix + 1, iy) + 1);
      d = std::min<int>(d, at(ix + 1, iy + 1) + 1);
      d = std::min<int>(d, at(ix, iy + 1) + 1);
      d = std::min<int>(d, at(ix - 1, iy + 1) + 1);
      clearance[size_t(iy) * cols + ix] = uint16_t(d);
    }
  }
  floor_min = floor_max = floor;
  if (!floor_offset.empty()) {
    const auto [lo, hi] = std::minmax_element(floor_offset.begin(), floor_offset.end());
    floor_min = floor + *lo;
    floor_max = floor + *hi;
  }
  flat_floor_clearance.clear();
  if (floor_min != floor_max) {
    // The same two-pass transform from the cells whose floor differs from `floor`.
    const uint16_t kFar = 65535;
    flat_floor_clearance.assign(n, 0);
    std::vector<uint16_t>& fc = flat_floor_clearance;
    auto far_at = [&](int ix, int iy) -> int {
      return InGrid(ix, iy) ? fc[size_t(iy) * cols + ix] : kFar;
    };
    for (int iy = 0; iy < rows; ++iy)
      for (int ix = 0; ix < cols; ++ix) {
        const size_t i = size_t(iy) * cols + ix;
        int d = (!wall[i] && FloorAt(ix, iy) != floor) ? 0 : kFar;
        if (d)
          d = std::min({d, far_at(ix - 1, iy) + 1, far_at(ix - 1, iy - 1) + 1,
                        far_at(ix, iy - 1) + 1, far_at(ix + 1, iy - 1) + 1});
        fc[i] = uint16_t(std::min(d, int(kFar)));
      }
    for (int iy = rows - 1; iy >= 0; --iy)
      for (int ix = cols - 1; ix >= 0; --ix) {
        const size_t i = size_t(iy) * cols + ix;
        const int d = std::min({int(fc[i]), far_at(ix + 1, iy) + 1, far_at(ix + 1, iy + 1) + 1,
                                far_at(ix, iy + 1) + 1, far_at(ix - 1, iy + 1) + 1});
        fc[i] = uint16_t(std::min(d, int(kFar)));
      }
  }
  if (FreeArea() <= 0.0) throw InputError(source + ": the world has no free space (every cell is wall)");
  if (floor_max >= ceiling)
    throw InputError(source + ": floor_heightmap: the floor surface reaches " + std::to_string(floor_max) +
                     " m, not below the ceiling at " + std::to_string(ceiling) + " m");
}

Eigen::Vector2i World::CellOf(double x, double y) const {
  return {int(std::floor((x - origin.x()) / scale)), int(std::floor((y - origin.y()) / scale))};
}

bool World::Occupied(const Eigen::Vector3d& p) const {
  const Eigen::Vector2i c = CellOf(p.x(), p.y());
  if (IsWall(c.x(), c.y())) return true;
  if (p.z() <= FloorAt(c.x(), c.y()) || p.z() >= ceiling) return true;
  for (const VoxelObject& o : objects) {
    const Eigen::Vector3d q = (p - o.position) / o.voxel;
    if (o.Filled(int(std::floor(q.x())), int(std::floor(q.y())), int(std::floor(q.z())))) return true;
  }
  return false;
}

double World::FreeArea() const {
  const size_t free = size_t(std::count(wall.begin(), wall.end(), uint8_t(0)));
  return double(free) * scale * scale;
}

double World::SurfaceDistance(const Eigen::Vector3d& p, double max_search) const {
  double best = max_search;
  const Eigen::Vector2i c = CellOf(p.x(), p.y());
  const bool inside_wall = IsWall(c.x(), c.y());
  const int reach = int(std::ceil(max_search / scale)) + 1;
  // Walls (and floor steps), as the boundaries of cell squares, searched in rings of cells
  // around c: every cell of ring r (Chebyshev distance r from c) is at least (r - 1) cells
  // away from p, so once that bound reaches the best distance no further ring can lower it.
  // The minimum over the rings searched is the minimum over the whole square, bit for bit.
  const double fz = inside_wall ? 0.0 : FloorAt(c.x(), c.y());
  const double ez = inside_wall ? 0.0 : std::max({fz - p.z(), 0.0, p.z() - ceiling});
  auto visit = [&](int ix, int iy) {
    if (IsWall(ix, iy) == inside_wall) return;  // the boundary lies between cells of different kind
    const Eigen::Vector2d lo = CellMin(ix, iy), hi = lo + Eigen::Vector2d(scale, scale);
    const double ex = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
    const double ey = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
    double d2 = std::hypot(ex, ey);
    // Only the part of the wall between floor and ceiling is a visible surface.
    if (!inside_wall) d2 = std::hypot(d2, ez);
    best = std::min(best, d2);
  };
  // (The bound gives up a billionth of a cell to rounding in CellMin.)
  for (int r = 0; r <= reach && (double(std::max(r - 1, 0)) - 1e-9) * scale < best; ++r) {
    if (r == 0) {
      visit(c.x(), c.y());
      continue;
    }
    for (int dx = -r; dx <= r; ++dx) {
      visit(c.x() + dx, c.y() - r);
      visit(c.x() + dx, c.y() + r);
    }
    for (int dy = -r + 1; dy <= r - 1; ++dy) {
      visit(c.x() - r, c.y() + dy);
      visit(c.x() + r, c.y() + dy);
    }
  }
  if (!inside_wall) {
    best = std::min(best, std::abs(p.z() - FloorAt(c.x(), c.y())));
    best = std::min(best, std::abs(ceiling - p.z()));
    for (const VoxelObject& o : objects) {
      // Distance to the nearest filled voxel box (upper bound for inside points is 0).
      const Eigen::Vector3d lo = o.position, hi = o.Max();
      const Eigen::Vector3d e = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
      if (e.norm() >= best) continue;
      for (int k = 0; k < o.nz; ++k)
        for (int iy = 0; iy < o.ny; ++iy)
          for (int ix = 0; ix < o.nx; ++ix) {
            if (!o.Filled(ix, iy, k)) continue;
            const Eigen::Vector3d vlo = lo + o.voxel * Eigen::Vector3d(ix, iy, k);
            const Eigen::Vector3d vhi = vlo + Eigen::Vector3d::Constant(o.voxel);
            best = std::min(best, (vlo - p).cwiseMax(p - vhi).cwiseMax(0.0).norm());
          }
    }
  }
  return best;
}

}  // namespace ceilsim
