#pragma once
// The range camera: takes a const World& and a pose, returns a RANGE image (CONVENTIONS.md
// "Measurements"). Nothing else: no simulation, no robot.
#include <cstdint>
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
ImageF RenderRangeExact(const World& world, const Pose& pose, const CameraOptions& options);

// Renders and then applies options.noise; `frame` selects the noise stream so that every frame
// of a run gets its own noise and the same (seed, frame) gives the same bytes.
ImageF RenderRange(const World& world, const Pose& pose, const CameraOptions& options,
                   uint64_t frame = 0);

}  // namespace ceilsim
