#pragma once
// Voxel-grid averaging (as PCL's VoxelGrid): the points of each cubic voxel of side `voxel`
// become one point at their mean, carrying how many points it stands for.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ceilsim {

struct AveragedPoints {
  std::vector<Eigen::Vector3d> points;  // in order of the voxels' first point
  std::vector<uint32_t> counts;         // points averaged into each
};

// Deterministic: the output order is the order in which the voxels are first met.
// Non-finite points are skipped. voxel must be > 0.
AveragedPoints VoxelAverage(const std::vector<Eigen::Vector3d>& points, double voxel);

}  // namespace ceilsim
