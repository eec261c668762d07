// bench_sensor_embree: the exact caster against Embree 3 on the same plans and poses
// (docs/sensor.md "Against Embree"). Benchmark only: ceilsim never links Embree; this target
// is built only when CMake finds it (Debian: libembree-dev, `bash tools/deps.sh --bench`).
//   bench_sensor_embree [--world FILE|default] [--threads N] [--size WxH]
//                       [--scene world|box] [--poses level|tilted] [--side exact|embree] [--reps N]
// --scene, --poses and --side keep one row or one renderer (for `perf stat -e instructions`
// of each side: the scene is built either way), --reps N renders each pose N times (default 1).
// For the world (default: the built-in apartment) and a plain 10 x 7.5 m box plan, level and
// tilted (pitch +-30, roll +-10 degrees), 20 poses each, one run: each pose rendered once by
// the exact caster and once by Embree (rtcIntersect16 packets of 4 x 4 pixels, the same
// ParallelFor over tile rows and thread count); prints the median and total milliseconds of
// each, their ratio, and how many pixels agree to 1 mm (Embree traces in float).
#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_plan.h"
#include "ceilsim/sensor/range_camera.h"
#include "ceilsim/world/world_loader.h"

using namespace ceilsim;
using namespace ceilsim::bench;

namespace {

// The world as quads: wall faces between wall and free cells (runs merged along the face
// line), the floor (runs of equal height along each grid row), the steps between floor
// heights, one ceiling quad, and the faces of filled voxels next to empty ones.
struct Mesh {
  std::vector<std::array<float, 3>> vertices;
  std::vector<std::array<unsigned, 4>> quads;
  void Quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
            const Eigen::Vector3d& d) {
    const unsigned base = unsigned(vertices.size());
    for (const Eigen::Vector3d* p : {&a, &b, &c, &d})
      vertices.push_back({float(p->x()), float(p->y()), float(p->z())});
    quads.push_back({base, base + 1, base + 2, base + 3});
  }
};

Mesh MeshOf(const World& w) {
  Mesh m;
  const double s = w.scale, gx = w.origin.x(), gy = w.origin.y();
  const double z0 = w.floor_min - 0.05, z1 = w.ceiling + 0.05;
  auto X = [&](int i) { return gx + i * s; };
  auto Y = [&](int i) { return gy + i * s; };
  // Walls: faces x = X(b) between cells b - 1 and b, runs along y.
  for (int b = 0; b <= w.cols; ++b)
    for (int iy = 0; iy < w.rows;) {
      if (w.IsWall(b - 1, iy) == w.IsWall(b, iy)) {
        ++iy;
        continue;
      }
      const int start = iy;
      while (iy < w.rows && w.IsWall(b - 1, iy) != w.IsWall(b, iy)) ++iy;
      m.Quad({X(b), Y(start), z0}, {X(b), Y(iy), z0}, {X(b), Y(iy), z1}, {X(b), Y(start), z1});
    }
  for (int b = 0; b <= w.rows; ++b)
    for (int ix = 0; ix < w.cols;) {
      if (w.IsWall(ix, b - 1) == w.IsWall(ix, b)) {
        ++ix;
        continue;
      }
      const int start = ix;
      while (ix < w.cols && w.IsWall(ix, b - 1) != w.IsWall(ix, b)) ++ix;
      m.Quad({X(start), Y(b), z0}, {X(ix), Y(b), z0}, {X(ix), Y(b), z1}, {X(start), Y(b), z1});
    }
  // Floor runs and steps.
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols;) {
      if (w.IsWall(ix, iy)) {
        ++ix;
        continue;
      }
      const int start = ix;
      const double f = w.FloorAt(ix, iy);
      while (ix < w.cols && !w.IsWall(ix, iy) && w.FloorAt(ix, iy) == f) ++ix;
      m.Quad({X(start), Y(iy), f}, {X(ix), Y(iy), f}, {X(ix), Y(iy + 1), f},
             {X(start), Y(iy + 1), f});
    }
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      if (w.IsWall(ix, iy)) continue;
      const double f = w.FloorAt(ix, iy);
      if (!w.IsWall(ix + 1, iy) && w.FloorAt(ix + 1, iy) != f) {
        const double lo = std::min(f, w.FloorAt(ix + 1, iy)),
                     hi = std::max(f, w.FloorAt(ix + 1, iy));
        m.Quad({X(ix + 1), Y(iy), lo}, {X(ix + 1), Y(iy + 1), lo}, {X(ix + 1), Y(iy + 1), hi},
               {X(ix + 1), Y(iy), hi});
      }
      if (!w.IsWall(ix, iy + 1) && w.FloorAt(ix, iy + 1) != f) {
        const double lo = std::min(f, w.FloorAt(ix, iy + 1)),
                     hi = std::max(f, w.FloorAt(ix, iy + 1));
        m.Quad({X(ix), Y(iy + 1), lo}, {X(ix + 1), Y(iy + 1), lo}, {X(ix + 1), Y(iy + 1), hi},
               {X(ix), Y(iy + 1), hi});
      }
    }
  m.Quad({X(0), Y(0), w.ceiling}, {X(w.cols), Y(0), w.ceiling}, {X(w.cols), Y(w.rows), w.ceiling},
         {X(0), Y(w.rows), w.ceiling});
  // Voxel objects: every face of a filled voxel whose neighbour is empty.
  for (const VoxelObject& ob : w.objects)
    for (int k = 0; k < ob.nz; ++k)
      for (int iy = 0; iy < ob.ny; ++iy)
        for (int ix = 0; ix < ob.nx; ++ix) {
          if (!ob.Filled(ix, iy, k)) continue;
          const Eigen::Vector3d lo = ob.position + ob.voxel * Eigen::Vector3d(ix, iy, k);
          const double v = ob.voxel;
          for (int a = 0; a < 3; ++a)
            for (int side : {0, 1}) {
              int n[3] = {ix, iy, k};
              n[a] += side ? 1 : -1;
              if (ob.Filled(n[0], n[1], n[2])) continue;
              const int b = (a + 1) % 3, c = (a + 2) % 3;
              Eigen::Vector3d p = lo;
              p[a] += side * v;
              Eigen::Vector3d eb = Eigen::Vector3d::Zero(), ec = Eigen::Vector3d::Zero();
              eb[b] = v, ec[c] = v;
              m.Quad(p, p + eb, p + eb + ec, p + ec);
            }
        }
  return m;
}

