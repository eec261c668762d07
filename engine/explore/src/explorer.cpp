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
  need(recent_pass_beyond >= 0 && std::isfinite(recent_pass_beyond), "recent_pass_beyond",
       recent_pass_beyond, ">= 0 m");
  need(recent_pass_ratio >= 0 && std::isfinite(recent_pass_ratio), "recent_pass_ratio",
       recent_pass_ratio, ">= 0");
  need(max_steps >= 0, "max_steps", max_steps, ">= 0");
  need(progress_steps >= 1, "progress_steps", progress_steps, ">= 1 step");
  need(progress_distance >= 0, "progress_distance", progress_distance, ">= 0 m");
  need(stuck_turns >= 1, "stuck_turns", stuck_turns, ">= 1");
  need(max_frontier_tries >= 1, "max_frontier_tries", max_frontier_tries, ">= 1");
  relocalization.Validate();
  need(max_unrelocalized >= 1, "max_unrelocalized", max_unrelocalized, ">= 1");
}

Explorer::Explorer(Simulation& sim, const ExploreOptions& options, RelocalizationLoop* loop)
    : sim_(sim),
      options_(options),
      grid_((options_.Validate(), options_.grid),
            Eigen::Vector2d(sim.robot().Estimate().x, sim.robot().Estimate().y)) {
  options_.planner.robot_radius = sim.scenario().robot_radius;
  trace_ = std::getenv("CEILSIM_EXPLORE_TRACE") != nullptr;
  options_.Validate();
  if (options_.relocalize) {
    if (!loop) {
      own_loop_ = std::make_unique<RelocalizationLoop>(options_.relocalization);
      loop = own_loop_.get();
    }
    loop_ = loop;
    events_base_ = loop_->events().size();
  }
  sim_.Measure();
  if (JudgeFrame()) Observe();
  spin_left_ = options_.initial_spin ? int(std::ceil(2 * kPi / options_.step_turn - 1e-9)) : 0;
}

Explorer::~Explorer() = default;

bool Explorer::JudgeFrame() {
  if (!loop_) return true;
  const size_t episodes = lost_.size();
  loop_->Observe(sim_);
  SyncLost();
  return lost_.size() == episodes && loop_->state() == LoopState::kTracking;
}

void Explorer::SyncLost() {
  const std::vector<RelocalizationEvent>& ev = loop_->events();
  while (events_base_ + lost_.size() < ev.size()) {  // a new episode: this frame made it lost
    ExploreLostEpisode ep;
    ep.step = steps_;
    ep.cause = ev[events_base_ + lost_.size()].cause;
    lost_.push_back(ep);
    OnLost();
  }
  if (!lost_.empty() && events_base_ + lost_.size() == ev.size()) {
    ExploreLostEpisode& ep = lost_.back();
    const RelocalizationEvent& e = ev.back();
    ep.frames = e.frames;
    if (e.found && !ep.found) {
      ep.found = true;
      ep.found_step = steps_;
      ep.found_pose = e.pose;
      OnRelocalized();
    }
  }
  if (loop_->state() == LoopState::kGaveUp && !finished_ && !lost_.empty()) {
    // The search found no place its map explains well enough (the map is partial while
    // exploring: what the robot sees at its frontier is not in it). The estimate (odometry and
    // ICP through the search) is the best pose it has: exploration resumes from it, unless
    // max_unrelocalized episodes have already ended so; then it stops "lost".
    lost_.back().resumed = true;
    int unresolved = 0;
    for (const ExploreLostEpisode& e : lost_) unresolved += e.found ? 0 : 1;
    if (unresolved >= options_.max_unrelocalized) {
      lost_.back().resumed = false;
      finished_ = true;
      stop_reason_ = "lost";
      return;
    }
    if (trace_) std::fprintf(stderr, "explore %d not relocalized; resumes\n", steps_);
    loop_->Reset();
    ClearRecent();
    since_plan_ = options_.replan_every;
    has_goal_ = false;
    measure_after_found_ = true;
  }
}

