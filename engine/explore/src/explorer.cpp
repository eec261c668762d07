#include "ceilsim/explore/explorer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "ceilsim/core/error.h"
#include "ceilsim/mapping/point_map.h"
#include "ceilsim/sim/simulation.h"

namespace ceilsim {
namespace {

double Dist(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).norm(); }
Eigen::Vector2d Xy(const PlanarPose& p) { return {p.x, p.y}; }

uint64_t RecentKey(int ix, int iy) { return (uint64_t(uint32_t(ix)) << 32) | uint32_t(iy); }
// Distance from p to the axis-aligned square [a, a + side]^2.
double SquareDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, double side) {
  const double ex = std::max({a.x() - p.x(), 0.0, p.x() - a.x() - side});
  const double ey = std::max({a.y() - p.y(), 0.0, p.y() - a.y() - side});
  return std::hypot(ex, ey);
}

}  // namespace

void ExploreOptions::Validate(const std::string& what) const {
  grid.Validate(what + ".grid");
  planner.Validate(what + ".planner");
  auto need = [&](bool ok, const char* field, double v, const char* range) {
    if (!ok || !std::isfinite(v))
      throw InputError(what + "." + field + " = " + std::to_string(v) + " is invalid (" + range +
                       ")");
  };
  need(drive_margin >= 0 && drive_margin <= planner.safety_margin, "drive_margin", drive_margin,
       "0 .. planner.safety_margin m");
  need(step_distance > 0 && step_distance <= 0.1 + 1e-12, "step_distance", step_distance,
       "0 .. 0.1 m");
  need(step_turn > 0 && step_turn <= Deg2Rad(10.0) + 1e-12, "step_turn", step_turn,
       "0 .. 10 deg in radians");
  need(heading_tolerance > 0 && heading_tolerance < kPi / 2, "heading_tolerance", heading_tolerance,
       "0 .. pi/2 rad");
  need(lookahead > 0, "lookahead", lookahead, "> 0 m");
  need(max_lookahead >= lookahead, "max_lookahead", max_lookahead, ">= lookahead");
  need(face_tolerance > 0 && face_tolerance < kPi, "face_tolerance", face_tolerance, "0 .. pi rad");
  need(turn_weight >= 0, "turn_weight", turn_weight, ">= 0 m/rad");
  need(goal_tolerance > 0, "goal_tolerance", goal_tolerance, "> 0 m");
  need(view_distance >= grid.resolution, "view_distance", view_distance, ">= grid.resolution");
  need(visited_radius >= 0, "visited_radius", visited_radius, ">= 0 m");
  need(min_frontier_cells >= 1, "min_frontier_cells", min_frontier_cells, ">= 1");
  need(gain_weight >= 0, "gain_weight", gain_weight, ">= 0");
  need(gain_cap >= 0, "gain_cap", gain_cap, ">= 0 m");
  need(replan_every >= 1, "replan_every", replan_every, ">= 1 step");
  need(recent_frames >= 0, "recent_frames", recent_frames, ">= 0");
  need(recent_min_count >= 1, "recent_min_count", recent_min_count, ">= 1");
  need(max_steps >= 0, "max_steps", max_steps, ">= 0");
}

Explorer::Explorer(Simulation& sim, const ExploreOptions& options)
    : sim_(sim),
      options_(options),
      grid_((options_.Validate(), options_.grid),
            Eigen::Vector2d(sim.robot().Estimate().x, sim.robot().Estimate().y)) {
  options_.planner.robot_radius = sim.scenario().robot_radius;
  trace_ = std::getenv("CEILSIM_EXPLORE_TRACE") != nullptr;
  options_.Validate();
  sim_.Measure();
  Observe();
  spin_left_ = options_.initial_spin ? int(std::ceil(2 * kPi / options_.step_turn - 1e-9)) : 0;
}

