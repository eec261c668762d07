#pragma once
// A synthetic apartment corner for registration tests: floor z = 0, walls x = 0 and y = 0
// (3 x 3 x 2.5 m), and two boxes standing on the floor, sampled on a regular grid.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace ceilsim::localization::test {

// Points every `spacing` metres on every face; exact normals alongside.
struct SyntheticScene {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
};
SyntheticScene MakeCornerScene(double spacing);

// Points of `scene` expressed in a frame whose pose in the scene is T (p_frame = T^-1 p).
std::vector<Eigen::Vector3d> InFrame(const std::vector<Eigen::Vector3d>& points,
                                     const Eigen::Isometry3d& T);

}  // namespace ceilsim::localization::test
