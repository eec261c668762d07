#include "ceilsim/eval/map_score.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>

#include "ceilsim/core/parallel_chunks.h"

#include "ceilsim/core/parallel_chunks.h"

namespace ceilsim::eval {
namespace {

Eigen::Vector3i KeyOf(const Eigen::Vector3d& p, double side) {
  return {int(std::floor(p.x() / side)), int(std::floor(p.y() / side)),
          int(std::floor(p.z() / side))};
}

}  // namespace

std::vector<double> SurfaceDistances(const World& world, const std::vector<Eigen::Vector3d>& points,
                                     double max_search, int threads) {
  std::vector<double> d(points.size());
  parallel::ForEachChunk(points.size(), 4096, parallel::ResolveThreads(threads),
                         [&](size_t, size_t begin, size_t end) {
                           for (size_t i = begin; i < end; ++i)
                             d[i] = world.SurfaceDistance(points[i], max_search);
                         });
  return d;
}

MapAccuracyResult SummarizeDistances(std::vector<double> distances) {
  MapAccuracyResult r;
  r.count = distances.size();
  if (distances.empty()) return r;
  double sum = 0.0, sum2 = 0.0;
  for (const double d : distances) {
    sum += d;
    sum2 += d * d;
    r.max = std::max(r.max, d);
  }
  r.mean = sum / double(distances.size());
  r.rmse = std::sqrt(sum2 / double(distances.size()));
  // The k-th smallest by selection, not a sort: the same values (an order statistic does not
  // depend on how the others are ordered). p99's rank is at or above p95's, so p95 is then
  // selected among the values below it.
  auto rank = [&](double p) {
    const size_t k = size_t(std::ceil(p * double(distances.size())));
    return std::clamp<size_t>(k, 1, distances.size()) - 1;
  };
  const size_t k95 = rank(0.95), k99 = rank(0.99);
  std::nth_element(distances.begin(), distances.begin() + long(k99), distances.end());
  r.p99 = distances[k99];
  std::nth_element(distances.begin(), distances.begin() + long(k95), distances.begin() + long(k99));
  r.p95 = distances[k95];
  return r;
}

MapAccuracyResult MapAccuracy(const World& world, const std::vector<Eigen::Vector3d>& points,
                              double max_search) {
  return SummarizeDistances(SurfaceDistances(world, points, max_search));
}

std::vector<RangeBandAccuracy> AccuracyByRange(const std::vector<double>& distances,
                                               const std::vector<double>& ranges,
                                               const std::vector<double>& edges) {
  assert(distances.size() == ranges.size() && edges.size() >= 2);
  std::vector<RangeBandAccuracy> out;
  for (size_t b = 0; b + 1 < edges.size(); ++b) {
    const bool last = b + 2 == edges.size();
    std::vector<double> in;
    for (size_t i = 0; i < ranges.size(); ++i)
      if (ranges[i] >= edges[b] && (ranges[i] < edges[b + 1] || last)) in.push_back(distances[i]);
    out.push_back({edges[b], edges[b + 1], SummarizeDistances(std::move(in))});
  }
  return out;
}

namespace {

// The map points grouped by voxel (KeyOf, side = the distance): an open-addressing table from
// a voxel to its run of points (kept at most half full), the points copied in voxel order so
// that each run is contiguous.
class VoxelRuns {
 public:
  VoxelRuns(const std::vector<Eigen::Vector3d>& points, double side) {
    Rehash(1024);
    std::vector<uint32_t> run_of(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      run_of[i] = Insert(KeyOf(points[i], side));
      ++begin_[run_of[i]];  // the count, for now
    }
    uint32_t total = 0;
    for (uint32_t& b : begin_) {
      const uint32_t count = b;
      b = total;
      total += count;
    }
    begin_.push_back(total);
    std::vector<uint32_t> next(begin_.begin(), begin_.end() - 1);
    sorted_.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) sorted_[next[run_of[i]]++] = points[i];
  }
  // The points of voxel k (n = 0 when it holds none).
  const Eigen::Vector3d* Run(const Eigen::Vector3i& k, size_t* n) const {
    for (size_t i = Hash(k) & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.run == kFree) break;
      if (s.key == k) {
        *n = begin_[s.run + 1] - begin_[s.run];
        return sorted_.data() + begin_[s.run];
      }
    }
    *n = 0;
    return nullptr;
  }