void Explorer::Observe() {
  const PlanarPose e = sim_.robot().Estimate();
  const std::vector<Eigen::Vector3d>& pts = sim_.last_points_world();
  grid_.InsertRays({e.x, e.y, sim_.robot().SensorHeight()}, pts);
  grid_.MarkDiscFree(e.x, e.y, options_.planner.robot_radius);
  // This frame's band cells (each once) in, the oldest frame's out.
  const OccupancyGridOptions& go = grid_.options();
  std::vector<uint64_t> cells;
  for (const Eigen::Vector3d& p : pts) {
    if (!p.allFinite() || p.z() < go.floor_z + go.obstacle_min_height ||
        p.z() > go.floor_z + go.obstacle_max_height)
      continue;
    cells.push_back(
        RecentKey(int(std::floor(p.x() / kRecentCell)), int(std::floor(p.y() / kRecentCell))));
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  for (uint64_t k : cells) ++recent_[k];
  recent_frames_.push_back(std::move(cells));
  while (int(recent_frames_.size()) > options_.recent_frames) {
    for (uint64_t k : recent_frames_.front())
      if (--recent_[k] == 0) recent_.erase(k);
    recent_frames_.pop_front();
  }
}

void Explorer::Resync() {
  Observe();
  since_plan_ = options_.replan_every;
  facing_ = false;
  if (finished_ && stop_reason_ == "no reachable frontier") finished_ = false;  // it may have moved
}

void Explorer::RebuildObstacles() {
  const std::vector<MapPoint> pts = sim_.map().Points();
  std::vector<Eigen::Vector3d> pos(pts.size());
  std::vector<uint32_t> counts(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    pos[i] = pts[i].position;
    counts[i] = pts[i].count;
  }
  grid_.SetObstaclesFromMap(pos, counts);
}

void Explorer::Move(bool drive, double amount, int ExploreMotions::*reason) {
  if (trace_) {  // CEILSIM_EXPLORE_TRACE: one line a motion on stderr (debugging)
    const PlanarPose e = sim_.robot().Estimate();
    const char* why = !reason                              ? "drive"
                      : reason == &ExploreMotions::spin    ? "spin"
                      : reason == &ExploreMotions::face    ? "face"
                      : reason == &ExploreMotions::pursuit ? "pursuit"
                                                           : "stuck";
    const Eigen::Vector2d g = grid_.Centre(goal_);
    std::fprintf(stderr, "explore %d %s %.3f at %.3f %.3f %.1f goal %.3f %.3f path %zu\n", steps_,
                 why, amount, e.x, e.y, Rad2Deg(e.yaw), g.x(), g.y(), path_.cells.size());
  }

  if (drive)
    ++motions_.drives;
  else {
    if (reason) ++(motions_.*reason);
    motions_.turned += std::abs(amount);
  }
  if (drive) {
    if (!sim_.Drive(amount)) {
      OnBump();
      since_plan_ = options_.replan_every;  // bumped: re-plan at once
    }
  } else {
    sim_.Turn(amount);
  }
  sim_.Measure();
  Observe();
  ++steps_;
  ++since_plan_;
}

bool Explorer::NearVisited(const Eigen::Vector2d& p) const {
  for (const Eigen::Vector2d& v : visited_)
    if (Dist(v, p) < options_.visited_radius) return true;
  return false;
}

int Explorer::RecentCount(int ix, int iy) const {
  const auto it = recent_.find(RecentKey(ix, iy));
  return it == recent_.end() ? 0 : it->second;
}

bool Explorer::SafeDrive(const PlanarPose& from, double distance, bool learn) {
  const double r = options_.planner.robot_radius + options_.drive_margin, res = grid_.resolution();
  const int n = std::max(1, int(std::ceil(std::abs(distance) / 0.01)));  // a sample every cm
  std::vector<Eigen::Vector2d> at(size_t(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const PlanarPose p = Compose(from, distance * i / n, 0.0);
    at[size_t(i)] = {p.x, p.y};
    if (i > 0 && grid_.StateAt(p.x, p.y) == CellState::kUnknown) return false;
  }
  // An obstacle square blocks when the sweep comes within r of it and nearer than at the start.
  auto blocks = [&](const Eigen::Vector2d& a, double side) {
    const double d0 = SquareDistance(at[0], a, side);
    for (size_t i = 1; i < at.size(); ++i) {
      const double d = SquareDistance(at[i], a, side);
      if (d < r && d < d0 - 1e-3) return true;
    }
    return false;
  };
  const Eigen::Vector2d lo_xy = at[0].cwiseMin(at.back()) - Eigen::Vector2d::Constant(r);
  const Eigen::Vector2d hi_xy = at[0].cwiseMax(at.back()) + Eigen::Vector2d::Constant(r);
  const GridCell lo = grid_.CellOf(lo_xy.x(), lo_xy.y()), hi = grid_.CellOf(hi_xy.x(), hi_xy.y());
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x)
      if (grid_.State({x, y}) == CellState::kOccupied &&
          blocks(grid_.origin() + res * Eigen::Vector2d(x, y), res))
        return false;
  const double c = kRecentCell;
  const int x0 = int(std::floor(lo_xy.x() / c)), x1 = int(std::floor(hi_xy.x() / c));
  const int y0 = int(std::floor(lo_xy.y() / c)), y1 = int(std::floor(hi_xy.y() / c));
  bool safe = true;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (RecentCount(x, y) < options_.recent_min_count) continue;
      const Eigen::Vector2d a(x * c, y * c);
      if (!blocks(a, c)) continue;
      if (!learn) return false;
      safe = false;
      const Eigen::Vector2d m = a + Eigen::Vector2d::Constant(c / 2);
      grid_.MarkObstacle(grid_.CellOf(m.x(), m.y()));
    }
  return safe;
}