void Explorer::OnLost() {
  // Nothing planned on the map made while lost: no goal, no path, and the recent obstacle
  // points (placed where the wrong estimate put them) forgotten.
  if (trace_) {
    const LocalizationReport& l = sim_.frames().back().localization;
    std::fprintf(stderr, "explore %d lost: %s (registration: fitness %.2f, rmse %.3f%s%s)\n",
                 steps_, lost_.back().cause.c_str(), l.fitness, l.rmse,
                 l.message.empty() ? "" : ", ", l.message.c_str());
  }
  has_goal_ = false;
  facing_ = false;
  path_ = Path{};
  path_pos_ = 0;
  blocked_ = 0;
  stuck_in_row_ = 0;
  ClearRecent();
}

void Explorer::OnRelocalized() {
  const ExploreLostEpisode& ep = lost_.back();
  if (trace_)
    std::fprintf(stderr, "explore %d relocalized at %.3f %.3f %.1f after %d frames\n", steps_,
                 ep.found_pose.x, ep.found_pose.y, Rad2Deg(ep.found_pose.yaw), ep.frames);
  // The last frame's points were placed at the estimate before the correction: not in the grid.
  // One more measurement at the found pose goes into it before the next plan.
  ClearRecent();
  since_plan_ = options_.replan_every;
  has_goal_ = false;
  measure_after_found_ = true;
}

void Explorer::Relocalize() {
  // Stop and relocalize: a turn in place (the loop's recovery_turn) and a measurement a step,
  // nothing of it in the grid.
  ++motions_.relocalize;
  motions_.turned += options_.relocalization.recovery_turn;
  loop_->Recover(sim_);
  if (trace_) {
    const relocalization::RelocalizationStep& r = loop_->last_step();
    std::fprintf(stderr,
                 "explore %d relocalize: best %.3f %.3f %.1f score %.3f runner-up %.3f, view %.0f "
                 "deg, %s\n",
                 steps_, r.estimate.x, r.estimate.y, Rad2Deg(r.estimate.yaw), r.best_score,
                 r.runner_up_score, Rad2Deg(r.view), r.message.c_str());
  }
  ++steps_;
  SyncLost();
}

void Explorer::Observe() {
  const PlanarPose e = sim_.robot().Estimate();
  const std::vector<Eigen::Vector3d>& pts = sim_.last_points_world();
  grid_.InsertRays({e.x, e.y, sim_.robot().SensorHeight()}, pts);
  grid_.MarkDiscFree(e.x, e.y, options_.planner.robot_radius);
  FollowGridShift();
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
  outvoted_.clear();
  if (options_.recent_vote) {
    RayFrame f;
    f.sensor = Eigen::Vector3d(e.x, e.y, sim_.robot().SensorHeight()).cast<float>();
    f.points.reserve(pts.size());
    for (const Eigen::Vector3d& p : pts)
      if (p.allFinite()) f.points.push_back(p.cast<float>());
    recent_rays_.push_back(std::move(f));
  }
  while (int(recent_frames_.size()) > options_.recent_frames) {
    for (uint64_t k : recent_frames_.front())
      if (--recent_[k] == 0) recent_.erase(k);
    recent_frames_.pop_front();
  }
  while (recent_rays_.size() > recent_frames_.size()) recent_rays_.pop_front();
}

void Explorer::ClearRecent() {
  recent_.clear();
  recent_frames_.clear();
  recent_rays_.clear();
  outvoted_.clear();
}

bool Explorer::RecentOutvoted(int ix, int iy) {
  if (!options_.recent_vote) return false;
  const uint64_t key = RecentKey(ix, iy);
  const auto it = outvoted_.find(key);
  if (it != outvoted_.end()) return it->second;
  const OccupancyGridOptions& go = grid_.options();
  const RayVote v = VoteSquare(recent_rays_, {ix * kRecentCell, iy * kRecentCell}, kRecentCell,
                               go.floor_z + go.obstacle_min_height,
                               go.floor_z + go.obstacle_max_height, options_.recent_pass_beyond);
  const bool out = v.hits > 0 && v.passes > options_.recent_pass_ratio * v.hits;
  if (trace_)
    std::fprintf(stderr, "explore %d recent cell %.3f %.3f: %d hits, %d passes%s\n", steps_,
                 (ix + 0.5) * kRecentCell, (iy + 0.5) * kRecentCell, v.hits, v.passes,
                 out ? ": outvoted" : "");
  outvoted_[key] = out;
  return out;
}

