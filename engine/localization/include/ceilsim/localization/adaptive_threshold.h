#pragma once
// KISS-ICP's adaptive correspondence threshold (Vizzo et al. 2023, "KISS-ICP: In Defense of
// Point-to-Point ICP", RA-L 8(2), Sec. III-C): the deviation between the motion a model
// predicted (constant velocity, wheel odometry) and the motion ICP found is turned into a
// point displacement bound
//   delta = 2 r_max sin(theta / 2) + |t|            (theta, t: angle, translation of deviation)
// and sigma = sqrt(mean of delta^2 over frames whose delta exceeded min_motion). The caller
// uses tau = 3 sigma as max_correspondence_distance and sigma / 3 as the kernel scale.
#include <Eigen/Geometry>
#include <cstddef>

namespace ceilsim::localization {

struct AdaptiveThresholdOptions {
  double initial_threshold = 2.0;  // sigma (metres) before any sample
  double min_motion = 0.1;         // metres: deviations below this are not sampled
  double max_range = 10.0;         // metres: r_max, the sensor's range
  void Validate() const;           // throws InputError naming the field
};

class AdaptiveThreshold {
 public:
  explicit AdaptiveThreshold(const AdaptiveThresholdOptions& options = {});
  // Model deviation = T_predicted^-1 * T_registered of the last frame.
  void UpdateModelDeviation(const Eigen::Isometry3d& model_deviation);
  // sigma (metres): initial_threshold until the first sample.
  double ComputeThreshold() const;
  // max_correspondence_distance = 3 sigma, kernel_scale = sigma / 3 (KISS-ICP).
  double CorrespondenceDistance() const { return 3.0 * ComputeThreshold(); }
  double KernelScale() const { return ComputeThreshold() / 3.0; }
  size_t samples() const { return samples_; }

 private:
  AdaptiveThresholdOptions options_;
  double sum_squared_ = 0.0;
  size_t samples_ = 0;
};

// delta of the header comment: the largest displacement a point at range r_max undergoes.
double ModelError(const Eigen::Isometry3d& model_deviation, double max_range);

}  // namespace ceilsim::localization
