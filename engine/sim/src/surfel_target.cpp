#include "surfel_target.h"

namespace ceilsim {

void SurfelTarget::Update(const SurfelMap& map, const Eigen::Vector3d& centre, double radius) {
  points_.clear();
  normals_.clear();
  grid_.Clear();
  const double r2 = radius * radius;
  for (const SurfelValue& s : map.Surfels(false)) {
    if (radius > 0.0 && (s.position - centre).squaredNorm() > r2) continue;
    if (!s.position.allFinite() || !s.normal.allFinite()) continue;
    grid_.Set(uint32_t(points_.size()), s.position);
    points_.push_back(s.position);
    normals_.push_back(s.normal);
  }
}

}  // namespace ceilsim
