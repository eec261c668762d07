#include "ceilsim/core/pose.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "ceilsim/core/error.h"

namespace ceilsim {

Eigen::Matrix3d Pose::Rotation() const {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d Pose::ToIsometry() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Rotation();
  T.translation() = position;
  return T;
}

Pose Pose::FromIsometry(const Eigen::Isometry3d& T) {
  // R = Rz(y) Ry(-p) Rx(r): R(2,0) = sin(p), R(1,0)/R(0,0) = tan(y), R(2,1)/R(2,2) = tan(r).
  const Eigen::Matrix3d R = T.linear();
  Pose p;
  p.position = T.translation();
  p.pitch = std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  p.yaw = std::atan2(R(1, 0), R(0, 0));
  p.roll = std::atan2(R(2, 1), R(2, 2));
  return p;
}

Eigen::Matrix3d OpticalToBody() {
  // optical x right = body -y, optical y down = body -z, optical z forward = body x.
  Eigen::Matrix3d M;
  M << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return M;
}

Eigen::Isometry3d BodyToOpticalPose(const Eigen::Isometry3d& world_from_body) {
  Eigen::Isometry3d body_from_optical = Eigen::Isometry3d::Identity();
  body_from_optical.linear() = OpticalToBody();
  return world_from_body * body_from_optical;
}

Eigen::Isometry3d OpticalToBodyPose(const Eigen::Isometry3d& world_from_optical) {
  Eigen::Isometry3d optical_from_body = Eigen::Isometry3d::Identity();
  optical_from_body.linear() = OpticalToBody().transpose();
  return world_from_optical * optical_from_body;
}

double WrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0) a += 2.0 * kPi;
  return a - kPi;
}

Pose ParsePose(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      double d = std::stod(item, &used);
      while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
      if (used != item.size() || !std::isfinite(d)) throw std::invalid_argument(item);
      v.push_back(d);
    } catch (const std::exception&) {
      throw InputError(what + ": '" + item + "' is not a number in pose '" + text + "'");
    }
  }
  if (v.size() != 6)
    throw InputError(what + ": pose '" + text + "' needs 6 values x,y,z,yaw,pitch,roll, got " +
                     std::to_string(v.size()));
  Pose p;
  p.position = {v[0], v[1], v[2]};
  p.yaw = Deg2Rad(v[3]);
  p.pitch = Deg2Rad(v[4]);
  p.roll = Deg2Rad(v[5]);
  return p;
}

std::string FormatPose(const Pose& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f,%.3f,%.3f,%.3f", p.position.x(), p.position.y(),
                p.position.z(), Rad2Deg(p.yaw), Rad2Deg(p.pitch), Rad2Deg(p.roll));
  return buf;
}

}  // namespace ceilsim