void Explorer::OnBump() {
  // The bump sensor: something touches the disc's front. The arc of cells just beyond the rim,
  // +-30 deg about the heading, become obstacles (the robot's own evidence, where its estimate
  // puts it, so the planner goes round it however far the grid has drifted).
  const PlanarPose e = sim_.robot().Estimate();
  const double rr = options_.planner.robot_radius + grid_.resolution() / 2;
  for (int k = -6; k <= 6; ++k) {
    const double a = e.yaw + Deg2Rad(5.0 * k);
    grid_.MarkObstacle(grid_.CellOf(e.x + rr * std::cos(a), e.y + rr * std::sin(a)));
  }
}

bool Explorer::LineTraversable(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double len = Dist(a, b), step = grid_.resolution() / 2;
  const int n = std::max(1, int(std::ceil(len / step)));
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (double(i) / n);
    if (!Traversable(grid_, clearance_, options_.planner, grid_.CellOf(p.x(), p.y()))) return false;
  }
  return true;
}

bool Explorer::ChooseGoal(GridCell start) {
  const PlannerOptions& po = options_.planner;
  const std::vector<double> cost = PathCosts(grid_, clearance_, start, po);
  const PlanarPose e = sim_.robot().Estimate();
  const double res = grid_.resolution();
  const int reach = int(std::ceil(options_.view_distance / res));
  double best = std::numeric_limits<double>::infinity();
  GridCell best_cell{};
  Eigen::Vector2d best_look = Eigen::Vector2d::Zero();
  for (const Frontier& f : frontiers_) {
    // The cheapest reachable cell within view_distance of a frontier cell, seen over free cells
    // (a straight line of free cells: the camera must see the frontier from the goal).
    double f_best = std::numeric_limits<double>::infinity();
    GridCell f_cell{};
    for (size_t k = 0; k < f.cells.size(); k += 2) {
      const GridCell fc = f.cells[k];
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          if (dx * dx + dy * dy > reach * reach) continue;
          const GridCell c{fc.x + dx, fc.y + dy};
          if (!grid_.InGrid(c)) continue;
          const double g = cost[grid_.Index(c)];
          if (!(g < f_best)) continue;
          if (!Traversable(grid_, clearance_, po, c) || NearVisited(grid_.Centre(c))) continue;
          // Line of sight over non-occupied cells.
          bool clear = true;
          const int steps = std::max(std::abs(dx), std::abs(dy));
          for (int s = 1; s < steps && clear; ++s) {
            const GridCell m{fc.x + int(std::lround(double(dx) * s / steps)),
                             fc.y + int(std::lround(double(dy) * s / steps))};
            clear = grid_.State(m) != CellState::kOccupied;
          }
          if (!clear) continue;
          f_best = g;
          f_cell = c;
        }
    }
    if (!std::isfinite(f_best)) continue;
    const Eigen::Vector2d to = grid_.Centre(f_cell) - Xy(e);
    const double turn =
        to.norm() > 1e-9 ? std::abs(WrapAngle(std::atan2(to.y(), to.x()) - e.yaw)) : 0.0;
    const double score = f_best -
                         options_.gain_weight * std::min(f.Length(res), options_.gain_cap) +
                         options_.turn_weight * turn;
    if (score < best) {
      best = score;
      best_cell = f_cell;
      best_look = f.centroid;
    }
  }
  if (!std::isfinite(best)) return false;
  path_ = PlanPath(grid_, clearance_, start, best_cell, po);
  if (!path_.found) return false;
  goal_ = best_cell;
  goal_look_ = best_look;
  has_goal_ = true;
  return true;
}

