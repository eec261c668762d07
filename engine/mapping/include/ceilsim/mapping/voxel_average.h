#pragma once
// Voxel-grid averaging (as PCL's VoxelGrid): the points of each cubic voxel of side `voxel`
// become one point at their mean, carrying how many points it stands for.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ceilsim/core/cell_hash_table.h"

namespace ceilsim {

struct AveragedPoints {
  std::vector<Eigen::Vector3d> points;  // in order of the voxels' first point
  std::vector<uint32_t> counts;         // points averaged into each
};

// Accumulates points one by one; reusable (Clear keeps the memory). Deterministic: the output
// order is the order in which the voxels are first met. Non-finite and out-of-range points
// (|p| / voxel >= 2^20) are skipped and counted.
class VoxelAverager {
 public:
  explicit VoxelAverager(double voxel);
  void Add(const Eigen::Vector3d& p);
  AveragedPoints Result() const;
  void Clear();
  size_t skipped() const { return skipped_; }
  size_t Bytes() const;

 private:
  double inv_;
  CellHashTable index_;
  std::vector<Eigen::Vector3d> sums_;
  std::vector<uint32_t> counts_;
  uint64_t last_key_ = CellHashTable::kEmpty;
  uint32_t last_index_ = 0;
  size_t skipped_ = 0;
};

// voxel must be > 0.
AveragedPoints VoxelAverage(const std::vector<Eigen::Vector3d>& points, double voxel);

}  // namespace ceilsim
