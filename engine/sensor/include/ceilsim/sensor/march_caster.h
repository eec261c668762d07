#pragma once
// The original report's ray marcher, kept faithfully as a baseline (docs/sensor.md "March"):
// samples at t = k * step, k = 1, 2, ...; the first sample where World::Occupied is true gives
// range = k * step. Its faults are kept on purpose: ranges are quantised to the step, and a ray
// that clips a wall corner by less than a step between two samples slips through it.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ceilsim/world/world.h"

namespace ceilsim {

// Range of the first occupied sample, 0 when none within max_range. The definition: every
// sample tested with World::Occupied, one after the other.
double MarchRay(const World& world, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double max_range, double step);

// The same marcher with the same result for every ray, bit for bit (docs/sensor.md "March,
// fast"), for whole images: it skips the samples that provably lie in free space. Around a free
// sample, the cells within the wall clearance (and, for a height-map floor, the flat-floor
// clearance) form a square of free cells over one floor height, so the box above that floor
// and below the ceiling, shrunk by kMargin, is free; every sample whose ray point lies in it
// is free, so the march jumps to the first sample at or past the box's exit. The margin
// (1 um) is ten million times the rounding of a sample's position, so a skipped sample could
// not have tested occupied. Samples outside such a box, and near voxel objects (within the
// object's box grown by the margin), are tested with World::Occupied as MarchRay does.
class MarchCaster {
 public:
  static constexpr double kMargin = 1e-6;  // metres
  explicit MarchCaster(const World& world) : w_(world) {}
  double Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range,
              double step) const;

 private:
  const World& w_;
};

}  // namespace ceilsim