void Explorer::FollowGridShift() {
  const GridCell t = grid_.total_shift();
  const int dx = t.x - shift_seen_.x, dy = t.y - shift_seen_.y;
  if (dx == 0 && dy == 0) return;
  shift_seen_ = t;
  auto move = [&](GridCell& c) { c = {c.x + dx, c.y + dy}; };
  move(goal_);
  move(look_cell_);
  for (GridCell& c : path_.cells) move(c);
  for (Frontier& f : frontiers_)
    for (GridCell& c : f.cells) move(c);
  clearance_ = Clearance::Compute(grid_, options_.planner.ClearanceCap());
}

size_t Explorer::frontier_cells_left() const {
  size_t n = 0;
  for (const Frontier& f : frontiers_) n += f.cells.size();
  return n;
}

uint64_t Explorer::WorldKey(GridCell c) const {
  // Cells anchored in the world (the grid's lattice without its shift), so growth keeps them.
  const GridCell t = grid_.total_shift();
  return RecentKey(c.x - t.x, c.y - t.y);
}

void Explorer::MarkTried() {
  const int r = int(std::ceil(options_.view_distance / grid_.resolution()));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const GridCell c{look_cell_.x + dx, look_cell_.y + dy};
      if (dx * dx + dy * dy <= r * r && IsFrontierCell(grid_, c)) ++tried_[WorldKey(c)];
    }
}

void Explorer::DropTriedFrontiers() {
  motions_.frontier_cells_dropped = 0;
  if (tried_.empty()) return;
  std::vector<Frontier> kept;
  for (Frontier& f : frontiers_) {
    Frontier g;
    for (const GridCell& c : f.cells) {
      const auto it = tried_.find(WorldKey(c));
      if (it != tried_.end() && it->second >= options_.max_frontier_tries)
        ++motions_.frontier_cells_dropped;
      else
        g.cells.push_back(c);
    }
    if (int(g.cells.size()) < options_.min_frontier_cells) {
      motions_.frontier_cells_dropped += g.cells.size();
      continue;
    }
    for (const GridCell& c : g.cells) g.centroid += grid_.Centre(c);
    g.centroid /= double(g.cells.size());
    kept.push_back(std::move(g));
  }
  frontiers_ = std::move(kept);
}

void Explorer::Abandon() {
  AddVisited(grid_.Centre(goal_));
  has_goal_ = false;
  facing_ = false;
  blocked_ = 0;
  ++motions_.goals_abandoned;
}