struct EmbreeScene {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  size_t quads = 0;
  EmbreeScene(const World& w, int threads) {
    device = rtcNewDevice(("threads=" + std::to_string(threads)).c_str());
    if (!device) throw std::runtime_error("rtcNewDevice failed");
    rtcSetDeviceErrorFunction(
        device,
        [](void*, RTCError code, const char* text) {
          std::fprintf(stderr, "embree error %d: %s\n", int(code), text);
        },
        nullptr);
    scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    const Mesh mesh = MeshOf(w);
    quads = mesh.quads.size();
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_QUAD);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
    for (size_t i = 0; i < mesh.vertices.size(); ++i)
      std::memcpy(v + 3 * i, mesh.vertices[i].data(), 3 * sizeof(float));
    auto* q = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, 4 * sizeof(unsigned), mesh.quads.size()));
    for (size_t i = 0; i < mesh.quads.size(); ++i)
      std::memcpy(q + 4 * i, mesh.quads[i].data(), 4 * sizeof(unsigned));
    rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);
  }
  ~EmbreeScene() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // RANGE image as the camera's: 4 x 4 pixel packets, rows of tiles handed out by ParallelFor.
  ImageF Render(const Pose& p, const CameraIntrinsics& K, int threads) const {
    ImageF out(K.width, K.height, 0.0f);
    const PixelRays rays(p, K);
    const int tiles_x = (K.width + 3) / 4, tiles_y = (K.height + 3) / 4;
    ParallelFor(tiles_y, threads, [&](int ty) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // primary rays of a 4 x 4 tile
      alignas(64) RTCRayHit16 packet;
      alignas(64) int valid[16];
      for (int tx = 0; tx < tiles_x; ++tx) {
        for (int j = 0; j < 16; ++j) {
          const int u = tx * 4 + (j & 3), row = ty * 4 + (j >> 2);
          valid[j] = (u < K.width && row < K.height) ? -1 : 0;
          const Eigen::Vector3d d = valid[j] ? rays.Dir(u, row) : Eigen::Vector3d(1, 0, 0);
          packet.ray.org_x[j] = float(p.position.x());
          packet.ray.org_y[j] = float(p.position.y());
          packet.ray.org_z[j] = float(p.position.z());
          packet.ray.tnear[j] = 0.0f;
          packet.ray.dir_x[j] = float(d.x());
          packet.ray.dir_y[j] = float(d.y());
          packet.ray.dir_z[j] = float(d.z());
          packet.ray.time[j] = 0.0f;
          packet.ray.tfar[j] = float(K.max_range);
          packet.ray.mask[j] = ~0u;
          packet.ray.id[j] = unsigned(j);
          packet.ray.flags[j] = 0;
          packet.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene, &context, &packet);
        for (int j = 0; j < 16; ++j) {
          if (!valid[j] || packet.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
          const float t = packet.ray.tfar[j];
          if (t >= K.min_range)
            out.data[size_t(ty * 4 + (j >> 2)) * K.width + tx * 4 + (j & 3)] = t;
        }
      }
    });
    return out;
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string world_arg = "default";
  std::string only_scene, only_poses, only_side;
  int threads = 2, width = 640, height = 480, reps = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--world") && i + 1 < argc)
      world_arg = argv[++i];
    else if (!std::strcmp(argv[i], "--scene") && i + 1 < argc)
      only_scene = argv[++i];
    else if (!std::strcmp(argv[i], "--poses") && i + 1 < argc)
      only_poses = argv[++i];
    else if (!std::strcmp(argv[i], "--side") && i + 1 < argc)
      only_side = argv[++i];
    else if (!std::strcmp(argv[i], "--reps") && i + 1 < argc)
      reps = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--size") && i + 1 < argc &&
             std::sscanf(argv[i + 1], "%dx%d", &width, &height) == 2)
      ++i;
    else {
      std::fprintf(stderr,
                   "usage: bench_sensor_embree [--world FILE|default] [--threads N] [--size WxH] "
                   "[--scene world|box] [--poses level|tilted] [--side exact|embree] [--reps N]\n");
      return 2;
    }
  }
  if (threads < 1 || width < 1 || height < 1 || width > 8192 || height > 8192 || reps < 1 ||
      reps > 1000) {
    std::fprintf(stderr,
                 "bench_sensor_embree: --threads >= 1, --size 1..8192 x 1..8192, --reps 1..1000\n");
    return 2;
  }
  auto one_of = [](const std::string& v, const char* flag, const char* a, const char* b) {
    if (v.empty() || v == a || v == b) return true;
    std::fprintf(stderr, "bench_sensor_embree: %s: '%s' is not one of %s, %s\n", flag, v.c_str(), a,
                 b);
    return false;
  };
  if (!one_of(only_scene, "--scene", "world", "box") ||
      !one_of(only_poses, "--poses", "level", "tilted") ||
      !one_of(only_side, "--side", "exact", "embree"))
    return 2;
  const bool run_exact = only_side != "embree", run_embree = only_side != "exact";
  World world;
  try {
    world = LoadWorldOrDefault(world_arg);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_sensor_embree: %s\n", e.what());
    return 2;
  }
  const World box = BoxPlan();
  std::printf("Embree %d.%d.%d; %dx%d, %d threads, 20 poses a row, one run\n", RTC_VERSION_MAJOR,
              RTC_VERSION_MINOR, RTC_VERSION_PATCH, width, height, threads);
  for (const char* scene : {"world", "box"}) {
    if (!only_scene.empty() && only_scene != scene) continue;
    const World& w = std::strcmp(scene, "box") ? world : box;
    const EmbreeScene embree(w, threads);
    for (bool tilted : {false, true}) {
      if (!only_poses.empty() && only_poses != (tilted ? "tilted" : "level")) continue;
      CameraOptions o;
      o.intrinsics.width = width, o.intrinsics.height = height;
      o.intrinsics.min_range = 0.0;
      o.threads = threads;
      const std::vector<Pose> poses = FixedPoses(w, tilted);
      if (run_exact) (void)RenderRangeExact(w, poses[0], o);  // warm-up of both
      if (run_embree) (void)embree.Render(poses[0], o.intrinsics, threads);
      std::vector<double> exact_ms, embree_ms;
      double exact_cpu = 0, embree_cpu = 0;  // process CPU ms, summed over threads
      auto cpu_ms = [] { return 1000.0 * double(std::clock()) / CLOCKS_PER_SEC; };
      long agree = 0, valid = 0;
      for (int rep = 0; rep < reps; ++rep)
        for (const Pose& p : poses) {
          ImageF a, b;
          const double c0 = cpu_ms();
          if (run_exact) exact_ms.push_back(Millis([&] { a = RenderRangeExact(w, p, o); }));
          const double c1 = cpu_ms();
          if (run_embree)
            embree_ms.push_back(Millis([&] { b = embree.Render(p, o.intrinsics, threads); }));
          embree_cpu += cpu_ms() - c1, exact_cpu += c1 - c0;
          if (!run_exact || !run_embree) continue;
          for (size_t i = 0; i < a.data.size(); ++i) {
            if (a.data[i] == 0.0f && b.data[i] == 0.0f) continue;
            ++valid;
            agree += std::abs(a.data[i] - b.data[i]) < 1e-3f;
          }
        }
      double sum_exact = 0, sum_embree = 0, worst = 0;
      for (double ms : exact_ms) sum_exact += ms;
      for (double ms : embree_ms) sum_embree += ms;
      for (size_t k = 0; k < std::min(exact_ms.size(), embree_ms.size()); ++k)
        worst = std::max(worst, exact_ms[k] / embree_ms[k]);
      std::printf(
          "%-5s %-6s (%zu quads)  exact median %7.3f ms, total %8.2f ms | embree median %7.3f ms, "
          "total %8.2f ms"
          " | exact/embree total %.2f, worst pose %.2f, cpu %.2f | %.3f%% of pixels agree to 1 "
          "mm\n",
          scene, tilted ? "tilted" : "level", embree.quads, Median(exact_ms), sum_exact,
          Median(embree_ms), sum_embree, sum_exact / sum_embree, worst, exact_cpu / embree_cpu,
          100.0 * double(agree) / double(std::max(1L, valid)));
    }
  }
  return 0;
}
