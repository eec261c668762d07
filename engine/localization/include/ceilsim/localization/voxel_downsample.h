#pragma once
// Voxel downsampling of a source scan: one point per occupied cubic voxel of side
// `voxel_size` (grid aligned with the origin). Deterministic: voxels come out in the order
// their first point appears in the input.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ceilsim/core/io.h"

namespace ceilsim::localization {

// Keeps the first point that falls into each voxel (KISS-ICP's VoxelDownsample; the kept
// points are measured ones, not averages). voxel_size > 0 (throws InputError otherwise).
std::vector<Eigen::Vector3d> VoxelDownsample(const std::vector<Eigen::Vector3d>& points,
                                             double voxel_size);

// Replaces each voxel's points by their centroid and, when the cloud has normals, by their
// normalised mean normal (Open3D's VoxelDownSample). Counts are dropped.
PointCloud VoxelDownsampleCentroids(const PointCloud& cloud, double voxel_size);

// The voxel of side `voxel` holding p as one 64-bit hash key (21 bits per axis, offset so
// that +-2^20 voxels fit), for voxel maps keyed by std::unordered_map<uint64_t, ...>.
uint64_t PackedVoxelKey(const Eigen::Vector3d& p, double voxel);

}  // namespace ceilsim::localization