void Explorer::Resync() {
  if (loop_) SyncLost();  // the caller's loop may have found the robot lost, or found it
  if (relocalizing() || measure_after_found_) return;  // those frames stay out of the grid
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

  if (has_goal_) ++goal_steps_;
  if (drive) {
    ++motions_.drives;
    stuck_in_row_ = 0;
  } else {
    if (reason == &ExploreMotions::stuck) ++stuck_in_row_;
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
  if (JudgeFrame()) Observe();
  ++steps_;
  ++since_plan_;
}

void Explorer::AddVisited(const Eigen::Vector2d& p) {
  visited_.push_back(p);
  if (options_.visited_radius <= 0) return;
  const double b = options_.visited_radius;
  visited_buckets_[RecentKey(int(std::floor(p.x() / b)), int(std::floor(p.y() / b)))].push_back(p);
}

bool Explorer::NearVisited(const Eigen::Vector2d& p) const {
  // Buckets of visited_radius: a goal nearer than that lies in one of the 3 x 3 around p's.
  if (options_.visited_radius <= 0) return false;
  const double b = options_.visited_radius;
  const int bx = int(std::floor(p.x() / b)), by = int(std::floor(p.y() / b));
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const auto it = visited_buckets_.find(RecentKey(bx + dx, by + dy));
      if (it == visited_buckets_.end()) continue;
      for (const Eigen::Vector2d& v : it->second)
        if (Dist(v, p) < options_.visited_radius) return true;
    }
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
      if (!blocks(a, c) || RecentOutvoted(x, y)) continue;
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
  const PlanarPose e = sim_.robot().Estimate();
  const double res = grid_.resolution();
  const int reach = int(std::ceil(options_.view_distance / res));
  // 1. Every frontier's goal candidates: traversable cells, not near a goal already visited,
  // within view_distance of one of its cells and seen from there over non-occupied cells (the
  // camera must see the frontier from the goal). Per cell and frontier the first frontier cell
  // that sees it is the one to face on arrival.
  struct Candidate {
    int frontier;
    GridCell seen;
  };
  std::unordered_map<size_t, std::vector<Candidate>> candidates;
  for (size_t fi = 0; fi < frontiers_.size(); ++fi) {
    const Frontier& f = frontiers_[fi];
    for (size_t k = 0; k < f.cells.size(); k += 2) {
      const GridCell fc = f.cells[k];
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          if (dx * dx + dy * dy > reach * reach) continue;
          const GridCell c{fc.x + dx, fc.y + dy};
          if (!grid_.InGrid(c) || !Traversable(grid_, clearance_, po, c)) continue;
          const auto it = candidates.find(grid_.Index(c));
          if (it != candidates.end() && it->second.back().frontier == int(fi)) continue;
          bool clear = true;
          const int steps = std::max(std::abs(dx), std::abs(dy));
          for (int s = 1; s < steps && clear; ++s) {
            const GridCell m{fc.x + int(std::lround(double(dx) * s / steps)),
                             fc.y + int(std::lround(double(dy) * s / steps))};
            clear = grid_.State(m) != CellState::kOccupied;
          }
          if (!clear || NearVisited(grid_.Centre(c))) continue;
          candidates[grid_.Index(c)].push_back({int(fi), fc});
        }
    }
  }
  // 2. A Dijkstra from the robot, stopped once no frontier can beat the best found: a frontier's
  // goal is its candidate settled first (its cheapest), its score path cost - gain + turns, and
  // no frontier scores below cost - gain_weight * gain_cap. So the search covers the floor up
  // to the best frontier (plus the largest gain), not the whole building.
  double best = std::numeric_limits<double>::infinity();
  GridCell best_cell{};
  Eigen::Vector2d best_look = Eigen::Vector2d::Zero();
  GridCell best_look_cell{};
  std::vector<uint8_t> done(frontiers_.size(), 0);
  const double most_gain = options_.gain_weight * options_.gain_cap;
  const auto settled = [&](size_t index, double g) {
    if (g - most_gain > best) return true;
    const auto it = candidates.find(index);
    if (it == candidates.end()) return false;
    const GridCell c{int(index % size_t(grid_.cols())), int(index / size_t(grid_.cols()))};
    for (const Candidate& k : it->second) {
      if (done[size_t(k.frontier)]) continue;
      done[size_t(k.frontier)] = 1;
      const Frontier& f = frontiers_[size_t(k.frontier)];
      const Eigen::Vector2d to = grid_.Centre(c) - Xy(e);
      const double travel = to.norm() > 1e-9 ? std::atan2(to.y(), to.x()) : e.yaw;
      double turn = to.norm() > 1e-9 ? std::abs(WrapAngle(travel - e.yaw)) : 0.0;
      const Eigen::Vector2d look = options_.face_only_open ? grid_.Centre(k.seen) : f.centroid;
      if (options_.face_only_open) {
        // And the turn on arrival, from the way it came to the frontier it is to see.
        const Eigen::Vector2d v = look - grid_.Centre(c);
        if (v.norm() > 1e-9)
          turn += std::max(0.0, std::abs(WrapAngle(std::atan2(v.y(), v.x()) - travel)) -
                                    options_.face_tolerance);
      }
      const double score = g - options_.gain_weight * std::min(f.Length(res), options_.gain_cap) +
                           options_.turn_weight * turn;
      if (score < best) {
        best = score;
        best_cell = c;
        best_look = look;
        best_look_cell = k.seen;
      }
    }
    return false;
  };
  std::vector<double> cost, length;
  std::vector<long long> parent;
  PathCostsUntil(grid_, clearance_, start, po, settled, &cost, &parent, &length);
  if (!std::isfinite(best)) return false;
  path_ = PathTo(grid_, best_cell, cost, parent, length);
  if (!path_.found) return false;
  goal_ = best_cell;
  goal_look_ = best_look;
  look_cell_ = best_look_cell;
  has_goal_ = true;
  goal_steps_ = 0;
  goal_best_length_ = path_.length;
  ++motions_.goals;
  return true;
}

