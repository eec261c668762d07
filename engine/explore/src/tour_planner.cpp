#include "ceilsim/explore/tour_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>

#include "ceilsim/core/error.h"
#include "ceilsim/navigation/clearance.h"
#include "ceilsim/navigation/occupancy_grid.h"

namespace ceilsim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

std::string PoseText(const PlanarPose& p) {
  char b[96];
  std::snprintf(b, sizeof b, "%.3f, %.3f m, %.1f deg", p.x, p.y, Rad2Deg(p.yaw));
  return b;
}

// The true map at the planning resolution: wall squares and object footprints. Cells touching
// one are occupied when a free cell borders them and unknown inside (neither is traversable;
// only the border matters for the clearance).
OccupancyGrid TrueGrid(const World& w, double res) {
  OccupancyGridOptions o;
  o.resolution = res;
  const int cols = int(std::ceil(w.Extent().x() / res - 1e-9));
  const int rows = int(std::ceil(w.Extent().y() / res - 1e-9));
  OccupancyGrid g(o, w.origin, cols, rows);
  std::vector<uint8_t> solid(size_t(cols) * rows, 0);
  auto stamp = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const GridCell lo = g.CellOf(a.x(), a.y());
    const GridCell hi = g.CellOf(b.x() - 1e-9, b.y() - 1e-9);
    for (int y = std::max(0, lo.y); y <= std::min(rows - 1, hi.y); ++y)
      for (int x = std::max(0, lo.x); x <= std::min(cols - 1, hi.x); ++x)
        solid[size_t(y) * cols + x] = 1;
  };
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix)
      if (w.wall[size_t(iy) * w.cols + ix])
        stamp(w.CellMin(ix, iy), w.CellMin(ix, iy) + Eigen::Vector2d::Constant(w.scale));
  for (const VoxelObject& ob : w.objects) stamp(ob.position.head<2>(), ob.Max().head<2>());
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      if (!solid[size_t(y) * cols + x]) {
        g.Set({x, y}, CellState::kFree);
        continue;
      }
      bool border = false;
      for (int k = 0; k < 4 && !border; ++k) {
        const int nx = x + kDx[k], ny = y + kDy[k];
        border = nx >= 0 && ny >= 0 && nx < cols && ny < rows && !solid[size_t(ny) * cols + nx];
      }
      if (border) g.Set({x, y}, CellState::kOccupied);
    }
  return g;
}

class TourSearch {
 public:
  TourSearch(const OccupancyGrid& g, const Clearance& c, const PlannerOptions& o)
      : g_(g), c_(c), o_(o), cost_(size_t(g.cols()) * g.rows(), kInf), parent_(cost_.size(), -1) {}

  bool Traversable(GridCell c) const { return ceilsim::Traversable(g_, c_, o_, c); }
  // The step from c in direction k is allowed (8-connected, no corner cutting).
  bool CanStep(GridCell c, int k) const {
    const GridCell m{c.x + kDx[k], c.y + kDy[k]};
    if (!g_.InGrid(m) || !Traversable(m)) return false;
    return k < 4 || (Traversable({c.x + kDx[k], c.y}) && Traversable({c.x, c.y + kDy[k]}));
  }
  // Dijkstra from `from` until a cell with want[i] is settled; its path (from .. it), or empty.
  std::vector<GridCell> ToNearest(GridCell from, const std::vector<uint8_t>& want) {
    for (size_t i : touched_) {
      cost_[i] = kInf;
      parent_[i] = -1;
    }
    touched_.clear();
    using Node = std::pair<double, long long>;
    std::priority_queue<Node, std::vector<Node>, std::greater<Node>> open;
    const long long s = (long long)g_.Index(from);
    cost_[size_t(s)] = 0;
    touched_.push_back(size_t(s));
    open.push({0.0, s});
    const double res = g_.resolution(), hard = o_.HardRadius(), soft = o_.SoftRadius();
    while (!open.empty()) {
      const auto [d, i] = open.top();
      open.pop();
      if (d > cost_[size_t(i)]) continue;
      const GridCell c{int(i % g_.cols()), int(i / g_.cols())};
      if (want[size_t(i)] && i != s) {
        std::vector<GridCell> path;
        for (long long k = i; k >= 0; k = parent_[size_t(k)])
          path.push_back({int(k % g_.cols()), int(k / g_.cols())});
        std::reverse(path.begin(), path.end());
        return path;
      }
      for (int k = 0; k < 8; ++k) {
        if (!CanStep(c, k)) continue;
        const GridCell m{c.x + kDx[k], c.y + kDy[k]};
        const size_t mi = g_.Index(m);
        const double len = res * (k < 4 ? 1.0 : std::sqrt(2.0)), cl = c_.At(m);
        const double step =
            cl >= soft ? len : len * (1.0 + o_.inflation_cost * (soft - cl) / (soft - hard));
        if (d + step < cost_[mi]) {
          if (cost_[mi] == kInf) touched_.push_back(mi);
          cost_[mi] = d + step;
          parent_[mi] = i;
          open.push({d + step, (long long)mi});
        }
      }
    }
    return {};
  }
  // Every point of the segment a -> b (sampled every half cell, a itself left out) is on a
  // traversable cell.
  bool Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const int n = std::max(1, int(std::ceil((b - a).norm() / (g_.resolution() / 2))));
    for (int i = 1; i <= n; ++i) {
      const Eigen::Vector2d p = a + (b - a) * (double(i) / n);
      if (!Traversable(g_.CellOf(p.x(), p.y()))) return false;
    }
    return true;
  }

 private:
  const OccupancyGrid& g_;
  const Clearance& c_;
  PlannerOptions o_;
  std::vector<double> cost_;
  std::vector<long long> parent_;
  std::vector<size_t> touched_;
};

}  // namespace

