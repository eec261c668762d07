#pragma once
// How well a planar scan placed at a pose agrees with the map. Positive information: a beam is
// EXPLAINED when a map obstacle lies near its end. Negative information: a beam is
// CONTRADICTED when its ray passes a solid cell of the map before it ends (the beam saw free
// space where the map has a wall), which separates places that look alike from inside, e.g.
// rooms that are 180-degree images of each other. The ray check is made robust to a slightly
// wrong pose and to a noisy map:
//  - only solid cells (SolidCells: seen repeatedly, not noise) block;
//  - a blocking cell must block the rays offset by `lateral` to either side too, so a ray
//    passing a corner or a door jamb at a tangent is not contradicted (obstacles narrower
//    than 2 x lateral across the ray never contradict);
//  - only cells before the ray's LAST point farther than `free_distance` from every obstacle
//    count, so a ray that runs into its wall at a grazing angle, or ends in a wall the map
//    holds thick, is not blocked by that same wall. A ray through a wall into the next room
//    reaches free space again behind it: that one is contradicted.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "ceilsim/relocalization/likelihood_field.h"
#include "ceilsim/relocalization/solid_cells.h"
#include "ceilsim/robot/robot.h"

namespace ceilsim::relocalization {

struct ScanAgreementOptions {
  // A beam of range r is explained by a map obstacle within explained_distance +
  // explained_slope x r of its end (depth noise and a small yaw error grow with range).
  double explained_distance = 0.1;  // m
  double explained_slope = 0.01;    // m per m
  // m: offset of the two confirming rays, more than a cell (a cell holding a face's points
  // reaches up to one cell beyond the face); they may cross within 2 x lateral of the ray's
  // solid cell along the ray, for walls crossed obliquely.
  double lateral = 0.075;
  double free_distance = 0.15;  // m: what counts as free space along the ray
  // Throws InputError naming the field.
  void Validate() const;
};

struct ScanAgreement {
  size_t beams = 0, explained = 0, contradicted = 0;
  ScanAgreement& operator+=(const ScanAgreement& o) {
    beams += o.beams, explained += o.explained, contradicted += o.contradicted;
    return *this;
  }
  double explained_share() const { return beams ? double(explained) / double(beams) : 0.0; }
  double contradicted_share() const { return beams ? double(contradicted) / double(beams) : 0.0; }
};

// True when the ray from `from` to `to` (world, metres) is blocked by the map (see above).
bool RayContradicted(const LikelihoodField& field, const SolidCells& solid,
                     const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                     const ScanAgreementOptions& options);

// Beams in the base frame (x forward, y left) placed at `pose`: how many are explained.
size_t CountExplained(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& beams,
                      const PlanarPose& pose, const ScanAgreementOptions& options);

// Both counts for the beams placed at `pose`.
ScanAgreement CheckScan(const LikelihoodField& field, const SolidCells& solid,
                        const std::vector<Eigen::Vector2d>& beams, const PlanarPose& pose,
                        const ScanAgreementOptions& options);

}  // namespace ceilsim::relocalization
