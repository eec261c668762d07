// bench_sensor: times the exact caster and the report's marcher on 20 fixed poses of a world
// (default: the built-in apartment) and measures the exact caster's error against analytic
// ranges in a 10 x 7.5 m box plan, where every range is the nearest of six planes.
//   bench_sensor [--world FILE|default] [--threads N] [--march-poses N] [--quick]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "ceilsim/core/random.h"
#include "ceilsim/sensor/exact_caster.h"
#include "ceilsim/sensor/range_camera.h"
#include "ceilsim/world/world_loader.h"

using namespace ceilsim;

namespace {

// 10 x 7.5 m room, 0.025 m cells, one ring of wall cells: free x in [0.025, 9.975), y in
// [0.025, 7.475), floor 0, ceiling 2.5.
World BoxPlan() {
  World w;
  w.cols = 400, w.rows = 300, w.scale = 0.025;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix)
      if (ix == 0 || iy == 0 || ix == w.cols - 1 || iy == w.rows - 1) w.wall[size_t(iy) * w.cols + ix] = 1;
  w.Finalize();
  return w;
}

double BoxAnalytic(const World& w, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double lo[3] = {w.scale, w.scale, w.floor}, hi[3] = {(w.cols - 1) * w.scale, (w.rows - 1) * w.scale, w.ceiling};
  double t = kNoHit;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) t = std::min(t, (hi[a] - o[a]) / d[a]);
    if (d[a] < 0) t = std::min(t, (lo[a] - o[a]) / d[a]);
  }
  return t;
}

// 20 poses at free cells at least 0.4 m from any wall, heights 0.2..1.6 m, all headings;
// `tilted` adds pitch in [-30, 30] and roll in [-10, 10] degrees.
std::vector<Pose> FixedPoses(const World& w, bool tilted) {
  std::vector<Pose> poses;
  Rng rng(2024);
  while (poses.size() < 20) {
    const int ix = int(rng.Uniform() * w.cols), iy = int(rng.Uniform() * w.rows);
    if (w.IsWall(ix, iy) || w.clearance[size_t(iy) * w.cols + ix] * w.scale < 0.4) continue;
    Pose p;
    p.position = {w.CellMin(ix, iy).x() + 0.5 * w.scale, w.CellMin(ix, iy).y() + 0.5 * w.scale,
                  w.FloorAt(ix, iy) + 0.2 + 1.4 * rng.Uniform()};
    p.yaw = Deg2Rad(360.0 * rng.Uniform() - 180.0);
    if (tilted) p.pitch = Deg2Rad(60.0 * rng.Uniform() - 30.0), p.roll = Deg2Rad(20.0 * rng.Uniform() - 10.0);
    poses.push_back(p);
  }
  return poses;
}

struct Timing {
  double median_ms = 0, fps = 0, mrays = 0;
  double cpu_ms = 0;  // process CPU time per frame, summed over threads (robust to a loaded host)
};

Timing Time(const World& w, const std::vector<Pose>& poses, CameraOptions o, int reps) {
  std::vector<double> ms;
  const std::clock_t c0 = std::clock();
  for (int r = 0; r < reps; ++r)
    for (const Pose& p : poses) {
      const auto t0 = std::chrono::steady_clock::now();
      const ImageF im = RenderRangeExact(w, p, o);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (im.data.empty()) std::abort();
    }
  Timing t;
  t.cpu_ms = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC / double(ms.size());
  std::sort(ms.begin(), ms.end());
  t.median_ms = ms[ms.size() / 2];
  t.fps = 1000.0 / t.median_ms;
  t.mrays = double(o.intrinsics.width) * o.intrinsics.height / (t.median_ms * 1000.0);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  std::string world_arg = "default";
  int threads = 2, march_poses = 20;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--world") && i + 1 < argc) world_arg = argv[++i];
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--march-poses") && i + 1 < argc) march_poses = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else {
      std::fprintf(stderr, "usage: bench_sensor [--world FILE|default] [--threads N] [--march-poses N] [--quick]\n");
      return 2;
    }
  }
  const World box = BoxPlan();
  World world;
  try {
    world = LoadWorldOrDefault(world_arg);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_sensor: %s\n", e.what());
    return 2;
  }
  std::printf("world %s: %dx%d cells at %.3f m (%.2f x %.2f m), %zu objects, floor %s; %d threads\n",
              world.source.c_str(), world.cols, world.rows, world.scale, world.Extent().x(), world.Extent().y(),
              world.objects.size(), world.floor_min == world.floor_max ? "flat" : "height map", threads);
  const int reps = quick ? 1 : 3;
  for (const char* scene : {"world", "box"}) {
    const World& w = std::strcmp(scene, "box") ? world : box;
    for (bool tilted : {false, true}) {
      const std::vector<Pose> poses = FixedPoses(w, tilted);
      for (auto [width, height] : {std::pair{640, 480}, std::pair{320, 240}}) {
        CameraOptions o;
        o.intrinsics.width = width, o.intrinsics.height = height;
        o.intrinsics.min_range = 0.0;
        o.threads = threads;
        const Timing e = Time(w, poses, o, reps);
        o.method = CastMethod::kMarch;
        const std::vector<Pose> some(poses.begin(), poses.begin() + std::min<size_t>(poses.size(), march_poses));
        const Timing m = Time(w, some, o, 1);
        std::printf("%-5s %-6s %dx%d  exact %8.3f ms (cpu %8.3f) %8.1f fps %7.1f Mrays/s | march %8.1f ms (cpu %8.1f) %6.2f fps %6.3f Mrays/s\n",
                    scene, tilted ? "tilted" : "level", width, height, e.median_ms, e.cpu_ms, e.fps, e.mrays,
                    m.median_ms, m.cpu_ms, m.fps, m.mrays);
      }
    }
  }
  // Accuracy in the box plan, every pixel of the 20 level and 20 tilted poses at 320x240.
  CameraIntrinsics K;
  K.width = 320, K.height = 240;
  const ExactCaster caster(box);
  double max_exact = 0, max_march = 0, sum_march = 0;
  long n = 0;
  for (bool tilted : {false, true})
    for (const Pose& p : FixedPoses(box, tilted)) {
      const PixelRays rays(p, K);
      for (int row = 0; row < K.height; ++row)
        for (int u = 0; u < K.width; ++u) {
          const Eigen::Vector3d d = rays.Dir(u, row);
          const double truth = BoxAnalytic(box, p.position, d);
          max_exact = std::max(max_exact, std::abs(caster.Cast(p.position, d, 100.0) - truth));
          if (row % 8 == 0 && u % 8 == 0) {
            const double m = CastRay(box, p.position, d, 100.0, CastMethod::kMarch, 0.01);
            max_march = std::max(max_march, std::abs(m - truth));
            sum_march += std::abs(m - truth);
            ++n;
          }
        }
    }
  std::printf("box accuracy: exact max |error| %.3g m over %d rays; march (0.01 m) max %.4f m, mean %.4f m over %ld rays\n",
              max_exact, 40 * 320 * 240, max_march, sum_march / double(n), n);
  return 0;
}
