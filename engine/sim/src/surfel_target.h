#pragma once
// The fused map's surfels as an ICP target (localization.icp_target: fused): the confirmed
// surfels near the robot, their positions and normals, in a PointGrid for exact nearest-
// neighbour search. Read-only use of SurfelMap's public API; rebuilt from it on each Update.
#include <Eigen/Core>
#include <vector>

#include "ceilsim/localization/point_grid.h"
#include "ceilsim/localization/registration_target.h"
#include "ceilsim/mapping/surfel_map.h"

namespace ceilsim {

class SurfelTarget : public localization::RegistrationTarget {
 public:
  explicit SurfelTarget(double cell = 0.05) : grid_(cell) {}

  // Takes the map's confirmed surfels within `radius` of `centre` (every one when radius <= 0).
  void Update(const SurfelMap& map, const Eigen::Vector3d& centre, double radius);

  const std::vector<Eigen::Vector3d>& points() const override { return points_; }
  const std::vector<Eigen::Vector3d>& normals() const override { return normals_; }
  int64_t Nearest(const Eigen::Vector3d& query, double max_distance,
                  double* squared_distance) const override {
    return grid_.Nearest(query, max_distance, squared_distance);
  }

 private:
  std::vector<Eigen::Vector3d> points_, normals_;
  localization::PointGrid grid_;
};

}  // namespace ceilsim
