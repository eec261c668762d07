#include "ceilsim/landmarks/stability_filter.h"

#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/landmarks/landmark_association.h"

namespace ceilsim {

void StabilityOptions::Validate(const std::string& what) const {
  if (!(max_distance > 0.0) || !std::isfinite(max_distance))
    throw InputError(what + ": stability max_distance = " + std::to_string(max_distance) +
                     " is invalid (> 0 m)");
  if (!(max_descriptor_distance > 0.0))
    throw InputError(what + ": stability max_descriptor_distance = " +
                     std::to_string(max_descriptor_distance) + " is invalid (> 0)");
}

std::vector<Landmark> FilterStableLandmarks(const std::vector<Landmark>& first,
                                            const std::vector<Landmark>& second,
                                            const Eigen::Isometry3d& second_from_first,
                                            const StabilityOptions& o) {
  std::vector<Landmark> out;
  const double max_sq = o.max_distance * o.max_distance;
  const Eigen::Matrix3d R = second_from_first.linear();
  for (const Landmark& a : first) {
    const Eigen::Vector3d predicted = second_from_first * a.point;
    for (const Landmark& b : second) {
      if ((b.point - predicted).squaredNorm() <= max_sq &&
          DescriptorDistance(a, b, R) <= o.max_descriptor_distance) {
        out.push_back(a);
        break;
      }
    }
  }
  return out;
}

std::vector<Landmark> DetectStableLandmarks(const Measurement& first, const Measurement& second,
                                            const Eigen::Isometry3d& second_from_first,
                                            const DetectorOptions& options,
                                            const StabilityOptions& stability) {
  return FilterStableLandmarks(DetectLandmarks(first, options), DetectLandmarks(second, options),
                               second_from_first, stability);
}

}  // namespace ceilsim
