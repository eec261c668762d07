#pragma once
// Pinhole range camera intrinsics (CONVENTIONS.md): square pixels, principal point at the
// image centre, horizontal field of view. Pixel (u, row) looks along
// (f, W/2-(u+0.5), H/2-(row+0.5)) in camera body axes, f = (W/2) / tan(hfov/2).
#include <Eigen/Core>
#include <vector>

#include "ceilsim/core/image.h"

namespace ceilsim {

struct CameraIntrinsics {
  int width = 320;
  int height = 240;
  double hfov = 60.0 * 3.14159265358979323846 / 180.0;  // radians
  double min_range = 0.1;                               // metres
  double max_range = 20.0;                              // metres

  double Focal() const;
  // Unnormalised ray direction in body axes through the pixel centre.
  Eigen::Vector3d Ray(double u, double row) const;
  // Unit ray direction through the centre of pixel (u, row).
  Eigen::Vector3d UnitRay(int u, int row) const;
  // Throws InputError naming `what` and the field when a value is out of range.
  void Validate(const std::string& what) const;
};

// A measurement as the robot receives it: a RANGE image (0 = no data) and its intrinsics.
struct Measurement {
  CameraIntrinsics intrinsics;
  ImageF range;
};

// RANGE -> DEPTH: depth = range * cos(angle to the optical axis).
ImageF RangeToDepth(const CameraIntrinsics& K, const ImageF& range);
// DEPTH -> RANGE.
ImageF DepthToRange(const CameraIntrinsics& K, const ImageF& depth);

// Back-projects every valid pixel into body-frame points (x forward, y left, z up).
std::vector<Eigen::Vector3d> BackProject(const Measurement& m);
// Same, also returning the pixel index (row * width + u) of each point.
std::vector<Eigen::Vector3d> BackProject(const Measurement& m, std::vector<int>* pixel_index);

}  // namespace ceilsim
