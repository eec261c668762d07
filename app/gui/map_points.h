#pragma once
// The map as the 3D view draws it: at most `max_points` of the map's points, chosen by a hash
// of each point's position (so the same point stays chosen while the map grows, and the choice
// is the same on every run), with counts and estimated normals.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ceilsim/mapping/point_map.h"

namespace ceilsim::gui {

struct DisplayPoints {
  std::vector<float> xyz;     // 3 per point
  std::vector<float> count;   // 1 per point
  std::vector<float> normal;  // 3 per point (unit; zero when it could not be estimated)
  // 1 per point: the surfel's confidence in [0, 1] from its sigma, log scale from 3 cm (0) to
  // 1 mm (1); 0 for a report map's points, which have no sigma.
  std::vector<float> confidence;
  size_t total = 0;           // points in the map
  float z_min = 0, z_max = 1;
  uint32_t max_count = 1;
  size_t size() const { return count.size(); }
};

// True when a point at p belongs to the kept `fraction` (in [0, 1]) of the map.
bool KeepPoint(const Eigen::Vector3d& p, double fraction);
// The confidence shown for a surfel of position sigma `sigma` (metres; 0 = none: 0).
float SigmaConfidence(double sigma);

// Decimates to about max_points (exactly all when the map is smaller) and, when
// `with_normals`, takes the points' own normals (map.method: fused's surfels) or, for points
// without one, estimates them from the kept points' neighbours within `normal_radius`
// (smallest eigenvector of their covariance; Hoppe et al. 1992).
DisplayPoints MakeDisplayPoints(const std::vector<MapPoint>& points, size_t max_points,
                                bool with_normals, double normal_radius = 0.1);

// About max_points of `points` by the same hash rule (for the current frame's highlight).
std::vector<Eigen::Vector3f> Decimate(const std::vector<Eigen::Vector3d>& points, size_t max_points);

}  // namespace ceilsim::gui
