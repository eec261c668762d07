#include "ceilsim/navigation/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "ceilsim/core/error.h"

namespace ceilsim {

void OccupancyGridOptions::Validate(const std::string& what) const {
  auto need = [&](bool ok, const char* field, double v, const char* range) {
    if (!ok || !std::isfinite(v))
      throw InputError(what + "." + field + " = " + std::to_string(v) + " is invalid (" + range +
                       ")");
  };
  need(resolution >= 0.005 && resolution <= 1.0, "resolution", resolution, "0.005 .. 1 m");
  need(half_extent > 0 && half_extent / resolution <= 4000, "half_extent", half_extent,
       "> 0 m and at most 4000 cells");
  need(std::isfinite(floor_z), "floor_z", floor_z, "finite");
  need(obstacle_min_height >= 0, "obstacle_min_height", obstacle_min_height, ">= 0 m");
  need(obstacle_max_height > obstacle_min_height, "obstacle_max_height", obstacle_max_height,
       "> obstacle_min_height");
  need(min_hits >= 1, "min_hits", min_hits, ">= 1");
  need(pass_ratio >= 0, "pass_ratio", pass_ratio, ">= 0");
  need(grow_margin >= resolution, "grow_margin", grow_margin, ">= resolution");
  need(max_cells >= 1 && max_cells <= 20000 && half_extent / resolution <= max_cells, "max_cells",
       max_cells, "1 .. 20000 and at least the first extent");
}

OccupancyGrid::OccupancyGrid(const OccupancyGridOptions& options, const Eigen::Vector2d& centre)
    : options_(options) {
  options_.Validate();
  const int half = int(std::ceil(options_.half_extent / options_.resolution));
  cols_ = rows_ = 2 * half;
  origin_ = centre - Eigen::Vector2d::Constant(half * options_.resolution);
  seen_free_.assign(size_t(cols_) * rows_, 0);
  fixed_.assign(seen_free_.size(), 0);
  map_hits_.assign(seen_free_.size(), 0);
  ray_hits_.assign(seen_free_.size(), 0);
  passes_.assign(seen_free_.size(), 0);
  max_hit_z_.assign(seen_free_.size(), -1e30f);
}

OccupancyGrid::OccupancyGrid(const OccupancyGridOptions& options, const Eigen::Vector2d& origin,
                             int cols, int rows)
    : options_(options), origin_(origin), cols_(cols), rows_(rows) {
  options_.Validate();
  if (cols <= 0 || rows <= 0)
    throw InputError("grid: size " + std::to_string(cols) + " x " + std::to_string(rows) +
                     " is not positive");
  seen_free_.assign(size_t(cols_) * rows_, 0);
  fixed_.assign(seen_free_.size(), 0);
  map_hits_.assign(seen_free_.size(), 0);
  ray_hits_.assign(seen_free_.size(), 0);
  passes_.assign(seen_free_.size(), 0);
  max_hit_z_.assign(seen_free_.size(), -1e30f);
}

OccupancyGrid OccupancyGrid::FromText(const std::vector<std::string>& text, double resolution) {
  const int rows = int(text.size());
  const int cols = rows ? int(text[0].size()) : 0;
  OccupancyGridOptions o;
  o.resolution = resolution;
  OccupancyGrid g(o, Eigen::Vector2d::Zero(), cols, rows);
  for (int r = 0; r < rows; ++r) {
    if (int(text[size_t(r)].size()) != cols)
      throw InputError("grid text: row " + std::to_string(r) + " has " +
                       std::to_string(text[size_t(r)].size()) + " cells, expected " +
                       std::to_string(cols));
    for (int x = 0; x < cols; ++x) {
      const char ch = text[size_t(r)][size_t(x)];
      const GridCell c{x, rows - 1 - r};
      if (ch == '.')
        g.Set(c, CellState::kFree);
      else if (ch == '#')
        g.Set(c, CellState::kOccupied);
      else if (ch != '?')
        throw InputError(std::string("grid text: cell '") + ch + "' is not '.', '#' or '?'");
    }
  }
  return g;
}

// Clamped to +-2^29 cells (27,000 km at 5 cm): a wild point stays far outside any grid, its
// conversion to int is defined (a double beyond int's range is undefined behaviour) and the
// difference of two cells cannot overflow.
GridCell OccupancyGrid::CellOf(double x, double y) const {
  constexpr double kLimit = double(1 << 29);
  const auto cell = [](double v) {
    const double f = std::floor(v);
    return f >= kLimit ? int(kLimit) : f >= -kLimit ? int(f) : int(-kLimit);  // NaN: -2^29
  };
  return {cell((x - origin_.x()) / options_.resolution),
          cell((y - origin_.y()) / options_.resolution)};
}

Eigen::Vector2d OccupancyGrid::Centre(GridCell c) const {
  return origin_ + options_.resolution * Eigen::Vector2d(c.x + 0.5, c.y + 0.5);
}

CellState OccupancyGrid::State(GridCell c) const {
  if (!InGrid(c)) return CellState::kUnknown;
  const size_t i = Index(c);
  if (fixed_[i] || map_hits_[i] >= uint32_t(options_.min_hits) ||
      (ray_hits_[i] >= uint32_t(options_.min_hits) &&
       double(passes_[i]) <= options_.pass_ratio * ray_hits_[i]))
    return CellState::kOccupied;
  return seen_free_[i] ? CellState::kFree : CellState::kUnknown;
}

void OccupancyGrid::Touch(GridCell c) {
  lo_.x = std::min(lo_.x, c.x);
  lo_.y = std::min(lo_.y, c.y);
  hi_.x = std::max(hi_.x, c.x);
  hi_.y = std::max(hi_.y, c.y);
  dirty_lo_.x = std::min(dirty_lo_.x, c.x);
  dirty_lo_.y = std::min(dirty_lo_.y, c.y);
  dirty_hi_.x = std::max(dirty_hi_.x, c.x);
  dirty_hi_.y = std::max(dirty_hi_.y, c.y);
}

std::pair<GridCell, GridCell> OccupancyGrid::TakeDirty() {
  const std::pair<GridCell, GridCell> d{dirty_lo_, dirty_hi_};
  dirty_lo_ = {1 << 30, 1 << 30};
  dirty_hi_ = {-1, -1};
  return d;
}

void OccupancyGrid::EnsureContains(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  if (!options_.grow || !lo.allFinite() || !hi.allFinite()) return;
  // Far beyond any allowed size (a wild point): clamp before converting to cells.
  const double lim = 2.0 * options_.max_cells * options_.resolution;
  const Eigen::Vector2d mid = origin_ + 0.5 * options_.resolution * Eigen::Vector2d(cols_, rows_);
  const Eigen::Vector2d l = Eigen::Vector2d::Constant(lim);
  const Eigen::Vector2d a = lo.cwiseMax(mid - l), b = hi.cwiseMin(mid + l);
  const GridCell c0 = CellOf(a.x(), a.y()), c1 = CellOf(b.x(), b.y());
  if (InGrid(c0) && InGrid(c1)) return;
  Grow(c0, c1);
}

void OccupancyGrid::Grow(GridCell need_lo, GridCell need_hi) {
  const int m = int(std::ceil(options_.grow_margin / options_.resolution));
  GridCell lo{0, 0}, hi{cols_ - 1, rows_ - 1};
  if (need_lo.x < 0) lo.x = need_lo.x - m;
  if (need_lo.y < 0) lo.y = need_lo.y - m;
  if (need_hi.x >= cols_) hi.x = need_hi.x + m;
  if (need_hi.y >= rows_) hi.y = need_hi.y + m;
  // At most max_cells a side: what is beyond is dropped (the side that needed less keeps more).
  auto clamp_side = [&](int& l, int& h, int n) {
    const int excess = (h - l + 1) - std::max(n, options_.max_cells);
    if (excess <= 0) return;
    const int west = -l, east = h - (n - 1);  // how much each side grows
    int cut_w = std::min(west, excess / 2), cut_e = std::min(east, excess - cut_w);
    cut_w = std::min(west, excess - cut_e);
    l += cut_w;
    h -= cut_e;
  };
  clamp_side(lo.x, hi.x, cols_);
  clamp_side(lo.y, hi.y, rows_);
  if (lo.x == 0 && lo.y == 0 && hi.x == cols_ - 1 && hi.y == rows_ - 1) return;
  const int nc = hi.x - lo.x + 1, nr = hi.y - lo.y + 1, dx = -lo.x, dy = -lo.y;
  auto move = [&](auto& v, auto fill) {
    std::remove_reference_t<decltype(v)> n(size_t(nc) * size_t(nr), fill);
    for (int y = 0; y < rows_; ++y)
      std::copy(v.begin() + std::ptrdiff_t(size_t(y) * cols_),
                v.begin() + std::ptrdiff_t(size_t(y + 1) * cols_),
                n.begin() + std::ptrdiff_t(size_t(y + dy) * nc + size_t(dx)));
    v.swap(n);
  };
  move(seen_free_, uint8_t(0));
  move(fixed_, uint8_t(0));
  move(map_hits_, 0u);
  move(ray_hits_, 0u);
  move(passes_, 0u);
  move(max_hit_z_, -1e30f);
  cols_ = nc;
  rows_ = nr;
  origin_ -= options_.resolution * Eigen::Vector2d(dx, dy);
  if (lo_.x <= hi_.x) {
    lo_ = {lo_.x + dx, lo_.y + dy};
    hi_ = {hi_.x + dx, hi_.y + dy};
  }
  if (dirty_lo_.x <= dirty_hi_.x) {
    dirty_lo_ = {dirty_lo_.x + dx, dirty_lo_.y + dy};
    dirty_hi_ = {dirty_hi_.x + dx, dirty_hi_.y + dy};
  }
  shift_ = {shift_.x + dx, shift_.y + dy};
  ++growths_;
}

void OccupancyGrid::MarkFree(GridCell c) {
  if (!InGrid(c)) return;
  uint8_t& f = seen_free_[Index(c)];
  if (!f) {
    f = 1;
    Touch(c);
  }
}

void OccupancyGrid::Set(GridCell c, CellState s) {
  if (!InGrid(c)) return;
  const size_t i = Index(c);
  seen_free_[i] = s != CellState::kUnknown;
  fixed_[i] = 0;
  map_hits_[i] = s == CellState::kOccupied ? uint32_t(options_.min_hits) : 0;
  ray_hits_[i] = 0;
  passes_[i] = 0;
  Touch(c);
}

void OccupancyGrid::MarkObstacle(GridCell c) {
  if (!InGrid(c)) return;
  fixed_[Index(c)] = 1;
  Touch(c);
}

void OccupancyGrid::InsertRays(const Eigen::Vector3d& sensor,
                               const std::vector<Eigen::Vector3d>& points) {
  const double z_lo = options_.floor_z + options_.obstacle_min_height;
  const double z_top = options_.floor_z + options_.obstacle_max_height;
  if (options_.grow) {  // room for every ray and the half cell beyond its end
    Eigen::Vector2d lo = sensor.head<2>(), hi = lo;
    for (const Eigen::Vector3d& p : points)
      if (p.allFinite()) {
        lo = lo.cwiseMin(p.head<2>());
        hi = hi.cwiseMax(p.head<2>());
      }
    const Eigen::Vector2d e = Eigen::Vector2d::Constant(options_.resolution);
    EnsureContains(lo - e, hi + e);
  }
  const GridCell s = CellOf(sensor.x(), sensor.y());
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) continue;
    const bool in_band = p.z() >= z_lo && p.z() <= z_top;
    // Clip the segment sensor -> p to z <= z_top (the part of the ray the robot's body would
    // sweep); below the band's bottom everything down to the floor counts as free.
    double t0 = 0.0, t1 = 1.0;
    const double dz = p.z() - sensor.z();
    if (sensor.z() > z_top) {
      if (dz >= 0) continue;
      t0 = (z_top - sensor.z()) / dz;
    }
    if (p.z() > z_top) {
      if (dz <= 0) continue;
      t1 = (z_top - sensor.z()) / dz;
    }
    if (t1 <= t0) continue;
    const Eigen::Vector3d a = sensor + t0 * (p - sensor);
    Eigen::Vector3d b = sensor + t1 * (p - sensor);
    GridCell c = t0 == 0.0 ? s : CellOf(a.x(), a.y());
    const bool keep_end = !(in_band && t1 == 1.0);
    if (in_band) {
      // The surface is at p; what blocks is behind it. The hit goes to the cell half a cell
      // further along the ray, so a wall face on a cell border occupies the wall's cell and
      // not the free cell in front of it.
      const Eigen::Vector2d d = (p - sensor).head<2>();
      const double n = d.norm();
      if (n > 1e-9) b.head<2>() += (0.5 * options_.resolution / n) * d;
      const GridCell h = CellOf(b.x(), b.y());
      if (InGrid(h)) {
        ++ray_hits_[Index(h)];
        max_hit_z_[Index(h)] = std::max(max_hit_z_[Index(h)], float(p.z()));
        Touch(h);
      }
    }
    const GridCell e = CellOf(b.x(), b.y());
    // Bresenham's line (integer error form), Bresenham 1965.
    const Eigen::Vector2d s2 = sensor.head<2>();
    const double inv_len2 = 1.0 / std::max(1e-12, (p - sensor).head<2>().squaredNorm());
    const Eigen::Vector2d dir2 = (p - sensor).head<2>();
    const int dx = std::abs(e.x - c.x), sx = c.x < e.x ? 1 : -1;
    const int dy = -std::abs(e.y - c.y), sy = c.y < e.y ? 1 : -1;
    int err = dx + dy;
    // A wild point (far beyond the grid) frees nothing; a ray that has left the grid (a convex
    // box) never comes back into it.
    if (std::max(dx, -dy) > 4 * (cols_ + rows_)) continue;
    bool was_in = false;
    for (;;) {
      if (InGrid(c))
        was_in = true;
      else if (was_in)
        break;
      const bool at_end = c.x == e.x && c.y == e.y;
      if (at_end) {
        if (keep_end) MarkFree(c);
        break;
      }
      MarkFree(c);
      if (InGrid(c)) {
        // A ray through a cell holding hits, below the highest of them: evidence against them.
        const size_t i = Index(c);
        if (ray_hits_[i] > 0) {
          const double t = (Centre(c) - s2).dot(dir2) * inv_len2;
          if (sensor.z() + t * (p.z() - sensor.z()) <= max_hit_z_[i]) {
            ++passes_[i];
            Touch(c);  // the vote may free it
          }
        }
      }
      const int e2 = 2 * err;
      if (e2 >= dy) {
        err += dy;
        c.x += sx;
      }
      if (e2 <= dx) {
        err += dx;
        c.y += sy;
      }
    }
  }
}

