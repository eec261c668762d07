#include "ceilsim/landmarks/landmark_pose.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cassert>
#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/core/random.h"

namespace ceilsim {

void LandmarkPoseOptions::Validate(const std::string& what) const {
  if (iterations < 1)
    throw InputError(what + ": pose iterations = " + std::to_string(iterations) +
                     " is invalid (>= 1)");
  if (!(inlier_distance > 0.0) || !std::isfinite(inlier_distance))
    throw InputError(what + ": pose inlier_distance = " + std::to_string(inlier_distance) +
                     " is invalid (> 0 m)");
  if (min_inliers < 3)
    throw InputError(what + ": pose min_inliers = " + std::to_string(min_inliers) +
                     " is invalid (>= 3)");
}

Eigen::Isometry3d FitRigid(const std::vector<Eigen::Vector3d>& source,
                           const std::vector<Eigen::Vector3d>& target) {
  assert(source.size() == target.size() && source.size() >= 3);
  // Umeyama (1991) eqs. (34)-(42) without scale: R = U S V^T of the cross-covariance.
  Eigen::Vector3d ms = Eigen::Vector3d::Zero(), mt = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < source.size(); ++i) {
    ms += source[i];
    mt += target[i];
  }
  ms /= double(source.size());
  mt /= double(source.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < source.size(); ++i) S += (target[i] - mt) * (source[i] - ms).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  T.translation() = mt - T.linear() * ms;
  return T;
}

namespace {

// Twice the triangle area is below this (m^2): the sample cannot fix a rotation.
constexpr double kMinSampleArea = 1e-4;

std::vector<int> Inliers(const std::vector<LandmarkMatch>& matches, const Eigen::Isometry3d& T,
                         double max_distance, double* sum_sq) {
  std::vector<int> in;
  *sum_sq = 0.0;
  for (int i = 0; i < int(matches.size()); ++i) {
    const double e = (T * matches[size_t(i)].source - matches[size_t(i)].target).squaredNorm();
    if (e <= max_distance * max_distance) {
      in.push_back(i);
      *sum_sq += e;
    }
  }
  return in;
}

Eigen::Isometry3d FitSubset(const std::vector<LandmarkMatch>& matches, const std::vector<int>& idx) {
  std::vector<Eigen::Vector3d> s, t;
  for (int i : idx) {
    s.push_back(matches[size_t(i)].source);
    t.push_back(matches[size_t(i)].target);
  }
  return FitRigid(s, t);
}

}  // namespace

LandmarkPoseResult EstimatePoseFromLandmarks(const std::vector<LandmarkMatch>& matches,
                                             const LandmarkPoseOptions& o) {
  LandmarkPoseResult best;
  const int n = int(matches.size());
  if (n < std::max(3, o.min_inliers)) return best;
  Rng rng(o.seed, 0x4C414E44u);  // "LAND"
  double best_sum = 0.0;
  for (int it = 0; it < o.iterations; ++it) {
    const int a = int(rng.Bits() % uint64_t(n));
    const int b = int(rng.Bits() % uint64_t(n));
    const int c = int(rng.Bits() % uint64_t(n));
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d& pa = matches[size_t(a)].source;
    const Eigen::Vector3d& pb = matches[size_t(b)].source;
    const Eigen::Vector3d& pc = matches[size_t(c)].source;
    if ((pb - pa).cross(pc - pa).norm() < kMinSampleArea) continue;
    const Eigen::Isometry3d T = FitSubset(matches, {a, b, c});
    double sum = 0.0;
    std::vector<int> in = Inliers(matches, T, o.inlier_distance, &sum);
    if (in.size() > best.inliers.size() || (in.size() == best.inliers.size() && sum < best_sum)) {
      best.inliers = std::move(in);
      best.transform = T;
      best_sum = sum;
    }
  }
  if (int(best.inliers.size()) < o.min_inliers) return LandmarkPoseResult{};
  // Refit on the consensus set, re-collect inliers, refit once more (local optimisation).
  for (int round = 0; round < 2; ++round) {
    const Eigen::Isometry3d T = FitSubset(matches, best.inliers);
    double sum = 0.0;
    std::vector<int> in = Inliers(matches, T, o.inlier_distance, &sum);
    if (int(in.size()) < o.min_inliers) break;
    best.transform = T;
    best.inliers = std::move(in);
    best_sum = sum;
  }
  best.rmse = std::sqrt(best_sum / double(best.inliers.size()));
  best.ok = true;
  return best;
}

}  // namespace ceilsim
