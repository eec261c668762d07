#include "ceilsim/eval/map_score.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <unordered_map>

#include "ceilsim/core/parallel_chunks.h"

namespace ceilsim::eval {
namespace {

struct KeyHash {
  size_t operator()(const Eigen::Vector3i& k) const {
    // Teschner et al. (2003) spatial hash.
    return size_t(k.x()) * 73856093u ^ size_t(k.y()) * 19349669u ^ size_t(k.z()) * 83492791u;
  }
};
struct KeyEq {
  bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
};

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
  std::sort(distances.begin(), distances.end());
  auto rank = [&](double p) {
    const size_t k = size_t(std::ceil(p * double(distances.size())));
    return distances[std::clamp<size_t>(k, 1, distances.size()) - 1];
  };
  r.p95 = rank(0.95);
  r.p99 = rank(0.99);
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

double Completeness(const std::vector<Eigen::Vector3d>& truth_samples,
                    const std::vector<Eigen::Vector3d>& map_points, double distance) {
  assert(distance > 0);
  if (truth_samples.empty()) return 0.0;
  std::unordered_multimap<Eigen::Vector3i, size_t, KeyHash, KeyEq> grid;
  grid.reserve(map_points.size());
  for (size_t i = 0; i < map_points.size(); ++i) grid.emplace(KeyOf(map_points[i], distance), i);
  const double d2 = distance * distance;
  size_t covered = 0;
  for (const Eigen::Vector3d& s : truth_samples) {
    const Eigen::Vector3i k = KeyOf(s, distance);
    bool found = false;
    for (int dz = -1; dz <= 1 && !found; ++dz)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dx = -1; dx <= 1 && !found; ++dx) {
          const auto [lo, hi] = grid.equal_range(k + Eigen::Vector3i(dx, dy, dz));
          for (auto it = lo; it != hi; ++it)
            if ((map_points[it->second] - s).squaredNorm() <= d2) {
              found = true;
              break;
            }
        }
    covered += found;
  }
  return double(covered) / double(truth_samples.size());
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
