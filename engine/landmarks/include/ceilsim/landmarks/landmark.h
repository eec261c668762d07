#pragma once
// A landmark found in one range image, in the camera BODY frame (x forward, y left, z up).
#include <Eigen/Core>
#include <array>

namespace ceilsim {

struct Landmark {
  int u = 0;    // pixel column it was found at
  int row = 0;  // pixel row it was found at
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // body frame, metres
  // kReport: the horizontal and vertical cross products (left x right, up x down).
  // kCrease: the unit normals of the left and the right face, both facing the camera.
  // Both are vectors in the body frame: rotate them with the frame to compare across frames.
  std::array<Eigen::Vector3d, 2> descriptor{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double score = 0.0;  // kReport: min of the two cross-product norms; kCrease: fold angle, rad
  // kCrease: unit direction of the crease line, pointing up (against gravity); zero for kReport.
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  bool convex = false;  // kCrease: the edge points towards the camera (an outside corner)
};

}  // namespace ceilsim
