#include "ceilsim/landmarks/landmark_association.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "ceilsim/core/error.h"

namespace ceilsim {

void AssociationOptions::Validate(const std::string& what) const {
  if (!(max_distance > 0.0) || !std::isfinite(max_distance))
    throw InputError(what + ": association max_distance = " + std::to_string(max_distance) +
                     " is invalid (> 0 m)");
  if (!(max_descriptor_distance > 0.0))
    throw InputError(what + ": association max_descriptor_distance = " +
                     std::to_string(max_descriptor_distance) + " is invalid (> 0)");
  if (!(descriptor_weight >= 0.0) || !std::isfinite(descriptor_weight))
    throw InputError(what + ": association descriptor_weight = " +
                     std::to_string(descriptor_weight) + " is invalid (>= 0)");
}

double DescriptorDistance(const Landmark& a, const Landmark& b, const Eigen::Matrix3d& R) {
  return (R * a.descriptor[0] - b.descriptor[0]).norm() +
         (R * a.descriptor[1] - b.descriptor[1]).norm();
}

std::vector<LandmarkMatch> AssociateLandmarks(const std::vector<Landmark>& previous,
                                              const std::vector<Landmark>& current,
                                              const Eigen::Isometry3d& current_from_previous,
                                              const AssociationOptions& o) {
  const Eigen::Matrix3d R = current_from_previous.linear();
  const bool use_descriptor = std::isfinite(o.max_descriptor_distance);
  std::vector<LandmarkMatch> pairs;
  for (int i = 0; i < int(previous.size()); ++i) {
    const Eigen::Vector3d predicted = current_from_previous * previous[size_t(i)].point;
    for (int j = 0; j < int(current.size()); ++j) {
      const double d = (current[size_t(j)].point - predicted).norm();
      if (d > o.max_distance) continue;
      double cost = d / o.max_distance;
      if (use_descriptor) {
        const double dd = DescriptorDistance(previous[size_t(i)], current[size_t(j)], R);
        if (dd > o.max_descriptor_distance) continue;
        cost += o.descriptor_weight * dd / o.max_descriptor_distance;
      }
      pairs.push_back({i, j, previous[size_t(i)].point, current[size_t(j)].point, cost});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const LandmarkMatch& a, const LandmarkMatch& b) {
    return std::tie(a.cost, a.source_index, a.target_index) <
           std::tie(b.cost, b.source_index, b.target_index);
  });
  std::vector<uint8_t> used_source(previous.size(), 0), used_target(current.size(), 0);
  std::vector<LandmarkMatch> out;
  for (const LandmarkMatch& m : pairs) {
    if (used_source[size_t(m.source_index)] || used_target[size_t(m.target_index)]) continue;
    used_source[size_t(m.source_index)] = used_target[size_t(m.target_index)] = 1;
    out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const LandmarkMatch& a, const LandmarkMatch& b) {
    return a.target_index < b.target_index;
  });
  return out;
}

}  // namespace ceilsim
