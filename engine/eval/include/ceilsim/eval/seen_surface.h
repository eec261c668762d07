#pragma once
// The true surface seen so far, for the completeness score (eval::Completeness): the first
// true surface point seen in each voxel of side r, in the order they were first seen.
// Voxels inside a box given at construction (the world's bounds) are one bit each, in blocks
// of 8 x 8 x 8 voxels (one cache line) allocated when first touched; voxels outside it go to
// a hash set. Either way the points are the same: docs/evaluation.md "Seen surface".
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "ceilsim/core/image.h"

namespace ceilsim::eval {

class SeenSurface {
 public:
  // Voxels of side `voxel` (> 0, asserts); [lo, hi] should hold every point the images can
  // hit (only the speed depends on it).
  SeenSurface(double voxel, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

  // Voxel index of one coordinate: floor(v / voxel), clamped to +-(2^20 - 2).
  int Index(double v) const;
  // Records pixel i of `range` (RANGE, row-major; 0 or not finite = no hit) as the point
  // T * (range[i] * rays[i]) in pixel order: the first point in each voxel not seen before is
  // kept. `rays` are the camera's unit rays, one per pixel, in the camera frame. The keys are
  // computed on `threads` threads (0 = all cores), the voxels visited in pixel order: the
  // result does not depend on the count.
  void AddImage(const ImageF& range, const std::vector<Eigen::Vector3d>& rays,
                const Eigen::Isometry3d& T, int threads = 1);
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  size_t size() const { return points_.size(); }
  double voxel() const { return voxel_; }
  void Clear();

 private:
  // Whether the voxel (i, j, k) was new (and is now marked).
  bool Mark(int i, int j, int k);

  double voxel_;
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero();      // first voxel of the box
  Eigen::Vector3i blocks_ = Eigen::Vector3i::Zero();  // blocks of 8^3 voxels along each axis
  std::vector<int32_t> directory_;        // block -> index into bits_ / 8, -1 = none yet
  std::vector<uint64_t> bits_;            // 8 words (512 voxels) a block
  std::unordered_set<uint64_t> outside_;  // packed keys of voxels outside the box
  std::vector<Eigen::Vector3d> points_;
  std::vector<uint64_t> keys_;  // per pixel of the last image: packed voxel key, or kNoKey
};

}  // namespace ceilsim::eval
