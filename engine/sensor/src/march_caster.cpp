#include "ceilsim/sensor/march_caster.h"

namespace ceilsim {

double MarchRay(const World& world, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double max_range, double step) {
  for (long k = 1;; ++k) {
    const double t = double(k) * step;
    if (t > max_range) return 0.0;
    if (world.Occupied(o + t * d)) return t;
  }
}

}  // namespace ceilsim
