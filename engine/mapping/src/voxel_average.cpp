#include "ceilsim/mapping/voxel_average.h"

#include <cassert>
#include <cmath>

namespace ceilsim {

namespace {
inline int FastFloor(double x) {
  const int i = int(x);
  return i - int(x < double(i));
}
}  // namespace

VoxelAverager::VoxelAverager(double voxel) : inv_(1.0 / voxel) { assert(voxel > 0.0); }

void VoxelAverager::Add(const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p * inv_;
  const double limit = double(kCellIndexLimit);
  if (!(std::abs(q.x()) < limit && std::abs(q.y()) < limit && std::abs(q.z()) < limit)) {
    ++skipped_;  // also NaN
    return;
  }
  const uint64_t key = PackCellKey({FastFloor(q.x()), FastFloor(q.y()), FastFloor(q.z())});
  if (key != last_key_) {  // neighbouring pixels mostly share a voxel
    bool inserted = false;
    last_index_ = index_.FindOrInsert(key, uint32_t(sums_.size()), &inserted);
    last_key_ = key;
    if (inserted) {
      sums_.push_back(Eigen::Vector3d::Zero());
      counts_.push_back(0);
    }
  }
  sums_[last_index_] += p;
  ++counts_[last_index_];
}

AveragedPoints VoxelAverager::Result() const {
  AveragedPoints out;
  out.points.resize(sums_.size());
  out.counts = counts_;
  for (size_t i = 0; i < sums_.size(); ++i) out.points[i] = sums_[i] / double(counts_[i]);
  return out;
}

void VoxelAverager::Clear() {
  index_.Clear();
  sums_.clear();
  counts_.clear();
  last_key_ = CellHashTable::kEmpty;
  skipped_ = 0;
}

size_t VoxelAverager::Bytes() const {
  return index_.Bytes() + sums_.capacity() * sizeof(Eigen::Vector3d) +
         counts_.capacity() * sizeof(uint32_t);
}

AveragedPoints VoxelAverage(const std::vector<Eigen::Vector3d>& points, double voxel) {
  VoxelAverager avg(voxel);
  for (const Eigen::Vector3d& p : points) avg.Add(p);
  return avg.Result();
}

}  // namespace ceilsim
