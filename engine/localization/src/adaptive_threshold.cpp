#include "ceilsim/localization/adaptive_threshold.h"

#include <cmath>
#include <string>

#include "ceilsim/core/error.h"
#include "ceilsim/localization/se3.h"

namespace ceilsim::localization {

void AdaptiveThresholdOptions::Validate() const {
  if (!(initial_threshold > 0.0) || !std::isfinite(initial_threshold))
    throw InputError("initial_threshold: " + std::to_string(initial_threshold) +
                     " is not a length > 0");
  if (!(min_motion >= 0.0) || !std::isfinite(min_motion))
    throw InputError("min_motion: " + std::to_string(min_motion) + " is not a length >= 0");
  if (!(max_range > 0.0) || !std::isfinite(max_range))
    throw InputError("max_range: " + std::to_string(max_range) + " is not a length > 0");
}

AdaptiveThreshold::AdaptiveThreshold(const AdaptiveThresholdOptions& options)
    : options_(options) {
  options_.Validate();
}

double ModelError(const Eigen::Isometry3d& model_deviation, double max_range) {
  const double theta = RotationAngle(model_deviation.linear(), Eigen::Matrix3d::Identity());
  return 2.0 * max_range * std::sin(theta / 2.0) + model_deviation.translation().norm();
}

void AdaptiveThreshold::UpdateModelDeviation(const Eigen::Isometry3d& model_deviation) {
  const double e = ModelError(model_deviation, options_.max_range);
  if (e > options_.min_motion) {
    sum_squared_ += e * e;
    ++samples_;
  }
}

double AdaptiveThreshold::ComputeThreshold() const {
  if (samples_ == 0) return options_.initial_threshold;
  return std::sqrt(sum_squared_ / double(samples_));
}

}  // namespace ceilsim::localization
