#pragma once
// The range camera: takes a const World& and a pose, returns a RANGE image (CONVENTIONS.md
// "Measurements"). Nothing else: no simulation, no robot.
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "ceilsim/core/image.h"
#include "ceilsim/core/intrinsics.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/sensor/sensor_noise.h"
#include "ceilsim/world/world.h"

namespace ceilsim {

enum class CastMethod {
  kExact,  // analytic grid traversal: exact entry distance
  kMarch,  // the original report's fixed-step marcher, faults included
};
CastMethod ParseCastMethod(const std::string& text, const std::string& what);
const char* ToString(CastMethod m);

struct CameraOptions {
  CameraIntrinsics intrinsics;
  CastMethod method = CastMethod::kExact;
  double march_step = 0.01;  // metres, kMarch only
  int threads = 0;           // 0 = all hardware threads; output is identical for any count
  SensorNoise noise;         // every stage off by default
  // Throws InputError naming `what` and the field.
  void Validate(const std::string& what) const;
};

// Casts one ray from `origin` along the unit vector `dir` (world frame); returns the distance to
// the first filled point, or 0 when nothing is hit within max_range. min_range is not applied.
double CastRay(const World& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
               double max_range, CastMethod method, double march_step);

// Renders the noiseless RANGE image: 0 where nothing is hit within [min_range, max_range].
// kExact shares work exactly (docs/sensor.md "Sharing work"): a level camera traces each image
// column once; any other pose shares wall faces between traced rows of a column. kMarch casts
// every pixel.
ImageF RenderRangeExact(const World& world, const Pose& pose, const CameraOptions& options);

// The same image, every pixel cast on its own (ExactCaster::Cast or MarchRay, no sharing):
// the reference the shared paths are tested against.
ImageF RenderRangePerPixel(const World& world, const Pose& pose, const CameraOptions& options);

// World-frame unit ray through pixel (u, row) (fractional for lateral noise), exactly as the
// renderers compute it: R * normalize(f, W/2 - (u + 0.5), H/2 - (row + 0.5)) (within an ulp
// of CameraIntrinsics::UnitRay).
class PixelRays {
 public:
  PixelRays(const Pose& pose, const CameraIntrinsics& intrinsics);
  Eigen::Vector3d Dir(double u, double row) const {
    double inv_norm;
    return Dir(u, row, &inv_norm);
  }
  // Also returns 1 / |(f, W/2 - (u + 0.5), H/2 - (row + 0.5))|.
  Eigen::Vector3d Dir(double u, double row, double* inv_norm) const {
    const double a = half_w_ - (u + 0.5), b = half_h_ - (row + 0.5);
    *inv_norm = 1.0 / std::sqrt((f_ * f_ + a * a) + b * b);  // one division, not three
    const double x = f_ * *inv_norm, y = a * *inv_norm, z = b * *inv_norm;
    return {Row(0, x, y, z), Row(1, x, y, z), Row(2, x, y, z)};
  }
  // Component i of R (x, y, z), with the operations in the order Eigen 3.4's R * v takes for
  // these types (so the rays, and the images, are those of `R * (v * inv_norm)` bit for bit:
  // RangeCamera.PixelRaysAreEigensProduct); written out so that the renderers can compute
  // the same numbers two rays at a time (range_camera.cpp, TiltedColumn).
  double Row(int i, double x, double y, double z) const {
    return i < 2 ? (R_(i, 0) * x + R_(i, 1) * y) + R_(i, 2) * z
                 : R_(i, 0) * x + (R_(i, 1) * y + R_(i, 2) * z);
  }
  const Eigen::Matrix3d& R() const { return R_; }
  double focal() const { return f_; }
  double half_width() const { return half_w_; }
  double half_height() const { return half_h_; }
  // Pitch 0 and roll 0: every pixel of an image column lies in one vertical plane.
  bool Level() const { return R_(0, 2) == 0.0 && R_(1, 2) == 0.0 && R_(2, 0) == 0.0 && R_(2, 1) == 0.0; }

 private:
  Eigen::Matrix3d R_;
  double f_, half_w_, half_h_;
};

// Runs fn(i) for i in [0, n) on `threads` threads (0 = hardware concurrency).
void ParallelFor(int n, int threads, const std::function<void(int)>& fn);

// Renders and then applies options.noise; `frame` selects the noise stream so that every frame
// of a run gets its own noise and the same (seed, frame) gives the same bytes.
ImageF RenderRange(const World& world, const Pose& pose, const CameraOptions& options,
                   uint64_t frame = 0);

}  // namespace ceilsim
