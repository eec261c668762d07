#include "ceilsim/navigation/astar.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>

#include "ceilsim/core/error.h"

namespace ceilsim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

double StepCost(const Clearance& clr, const PlannerOptions& o, GridCell to, double len) {
  const double c = clr.At(to), hard = o.HardRadius(), soft = o.SoftRadius();
  if (c >= soft || soft <= hard) return len;
  return len * (1.0 + o.inflation_cost * (soft - c) / (soft - hard));
}

struct Node {
  double f;
  long long index;
  bool operator>(const Node& n) const { return f > n.f || (f == n.f && index > n.index); }
};

// Shared search: A* when goal is given (heuristic on), Dijkstra over everything otherwise.
void Search(const OccupancyGrid& grid, const Clearance& clr, GridCell start, const GridCell* goal,
            const PlannerOptions& o, std::vector<double>* g, std::vector<long long>* parent,
            std::vector<double>* len,
            const std::function<bool(size_t, double)>* settled = nullptr) {
  const int cols = grid.cols();
  const size_t n = size_t(cols) * grid.rows();
  g->assign(n, kInf);
  parent->assign(n, -1);
  len->assign(n, kInf);
  if (!grid.InGrid(start)) return;
  const double res = grid.resolution();
  std::vector<uint8_t> closed(n, 0);
  std::priority_queue<Node, std::vector<Node>, std::greater<Node>> open;
  const long long s = (long long)grid.Index(start);
  (*g)[size_t(s)] = 0;
  (*len)[size_t(s)] = 0;
  auto h = [&](GridCell c) { return goal ? res * OctileDistance(c, *goal) : 0.0; };
  open.push({h(start), s});
  const long long goal_index = goal ? (long long)grid.Index(*goal) : -1;
  while (!open.empty()) {
    const Node top = open.top();
    open.pop();
    if (closed[size_t(top.index)]) continue;
    closed[size_t(top.index)] = 1;
    if (top.index == goal_index) return;
    if (settled && (*settled)(size_t(top.index), (*g)[size_t(top.index)])) return;
    const GridCell c{int(top.index % cols), int(top.index / cols)};
    for (int k = 0; k < 8; ++k) {
      const GridCell m{c.x + kDx[k], c.y + kDy[k]};
      if (!grid.InGrid(m) || !Traversable(grid, clr, o, m)) continue;
      if (k >= 4 && (!Traversable(grid, clr, o, {c.x + kDx[k], c.y}) ||
                     !Traversable(grid, clr, o, {c.x, c.y + kDy[k]})))
        continue;  // no corner cutting
      const size_t mi = grid.Index(m);
      if (closed[mi]) continue;
      const double step = res * (k < 4 ? 1.0 : std::sqrt(2.0));
      const double ng = (*g)[size_t(top.index)] + StepCost(clr, o, m, step);
      if (ng < (*g)[mi]) {
        (*g)[mi] = ng;
        (*parent)[mi] = top.index;
        (*len)[mi] = (*len)[size_t(top.index)] + step;
        open.push({ng + h(m), (long long)mi});
      }
    }
  }
}

}  // namespace

void PlannerOptions::Validate(const std::string& what) const {
  auto need = [&](bool ok, const char* field, double v, const char* range) {
    if (!ok || !std::isfinite(v))
      throw InputError(what + "." + field + " = " + std::to_string(v) + " is invalid (" + range +
                       ")");
  };
  need(robot_radius > 0, "robot_radius", robot_radius, "> 0 m");
  need(safety_margin >= 0, "safety_margin", safety_margin, ">= 0 m");
  need(inflation_margin >= safety_margin, "inflation_margin", inflation_margin, ">= safety_margin");
  need(inflation_cost >= 0, "inflation_cost", inflation_cost, ">= 0");
}

double OctileDistance(GridCell a, GridCell b) {
  const double dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
  return std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
}

bool Traversable(const OccupancyGrid& grid, const Clearance& clearance, const PlannerOptions& o,
                 GridCell c) {
  return grid.State(c) == CellState::kFree && clearance.At(c) > o.HardRadius();
}

Path PlanPath(const OccupancyGrid& grid, const Clearance& clearance, GridCell start, GridCell goal,
              const PlannerOptions& options) {
  options.Validate();
  auto name = [](GridCell c) {
    return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
  };
  if (!grid.InGrid(goal))
    throw InputError("planner: goal cell " + name(goal) + " is outside the grid");
  if (grid.State(goal) == CellState::kOccupied)
    throw InputError("planner: goal cell " + name(goal) + " is in an obstacle");
  if (!Traversable(grid, clearance, options, goal))
    throw InputError("planner: goal cell " + name(goal) + " is not free for a robot of radius " +
                     std::to_string(options.robot_radius) + " m (clearance " +
                     std::to_string(clearance.At(goal)) + " m, needs > " +
                     std::to_string(options.HardRadius()) + " m, or the cell is unknown)");
  if (!grid.InGrid(start))
    throw InputError("planner: start cell " + name(start) + " is outside the grid");
  std::vector<double> g, len;
  std::vector<long long> parent;
  Search(grid, clearance, start, &goal, options, &g, &parent, &len);
  Path p;
  const size_t gi = grid.Index(goal);
  if (!std::isfinite(g[gi])) return p;
  p.found = true;
  p.cost = g[gi];
  p.length = len[gi];
  for (long long i = (long long)gi; i >= 0; i = parent[size_t(i)])
    p.cells.push_back({int(i % grid.cols()), int(i / grid.cols())});
  std::reverse(p.cells.begin(), p.cells.end());
  return p;
}

std::vector<double> PathCosts(const OccupancyGrid& grid, const Clearance& clearance, GridCell start,
                              const PlannerOptions& options, std::vector<long long>* parent,
                              std::vector<double>* lengths) {
  options.Validate();
  std::vector<double> g, len;
  std::vector<long long> par;
  Search(grid, clearance, start, nullptr, options, &g, &par, &len);
  if (parent) *parent = std::move(par);
  if (lengths) *lengths = std::move(len);
  return g;
}

void PathCostsUntil(const OccupancyGrid& grid, const Clearance& clearance, GridCell start,
                    const PlannerOptions& options,
                    const std::function<bool(size_t, double)>& settled, std::vector<double>* costs,
                    std::vector<long long>* parent, std::vector<double>* lengths) {
  options.Validate();
  std::vector<double> g, len;
  std::vector<long long> par;
  Search(grid, clearance, start, nullptr, options, &g, &par, &len, &settled);
  if (costs) *costs = std::move(g);
  if (parent) *parent = std::move(par);
  if (lengths) *lengths = std::move(len);
}

Path PathTo(const OccupancyGrid& grid, GridCell goal, const std::vector<double>& costs,
            const std::vector<long long>& parent, const std::vector<double>& lengths) {
  Path p;
  if (!grid.InGrid(goal)) return p;
  const size_t gi = grid.Index(goal);
  if (gi >= costs.size() || !std::isfinite(costs[gi])) return p;
  p.found = true;
  p.cost = costs[gi];
  p.length = lengths[gi];
  for (long long i = (long long)gi; i >= 0; i = parent[size_t(i)])
    p.cells.push_back({int(i % grid.cols()), int(i / grid.cols())});
  std::reverse(p.cells.begin(), p.cells.end());
  return p;
}

}  // namespace ceilsim
