#pragma once
// The original report's ray marcher, kept faithfully as a baseline (docs/sensor.md "March"):
// samples at t = k * step, k = 1, 2, ...; the first sample where World::Occupied is true gives
// range = k * step. Its faults are kept on purpose: ranges are quantised to the step, and a ray
// that clips a wall corner by less than a step between two samples slips through it.
#include <Eigen/Core>

#include "ceilsim/world/world.h"

namespace ceilsim {

// Range of the first occupied sample, 0 when none within max_range.
double MarchRay(const World& world, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double max_range, double step);

}  // namespace ceilsim
