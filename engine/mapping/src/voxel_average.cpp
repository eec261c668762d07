#include "ceilsim/mapping/voxel_average.h"

#include <cassert>
#include <cmath>

#include "ceilsim/mapping/cell_hash_table.h"

namespace ceilsim {

AveragedPoints VoxelAverage(const std::vector<Eigen::Vector3d>& points, double voxel) {
  assert(voxel > 0.0);
  const double inv = 1.0 / voxel;
  CellHashTable index;
  std::vector<Eigen::Vector3d> sums;
  AveragedPoints out;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d q = p * inv;
    if (!(q.cwiseAbs().maxCoeff() < double(kCellIndexLimit))) continue;  // also NaN
    const Eigen::Vector3i c(int(std::floor(q.x())), int(std::floor(q.y())), int(std::floor(q.z())));
    bool inserted = false;
    const uint32_t i = index.FindOrInsert(PackCellKey(c), uint32_t(sums.size()), &inserted);
    if (inserted) {
      sums.push_back(p);
      out.counts.push_back(1);
    } else {
      sums[i] += p;
      ++out.counts[i];
    }
  }
  out.points.resize(sums.size());
  for (size_t i = 0; i < sums.size(); ++i) out.points[i] = sums[i] / double(out.counts[i]);
  return out;
}

}  // namespace ceilsim
