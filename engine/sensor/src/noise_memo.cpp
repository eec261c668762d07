#include "noise_memo.h"

#include <limits>

namespace ceilsim {

GaussianMemo& GaussianMemo::For(const SensorNoise& noise, uint64_t frame, NoiseStage stage,
                                size_t count) {
  thread_local GaussianMemo memo[3];  // kLateralU, kLateralV, kAxial
  GaussianMemo& m = memo[stage == NoiseStage::kLateralU   ? 0
                         : stage == NoiseStage::kLateralV ? 1
                                                          : 2];
  if (m.noise_.seed != noise.seed || m.frame_ != frame || m.stage_ != stage || m.count_ != count) {
    m.noise_.seed = noise.seed;  // NoiseGaussian reads only the seed
    m.frame_ = frame;
    m.stage_ = stage;
    m.count_ = count;
    if (count <= kMaxPixels) {
      m.values_.assign(count, std::numeric_limits<double>::quiet_NaN());
    } else {
      m.values_.clear();
      m.values_.shrink_to_fit();
    }
  }
  return m;
}

}  // namespace ceilsim
