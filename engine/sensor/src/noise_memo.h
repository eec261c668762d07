#pragma once
// The standard normal draws of one noise stage over one frame's pixels, kept on the calling
// thread. A UI re-renders the same frame (same seed, frame number and size) at every step of
// a camera slider; the draws, which cost as much as casting the rays, are then taken from the
// memo instead of being drawn again. A draw is still NoiseGaussian's value, bit for bit, so
// the memo changes no output. Memory: 8 bytes a pixel per stage, kept by each rendering
// thread, for images of up to kMaxPixels (larger ones draw every time and keep nothing).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ceilsim/sensor/sensor_noise.h"

namespace ceilsim {

class GaussianMemo {
 public:
  static constexpr size_t kMaxPixels = size_t(1) << 21;  // 2 M pixels: 16 MiB a stage

  // The calling thread's memo of `stage` (kLateralU, kLateralV or kAxial), emptied unless its
  // last use had the same seed, frame and pixel count. Other threads may call Get on it for
  // distinct indices while the caller waits for them (ParallelFor).
  static GaussianMemo& For(const SensorNoise& noise, uint64_t frame, NoiseStage stage,
                           size_t count);

  // NoiseGaussian(noise, frame, stage, i), drawn once.
  double Get(size_t i) {
    if (values_.empty()) return NoiseGaussian(noise_, frame_, stage_, i);  // beyond kMaxPixels
    double g = values_[i];
    if (g != g) values_[i] = g = NoiseGaussian(noise_, frame_, stage_, i);  // NaN: not drawn yet
    return g;
  }

 private:
  SensorNoise noise_;  // only its seed is used
  uint64_t frame_ = 0;
  NoiseStage stage_ = NoiseStage::kLateralU;
  size_t count_ = 0;
  std::vector<double> values_;  // NaN where not drawn yet; empty beyond kMaxPixels
};

}  // namespace ceilsim
