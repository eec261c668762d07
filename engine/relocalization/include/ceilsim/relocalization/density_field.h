#pragma once
// A smoothed density of the map's obstacle points, as the blurred occupancy of correlative scan
// matching (Olson 2009, "Real-time correlative scan matching", section III.B): each point adds
// a Gaussian of width sigma to a fine grid. A noisy map holds a wall thick (its far side seen
// from far off, with depth noise); the nearest-obstacle distance of the likelihood field is 0
// all through it, while the density peaks on the surface observed most often. A pose search
// on the density is therefore precise to a fraction of the wall's thickness.
#include <Eigen/Core>
#include <vector>

namespace ceilsim::relocalization {

struct DensityFieldOptions {
  double resolution = 0.025;  // m
  double sigma = 0.04;        // m: the Gaussian's width
  double floor = 0.01;        // the density's floor, as a share of its maximum
  // Throws InputError naming the field.
  void Validate() const;
};

class DensityField {
 public:
  DensityField() = default;
  // 2-D obstacle points; needs at least one.
  DensityField(const std::vector<Eigen::Vector2d>& points, const DensityFieldOptions& options);
  // log(density / max + floor), bilinear between cell centres; log(floor) outside the grid.
  double LogDensity(double x, double y) const;

 private:
  DensityFieldOptions options_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double inv_res_ = 0.0;
  int cols_ = 0, rows_ = 0;
  std::vector<float> log_d_;
};

}  // namespace ceilsim::relocalization