void OccupancyGrid::SetObstaclesFromMap(const std::vector<Eigen::Vector3d>& positions,
                                        const std::vector<uint32_t>& counts) {
  std::fill(map_hits_.begin(), map_hits_.end(), 0u);
  if (lo_.x <= hi_.x) {  // every touched cell may change
    Touch(lo_);
    Touch(hi_);
  }
  const double z_lo = options_.floor_z + options_.obstacle_min_height;
  const double z_top = options_.floor_z + options_.obstacle_max_height;
  for (size_t i = 0; i < positions.size(); ++i) {
    const Eigen::Vector3d& p = positions[i];
    if (!(p.z() >= z_lo && p.z() <= z_top)) continue;
    const GridCell c = CellOf(p.x(), p.y());
    if (!InGrid(c)) continue;
    map_hits_[Index(c)] += i < counts.size() ? counts[i] : 1u;
    Touch(c);
  }
}

void OccupancyGrid::MarkDiscFree(double x, double y, double radius) {
  EnsureContains({x - radius, y - radius}, {x + radius, y + radius});
  const GridCell lo = CellOf(x - radius, y - radius), hi = CellOf(x + radius, y + radius);
  for (int cy = lo.y; cy <= hi.y; ++cy)
    for (int cx = lo.x; cx <= hi.x; ++cx)
      if ((Centre({cx, cy}) - Eigen::Vector2d(x, y)).norm() <= radius) MarkFree({cx, cy});
}

size_t OccupancyGrid::CountState(CellState s) const {
  size_t n = 0;
  for (int y = 0; y < rows_; ++y)
    for (int x = 0; x < cols_; ++x) n += State({x, y}) == s;
  return n;
}

}  // namespace ceilsim
