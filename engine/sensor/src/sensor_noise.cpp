#include "ceilsim/sensor/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/core/random.h"
#include "ceilsim/sensor/range_camera.h"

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

// Ziggurat tables for N(0, 1), 128 layers of equal area V under f(x) = exp(-x^2 / 2) (the
// normal density without its constant) with the tail beyond R in the base layer (Marsaglia &
// Tsang 2000, "The Ziggurat method for generating random variables", J. Stat. Softw. 5(8);
// the table as in Doornik 2005, "An improved Ziggurat method to generate normal random
// samples"): x[1] = R, x[i + 1] = f^-1(V / x[i] + f(x[i])), x[128] = 0, and x[0] = V / f(R),
// the width of the base layer's rectangle of area V.
struct Ziggurat {
  static constexpr double kR = 3.442619855899, kV = 9.91256303526217e-3;
  double x[129], ratio[128];
  Ziggurat() {
    double f = std::exp(-0.5 * kR * kR);
    x[0] = kV / f;
    x[1] = kR;
    x[128] = 0.0;
    for (int i = 2; i < 128; ++i) {
      x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + f));
      f = std::exp(-0.5 * x[i] * x[i]);
    }
    for (int i = 0; i < 128; ++i) ratio[i] = x[i + 1] / x[i];
  }
};

const Ziggurat& ZigguratTables() {
  static const Ziggurat tables;
  return tables;
}

double Open01(uint64_t h) { return (double(h >> 11) + 0.5) * 0x1.0p-53; }  // in (0, 1)

}  // namespace

NoiseStream::NoiseStream(const SensorNoise& n, uint64_t frame, NoiseStage stage)
    : key_(Mix64(Mix64(n.seed) ^ Stream(frame, stage))),  // Hash3(seed, stream, i) = Mix64(key ^ i)
      x_(ZigguratTables().x),
      ratio_(ZigguratTables().ratio) {}

double NoiseStream::GaussianWedgeOrTail(uint64_t h, double u, int layer) const {
  // Each further uniform is the next hash of the chain h -> Mix64(h): still a pure function of
  // (seed, frame, stage, index).
  for (;;) {
    if (layer == 0) {
      // Beyond R (Marsaglia 1964): x = -ln(U1) / R, y = -ln(U2), accepted when 2y > x^2.
      double x, y;
      do {
        h = Mix64(h);
        x = std::log(Open01(h)) / Ziggurat::kR;
        h = Mix64(h);
        y = std::log(Open01(h));
      } while (-2.0 * y < x * x);
      return u < 0.0 ? x - Ziggurat::kR : Ziggurat::kR - x;
    }
    // The wedge between x[layer + 1] and x[layer]: a point uniform in the layer's height,
    // accepted below the density (both sides divided by f(x)).
    const double x = u * x_[layer];
    const double f0 = std::exp(-0.5 * (x_[layer] * x_[layer] - x * x));
    const double f1 = std::exp(-0.5 * (x_[layer + 1] * x_[layer + 1] - x * x));
    h = Mix64(h);
    if (f1 + (double(h >> 11) * 0x1.0p-53) * (f0 - f1) < 1.0) return x;
    h = Mix64(h);  // rejected: a new layer and u
    layer = int(h & 127);
    u = double(int64_t(h) >> 11) * 0x1.0p-52;
    if (std::abs(u) < ratio_[layer]) return u * x_[layer];
  }
}

double NoiseGaussian(const SensorNoise& n, uint64_t frame, NoiseStage stage, uint64_t index) {
  return NoiseStream(n, frame, stage).Gaussian(index);
}

double NoiseUniform(const SensorNoise& n, uint64_t frame, NoiseStage stage, uint64_t index) {
  return NoiseStream(n, frame, stage).Uniform(index);
}

void ApplyImageNoise(const CameraIntrinsics& K, const SensorNoise& noise, uint64_t frame,
                     ImageF* range, int threads) {
  const int W = range->width, H = range->height;
  std::vector<float>& r = range->data;
  if (noise.edges) {
    // A valid pixel farther than a valid 4-neighbour by more than the threshold sits on the
    // far side of a depth discontinuity: missing, or a "flying" pixel between the two surfaces.
    const std::vector<float> src = r;
    const NoiseStream missing(noise, frame, NoiseStage::kEdgeMissing);
    const NoiseStream blend_draws(noise, frame, NoiseStage::kEdgeBlend);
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
        if (missing.Uniform(i) < noise.edge_missing_probability) {
          r[i] = 0.0f;
        } else {
          const double blend = blend_draws.Uniform(i);
          r[i] = float(near + blend * (far - near));
        }
      }
    });
  }
  const double f = K.Focal();
  const NoiseStream axial(noise, frame, NoiseStage::kAxial);
  const NoiseStream dropout(noise, frame, NoiseStage::kDropout);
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
        z += (noise.axial_a + noise.axial_b * dz * dz) * axial.Gaussian(i);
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
      if (noise.dropout && dropout.Uniform(i) < noise.dropout_probability) z = 0.0;
      const double t = z / cos_axis;
      r[i] = (z > 0.0 && t >= K.min_range && t <= K.max_range) ? float(t) : 0.0f;
    }
  });
}

}  // namespace ceilsim
