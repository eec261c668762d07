#include "ceilsim/robot/robot.h"

#include <cmath>

namespace ceilsim {

PlanarPose Compose(const PlanarPose& p, double distance, double turn) {
  PlanarPose q = p;
  q.x += distance * std::cos(p.yaw);
  q.y += distance * std::sin(p.yaw);
  q.yaw = WrapAngle(p.yaw + turn);
  return q;
}

Robot::Robot(const PlanarPose& start, double sensor_height, double sensor_pitch)
    : estimate_(start), sensor_height_(sensor_height), sensor_pitch_(sensor_pitch) {}

void Robot::ApplyOdometry(const OdometryReading& reading) {
  estimate_ = Compose(estimate_, reading.distance, reading.turn);
  odometry_distance_ += std::abs(reading.distance);
  if (reading.bumped) ++bumps_;
}

void Robot::SetEstimateFromCamera(const Eigen::Isometry3d& world_from_camera) {
  const Pose p = Pose::FromIsometry(world_from_camera);
  estimate_ = {p.position.x(), p.position.y(), p.yaw};
}

Pose Robot::EstimatedCameraPose() const {
  Pose p;
  p.position = {estimate_.x, estimate_.y, sensor_height_};
  p.yaw = estimate_.yaw;
  p.pitch = sensor_pitch_;
  return p;
}

}  // namespace ceilsim
