#pragma once
// Landmark association between two frames by predicted position and descriptor.
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "ceilsim/landmarks/landmark.h"

namespace ceilsim {

// A correspondence: `source` (previous frame) should map onto `target` (current frame).
struct LandmarkMatch {
  int source_index = -1;  // into the previous landmarks (or track index for the tracker)
  int target_index = -1;  // into the current landmarks
  Eigen::Vector3d source = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double cost = 0.0;
};

struct AssociationOptions {
  double max_distance = 0.15;  // m between the predicted and the detected point
  // Gate on |R d0 - d0'| + |R d1 - d1'| (R = predicted rotation); infinity = ignore descriptors.
  double max_descriptor_distance = 0.6;
  double descriptor_weight = 0.5;  // cost = dist / max_distance + weight * ddesc / max_ddesc
  void Validate(const std::string& what) const;
};

// Greedy one-to-one assignment in increasing cost (ties by index, so deterministic).
// current_from_previous is the PREDICTED motion (odometry). Matches are sorted by target_index.
std::vector<LandmarkMatch> AssociateLandmarks(const std::vector<Landmark>& previous,
                                              const std::vector<Landmark>& current,
                                              const Eigen::Isometry3d& current_from_previous,
                                              const AssociationOptions& options);

// Descriptor distance after rotating `a`'s descriptor by R.
double DescriptorDistance(const Landmark& a, const Landmark& b, const Eigen::Matrix3d& R);

}  // namespace ceilsim
