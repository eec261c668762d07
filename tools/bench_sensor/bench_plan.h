#pragma once
// The plans and poses every sensor benchmark shares (bench_sensor and its Embree peer): the
// world given on the command line (default: the built-in apartment), a plain 10 x 7.5 m box
// plan, and 20 seeded poses in each, level or tilted.
#include <algorithm>
#include <chrono>
#include <vector>

#include "ceilsim/core/pose.h"
#include "ceilsim/core/random.h"
#include "ceilsim/sensor/exact_caster.h"
#include "ceilsim/world/world.h"

namespace ceilsim::bench {

// 10 x 7.5 m room, 0.025 m cells, one ring of wall cells: free x in [0.025, 9.975), y in
// [0.025, 7.475), floor 0, ceiling 2.5.
inline World BoxPlan() {
  World w;
  w.cols = 400, w.rows = 300, w.scale = 0.025;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix)
      if (ix == 0 || iy == 0 || ix == w.cols - 1 || iy == w.rows - 1)
        w.wall[size_t(iy) * w.cols + ix] = 1;
  w.Finalize();
  return w;
}

// The box plan's range along a unit ray: the nearest of its six planes.
inline double BoxAnalytic(const World& w, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double lo[3] = {w.scale, w.scale, w.floor},
               hi[3] = {(w.cols - 1) * w.scale, (w.rows - 1) * w.scale, w.ceiling};
  double t = kNoHit;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) t = std::min(t, (hi[a] - o[a]) / d[a]);
    if (d[a] < 0) t = std::min(t, (lo[a] - o[a]) / d[a]);
  }
  return t;
}

// 20 poses at free cells at least 0.4 m from any wall, heights 0.2..1.6 m above the cell's
// floor, all headings; `tilted` adds pitch in [-30, 30] and roll in [-10, 10] degrees.
inline std::vector<Pose> FixedPoses(const World& w, bool tilted) {
  std::vector<Pose> poses;
  Rng rng(2024);
  while (poses.size() < 20) {
    const int ix = int(rng.Uniform() * w.cols), iy = int(rng.Uniform() * w.rows);
    if (w.IsWall(ix, iy) || w.clearance[size_t(iy) * w.cols + ix] * w.scale < 0.4) continue;
    Pose p;
    p.position = {w.CellMin(ix, iy).x() + 0.5 * w.scale, w.CellMin(ix, iy).y() + 0.5 * w.scale,
                  w.FloorAt(ix, iy) + 0.2 + 1.4 * rng.Uniform()};
    p.yaw = Deg2Rad(360.0 * rng.Uniform() - 180.0);
    if (tilted)
      p.pitch = Deg2Rad(60.0 * rng.Uniform() - 30.0), p.roll = Deg2Rad(20.0 * rng.Uniform() - 10.0);
    poses.push_back(p);
  }
  return poses;
}

// Wall time of fn() in milliseconds.
template <class F>
double Millis(F&& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace ceilsim::bench
