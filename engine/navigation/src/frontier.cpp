#include "ceilsim/navigation/frontier.h"

namespace ceilsim {

bool IsFrontierCell(const OccupancyGrid& grid, GridCell c) {
  if (grid.State(c) != CellState::kFree) return false;
  const GridCell n[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
  for (const GridCell& m : n)
    if (grid.State(m) == CellState::kUnknown) return true;
  return false;
}

std::vector<Frontier> FindFrontiers(const OccupancyGrid& grid, int min_cells) {
  std::vector<Frontier> out;
  const GridCell lo = grid.touched_lo(), hi = grid.touched_hi();
  if (lo.x > hi.x) return out;
  const int w = hi.x - lo.x + 1, h = hi.y - lo.y + 1;
  std::vector<uint8_t> mark(size_t(w) * h, 0);  // 1 = frontier cell, 2 = already grouped
  auto at = [&](int x, int y) -> uint8_t& { return mark[size_t(y - lo.y) * w + (x - lo.x)]; };
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) at(x, y) = IsFrontierCell(grid, {x, y}) ? 1 : 0;
  std::vector<GridCell> stack;
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) {
      if (at(x, y) != 1) continue;
      Frontier f;
      at(x, y) = 2;
      stack.assign(1, {x, y});
      while (!stack.empty()) {
        const GridCell c = stack.back();
        stack.pop_back();
        f.cells.push_back(c);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = c.x + dx, ny = c.y + dy;
            if (nx < lo.x || ny < lo.y || nx > hi.x || ny > hi.y || at(nx, ny) != 1) continue;
            at(nx, ny) = 2;
            stack.push_back({nx, ny});
          }
      }
      if (int(f.cells.size()) < min_cells) continue;
      for (const GridCell& c : f.cells) f.centroid += grid.Centre(c);
      f.centroid /= double(f.cells.size());
      out.push_back(std::move(f));
    }
  return out;
}

}  // namespace ceilsim
