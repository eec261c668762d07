#pragma once
// Rigid motion from landmark matches: closed-form least squares (Umeyama 1991, the SVD form of
// Horn 1987) inside RANSAC over 3-point samples (Fischler & Bolles 1981), seeded.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "ceilsim/landmarks/landmark_association.h"

namespace ceilsim {

struct LandmarkPoseOptions {
  int iterations = 200;          // RANSAC samples
  double inlier_distance = 0.05; // m: |T source - target| below this is an inlier
  int min_inliers = 3;
  uint64_t seed = 0;
  void Validate(const std::string& what) const;
};

struct LandmarkPoseResult {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // target <- source
  std::vector<int> inliers;  // indices into the matches, increasing
  double rmse = 0.0;         // over the inliers, m
  bool ok = false;           // false: fewer than min_inliers, or every sample degenerate
};

// Least-squares rigid transform mapping sources onto targets (no scale); the points must
// number >= 3 and not be collinear (checked by the caller).
Eigen::Isometry3d FitRigid(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target);

// Same seed and matches -> same result, bit for bit.
LandmarkPoseResult EstimatePoseFromLandmarks(const std::vector<LandmarkMatch>& matches,
                                             const LandmarkPoseOptions& options = {});

}  // namespace ceilsim
