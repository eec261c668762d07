#include "ceilsim/sensor/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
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

namespace {

// Per-pixel geometry of an image size and focal length: cos of the angle between the pixel's
// ray and the optical axis (f / |(f, a, b)|) and its inverse, computed once and shared by every
// frame of that camera (the last few kept).
struct PixelGeometry {
  int width = 0, height = 0;
  double focal = 0.0;
  std::vector<double> cos_axis, sec_axis;
};

std::shared_ptr<const PixelGeometry> GeometryFor(const CameraIntrinsics& K) {
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const PixelGeometry>> kept;  // most recent last
  const double f = K.Focal();
  {
    const std::lock_guard<std::mutex> lock(mutex);
    for (const auto& g : kept)
      if (g->width == K.width && g->height == K.height && g->focal == f) return g;
  }
  auto g = std::make_shared<PixelGeometry>();
  g->width = K.width, g->height = K.height, g->focal = f;
  const size_t n = size_t(K.width) * K.height;
  g->cos_axis.resize(n);
  g->sec_axis.resize(n);
  for (int row = 0; row < K.height; ++row) {
    const double b = K.height / 2.0 - (row + 0.5);
    for (int u = 0; u < K.width; ++u) {
      const double a = K.width / 2.0 - (u + 0.5);
      const double norm = std::sqrt(f * f + a * a + b * b);
      g->cos_axis[size_t(row) * K.width + u] = f / norm;
      g->sec_axis[size_t(row) * K.width + u] = norm / f;
    }
  }
  const std::lock_guard<std::mutex> lock(mutex);
  if (kept.size() >= 4) kept.erase(kept.begin());
  kept.push_back(g);
  return g;
}

// 1 / n for the disparity steps n = round(1 / (z c)) of depths beyond 1 / (4096 c) (9 cm for
// the Kinect's c): a multiplication instead of a division; nearer depths divide.
const std::vector<double>& InverseIntegers() {
  static const std::vector<double> table = [] {
    std::vector<double> t(4096, 0.0);
    for (size_t n = 1; n < t.size(); ++n) t[n] = 1.0 / double(n);
    return t;
  }();
  return table;
}

}  // namespace

