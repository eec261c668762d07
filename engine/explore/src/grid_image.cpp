#include "ceilsim/explore/grid_image.h"

#include <stb_image_write.h>

#include "ceilsim/core/error.h"

namespace ceilsim {

Image<Rgb> DrawExplorerGrid(const Explorer& ex) {
  const OccupancyGrid& g = ex.grid();
  GridCell lo = g.touched_lo(), hi = g.touched_hi();
  if (lo.x > hi.x) lo = hi = {0, 0};
  const int w = hi.x - lo.x + 1, h = hi.y - lo.y + 1;
  Image<Rgb> img(w, h, Rgb{128, 128, 128});
  auto put = [&](GridCell c, Rgb col) {
    if (c.x >= lo.x && c.y >= lo.y && c.x <= hi.x && c.y <= hi.y) img.at(c.x - lo.x, hi.y - c.y) = col;
  };
  for (int y = lo.y; y <= hi.y; ++y)
    for (int x = lo.x; x <= hi.x; ++x) {
      const CellState s = g.State({x, y});
      if (s == CellState::kFree) put({x, y}, {255, 255, 255});
      else if (s == CellState::kOccupied) put({x, y}, {0, 0, 0});
    }
  for (const Frontier& f : ex.frontiers())
    for (const GridCell& c : f.cells) put(c, {40, 90, 255});
  for (const GridCell& c : ex.plan().cells) put(c, {230, 30, 30});
  if (ex.has_goal()) put(ex.goal(), {0, 200, 0});
  return img;
}

void WriteExplorerGrid(const std::string& path, const Explorer& ex) {
  const Image<Rgb> img = DrawExplorerGrid(ex);
  if (!stbi_write_png(path.c_str(), img.width, img.height, 3, img.data.data(), img.width * 3))
    throw InputError(path + ": cannot write PNG");
}

}  // namespace ceilsim
