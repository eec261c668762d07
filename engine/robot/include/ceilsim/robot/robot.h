#pragma once
// The robot's belief about itself: a planar base pose (x, y, yaw) integrated from odometry and
// corrected by localization, and the sensor mount it commands (height above the world's z = 0,
// pitch). It never holds the true pose and never sees the world.
#include <Eigen/Geometry>

#include "ceilsim/core/pose.h"
#include "ceilsim/robot/odometry.h"

namespace ceilsim {

struct PlanarPose {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

// Applies "drive `distance` along the heading, then turn by `turn`" to a planar pose.
PlanarPose Compose(const PlanarPose& p, double distance, double turn);

class Robot {
 public:
  Robot() = default;
  Robot(const PlanarPose& start, double sensor_height, double sensor_pitch);

  void ApplyOdometry(const OdometryReading& reading);
  void SetSensorHeight(double z) { sensor_height_ = z; }
  void SetSensorPitch(double pitch) { sensor_pitch_ = pitch; }
  // Replaces the estimate, e.g. with a localization result.
  void SetEstimate(const PlanarPose& p) { estimate_ = p; }
  // Sets the estimate from a full camera pose (keeps x, y, yaw).
  void SetEstimateFromCamera(const Eigen::Isometry3d& world_from_camera);

  const PlanarPose& Estimate() const { return estimate_; }
  double SensorHeight() const { return sensor_height_; }
  double SensorPitch() const { return sensor_pitch_; }
  // The camera pose the robot believes: (x, y, sensor height, yaw, pitch, 0).
  Pose EstimatedCameraPose() const;
  int Bumps() const { return bumps_; }
  double OdometryDistance() const { return odometry_distance_; }

 private:
  PlanarPose estimate_;
  double sensor_height_ = 0.5, sensor_pitch_ = 0.0;
  int bumps_ = 0;
  double odometry_distance_ = 0.0;
};

}  // namespace ceilsim
