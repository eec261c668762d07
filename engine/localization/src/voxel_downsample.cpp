#include "ceilsim/localization/voxel_downsample.h"

#include <cmath>
#include <string>
#include <unordered_map>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {
namespace {

struct VoxelKey {
  int64_t x, y, z;
  bool operator==(const VoxelKey&) const = default;
};

struct VoxelKeyHash {
  size_t operator()(const VoxelKey& k) const {
    // Teschner et al. 2003, "Optimized Spatial Hashing for Collision Detection".
    return size_t(k.x * 73856093) ^ size_t(k.y * 19349669) ^ size_t(k.z * 83492791);
  }
};

VoxelKey KeyOf(const Eigen::Vector3d& p, double inv) {
  return {int64_t(std::floor(p.x() * inv)), int64_t(std::floor(p.y() * inv)),
          int64_t(std::floor(p.z() * inv))};
}

void CheckVoxelSize(double voxel_size) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size))
    throw InputError("voxel_size: " + std::to_string(voxel_size) + " is not a positive length");
}

}  // namespace

std::vector<Eigen::Vector3d> VoxelDownsample(const std::vector<Eigen::Vector3d>& points,
                                             double voxel_size) {
  CheckVoxelSize(voxel_size);
  const double inv = 1.0 / voxel_size;
  std::unordered_map<VoxelKey, size_t, VoxelKeyHash> seen;
  seen.reserve(points.size() / 4 + 16);
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) continue;
    if (seen.emplace(KeyOf(p, inv), out.size()).second) out.push_back(p);
  }
  return out;
}

PointCloud VoxelDownsampleCentroids(const PointCloud& cloud, double voxel_size) {
  CheckVoxelSize(voxel_size);
  const bool has_n = cloud.normals.size() == cloud.points.size() && !cloud.normals.empty();
  const double inv = 1.0 / voxel_size;
  std::unordered_map<VoxelKey, size_t, VoxelKeyHash> slot;
  slot.reserve(cloud.points.size() / 4 + 16);
  PointCloud out;
  std::vector<int> n;
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (!p.allFinite()) continue;
    auto [it, fresh] = slot.emplace(KeyOf(p, inv), out.points.size());
    if (fresh) {
      out.points.push_back(Eigen::Vector3d::Zero());
      if (has_n) out.normals.push_back(Eigen::Vector3d::Zero());
      n.push_back(0);
    }
    out.points[it->second] += p;
    if (has_n) out.normals[it->second] += cloud.normals[i];
    ++n[it->second];
  }
  for (size_t j = 0; j < out.points.size(); ++j) {
    out.points[j] /= double(n[j]);
    if (has_n && out.normals[j].norm() > 0.0) out.normals[j].normalize();
  }
  return out;
}

uint64_t PackedVoxelKey(const Eigen::Vector3d& p, double voxel) {
  const Eigen::Vector3i v = (p / voxel).array().floor().cast<int>();
  const uint64_t b = uint64_t(1) << 20, m = (uint64_t(1) << 21) - 1;
  return ((uint64_t(int64_t(v.x()) + int64_t(b)) & m) << 42) |
         ((uint64_t(int64_t(v.y()) + int64_t(b)) & m) << 21) |
         (uint64_t(int64_t(v.z()) + int64_t(b)) & m);
}

}  // namespace ceilsim::localization
