#include "ceilsim/sensor/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/core/random.h"
#include "ceilsim/sensor/range_camera.h"
#include "noise_memo.h"

namespace ceilsim {

SensorNoise SensorNoise::Kinect(uint64_t seed) {
  SensorNoise n;  // the defaults are the Kinect v1 values (docs/sensor.md "Noise")
  n.seed = seed;
  n.axial = n.lateral = n.quantize = n.dropout = n.edges = true;
  return n;
}

void SensorNoise::Validate(const std::string& what) const {
  auto need = [&](bool ok, const char* field, double value, const char* range) {
    if (!ok || !std::isfinite(value))
      throw InputError(what + ": noise " + field + " = " + std::to_string(value) + " is invalid (" + range + ")");
  };
  need(axial_a >= 0.0, "axial_a", axial_a, ">= 0 m");
  need(axial_b >= 0.0, "axial_b", axial_b, ">= 0 1/m");
  need(axial_c >= 0.0, "axial_c", axial_c, ">= 0 m");
  need(lateral_sigma_px >= 0.0 && lateral_sigma_px <= 100.0, "lateral_sigma_px", lateral_sigma_px, "0..100 pixels");
  need(quant_coefficient >= 0.0, "quant_coefficient", quant_coefficient, ">= 0 1/m");
  need(quant_coefficient > 0.0 || quant_step > 0.0, "quant_step", quant_step, "> 0 m when quant_coefficient is 0");
  need(dropout_probability >= 0.0 && dropout_probability <= 1.0, "dropout_probability", dropout_probability, "0..1");
  need(edge_threshold > 0.0, "edge_threshold", edge_threshold, "> 0 m");
  need(edge_missing_probability >= 0.0 && edge_missing_probability <= 1.0, "edge_missing_probability",
       edge_missing_probability, "0..1");
}

namespace {
uint64_t Stream(uint64_t frame, NoiseStage stage) { return Mix64(frame) ^ uint64_t(stage); }
}  // namespace

double NoiseGaussian(const SensorNoise& n, uint64_t frame, NoiseStage stage, uint64_t index) {
  return Gaussian(n.seed, Stream(frame, stage), index);
}

double NoiseUniform(const SensorNoise& n, uint64_t frame, NoiseStage stage, uint64_t index) {
  return Uniform01(n.seed, Stream(frame, stage), index);
}

void ApplyImageNoise(const CameraIntrinsics& K, const SensorNoise& noise, uint64_t frame,
                     ImageF* range, int threads) {
  const int W = range->width, H = range->height;
  std::vector<float>& r = range->data;
  if (noise.edges) {
    // A valid pixel farther than a valid 4-neighbour by more than the threshold sits on the
    // far side of a depth discontinuity: missing, or a "flying" pixel between the two surfaces.
    const std::vector<float> src = r;
    ParallelFor(H, threads, [&](int row) {
      for (int u = 0; u < W; ++u) {
        const size_t i = size_t(row) * W + u;
        const float far = src[i];
        if (!(far > 0.0f)) continue;
        float near = far;
        auto look = [&](int uu, int rr) {
          if (uu < 0 || rr < 0 || uu >= W || rr >= H) return;
          const float q = src[size_t(rr) * W + uu];
          if (q > 0.0f && far - q > noise.edge_threshold) near = std::min(near, q);
        };
        look(u - 1, row), look(u + 1, row), look(u, row - 1), look(u, row + 1);
        if (near == far) continue;
        if (NoiseUniform(noise, frame, NoiseStage::kEdgeMissing, i) < noise.edge_missing_probability) {
          r[i] = 0.0f;
        } else {
          const double blend = NoiseUniform(noise, frame, NoiseStage::kEdgeBlend, i);
          r[i] = float(near + blend * (far - near));
        }
      }
    });
  }
  const double f = K.Focal();
  GaussianMemo* axial =
      noise.axial ? &GaussianMemo::For(noise, frame, NoiseStage::kAxial, r.size()) : nullptr;
  // Rows are independent (every draw is the pixel's own): the same bytes for any thread count.
  ParallelFor(H, threads, [&](int row) {
    const double b = K.height / 2.0 - (row + 0.5);
    for (int u = 0; u < W; ++u) {
      const size_t i = size_t(row) * W + u;
      if (!(r[i] > 0.0f)) continue;
      const double a = K.width / 2.0 - (u + 0.5);
      const double cos_axis = f / std::sqrt(f * f + a * a + b * b);  // depth = range * cos
      double z = double(r[i]) * cos_axis;
      if (noise.axial) {
        // Nguyen, Izadi & Lovell (2012), eq. 4: sigma_z = a + b (z - c)^2.
        const double dz = z - noise.axial_c;
        z += (noise.axial_a + noise.axial_b * dz * dz) * axial->Get(i);
      }
      if (noise.quantize && z > 0.0) {
        if (noise.quant_coefficient > 0.0) {
          // Disparity is proportional to 1/z and comes in fixed steps (Khoshelham & Elberink
          // 2012): quantising 1/z by c gives depth steps of about c z^2.
          const double w = std::round((1.0 / z) / noise.quant_coefficient) * noise.quant_coefficient;
          z = w > 0.0 ? 1.0 / w : 0.0;
        } else {
          z = std::round(z / noise.quant_step) * noise.quant_step;
        }
      }
      if (noise.dropout &&
          NoiseUniform(noise, frame, NoiseStage::kDropout, i) < noise.dropout_probability)
        z = 0.0;
      const double t = z / cos_axis;
      r[i] = (z > 0.0 && t >= K.min_range && t <= K.max_range) ? float(t) : 0.0f;
    }
  });
}

}  // namespace ceilsim
