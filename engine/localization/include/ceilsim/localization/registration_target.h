#pragma once
// What Register() aligns a scan to: target points, one normal per point (or none) and an exact
// nearest-neighbour search within a radius. TargetIndex (a KD-tree over a fixed cloud) and
// VoxelTarget (the loop's incremental voxel map) are the two kinds.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ceilsim::localization {

class RegistrationTarget {
 public:
  virtual ~RegistrationTarget() = default;
  virtual const std::vector<Eigen::Vector3d>& points() const = 0;
  // Empty or one per point (a zero normal: no plane there).
  virtual const std::vector<Eigen::Vector3d>& normals() const = 0;
  // Index of the nearest point strictly closer than max_distance, or -1; writes its squared
  // distance. Thread-safe (const).
  virtual int64_t Nearest(const Eigen::Vector3d& query, double max_distance,
                          double* squared_distance) const = 0;
  size_t size() const { return points().size(); }
  bool empty() const { return points().empty(); }
  bool has_normals() const { return !normals().empty(); }
};

}  // namespace ceilsim::localization
