#include "ceilsim/robot/odometry.h"

#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"

namespace ceilsim {

OdometryNoise OdometryNoise::Default(uint64_t seed) {
  OdometryNoise n;
  n.distance_sigma = 0.05;
  n.turn_sigma = Deg2Rad(2.0);
  n.yaw_bias_per_m = Deg2Rad(0.5);
  n.seed = seed;
  return n;
}

void OdometryNoise::Validate(const std::string& what) const {
  auto check = [&](const char* field, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      throw InputError(what + ": " + field + " = " + std::to_string(v) + " is outside [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
  };
  check("distance_sigma", distance_sigma, 0.0, 1.0);
  check("turn_sigma", turn_sigma, 0.0, 1.0);
  check("yaw_bias_per_m", yaw_bias_per_m, -0.5, 0.5);
}

OdometryReading CorruptOdometry(const OdometryReading& truth, const OdometryNoise& noise,
                                Rng& rng) {
  OdometryReading r = truth;
  const double d = std::abs(truth.distance);
  // Always draw both numbers so the stream stays aligned whatever the motion.
  const double nd = rng.Normal(), nt = rng.Normal();
  r.distance += noise.distance_sigma * d * nd;
  r.turn += noise.turn_sigma * std::abs(truth.turn) * nt + noise.yaw_bias_per_m * d;
  return r;
}

}  // namespace ceilsim