void ApplyImageNoise(const CameraIntrinsics& K, const SensorNoise& noise, uint64_t frame,
                     ImageF* range, int threads) {
  if (!(noise.edges || noise.axial || noise.quantize || noise.dropout)) return;
  const int W = range->width, H = range->height;
  float* r = range->data.data();
  // One pass, the stages in order per pixel: edges, axial, quantisation, dropout. The edge test
  // reads the image as it came in (a copy kept by the calling thread between frames, so no
  // page is faulted in again); every other stage reads only the pixel's own value.
  thread_local std::vector<float> scratch;
  const float* src = r;
  if (noise.edges) {
    scratch.assign(range->data.begin(), range->data.end());
    src = scratch.data();
  }
  const std::shared_ptr<const PixelGeometry> geometry = GeometryFor(K);
  const double* cos_axis = geometry->cos_axis.data();
  const double* sec_axis = geometry->sec_axis.data();
  const std::vector<double>& inverse = InverseIntegers();
  const double c = noise.quant_coefficient, inv_c = c > 0.0 ? 1.0 / c : 0.0;
  const double inv_step = noise.quant_step > 0.0 ? 1.0 / noise.quant_step : 0.0;
  const bool depth_stages = noise.axial || noise.quantize;
  const float threshold = float(noise.edge_threshold);
  // Depth z back to range along the pixel's ray (t = z / cos), quantised first; 0 outside
  // [min_range, max_range].
  auto QuantisedRange = [&](double z, size_t i) {
    double t = 0.0;
    if (z > 0.0) {
      if (noise.quantize && inv_c > 0.0) {
        // Disparity is proportional to 1/z and comes in fixed steps (Khoshelham & Elberink
        // 2012): 1/z rounded to a multiple n c gives depth steps of about c z^2, z = 1/(n c).
        const double q = (1.0 / z) * inv_c;
        if (q < 4095.5) {
          // std::round(q) for 0 < q < 4096 without the libm call: the integer part, plus
          // one where the fraction (exact: q - trunc(q) loses nothing) is at least a half.
          const int n = int(q) + (q - double(int(q)) >= 0.5);
          if (n > 0) t = sec_axis[i] * inv_c * inverse[size_t(n)];
        } else {
          const double n = std::round(q);
          t = sec_axis[i] * inv_c * (n < 4096.0 ? inverse[size_t(n)] : 1.0 / n);
        }
      } else if (noise.quantize) {
        t = std::round(z * inv_step) * noise.quant_step * sec_axis[i];
      } else {
        t = z * sec_axis[i];
      }
    }
    return (t > 0.0 && t >= K.min_range && t <= K.max_range) ? float(t) : 0.0f;
  };
  const NoiseStream missing(noise, frame, NoiseStage::kEdgeMissing);
  const NoiseStream blend_draws(noise, frame, NoiseStage::kEdgeBlend);
  const NoiseStream axial(noise, frame, NoiseStage::kAxial);
  const NoiseStream dropout(noise, frame, NoiseStage::kDropout);
  // The default chain (axial, then quantisation by the coefficient) in two passes a row: the
  // first takes the branches (holes, edges, dropout) and the draws and lists the pixels that
  // go on; the second is the same arithmetic without branches between pixels, so that their
  // long chains (a division, a table look-up) overlap. Same operations, same bytes.
  const bool listed = noise.axial && noise.quantize && inv_c > 0.0;
  // Rows are independent (every draw is the pixel's own): the same bytes for any thread count.
  ParallelFor(H, threads, [&](int row) {
    thread_local std::vector<double> value_buffer, draw_buffer;
    thread_local std::vector<int> column_buffer;
    std::vector<double>& values = value_buffer;
    std::vector<double>& draws = draw_buffer;
    std::vector<int>& columns = column_buffer;
    if (listed) values.resize(size_t(W)), draws.resize(size_t(W)), columns.resize(size_t(W));
    int listed_count = 0;
    const float* up = row > 0 ? src + size_t(row - 1) * W : nullptr;
    const float* down = row + 1 < H ? src + size_t(row + 1) * W : nullptr;
    const float* here = src + size_t(row) * W;
    for (int u = 0; u < W; ++u) {
      const size_t i = size_t(row) * W + u;
      float value = here[u];
      if (!(value > 0.0f)) continue;
      if (noise.edges) {
        // A valid pixel farther than a valid 4-neighbour by more than the threshold sits on
        // the far side of a depth discontinuity: missing, or a "flying" pixel between the two.
        const float far = value;
        float near = far;
        auto look = [&](float q) {
          if (q > 0.0f && far - q > threshold) near = std::min(near, q);
        };
        if (u > 0) look(here[u - 1]);
        if (u + 1 < W) look(here[u + 1]);
        if (up) look(up[u]);
        if (down) look(down[u]);
        if (near != far) {
          if (missing.Uniform(i) < noise.edge_missing_probability) {
            r[i] = 0.0f;
            continue;
          }
          value = float(near + blend_draws.Uniform(i) * (far - near));
        }
      }
      if (noise.dropout && dropout.Uniform(i) < noise.dropout_probability) {
        r[i] = 0.0f;
        continue;
      }
      if (!depth_stages) {
        r[i] = (value >= K.min_range && value <= K.max_range) ? value : 0.0f;
        continue;
      }
      if (listed) {
        values[size_t(listed_count)] = double(value) * cos_axis[i];  // depth = range * cos
        draws[size_t(listed_count)] = axial.Gaussian(i);
        columns[size_t(listed_count)] = u;
        ++listed_count;
        continue;
      }
      double z = double(value) * cos_axis[i];  // depth = range * cos
      if (noise.axial) {
        // Nguyen, Izadi & Lovell (2012), eq. 4: sigma_z = a + b (z - c)^2.
        const double dz = z - noise.axial_c;
        z += (noise.axial_a + noise.axial_b * dz * dz) * axial.Gaussian(i);
      }
      r[i] = QuantisedRange(z, i);
    }
    for (int k = 0; k < listed_count; ++k) {
      const size_t i = size_t(row) * W + size_t(columns[size_t(k)]);
      double z = values[size_t(k)];
      const double dz = z - noise.axial_c;
      z += (noise.axial_a + noise.axial_b * dz * dz) * draws[size_t(k)];
      r[i] = QuantisedRange(z, i);
    }
  });
}

}  // namespace ceilsim
