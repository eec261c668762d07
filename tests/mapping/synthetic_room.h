#pragma once
// A synthetic apartment-like scene for the map's tests and benchmark, built in code so the
// map never depends on the world module: an axis-aligned room with a few boxes of furniture,
// ray-cast exactly (slab method, Kay & Kajiya 1986) into a RANGE image.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ceilsim/core/intrinsics.h"
#include "ceilsim/core/pose.h"

namespace ceilsim::testing {

struct Box {
  Eigen::Vector3d lo, hi;
};

struct SyntheticRoom {
  Box room{{0.0, 0.0, 0.0}, {6.0, 4.0, 2.5}};  // the camera sees its inside
  std::vector<Box> furniture{
      {{1.0, 2.8, 0.0}, {2.6, 3.6, 0.75}},  // table
      {{4.8, 0.2, 0.0}, {5.8, 0.8, 2.0}},   // cupboard
      {{0.3, 0.3, 0.0}, {2.3, 1.2, 0.45}},  // sofa seat
      {{3.2, 1.9, 0.0}, {3.6, 2.3, 1.1}},   // pedestal
  };

  // Range along the unit ray from o (inside the room), or 0 when beyond max_range.
  double Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range) const {
    double t_exit = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0) t_exit = std::min(t_exit, (room.hi[a] - o[a]) / d[a]);
      if (d[a] < 0) t_exit = std::min(t_exit, (room.lo[a] - o[a]) / d[a]);
    }
    double best = t_exit;
    for (const Box& b : furniture) {
      double t0 = 0.0, t1 = best;
      for (int a = 0; a < 3 && t0 <= t1; ++a) {
        if (d[a] == 0.0) {
          if (o[a] < b.lo[a] || o[a] > b.hi[a]) t0 = t1 + 1.0;
          continue;
        }
        double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      if (t0 <= t1 && t0 > 0.0) best = std::min(best, t0);
    }
    return best <= max_range ? best : 0.0;
  }

  Measurement Render(const CameraIntrinsics& K, const Pose& pose) const {
    Measurement m;
    m.intrinsics = K;
    m.range = ImageF(K.width, K.height, 0.0f);
    const Eigen::Matrix3d R = pose.Rotation();
    for (int row = 0; row < K.height; ++row)
      for (int u = 0; u < K.width; ++u)
        m.range.at(u, row) = float(Cast(pose.position, R * K.UnitRay(u, row), K.max_range));
    return m;
  }
};

// Ten poses walking through the room, turning 12 degrees per step, plus an eleventh.
inline std::vector<Pose> WalkPoses(int n = 11) {
  std::vector<Pose> poses;
  for (int i = 0; i < n; ++i) {
    Pose p;
    p.position = {2.0 + 0.15 * i, 1.8 + 0.05 * i, 1.0};
    p.yaw = Deg2Rad(-30.0 + 12.0 * i);
    p.pitch = Deg2Rad(-10.0);
    poses.push_back(p);
  }
  return poses;
}

}  // namespace ceilsim::testing
