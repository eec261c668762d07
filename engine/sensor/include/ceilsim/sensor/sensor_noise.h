#pragma once
// Sensor noise models, all off by default, seeded, each stage switchable on its own.
#include <cmath>
#include <cstdint>
#include <string>

#include "ceilsim/core/image.h"
#include "ceilsim/core/intrinsics.h"
#include "ceilsim/core/random.h"

namespace ceilsim {

struct SensorNoise {
  uint64_t seed = 0;
  // Axial Gaussian on depth: sigma(z) = a + b (z - c)^2 (Nguyen, Izadi & Lovell 2012).
  bool axial = false;
  double axial_a = 0.0012;  // m
  double axial_b = 0.0019;  // 1/m
  double axial_c = 0.4;     // m
  // Lateral noise: the pixel's ray is displaced by a Gaussian of this many pixels.
  bool lateral = false;
  double lateral_sigma_px = 0.8;
  // Depth quantisation (Kinect-style disparity steps): z quantised so that the step grows as
  // z^2 * quant_coefficient (m per m^2); a fixed step when quant_coefficient == 0.
  bool quantize = false;
  double quant_coefficient = 0.00285;  // m per m^2
  double quant_step = 0.001;           // m, fixed step when quant_coefficient == 0
  // Independent dropout of valid pixels.
  bool dropout = false;
  double dropout_probability = 0.01;
  // Depth discontinuities (jump > edge_threshold between 4-neighbours): pixels on the far side
  // are missing with edge_missing_probability; the rest become "flying" pixels, their range
  // blended between the two surfaces.
  bool edges = false;
  double edge_threshold = 0.1;  // m
  double edge_missing_probability = 0.5;

  // The Kinect-like preset used by --noise kinect and the default scenario: every stage on.
  static SensorNoise Kinect(uint64_t seed);
  bool AnyOn() const { return axial || lateral || quantize || dropout || edges; }
  void Validate(const std::string& what) const;
};

// The random streams, one per stage: a draw is a pure function of (seed, frame, stage, pixel
// index) (core/random.h), so noise does not depend on the thread count or visiting order.
enum class NoiseStage : uint64_t { kLateralU = 1, kLateralV, kEdgeMissing, kEdgeBlend, kAxial, kDropout };

// The draws of one stage over one frame. The part of the counter hash that depends only on
// (seed, frame, stage) is taken once here, so a draw is one SplitMix64 round of the pixel
// index: Uniform(i) is bit for bit core/random.h's Uniform01(seed, stream, i); Gaussian(i) is
// a standard normal by the Ziggurat method (Marsaglia & Tsang 2000, in Doornik's 2005 form:
// 128 layers), 98.8% of draws one hash, one table look-up and one multiply; the rest take
// further hashes of the same (frame, stage, pixel), so a draw stays a pure function of them.
class NoiseStream {
 public:
  NoiseStream(const SensorNoise& n, uint64_t frame, NoiseStage stage);
  // In [0, 1) with 53 random bits.
  double Uniform(uint64_t index) const { return double(Bits(index) >> 11) * 0x1.0p-53; }
  // N(0, 1). The low 7 bits of the hash pick the layer, the high 53 a signed uniform u in
  // [-1, 1); inside the layer's rectangle (|u| < x[i+1] / x[i]) the draw is u x[i].
  double Gaussian(uint64_t index) const {
    const uint64_t h = Bits(index);
    const int layer = int(h & 127);
    const double u = double(int64_t(h) >> 11) * 0x1.0p-52;
    if (std::abs(u) < ratio_[layer]) return u * x_[layer];
    return GaussianWedgeOrTail(h, u, layer);
  }

 private:
  uint64_t Bits(uint64_t index) const { return Mix64(key_ ^ index); }
  double GaussianWedgeOrTail(uint64_t h, double u, int layer) const;
  uint64_t key_;
  const double* x_;      // 129 layer edges x[0] = V / f(R) > x[1] = R > ... > x[128] = 0
  const double* ratio_;  // x[i + 1] / x[i]
};

// NoiseStream(n, frame, stage).Gaussian(index) and .Uniform(index), one draw.
double NoiseGaussian(const SensorNoise& n, uint64_t frame, NoiseStage stage, uint64_t index);
double NoiseUniform(const SensorNoise& n, uint64_t frame, NoiseStage stage, uint64_t index);

// Applies the stages that need no world, in this order: edges, axial, quantisation, dropout
// (lateral noise is applied by RenderRange, which re-casts the rays). `range` is a RANGE image
// taken with `intrinsics`; pixels pushed outside [min_range, max_range] become 0. Rows go to
// `threads` threads (0 = all hardware threads); the result does not depend on the count.
void ApplyImageNoise(const CameraIntrinsics& intrinsics, const SensorNoise& noise, uint64_t frame,
                     ImageF* range, int threads = 1);

}  // namespace ceilsim