bool Explorer::Replan(bool keep_goal) {
  ++replans_;
  since_plan_ = 0;
  facing_ = false;
  if (options_.obstacles_from_map) RebuildObstacles();
  clearance_ = Clearance::Compute(grid_, options_.planner.ClearanceCap());
  frontiers_ = FindFrontiers(grid_, options_.min_frontier_cells);
  // Plan from the robot's cell or, when it stands inside the inflation, from the nearest
  // traversable cell it can reach in a straight safe line.
  const PlanarPose e = sim_.robot().Estimate();
  const GridCell here = grid_.CellOf(e.x, e.y);
  GridCell start = here;
  if (!Traversable(grid_, clearance_, options_.planner, here)) {
    const int reach = int(std::ceil(0.6 / grid_.resolution()));
    double best = std::numeric_limits<double>::infinity();
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const GridCell c{here.x + dx, here.y + dy};
        if (!Traversable(grid_, clearance_, options_.planner, c)) continue;
        const Eigen::Vector2d d = grid_.Centre(c) - Xy(e);
        if (d.norm() >= best) continue;
        const PlanarPose toward{e.x, e.y, std::atan2(d.y(), d.x())};
        if (!SafeDrive(toward, d.norm())) continue;
        best = d.norm();
        start = c;
      }
  }
  bool ok = false;
  if (keep_goal && has_goal_ && Traversable(grid_, clearance_, options_.planner, goal_) &&
      !NearVisited(grid_.Centre(goal_))) {
    // Keep the goal while its frontier is still there (hysteresis against dithering).
    bool useful = false;
    const double lim = options_.view_distance + 2 * grid_.resolution();
    for (const Frontier& f : frontiers_)
      for (const GridCell& c : f.cells)
        if (!useful && Dist(grid_.Centre(c), grid_.Centre(goal_)) <= lim) useful = true;
    if (useful) {
      path_ = PlanPath(grid_, clearance_, start, goal_, options_.planner);
      ok = path_.found;
    }
  }
  if (!ok) {
    has_goal_ = false;
    ok = ChooseGoal(start);
  }
  if (!ok) {
    path_ = Path{};
    has_goal_ = false;
    return false;
  }
  if (!(start == here)) path_.cells.insert(path_.cells.begin(), here);
  path_pos_ = 0;
  return true;
}

bool Explorer::TurnToward(double heading, int ExploreMotions::*reason, double tolerance) {
  const double err = WrapAngle(heading - sim_.robot().Estimate().yaw);
  if (std::abs(err) <= tolerance) return false;
  Move(false, std::clamp(err, -options_.step_turn, options_.step_turn), reason);
  return true;
}

bool Explorer::Step() {
  if (finished_) return false;
  if (steps_ >= options_.max_steps) {
    finished_ = true;
    stop_reason_ = "max_steps";
    return false;
  }
  if (spin_left_ > 0) {
    --spin_left_;
    Move(false, options_.step_turn, &ExploreMotions::spin);
    return true;
  }
  for (int attempt = 0; attempt < 8; ++attempt) {
    if (!has_goal_ || path_.cells.empty() || since_plan_ >= options_.replan_every) {
      if (!Replan(has_goal_ && !facing_)) {
        finished_ = true;
        stop_reason_ = "no reachable frontier";
        return false;
      }
    }
    const PlanarPose e = sim_.robot().Estimate();
    const Eigen::Vector2d here = Xy(e), goal = grid_.Centre(goal_);
    if (facing_ || Dist(here, goal) <= options_.goal_tolerance) {
      // Arrived: look at the frontier, then drop it (what is left of it cannot be seen from here).
      facing_ = true;
      const Eigen::Vector2d d = goal_look_ - here;
      if (d.norm() > 1e-6 &&
          TurnToward(std::atan2(d.y(), d.x()), &ExploreMotions::face, options_.face_tolerance))
        return true;
      visited_.push_back(goal);
      has_goal_ = false;
      facing_ = false;
      continue;
    }
    // Pure pursuit on the cell path: the nearest cell ahead, then the first one lookahead away.
    const size_t n = path_.cells.size();
    size_t nearest = path_pos_;
    for (size_t i = path_pos_; i < std::min(n, path_pos_ + 30); ++i)
      if (Dist(grid_.Centre(path_.cells[i]), here) < Dist(grid_.Centre(path_.cells[nearest]), here))
        nearest = i;
    path_pos_ = nearest;
    size_t t = path_pos_;
    while (t + 1 < n && Dist(grid_.Centre(path_.cells[t]), here) < options_.lookahead) ++t;
    // Further along while a straight traversable line reaches (line-of-sight pursuit).
    while (t + 1 < n && Dist(grid_.Centre(path_.cells[t + 1]), here) <= options_.max_lookahead &&
           LineTraversable(here, grid_.Centre(path_.cells[t + 1])))
      ++t;
    const Eigen::Vector2d target = grid_.Centre(path_.cells[t]);
    const Eigen::Vector2d d = target - here;
    if (d.norm() < 0.01) {
      facing_ = true;  // the path ends here
      continue;
    }
    const double heading = std::atan2(d.y(), d.x());
    if (TurnToward(heading, &ExploreMotions::pursuit, options_.heading_tolerance)) return true;
    const double step = std::min(options_.step_distance, d.norm());
    if (!SafeDrive(e, step, /*learn=*/true)) {
      if (++blocked_ >= 3) {
        visited_.push_back(grid_.Centre(goal_));
        has_goal_ = false;
        blocked_ = 0;
      }
      since_plan_ = options_.replan_every;  // re-plan on the updated grid
      continue;
    }
    blocked_ = 0;
    Move(true, step);
    return true;
  }
  // Nothing safe to do this step: turn in place (always safe) and look again.
  since_plan_ = options_.replan_every;
  Move(false, options_.step_turn, &ExploreMotions::stuck);
  return true;
}

}  // namespace ceilsim
