#pragma once
// Odometry: what the wheels report for a commanded motion. The simulation knows the true
// motion; the robot receives only an OdometryReading.
#include <cstdint>
#include <string>

#include "ceilsim/core/random.h"

namespace ceilsim {

// A planar motion of the base, in the robot's own frame: drive along its heading, then turn.
struct OdometryReading {
  double distance = 0.0;  // metres driven along the heading (negative = backwards)
  double turn = 0.0;      // radians, counter-clockwise
  bool bumped = false;    // the motion was stopped by contact; the robot is not told where
};

// Noise added to true motion: Gaussian with sigma proportional to distance and to angle,
// plus a constant yaw bias per metre driven (a drifting gyro or unequal wheel radii).
struct OdometryNoise {
  double distance_sigma = 0.0;  // sigma per metre driven (0.05 = 5 % of distance)
  double turn_sigma = 0.0;      // sigma per radian turned (rad/rad)
  double yaw_bias_per_m = 0.0;  // radians of yaw error per metre driven
  uint64_t seed = 0;

  // The default scenario's values: 5 % of distance, 2 deg per radian, 0.5 deg/m bias.
  static OdometryNoise Default(uint64_t seed);
  bool AnyOn() const { return distance_sigma != 0 || turn_sigma != 0 || yaw_bias_per_m != 0; }
  void Validate(const std::string& what) const;
};

// Turns a true motion into the reading the robot gets, drawing from `rng`.
OdometryReading CorruptOdometry(const OdometryReading& truth, const OdometryNoise& noise, Rng& rng);

}  // namespace ceilsim
