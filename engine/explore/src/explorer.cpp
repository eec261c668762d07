#include "ceilsim/explore/explorer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ceilsim/core/error.h"
#include "ceilsim/mapping/point_map.h"
#include "ceilsim/sim/simulation.h"

namespace ceilsim {
namespace {

double Dist(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).norm(); }
Eigen::Vector2d Xy(const PlanarPose& p) { return {p.x, p.y}; }

}  // namespace

void ExploreOptions::Validate(const std::string& what) const {
  grid.Validate(what + ".grid");
  planner.Validate(what + ".planner");
  auto need = [&](bool ok, const char* field, double v, const char* range) {
    if (!ok || !std::isfinite(v))
      throw InputError(what + "." + field + " = " + std::to_string(v) + " is invalid (" + range + ")");
  };
  need(drive_margin >= 0 && drive_margin <= planner.safety_margin, "drive_margin", drive_margin,
       "0 .. planner.safety_margin m");
  need(step_distance > 0 && step_distance <= 0.1 + 1e-12, "step_distance", step_distance, "0 .. 0.1 m");
  need(step_turn > 0 && step_turn <= Deg2Rad(10.0) + 1e-12, "step_turn", step_turn, "0 .. 10 deg in radians");
  need(heading_tolerance > 0 && heading_tolerance < kPi / 2, "heading_tolerance", heading_tolerance,
       "0 .. pi/2 rad");
  need(lookahead > 0, "lookahead", lookahead, "> 0 m");
  need(goal_tolerance > 0, "goal_tolerance", goal_tolerance, "> 0 m");
  need(view_distance >= grid.resolution, "view_distance", view_distance, ">= grid.resolution");
  need(visited_radius >= 0, "visited_radius", visited_radius, ">= 0 m");
  need(min_frontier_cells >= 1, "min_frontier_cells", min_frontier_cells, ">= 1");
  need(gain_weight >= 0, "gain_weight", gain_weight, ">= 0");
  need(gain_cap >= 0, "gain_cap", gain_cap, ">= 0 m");
  need(replan_every >= 1, "replan_every", replan_every, ">= 1 step");
  need(max_steps >= 0, "max_steps", max_steps, ">= 0");
}

Explorer::Explorer(Simulation& sim, const ExploreOptions& options)
    : sim_(sim),
      options_(options),
      grid_((options_.Validate(), options_.grid), Eigen::Vector2d(sim.robot().Estimate().x, sim.robot().Estimate().y)) {
  options_.planner.robot_radius = sim.scenario().robot_radius;
  options_.Validate();
  sim_.Measure();
  Observe();
  spin_left_ = options_.initial_spin ? int(std::ceil(2 * kPi / options_.step_turn - 1e-9)) : 0;
}

void Explorer::Observe() {
  const PlanarPose e = sim_.robot().Estimate();
  grid_.InsertRays({e.x, e.y, sim_.robot().SensorHeight()}, sim_.last_points_world());
  grid_.MarkDiscFree(e.x, e.y, options_.planner.robot_radius);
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

void Explorer::Move(bool drive, double amount) {
  if (drive) {
    if (!sim_.Drive(amount)) since_plan_ = options_.replan_every;  // bumped: re-plan at once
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

bool Explorer::SafeDrive(const PlanarPose& from, double distance) const {
  // The disc of radius + drive_margin swept along the step must hold no occupied cell and its
  // centre must stay on known free cells (checked every centimetre and at the end).
  const double r = options_.planner.robot_radius + options_.drive_margin, res = grid_.resolution();
  const int n = std::max(1, int(std::ceil(std::abs(distance) / 0.01)));
  for (int i = 0; i <= n; ++i) {
    const PlanarPose p = Compose(from, distance * i / n, 0.0);
    if (grid_.StateAt(p.x, p.y) != CellState::kFree) return false;
    const GridCell lo = grid_.CellOf(p.x - r, p.y - r), hi = grid_.CellOf(p.x + r, p.y + r);
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        if (grid_.State({x, y}) != CellState::kOccupied) continue;
        const Eigen::Vector2d a = grid_.origin() + res * Eigen::Vector2d(x, y);
        const double ex = std::max({a.x() - p.x, 0.0, p.x - a.x() - res});
        const double ey = std::max({a.y() - p.y, 0.0, p.y - a.y() - res});
        if (ex * ex + ey * ey < r * r) return false;
      }
  }
  return true;
}

bool Explorer::ChooseGoal(GridCell start) {
  const PlannerOptions& po = options_.planner;
  const std::vector<double> cost = PathCosts(grid_, clearance_, start, po);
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
            const GridCell m{fc.x + int(std::lround(double(dx) * s / steps)), fc.y + int(std::lround(double(dy) * s / steps))};
            clear = grid_.State(m) != CellState::kOccupied;
          }
          if (!clear) continue;
          f_best = g;
          f_cell = c;
        }
    }
    if (!std::isfinite(f_best)) continue;
    const double score = f_best - options_.gain_weight * std::min(f.Length(res), options_.gain_cap);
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

bool Explorer::TurnToward(double heading) {
  const double err = WrapAngle(heading - sim_.robot().Estimate().yaw);
  if (std::abs(err) <= options_.heading_tolerance) return false;
  Move(false, std::clamp(err, -options_.step_turn, options_.step_turn));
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
    Move(false, options_.step_turn);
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
      if (d.norm() > 1e-6 && TurnToward(std::atan2(d.y(), d.x()))) return true;
      visited_.push_back(goal);
      has_goal_ = false;
      facing_ = false;
      continue;
    }
    // Pure pursuit on the cell path: the nearest cell ahead, then the first one lookahead away.
    const size_t n = path_.cells.size();
    size_t nearest = path_pos_;
    for (size_t i = path_pos_; i < std::min(n, path_pos_ + 30); ++i)
      if (Dist(grid_.Centre(path_.cells[i]), here) < Dist(grid_.Centre(path_.cells[nearest]), here)) nearest = i;
    path_pos_ = nearest;
    size_t t = path_pos_;
    while (t + 1 < n && Dist(grid_.Centre(path_.cells[t]), here) < options_.lookahead) ++t;
    const Eigen::Vector2d target = grid_.Centre(path_.cells[t]);
    const Eigen::Vector2d d = target - here;
    if (d.norm() < 0.01) {
      facing_ = true;  // the path ends here
      continue;
    }
    const double heading = std::atan2(d.y(), d.x());
    if (TurnToward(heading)) return true;
    const double step = std::min(options_.step_distance, d.norm());
    if (!SafeDrive(e, step)) {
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
  Move(false, options_.step_turn);
  return true;
}

}  // namespace ceilsim
