#pragma once
// Map scores against the true world: accuracy (how far map points lie from the true surface)
// and completeness (how much of the true surface has a map point near it), as in the
// Middlebury MVS / Tanks and Temples sense (Seitz et al. 2006; Knapitsch et al. 2017).
#include <Eigen/Core>
#include <vector>

#include "ceilsim/world/world.h"

namespace ceilsim::eval {

struct MapAccuracyResult {
  double mean = 0.0, rmse = 0.0, max = 0.0;  // metres, World::SurfaceDistance per point
  double p95 = 0.0, p99 = 0.0;  // metres: nearest-rank percentiles (sorted[ceil(p n) - 1])
  size_t count = 0;
};

// SurfaceDistance is searched up to max_search metres, so larger errors read as max_search.
MapAccuracyResult MapAccuracy(const World& world, const std::vector<Eigen::Vector3d>& points,
                              double max_search = 0.5);
// The same figures of given distances (metres, >= 0).
MapAccuracyResult SummarizeDistances(std::vector<double> distances);
// World::SurfaceDistance of each point, searched up to max_search metres, on `threads` threads
// (0 = every core; each point's distance is its own, so any thread count gives the same bytes).
std::vector<double> SurfaceDistances(const World& world, const std::vector<Eigen::Vector3d>& points,
                                     double max_search = 0.5, int threads = 0);

// Accuracy of the points whose measurement range lies in [lo, hi) (the last band also takes
// ranges >= its hi: nothing is left out), for bands edges[i] .. edges[i + 1].
struct RangeBandAccuracy {
  double lo = 0.0, hi = 0.0;  // metres
  MapAccuracyResult accuracy;
};
std::vector<RangeBandAccuracy> AccuracyByRange(const std::vector<double>& distances,
                                               const std::vector<double>& ranges,
                                               const std::vector<double>& edges);

// Share of `truth_samples` with a map point within `distance` (> 0, asserts), by a voxel hash
// of side `distance` searched over the 27 neighbouring voxels. 0 when there are no samples.
// The samples go to `threads` threads (0 = every core); the share does not depend on it.
double Completeness(const std::vector<Eigen::Vector3d>& truth_samples,
                    const std::vector<Eigen::Vector3d>& map_points, double distance,
                    int threads = 1);

// Points on the true surface seen from the free space: wall faces (between a free and a wall
// cell, from the floor to the ceiling), the floor and the ceiling over free cells, on a lattice
// of about `spacing` metres (> 0). Voxel objects are not sampled.
std::vector<Eigen::Vector3d> SampleTrueSurface(const World& world, double spacing);

}  // namespace ceilsim::eval
