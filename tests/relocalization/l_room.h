#pragma once
// The relocalization tests' small world: an L-shaped 6 m x 4 m room with a pillar (not
// symmetric), built in code.
#include "ceilsim/world/world.h"

namespace ceilsim::relocalization {

// 0.05 m cells; free interior x in [0.1, 6.1], y in [0.1, 4.1] minus the north-east block
// x >= 4.1, y >= 2.6 (the L) and a 0.4 m pillar at x in [2.0, 2.4], y in [1.0, 1.4].
inline World LRoom() {
  World w;
  w.cols = 124;
  w.rows = 84;
  w.scale = 0.05;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      const double x = (ix + 0.5) * w.scale, y = (iy + 0.5) * w.scale;
      const bool border = x < 0.1 || y < 0.1 || x > 6.1 || y > 4.1;
      const bool notch = x > 4.1 && y > 2.6;
      const bool pillar = x > 2.0 && x < 2.4 && y > 1.0 && y < 1.4;
      w.wall[size_t(iy) * w.cols + ix] = border || notch || pillar;
    }
  w.source = "L-room";
  w.Finalize();
  return w;
}

}  // namespace ceilsim::relocalization
