#pragma once
// Two more small worlds for the relocalization tests, built in code (0.05 m cells):
//  - TwinRooms: two identical 4 x 3 m rooms side by side, the second the first moved 4.1 m
//    east (a 0.1 m wall between them, no door), each with a pillar off its centre and a notch
//    in its north-east corner, so each room alone is not symmetric but the pair is repetitive.
//  - OpenHall: one empty 9 x 9 m hall, its walls beyond the camera's 8 m from most of it.
#include "ceilsim/world/world.h"

namespace ceilsim::relocalization {

// Room A: free x in [0.1, 4.1], y in [0.1, 3.1] minus the pillar x in [1.1, 1.5], y in
// [0.9, 1.3] and the notch x > 3.1, y > 2.3. Room B: the same, 4.1 m east (x in [4.2, 8.2]).
inline World TwinRooms() {
  World w;
  w.cols = 166;
  w.rows = 64;
  w.scale = 0.05;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  auto filled_in_a = [](double x, double y) {  // x, y relative to room A
    const bool border = x < 0.1 || y < 0.1 || x > 4.1 || y > 3.1;
    const bool notch = x > 3.1 && y > 2.3;
    const bool pillar = x > 1.1 && x < 1.5 && y > 0.9 && y < 1.3;
    return border || notch || pillar;
  };
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      const double x = (ix + 0.5) * w.scale, y = (iy + 0.5) * w.scale;
      const bool filled = x < 4.15 ? filled_in_a(x, y) : filled_in_a(x - 4.1, y);
      w.wall[size_t(iy) * w.cols + ix] = filled;
    }
  w.source = "twin rooms";
  w.Finalize();
  return w;
}

// Free x, y in [0.1, 9.1].
inline World OpenHall() {
  World w;
  w.cols = 184;
  w.rows = 184;
  w.scale = 0.05;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      const double x = (ix + 0.5) * w.scale, y = (iy + 0.5) * w.scale;
      w.wall[size_t(iy) * w.cols + ix] = x < 0.1 || y < 0.1 || x > 9.1 || y > 9.1;
    }
  w.source = "open hall";
  w.Finalize();
  return w;
}

}  // namespace ceilsim::relocalization
