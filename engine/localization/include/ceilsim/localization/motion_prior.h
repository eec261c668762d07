#pragma once
// The motion prior of scan-to-map registration for a ground robot (docs/localization.md
// "Motion prior"): the covariance of the sensor's planar pose (x, y, yaw; rotations about the
// sensor, the order Register() uses for indices 0, 1, 5), carried through each step by the
// robot's belief of its odometry noise and narrowed by what each scan tells. A plain
// extended-Kalman-filter covariance: the estimate itself is ICP's.
#include <Eigen/Geometry>
#include <string>

namespace ceilsim::localization {

// The robot's belief of its odometry noise (it may differ from the simulated odometry's).
struct MotionNoiseBelief {
  double distance_sigma = 0.05;             // sigma per metre driven, along the heading
  double across_share = 0.1;                // sigma across the heading, as a share of the one along
  double turn_sigma = 0.03490658503988659;  // rad per rad turned (2 deg/rad)
  double yaw_per_m = 0.008726646259971648;  // rad per metre driven (0.5 deg/m yaw bias)
  // Floors per step (keep the covariance invertible when the robot stands still).
  double min_translation_sigma = 5e-4;  // m
  double min_yaw_sigma = 1e-4;          // rad
  // Throws InputError naming `what`.field when a value is negative or not finite.
  void Validate(const std::string& what) const;
};

// Covariance at `to` of a pose that had covariance P at `from` and moved to `to` by odometry:
// P' = F P F^T + Q. F carries a yaw error at `from` into a position error at `to` (the lever
// (to - from) turned by 90 deg); Q is the step's noise: along the heading at `to`
// distance_sigma * d + floor, across across_share of it, yaw turn_sigma * |turn| +
// yaw_per_m * d + floor (sigmas add linearly, as the odometry model's terms do).
Eigen::Matrix3d PropagateCovariance(const Eigen::Matrix3d& P, const Eigen::Isometry3d& from,
                                    const Eigen::Isometry3d& to, const MotionNoiseBelief& noise);

// The covariance after fusing a measurement of information I (inverse covariance, same
// order): (P^-1 + I)^-1, symmetric. P must be positive definite.
Eigen::Matrix3d FuseInformation(const Eigen::Matrix3d& P, const Eigen::Matrix3d& information);

}  // namespace ceilsim::localization