 private:
  static constexpr uint32_t kFree = ~uint32_t(0);
  struct Slot {
    Eigen::Vector3i key = Eigen::Vector3i::Zero();
    uint32_t run = kFree;
  };
  static size_t Hash(const Eigen::Vector3i& k) {
    uint64_t z = uint64_t(uint32_t(k.x())) * 0x9E3779B97F4A7C15ull ^
                 uint64_t(uint32_t(k.y())) * 0xC2B2AE3D27D4EB4Full ^
                 uint64_t(uint32_t(k.z())) * 0x165667B19E3779F9ull;
    return size_t(z ^ (z >> 29));
  }
  void Rehash(size_t capacity) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(capacity, Slot{});
    mask_ = capacity - 1;
    for (const Slot& s : old)
      if (s.run != kFree) Place(s);
  }
  Slot& Place(const Slot& s) {
    size_t i = Hash(s.key) & mask_;
    while (slots_[i].run != kFree) i = (i + 1) & mask_;
    return slots_[i] = s;
  }
  uint32_t Insert(const Eigen::Vector3i& k) {
    for (size_t i = Hash(k) & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.run == kFree) break;
      if (s.key == k) return s.run;
    }
    if (2 * (begin_.size() + 1) > slots_.size()) Rehash(2 * slots_.size());
    const uint32_t run = uint32_t(begin_.size());
    begin_.push_back(0);
    Place(Slot{k, run});
    return run;
  }
  std::vector<Slot> slots_;
  size_t mask_ = 0;
  std::vector<uint32_t> begin_;  // run r is sorted_[begin_[r], begin_[r + 1])
  std::vector<Eigen::Vector3d> sorted_;
};

}  // namespace

double Completeness(const std::vector<Eigen::Vector3d>& truth_samples,
                    const std::vector<Eigen::Vector3d>& map_points, double distance, int threads) {
  assert(distance > 0);
  if (truth_samples.empty()) return 0.0;
  const VoxelRuns grid(map_points, distance);
  const double d2 = distance * distance;
  // A point within `distance` of s lies in s's voxel or one of its 26 neighbours (voxels of
  // side `distance`); the own voxel first, where the nearest point usually is.
  static const std::array<Eigen::Vector3i, 27> kOrder = [] {
    std::array<Eigen::Vector3i, 27> o;
    o[0] = Eigen::Vector3i::Zero();
    int n = 1;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (dx || dy || dz) o[size_t(n++)] = Eigen::Vector3i(dx, dy, dz);
    return o;
  }();
  constexpr size_t kChunk = 4096;
  std::vector<size_t> covered(parallel::ChunkCount(truth_samples.size(), kChunk), 0);
  parallel::ForEachChunk(truth_samples.size(), kChunk, parallel::ResolveThreads(threads),
                         [&](size_t c, size_t begin, size_t end) {
                           for (size_t i = begin; i < end; ++i) {
                             const Eigen::Vector3d& s = truth_samples[i];
                             const Eigen::Vector3i k = KeyOf(s, distance);
                             bool found = false;
                             for (const Eigen::Vector3i& step : kOrder) {
                               size_t n = 0;
                               const Eigen::Vector3d* run = grid.Run(k + step, &n);
                               for (size_t j = 0; j < n && !found; ++j)
                                 found = (run[j] - s).squaredNorm() <= d2;
                               if (found) break;
                             }
                             covered[c] += found;
                           }
                         });
  size_t total = 0;
  for (const size_t n : covered) total += n;
  return double(total) / double(truth_samples.size());
}

std::vector<Eigen::Vector3d> SampleTrueSurface(const World& w, double spacing) {
  assert(spacing > 0);
  std::vector<Eigen::Vector3d> out;
  const int per_cell = std::max(1, int(std::round(w.scale / spacing)));  // samples per cell side
  const int stride = std::max(1, int(std::round(spacing / w.scale)));    // cells between samples
  const double step = w.scale / per_cell;
  const double height = w.ceiling;
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix) {
      if (w.IsWall(ix, iy)) continue;
      const Eigen::Vector2d lo = w.CellMin(ix, iy);
      const double fz = w.FloorAt(ix, iy);
      // Floor and ceiling over the cell (every `stride`-th cell when spacing > scale).
      if (ix % stride == 0 && iy % stride == 0)
        for (int a = 0; a < per_cell; ++a)
          for (int b = 0; b < per_cell; ++b) {
            const double x = lo.x() + (a + 0.5) * step, y = lo.y() + (b + 0.5) * step;
            out.emplace_back(x, y, fz);
            out.emplace_back(x, y, height);
          }
      // Wall faces of this free cell.
      const int nz = std::max(1, int(std::round((height - fz) / spacing)));
      const int nbr[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& n : nbr) {
        if (!w.IsWall(ix + n[0], iy + n[1])) continue;
        const int along = n[0] != 0 ? iy : ix;  // thin out faces with the same stride
        if (along % stride != 0) continue;
        for (int a = 0; a < per_cell; ++a) {
          const double t = (a + 0.5) * step;
          const double x = n[0] > 0 ? lo.x() + w.scale : n[0] < 0 ? lo.x() : lo.x() + t;
          const double y = n[1] > 0 ? lo.y() + w.scale : n[1] < 0 ? lo.y() : lo.y() + t;
          for (int k = 0; k < nz; ++k) out.emplace_back(x, y, fz + (k + 0.5) * (height - fz) / nz);
        }
      }
    }
  return out;
}

}  // namespace ceilsim::eval
