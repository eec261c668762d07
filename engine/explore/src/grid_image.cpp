#include "ceilsim/explore/grid_image.h"

#include <stb_image_write.h>

#include <cassert>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"

namespace ceilsim {

Image<Rgb> DrawExplorerGrid(const Explorer& ex, int scale) {
  assert(scale >= 1);
  const OccupancyGrid& g = ex.grid();
  GridCell lo = g.touched_lo(), hi = g.touched_hi();
  if (lo.x > hi.x) lo = hi = {0, 0};
  const int w = hi.x - lo.x + 1, h = hi.y - lo.y + 1;
  Image<Rgb> img(w * scale, h * scale, Rgb{128, 128, 128});
  auto put = [&](GridCell c, Rgb col) {
    if (c.x < lo.x || c.y < lo.y || c.x > hi.x || c.y > hi.y) return;
    for (int j = 0; j < scale; ++j)
      for (int i = 0; i < scale; ++i)
        img.at((c.x - lo.x) * scale + i, (hi.y - c.y) * scale + j) = col;
  };
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) {
      const CellState s = g.State({x, y});
      if (s == CellState::kFree)
        put({x, y}, {255, 255, 255});
      else if (s == CellState::kOccupied)
        put({x, y}, {0, 0, 0});
    }
  for (const Frontier& f : ex.frontiers())
    for (const GridCell& c : f.cells) put(c, {40, 90, 255});
  for (const GridCell& c : ex.plan().cells) put(c, {230, 30, 30});
  if (ex.has_goal()) put(ex.goal(), {0, 200, 0});
  return img;
}

void WriteExplorerGrid(const std::string& path, const Explorer& ex, int scale) {
  const Image<Rgb> img = DrawExplorerGrid(ex, scale);
  WritePng8(path, img.width, img.height, 3, reinterpret_cast<const uint8_t*>(img.data.data()),
            img.width * 3);
}

Image<Rgb> DrawCoverageMisses(const World& w, const CoverageScorer& scorer,
                              const OccupancyGrid& grid) {
  Image<Rgb> img(w.cols, w.rows, Rgb{0, 0, 0});
  const std::vector<uint8_t>& reach = scorer.reachable();
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      Rgb& px = img.at(ix, w.rows - 1 - iy);
      if (w.IsWall(ix, iy)) {
        px = {70, 70, 70};
        continue;
      }
      if (!reach[size_t(iy) * w.cols + ix]) continue;
      const Eigen::Vector2d c = w.CellMin(ix, iy) + Eigen::Vector2d::Constant(w.scale / 2);
      const CellState s = grid.StateAt(c.x(), c.y());
      px = s == CellState::kFree       ? Rgb{255, 255, 255}
           : s == CellState::kOccupied ? Rgb{255, 150, 0}
                                       : Rgb{230, 30, 30};
    }
  return img;
}

void WriteCoverageMisses(const std::string& path, const World& w, const CoverageScorer& scorer,
                         const OccupancyGrid& grid) {
  const Image<Rgb> img = DrawCoverageMisses(w, scorer, grid);
  WritePng8(path, img.width, img.height, 3, reinterpret_cast<const uint8_t*>(img.data.data()),
            img.width * 3);
}

}  // namespace ceilsim
