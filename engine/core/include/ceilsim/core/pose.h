#pragma once
// 6-DoF pose in the world frame (CONVENTIONS.md): x east, y north, z up; yaw about +z
// (0 = looking along +x, counter-clockwise positive), positive pitch looks up, roll about the
// viewing axis. R(world<-body) = Rz(yaw) Ry(-pitch) Rx(roll); body axes x forward, y left, z up.
#include <Eigen/Geometry>
#include <string>

namespace ceilsim {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;    // radians
  double pitch = 0.0;  // radians
  double roll = 0.0;   // radians

  Eigen::Matrix3d Rotation() const;
  // T(world<-camera body).
  Eigen::Isometry3d ToIsometry() const;
  // Inverse of ToIsometry; pitch in [-pi/2, pi/2].
  static Pose FromIsometry(const Eigen::Isometry3d& T);
};

// The camera's optical frame (x right, y down, z forward), as TUM trajectories store it.
// T(body<-optical).
Eigen::Matrix3d OpticalToBody();
Eigen::Isometry3d BodyToOpticalPose(const Eigen::Isometry3d& world_from_body);
Eigen::Isometry3d OpticalToBodyPose(const Eigen::Isometry3d& world_from_optical);

// Wraps an angle to (-pi, pi].
double WrapAngle(double a);
constexpr double kPi = 3.14159265358979323846;
constexpr double Deg2Rad(double d) { return d * kPi / 180.0; }
constexpr double Rad2Deg(double r) { return r * 180.0 / kPi; }

// Parses "x,y,z,yaw,pitch,roll" (metres, degrees); throws InputError naming `what`.
Pose ParsePose(const std::string& text, const std::string& what);
std::string FormatPose(const Pose& p);

}  // namespace ceilsim