bool Explorer::Replan(bool keep_goal) {
  ++replans_;
  since_plan_ = 0;
  facing_ = false;
  if (options_.obstacles_from_map) RebuildObstacles();
  // Incremental: only what changed since the last plan, and its surroundings (clearance.h).
  const std::pair<GridCell, GridCell> dirty = grid_.TakeDirty();
  if (clearance_.max_distance() <= 0)
    clearance_ = Clearance::Compute(grid_, options_.planner.ClearanceCap());
  else
    clearance_.Update(grid_, dirty.first, dirty.second);
  frontiers_ = FindFrontiers(grid_, options_.min_frontier_cells);
  DropTriedFrontiers();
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
      if (ok && path_.length < goal_best_length_ - options_.progress_distance) {
        goal_best_length_ = path_.length;
        goal_steps_ = 0;
      }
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
  if (stuck_in_row_ >= options_.stuck_turns) {
    finished_ = true;
    stop_reason_ = "stuck";
    return false;
  }
  if (loop_) SyncLost();
  if (finished_) return false;  // the loop gave up
  if (loop_ && loop_->state() == LoopState::kGaveUp) {
    finished_ = true;
    stop_reason_ = "lost";
    return false;
  }
  if (relocalizing()) {
    SyncLost();  // an episode the caller's loop started (the UI's measure)
    Relocalize();
    return true;
  }
  if (measure_after_found_) {  // relocalized: the first view at the found pose, then plan
    measure_after_found_ = false;
    sim_.Measure();
    if (JudgeFrame()) Observe();
    ++steps_;
    return true;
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
    if (!facing_ && goal_steps_ > options_.progress_steps) {
      Abandon();  // no progress towards it: the plan is not working
      since_plan_ = options_.replan_every;
      continue;
    }
    const PlanarPose e = sim_.robot().Estimate();
    const Eigen::Vector2d here = Xy(e), goal = grid_.Centre(goal_);
    if (!facing_ && options_.face_only_open && Dist(here, goal) <= options_.goal_tolerance) {
      // Arrived: is the part of the frontier it came to see still open?
      bool open = false;
      for (int dy = -2; dy <= 2 && !open; ++dy)
        for (int dx = -2; dx <= 2 && !open; ++dx)
          open = IsFrontierCell(grid_, {look_cell_.x + dx, look_cell_.y + dy});
      if (!open) {
        ++motions_.faces_skipped;
        AddVisited(goal);
        has_goal_ = false;
        continue;
      }
    }
    if (facing_ || Dist(here, goal) <= options_.goal_tolerance) {
      // Arrived: look at the frontier, then drop it (what is left of it cannot be seen from here).
      facing_ = true;
      const Eigen::Vector2d d = goal_look_ - here;
      if (d.norm() > 1e-6 &&
          TurnToward(std::atan2(d.y(), d.x()), &ExploreMotions::face, options_.face_tolerance))
        return true;
      MarkTried();  // what is still open there after looking counts one try
      AddVisited(goal);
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
      if (++blocked_ >= 3) Abandon();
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
