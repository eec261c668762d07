#include "ceilsim/relocalization/lost_detector.h"

#include <cmath>
#include <cstdio>

#include "ceilsim/core/error.h"

namespace ceilsim::relocalization {

void LostDetectorOptions::Validate() const {
  if (!(min_fitness >= 0 && min_fitness <= 1))
    throw InputError("relocalization.lost.min_fitness = " + std::to_string(min_fitness) +
                     ": must be in [0, 1]");
  if (!(max_rmse > 0 && std::isfinite(max_rmse)))
    throw InputError("relocalization.lost.max_rmse = " + std::to_string(max_rmse) +
                     ": must be > 0");
  if (frames < 1)
    throw InputError("relocalization.lost.frames = " + std::to_string(frames) + ": must be >= 1");
}

LostVerdict JudgeRegistration(double fitness, double rmse, const LostDetectorOptions& options) {
  LostVerdict v;
  char buf[96];
  if (!(fitness >= options.min_fitness)) {
    std::snprintf(buf, sizeof buf, "fitness %.2f < %.2f", fitness, options.min_fitness);
    v.reason = buf;
  } else if (!(rmse <= options.max_rmse)) {
    std::snprintf(buf, sizeof buf, "inlier RMSE %.3f m > %.3f m", rmse, options.max_rmse);
    v.reason = buf;
  }
  v.bad_frame = !v.reason.empty();
  return v;
}

LostDetector::LostDetector(const LostDetectorOptions& options) : options_(options) {
  options_.Validate();
}

LostVerdict LostDetector::Update(bool attempted, double fitness, double rmse) {
  if (!attempted) {
    LostVerdict v;
    v.streak = streak_;
    v.lost = streak_ >= options_.frames;
    return v;
  }
  LostVerdict v = JudgeRegistration(fitness, rmse, options_);
  streak_ = v.bad_frame ? streak_ + 1 : 0;
  v.streak = streak_;
  v.lost = streak_ >= options_.frames;
  return v;
}

}  // namespace ceilsim::relocalization
