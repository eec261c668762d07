#pragma once
// Which true corners a range frame sees. A corner is sampled along its vertical segment; a
// sample is visible when it projects into the image, its distance d from the camera lies in
// [min_range, max_range], and some pixel of the (2r+1)^2 neighbourhood of its projection has a
// rendered range within range_tolerance + pixel_slack * d / f of d (f the focal length in
// pixels: the second term is the range change across pixel_slack pixel footprints on a
// surface at about 63 degrees incidence, so that the floor and ceiling ends of a concave
// corner, seen at grazing angles, still count). A nearer occluder or a ray that passes the
// corner into the distance fails the test. Takes the range image, not the sensor, as input.
#include <Eigen/Core>
#include <vector>

#include "ceilsim/core/image.h"
#include "ceilsim/core/intrinsics.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/eval/true_corners.h"
#include "ceilsim/world/world.h"

namespace ceilsim::eval {

struct VisibilityOptions {
  double sample_step = 0.05;      // metres between samples along a vertical edge (> 0)
  double range_tolerance = 0.05;  // metres
  double pixel_slack = 2.0;       // pixel footprints added to the tolerance (>= 0)
  int neighbourhood = 1;          // pixel radius r searched around the projection
};

struct VisibleCorner {
  TrueCorner corner;
  std::vector<Eigen::Vector3d> points;  // the visible samples, world frame
};

// `pose` is the camera body pose (world <- body, CONVENTIONS.md); `range` a RANGE image
// rendered from it with intrinsics K (same size).
std::vector<VisibleCorner> VisibleCorners(const std::vector<TrueCorner>& corners, const Pose& pose,
                                          const CameraIntrinsics& K, const ImageF& range,
                                          const VisibilityOptions& options = {});
// Convenience: extracts the corners of `world` with default TrueCornerOptions first.
std::vector<VisibleCorner> VisibleCorners(const World& world, const Pose& pose, const CameraIntrinsics& K,
                                          const ImageF& range, const VisibilityOptions& options = {});

// Pixel (u, row) as doubles (centre of pixel (u, row) at u + 0.5, row + 0.5) of a body-frame
// point; false when it lies behind the camera.
bool ProjectBody(const CameraIntrinsics& K, const Eigen::Vector3d& p_body, double* u, double* row);

}  // namespace ceilsim::eval
