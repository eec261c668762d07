// Point map benchmark: a 640 x 480 camera walks through a synthetic furnished room (ten
// frames, then an eleventh); times map building, the insertion of frame 11 into the 10-frame
// map, the voxel pre-average of one frame, and the cell table against std::unordered_map.
// Usage: bench_mapping [repetitions=7]
#include <malloc.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <unordered_map>

#include "ceilsim/mapping/critical_distance.h"
#include "ceilsim/mapping/point_map.h"
#include "ceilsim/mapping/voxel_average.h"
#include "synthetic_room.h"

using namespace ceilsim;
// The machine is shared: time the thread's CPU, not the wall clock.
struct Clock {
  using time_point = std::chrono::nanoseconds;
  static time_point now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return std::chrono::nanoseconds(int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec);
  }
};

namespace {

double Ms(Clock::time_point a, Clock::time_point b) { return double((b - a).count()) * 1e-6; }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Frame {
  std::vector<Eigen::Vector3d> points;
  Eigen::Isometry3d pose;
};

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  CameraIntrinsics K;
  K.width = 640;
  K.height = 480;
  const testing::SyntheticRoom room;
  std::vector<Frame> frames;
  size_t total_points = 0;
  for (const Pose& p : testing::WalkPoses(11)) {
    frames.push_back({BackProject(room.Render(K, p)), p.ToIsometry()});
    total_points += frames.back().points.size();
  }
  std::printf("frames: 11 x 640x480, %zu points in total, d_c(r=0.02) = %.3f m\n", total_points,
              CriticalDistance(K, 0.02));

  struct Config {
    const char* name;
    PointMapOptions options;
  };
  auto with = [](PointMapOptions o, NearFilter f, int n) {
    o.near_filter = f;
    o.search_subdivision = n;
    return o;
  };
  const std::vector<Config> configs = {
      {"default (weighted, borders, preaverage)", PointMapOptions{}},
      {"weighted, borders, no filter, n=auto(1)", with({}, NearFilter::kNone, 0)},
      {"weighted, borders, no filter, n=2", with({}, NearFilter::kNone, 2)},
      {"weighted, borders, no filter, n=3", with({}, NearFilter::kNone, 3)},
      {"weighted, borders, no filter, n=5 (voxel = r)", with({}, NearFilter::kNone, 5)},
      {"plain (report: unweighted, cells apart)", PointMapOptions::Plain()},
      {"plain + drop (report's pipeline)", with(PointMapOptions::Plain(), NearFilter::kDrop, 0)},
  };
  std::printf("\n%-48s %9s %9s %8s %10s %11s %9s\n", "config", "build ms", "Mpts/s", "points",
              "cells", "MB (est)", "frame11 ms");
  for (const Config& c : configs) {
    std::vector<double> build_ms, insert_ms;
    PointMap ten(c.options);
    for (int rep = 0; rep < reps; ++rep) {
      PointMap map(c.options);
      const auto t0 = Clock::now();
      for (int f = 0; f < 10; ++f) map.InsertFrame(frames[f].points, frames[f].pose, K);
      build_ms.push_back(Ms(t0, Clock::now()));
      if (rep == 0) ten = map;
      PointMap copy = ten;
      const auto t1 = Clock::now();
      copy.InsertFrame(frames[10].points, frames[10].pose, K);
      insert_ms.push_back(Ms(t1, Clock::now()));
    }
    size_t ten_points = 0;
    for (int f = 0; f < 10; ++f) ten_points += frames[f].points.size();
    const double b = Median(build_ms);
    std::printf("%-48s %9.1f %9.2f %8zu %10zu %11.2f %9.2f\n", c.name, b, ten_points / b / 1e3,
                ten.NumPoints(), ten.NumCells(), ten.Bytes() / 1e6, Median(insert_ms));
  }

  // Honest memory: heap in use (glibc mallinfo2) for a 10-frame map against Bytes().
  {
    const size_t before = mallinfo2().uordblks;
    auto* map = new PointMap(PointMapOptions{});
    for (int f = 0; f < 10; ++f) map->InsertFrame(frames[f].points, frames[f].pose, K);
    const size_t after = mallinfo2().uordblks;
    std::printf("\nmemory of the default 10-frame map: Bytes() = %.3f MB, heap growth = %.3f MB\n",
                map->Bytes() / 1e6, double(after - before) / 1e6);
    delete map;
  }

  // The per-frame pre-average alone (PCL VoxelGrid's job) on one 640x480 frame.
  {
    std::vector<double> ms;
    size_t out = 0;
    for (int rep = 0; rep < reps; ++rep) {
      const auto t0 = Clock::now();
      out = VoxelAverage(frames[10].points, 0.02).points.size();
      ms.push_back(Ms(t0, Clock::now()));
    }
    std::printf("VoxelAverage(frame 11, 0.02 m): %.2f ms, %zu -> %zu points\n", Median(ms),
                frames[10].points.size(), out);
  }

  // Cell tables: the keys of 0.05 m voxels of frames 1-10, then lookups of frame 11's keys.
  {
    std::vector<uint64_t> build, probe;
    auto key = [](const Eigen::Vector3d& p) {
      const Eigen::Vector3d q = p / 0.05;
      return PackCellKey({int(std::floor(q.x())), int(std::floor(q.y())), int(std::floor(q.z()))});
    };
    for (int f = 0; f < 11; ++f)
      for (const Eigen::Vector3d& p : frames[f].points)
        (f < 10 ? build : probe).push_back(key(frames[f].pose * p));
    std::vector<double> flat_ms, std_ms;
    uint64_t sink = 0;
    for (int rep = 0; rep < reps; ++rep) {
      CellHashTable flat;
      std::unordered_map<uint64_t, uint32_t> um;
      auto t0 = Clock::now();
      for (uint64_t k : build) flat.FindOrInsert(k, uint32_t(flat.size()), nullptr);
      for (uint64_t k : probe) sink += flat.Find(k);
      auto t1 = Clock::now();
      for (uint64_t k : build) um.emplace(k, uint32_t(um.size()));
      for (uint64_t k : probe) {
        auto it = um.find(k);
        sink += it == um.end() ? 0 : it->second;
      }
      auto t2 = Clock::now();
      flat_ms.push_back(Ms(t0, t1));
      std_ms.push_back(Ms(t1, t2));
    }
    std::printf(
        "cell table, %zu inserts + %zu lookups: CellHashTable %.2f ms, "
        "std::unordered_map %.2f ms (sink %llu)\n",
        build.size(), probe.size(), Median(flat_ms), Median(std_ms),
        (unsigned long long)(sink % 10));
  }
  return 0;
}
