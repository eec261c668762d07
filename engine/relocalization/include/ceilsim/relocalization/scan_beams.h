#pragma once
// Turns a range image into a planar scan: the end points whose height lies in a band around the
// sensor (walls, pillars, furniture; not the floor or the ceiling), levelled by the known mount
// pitch and projected onto the floor plane, thinned to a fixed number of beams spread evenly
// over bearing. The same band, applied to the map's points, gives the 2-D obstacle map.
#include <Eigen/Core>
#include <vector>

#include "ceilsim/core/intrinsics.h"

namespace ceilsim::relocalization {

struct HeightBand {
  double below = 0.35;  // metres below the sensor
  double above = 0.35;  // metres above the sensor
};

struct ScanBeamOptions {
  HeightBand band;
  double voxel = 0.05;  // metres: 2-D thinning before the bearing selection
  int max_beams = 60;   // kept beams (evenly spread over bearing)
  int pixel_step = 2;   // use every n-th column and row of the image
};

// End points in the base frame (x forward, y left), level; the band is relative to the
// sensor. `sensor_pitch` positive looking up. Deterministic.
std::vector<Eigen::Vector2d> ScanBeams(const Measurement& m, double sensor_pitch,
                                       const ScanBeamOptions& options);

// At most max_beams of the points, spread evenly over bearing (all when there are fewer).
std::vector<Eigen::Vector2d> SpreadOverBearing(const std::vector<Eigen::Vector2d>& points,
                                               int max_beams);

// The map points inside the band (world z within [height - below, height + above]) as 2-D points.
std::vector<Eigen::Vector2d> MapFootprint(const std::vector<Eigen::Vector3d>& map_points,
                                          double sensor_height, const HeightBand& band);

}  // namespace ceilsim::relocalization
