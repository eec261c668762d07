// bench_sensor: times the range camera (docs/sensor.md "Benchmarks") on 20 fixed poses of a
// world (default: the built-in apartment) and of a plain 10 x 7.5 m box plan, and measures the
// exact caster's error against analytic ranges in the box plan.
//   bench_sensor [--world FILE|default] [--threads N] [--march-poses N] [--quick]
//                [--only exact,march,noise,accuracy]
// Sections:
//   exact     the exact caster, level and tilted poses, 640x480 and 320x240
//   march     the report's marcher (CastMethod::kMarch) against a plain 1 cm fixed-step
//             marcher of the same plan (the peer, below), and how many pixels they share
//   noise     the Kinect noise stages at 320x240: the noisy render minus the noiseless one, and
//             ApplyImageNoise alone; the bytes for 1..4 threads compared
//   accuracy  exact and marcher errors against the box plan's analytic ranges
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "bench_plan.h"
#include "ceilsim/sensor/exact_caster.h"
#include "ceilsim/sensor/range_camera.h"
#include "ceilsim/world/world_loader.h"

using namespace ceilsim;
using namespace ceilsim::bench;

namespace {

struct Timing {
  double median_ms = 0, fps = 0, mrays = 0;
  double cpu_ms = 0;  // process CPU time per frame, summed over threads (robust to a loaded host)
};

template <class Render>
Timing Time(const std::vector<Pose>& poses, const CameraIntrinsics& K, int reps, Render&& render) {
  std::vector<double> ms;
  const std::clock_t c0 = std::clock();
  for (int r = 0; r < reps; ++r)
    for (const Pose& p : poses) {
      ImageF im;
      ms.push_back(Millis([&] { im = render(p); }));
      if (im.data.empty()) std::abort();
    }
  Timing t;
  t.cpu_ms = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC / double(ms.size());
  t.median_ms = Median(ms);
  t.fps = 1000.0 / t.median_ms;
  t.mrays = double(K.width) * K.height / (t.median_ms * 1000.0);
  return t;
}

// The peer of the report's marcher: a plain fixed-step marcher of the same plan, written the
// obvious way (samples at t = k step, a cell look-up by multiplying with 1 / scale, the wall
// byte, the cell's floor, the ceiling, each object's voxel), nothing skipped.
double PlainMarch(const World& w, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                  double max_range, double step) {
  const double inv_s = 1.0 / w.scale, gx = w.origin.x(), gy = w.origin.y();
  for (long k = 1;; ++k) {
    const double t = double(k) * step;
    if (t > max_range) return 0.0;
    const double x = o.x() + t * d.x(), y = o.y() + t * d.y(), z = o.z() + t * d.z();
    if (z >= w.ceiling) return t;
    const int ix = int(std::floor((x - gx) * inv_s)), iy = int(std::floor((y - gy) * inv_s));
    if (ix < 0 || iy < 0 || ix >= w.cols || iy >= w.rows) return t;
    const size_t c = size_t(iy) * w.cols + ix;
    if (w.wall[c]) return t;
    if (z <= (w.floor_offset.empty() ? w.floor : w.floor + w.floor_offset[c])) return t;
    for (const VoxelObject& ob : w.objects) {
      const double inv_v = 1.0 / ob.voxel;
      const int vx = int(std::floor((x - ob.position.x()) * inv_v));
      const int vy = int(std::floor((y - ob.position.y()) * inv_v));
      const int vz = int(std::floor((z - ob.position.z()) * inv_v));
      if (ob.Filled(vx, vy, vz)) return t;
    }
  }
}

ImageF RenderPlainMarch(const World& w, const Pose& p, const CameraOptions& o) {
  const CameraIntrinsics& K = o.intrinsics;
  ImageF out(K.width, K.height, 0.0f);
  const PixelRays rays(p, K);
  ParallelFor(K.height, o.threads, [&](int row) {
    for (int u = 0; u < K.width; ++u) {
      const double t = PlainMarch(w, p.position, rays.Dir(u, row), K.max_range, o.march_step);
      out.data[size_t(row) * K.width + u] = (t >= K.min_range && t > 0.0) ? float(t) : 0.0f;
    }
  });
  return out;
}

std::vector<std::string> Split(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  for (size_t at; (at = list.find(',', start)) != std::string::npos; start = at + 1)
    out.push_back(list.substr(start, at - start));
  out.push_back(list.substr(start));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string world_arg = "default", only;
  int threads = 2, march_poses = 20;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--world") && i + 1 < argc) world_arg = argv[++i];
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--march-poses") && i + 1 < argc) march_poses = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
      only = argv[++i];
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else {
      std::fprintf(
          stderr,
          "usage: bench_sensor [--world FILE|default] [--threads N] [--march-poses N] [--quick] "
          "[--only exact,march,noise,accuracy]\n");
      return 2;
    }
  }
  const std::vector<std::string> sections = only.empty() ? std::vector<std::string>{} : Split(only);
  for (const std::string& sec : sections)
    if (sec != "exact" && sec != "march" && sec != "noise" && sec != "accuracy") {
      std::fprintf(stderr,
                   "bench_sensor: --only: '%s' is not one of exact, march, noise, accuracy\n",
                   sec.c_str());
      return 2;
    }
  auto Wants = [&](const std::string&, const char* section) {
    return sections.empty() ||
           std::find(sections.begin(), sections.end(), section) != sections.end();
  };
  if (threads < 1 || march_poses < 1) {
    std::fprintf(stderr, "bench_sensor: --threads and --march-poses must be at least 1\n");
    return 2;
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
        const CameraIntrinsics& K = o.intrinsics;
        if (Wants(only, "exact")) {
          const Timing e =
              Time(poses, K, reps, [&](const Pose& p) { return RenderRangeExact(w, p, o); });
          std::printf("exact %-5s %-6s %dx%d  %8.3f ms (cpu %8.3f) %8.1f fps %7.1f Mrays/s\n",
                      scene, tilted ? "tilted" : "level", width, height, e.median_ms, e.cpu_ms,
                      e.fps, e.mrays);
        }
        if (Wants(only, "march")) {
          CameraOptions m = o;
          m.method = CastMethod::kMarch;
          const std::vector<Pose> some(poses.begin(),
                                       poses.begin() + std::min<size_t>(poses.size(), march_poses));
          const Timing report =
              Time(some, K, 1, [&](const Pose& p) { return RenderRangeExact(w, p, m); });
          const Timing plain =
              Time(some, K, 1, [&](const Pose& p) { return RenderPlainMarch(w, p, m); });
          long same = 0, all = 0;
          for (const Pose& p : some) {
            const ImageF a = RenderRangeExact(w, p, m), b = RenderPlainMarch(w, p, m);
            for (size_t i = 0; i < a.data.size(); ++i) same += a.data[i] == b.data[i];
            all += long(a.data.size());
          }
          std::printf(
              "march %-5s %-6s %dx%d  report's %8.1f ms (cpu %8.1f) | plain peer %8.1f ms (cpu "
              "%8.1f) | "
              "report/plain %.2f | %zu poses, %.4f%% of pixels equal\n",
              scene, tilted ? "tilted" : "level", width, height, report.median_ms, report.cpu_ms,
              plain.median_ms, plain.cpu_ms, report.median_ms / plain.median_ms, some.size(),
              100.0 * double(same) / double(all));
        }
        if (Wants(only, "noise") && width == 320) {
          // The Kinect noise stages: the noisy render (lateral re-cast, edges, axial,
          // quantisation, dropout) minus the noiseless render of the same pose.
          CameraOptions n = o;
          n.intrinsics.min_range = 0.1;
          CameraOptions clean = n;
          n.noise = SensorNoise::Kinect(1);
          std::vector<double> exact_ms, noisy_ms, stages_ms, image_ms;
          double cpu[3] = {0, 0, 0};  // process CPU ms: exact, kinect, image stages
          auto cpu_ms = [] { return 1000.0 * double(std::clock()) / CLOCKS_PER_SEC; };
          for (int r = 0; r < reps; ++r)
            for (size_t k = 0; k < poses.size(); ++k) {
              ImageF a, b;
              const uint64_t frame = uint64_t(r * 100 + k);
              double c0 = cpu_ms();
              exact_ms.push_back(Millis([&] { a = RenderRangeExact(w, poses[k], clean); }));
              double c1 = cpu_ms();
              noisy_ms.push_back(Millis([&] { b = RenderRange(w, poses[k], n, frame); }));
              double c2 = cpu_ms();
              stages_ms.push_back(noisy_ms.back() - exact_ms.back());
              image_ms.push_back(
                  Millis([&] { ApplyImageNoise(n.intrinsics, n.noise, frame, &a, n.threads); }));
              double c3 = cpu_ms();
              cpu[0] += c1 - c0, cpu[1] += c2 - c1, cpu[2] += c3 - c2;
            }
          const double frames = double(exact_ms.size());
          bool same = true;
          for (size_t k = 0; k < poses.size(); k += 5) {
            CameraOptions t = n;
            t.threads = 1;
            const ImageF ref = RenderRange(w, poses[k], t, k);
            for (int th = 2; th <= 4; ++th) {
              t.threads = th;
              same = same && RenderRange(w, poses[k], t, k).data == ref.data;
            }
          }
          std::printf(
              "noise %-5s %-6s %dx%d  exact %7.3f ms | kinect %7.3f ms | stages (kinect - exact) "
              "%7.3f ms | "
              "image stages alone %7.3f ms | cpu a frame: exact %7.3f, kinect %7.3f, image stages "
              "%7.3f ms | "
              "1..4 threads same bytes: %s\n",
              scene, tilted ? "tilted" : "level", width, height, Median(exact_ms), Median(noisy_ms),
              Median(stages_ms), Median(image_ms), cpu[0] / frames, cpu[1] / frames,
              cpu[2] / frames, same ? "yes" : "NO");
        }
      }
    }
  }
  if (!Wants(only, "accuracy")) return 0;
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
