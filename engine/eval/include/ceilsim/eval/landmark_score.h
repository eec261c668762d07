#pragma once
// Scores detected landmark points against the true corners a frame sees (docs/evaluation.md).
#include <Eigen/Core>
#include <vector>

#include "ceilsim/eval/visible_corners.h"

namespace ceilsim::eval {

struct LandmarkScore {
  size_t true_positives = 0;   // detections within tolerance of some visible corner's segment
  size_t false_positives = 0;  // detections farther than tolerance from every visible corner
  size_t false_negatives = 0;  // visible corners with no detection within tolerance
  size_t matched_corners = 0;  // visible corners with at least one detection
  size_t visible = 0;          // visible corners
  double precision = 0.0;      // TP / (TP + FP); 0 when there are no detections
  double recall = 0.0;         // matched_corners / visible; 0 when nothing is visible
};

// Distances are to the whole floor-to-ceiling segment of each visible corner (3-D).
LandmarkScore MatchLandmarks(const std::vector<Eigen::Vector3d>& detected,
                             const std::vector<VisibleCorner>& visible, double tolerance);

}  // namespace ceilsim::eval
