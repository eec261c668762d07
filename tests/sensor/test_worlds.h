#pragma once
// Worlds built in code for the sensor tests: a 5 m box, 200 x 200 cells of 0.025 m, the
// border ring of cells is wall, so the free interior is x, y in [0.025, 4.975); floor 0,
// ceiling 2.5.
#include "ceilsim/world/world.h"

namespace ceilsim::test {

inline World Box(int n = 200, double scale = 0.025, bool border = true) {
  World w;
  w.cols = w.rows = n;
  w.scale = scale;
  w.floor = 0.0;
  w.ceiling = 2.5;
  w.wall.assign(size_t(n) * n, 0);
  if (border)
    for (int i = 0; i < n; ++i) {
      w.wall[size_t(i)] = w.wall[size_t(n - 1) * n + i] = 1;
      w.wall[size_t(i) * n] = w.wall[size_t(i) * n + n - 1] = 1;
    }
  w.Finalize();
  return w;
}

inline void SetWall(World& w, int ix0, int iy0, int ix1, int iy1) {  // cells [ix0, ix1) x [iy0, iy1)
  for (int iy = iy0; iy < iy1; ++iy)
    for (int ix = ix0; ix < ix1; ++ix) w.wall[size_t(iy) * w.cols + ix] = 1;
}

inline void SetFloor(World& w, int ix0, int iy0, int ix1, int iy1, float offset) {
  if (w.floor_offset.empty()) w.floor_offset.assign(w.wall.size(), 0.0f);
  for (int iy = iy0; iy < iy1; ++iy)
    for (int ix = ix0; ix < ix1; ++ix) w.floor_offset[size_t(iy) * w.cols + ix] = offset;
}

// The box with a pillar: cells [120, 128) x [96, 104), i.e. x in [3.0, 3.2), y in [2.4, 2.6).
inline World BoxWithPillar() {
  World w = Box();
  SetWall(w, 120, 96, 128, 104);
  w.Finalize();
  return w;
}

}  // namespace ceilsim::test