void TourOptions::Validate(const std::string& what) const {
  auto need = [&](bool ok, const char* field, double v, const char* range) {
    if (!ok || !std::isfinite(v))
      throw InputError(what + "." + field + " = " + std::to_string(v) + " is invalid (" + range +
                       ")");
  };
  need(resolution >= 0.01 && resolution <= 0.5, "resolution", resolution, "0.01 .. 0.5 m");
  need(spacing >= 4 * resolution, "spacing", spacing, ">= 4 resolution cells");
  need(safety_margin >= 0, "safety_margin", safety_margin, ">= 0 m");
  need(inflation_margin >= safety_margin, "inflation_margin", inflation_margin, ">= safety_margin");
}

PlannedTour PlanTour(const World& world, const PlanarPose& start, double robot_radius,
                     const TourOptions& options) {
  options.Validate();
  if (!(robot_radius > 0) || !std::isfinite(robot_radius))
    throw InputError("tour: robot radius " + std::to_string(robot_radius) + " m must be > 0");
  const OccupancyGrid g = TrueGrid(world, options.resolution);
  PlannerOptions po;
  po.robot_radius = robot_radius;
  po.safety_margin = options.safety_margin;
  po.inflation_margin = options.inflation_margin;
  const Clearance clr = Clearance::Compute(g, po.ClearanceCap());
  TourSearch search(g, clr, po);
  const GridCell s = g.CellOf(start.x, start.y);
  if (!g.InGrid(s) || g.State(s) != CellState::kFree || clr.At(s) < robot_radius)
    throw InputError("tour: the start " + PoseText(start) + " is inside a wall or within " +
                     std::to_string(robot_radius) + " m (the robot's radius) of one");
  const int cols = g.cols(), rows = g.rows();
  const size_t n = size_t(cols) * rows;
  PlannedTour tour;
  const double cell_m2 = options.resolution * options.resolution;
  tour.free_m2 = double(g.CountState(CellState::kFree)) * cell_m2;

  // Reachable traversable cells (the start's own cell may be nearer a wall than the margin).
  std::vector<uint8_t> reach(n, 0);
  std::vector<GridCell> stack{s};
  reach[g.Index(s)] = 1;
  size_t reached = 0;
  while (!stack.empty()) {
    const GridCell c = stack.back();
    stack.pop_back();
    reached += search.Traversable(c);
    for (int k = 0; k < 8; ++k) {
      if (!search.CanStep(c, k)) continue;
      const GridCell m{c.x + kDx[k], c.y + kDy[k]};
      if (reach[g.Index(m)]) continue;
      reach[g.Index(m)] = 1;
      stack.push_back(m);
    }
  }
  tour.reachable_m2 = double(reached) * cell_m2;

  // Waypoints: one per piece of reachable floor in each square of `spacing`.
  const double sp = options.spacing;
  auto square = [&](GridCell c) {
    const Eigen::Vector2d p = g.Centre(c) - g.origin();
    return std::make_pair(int(std::floor(p.x() / sp)), int(std::floor(p.y() / sp)));
  };
  const int min_piece = std::max(1, int(std::lround(0.09 / cell_m2)));  // 0.3 x 0.3 m
  std::vector<uint8_t> seen(n, 0), want(n, 0);
  std::vector<GridCell> piece;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) {
      const GridCell c0{x, y};
      const size_t i0 = g.Index(c0);
      if (!reach[i0] || seen[i0] || !search.Traversable(c0)) continue;
      const auto sq = square(c0);
      piece.assign(1, c0);
      seen[i0] = 1;
      for (size_t k = 0; k < piece.size(); ++k) {
        const GridCell c = piece[k];
        for (int d = 0; d < 8; ++d) {
          if (!search.CanStep(c, d)) continue;
          const GridCell m{c.x + kDx[d], c.y + kDy[d]};
          const size_t mi = g.Index(m);
          if (seen[mi] || !reach[mi] || square(m) != sq) continue;
          seen[mi] = 1;
          piece.push_back(m);
        }
      }
      if (int(piece.size()) < min_piece) continue;
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const GridCell& c : piece) mean += g.Centre(c);
      mean /= double(piece.size());
      // The cell of largest clearance, nearest the piece's centroid among equals.
      GridCell best = piece[0];
      for (const GridCell& c : piece) {
        const double a = clr.At(c), b = clr.At(best);
        if (a > b ||
            (a == b && (g.Centre(c) - mean).squaredNorm() < (g.Centre(best) - mean).squaredNorm()))
          best = c;
      }
      want[g.Index(best)] = 1;
    }

  // Order and paths: nearest unvisited waypoint by path cost, then home.
  Eigen::Vector2d at(start.x, start.y);
  double yaw = start.yaw;
  auto drive_along = [&](const std::vector<GridCell>& path, const Eigen::Vector2d* end) {
    std::vector<Eigen::Vector2d> pts;
    for (size_t k = 1; k < path.size(); ++k) pts.push_back(g.Centre(path[k]));
    if (end) pts.push_back(*end);
    size_t i = 0;
    while (i < pts.size()) {
      size_t j = i;
      while (j + 1 < pts.size() && search.Line(at, pts[j + 1])) ++j;
      const Eigen::Vector2d d = pts[j] - at;
      if (d.norm() > 1e-9) {
        const double heading = std::atan2(d.y(), d.x()), turn = WrapAngle(heading - yaw);
        if (std::abs(turn) > 1e-9) {
          tour.motions.push_back({Motion::Kind::kTurn, turn, {}});
          tour.turned_rad += std::abs(turn);
        }
        tour.motions.push_back({Motion::Kind::kDrive, d.norm(), {}});
        tour.length_m += d.norm();
        yaw = WrapAngle(yaw + turn);
        at = pts[j];
      }
      i = j + 1;
    }
  };
  GridCell here = s;
  for (;;) {
    const std::vector<GridCell> path = search.ToNearest(here, want);
    if (path.empty()) break;
    here = path.back();
    want[g.Index(here)] = 0;
    drive_along(path, nullptr);
    tour.waypoints.push_back({g.Centre(here).x(), g.Centre(here).y(), yaw});
  }
  if (!(here == s)) {
    std::vector<uint8_t> home(n, 0);
    home[g.Index(s)] = 1;
    // The start cell may be non-traversable (near a wall): home is then its nearest
    // traversable neighbour's path plus the last straight bit.
    std::vector<GridCell> path = search.ToNearest(here, home);
    if (path.empty()) {
      for (int k = 0; k < 8 && path.empty(); ++k) {
        std::fill(home.begin(), home.end(), 0);
        const GridCell m{s.x + kDx[k], s.y + kDy[k]};
        if (!g.InGrid(m) || !search.Traversable(m)) continue;
        home[g.Index(m)] = 1;
        path = search.ToNearest(here, home);
      }
    } else {
      path.pop_back();  // the exact start instead of its cell's centre
    }
    const Eigen::Vector2d home_xy(start.x, start.y);
    drive_along(path, &home_xy);
  }
  const double back = WrapAngle(start.yaw - yaw);
  if (std::abs(back) > 1e-9 && !tour.motions.empty()) {
    tour.motions.push_back({Motion::Kind::kTurn, back, {}});
    tour.turned_rad += std::abs(back);
  }
  return tour;
}

}  // namespace ceilsim
