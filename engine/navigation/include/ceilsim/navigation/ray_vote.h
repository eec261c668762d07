#pragma once
// The rays' vote on one small square of floor (docs/navigation.md "Recent points"): how many
// measured points stand in it and how many rays of the same frames went straight through it.
// A point that many rays pass through is not an obstacle: at a silhouette (a door jamb against
// the room behind it) the sensor's lateral noise moves the jamb's range onto the neighbouring
// pixels' rays, which put it a few cm into the opening, where their neighbours' rays pass.
#include <Eigen/Core>
#include <deque>
#include <vector>

namespace ceilsim {

// One frame's rays: the sensor and the measured points, world frame (non-finite: no return).
struct RayFrame {
  Eigen::Vector3f sensor = Eigen::Vector3f::Zero();
  std::vector<Eigen::Vector3f> points;
};

struct RayVote {
  int hits = 0;    // points in the square with z in [z_lo, z_hi]
  int passes = 0;  // rays crossing it below the highest hit and ending >= beyond past it
  float max_hit_z = 0.0f;
};

// The vote on the square [lo, lo + side] x [lo, lo + side] over `frames`. A ray passes when
// its 2-D segment enters and leaves the square, its end lies at least `beyond` m (2-D) past
// where it leaves (a ray grazing a wall face ends on that face just past the square; one into
// an opening ends far away), and its height halfway through the square is at most max_hit_z (a
// ray above a low obstacle says nothing against it). No hit: passes are not counted.
RayVote VoteSquare(const std::deque<RayFrame>& frames, const Eigen::Vector2d& lo, double side,
                   double z_lo, double z_hi, double beyond);

}  // namespace ceilsim
