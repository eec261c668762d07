#pragma once
// The report's proposed stability filter: keep only the landmarks of one measurement that are
// seen again, at the place the known motion predicts, in a second measurement taken a small
// distance away. Noise-born landmarks move or vanish between the two; real corners stay.
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "ceilsim/core/intrinsics.h"
#include "ceilsim/landmarks/landmark.h"
#include "ceilsim/landmarks/landmark_detector.h"

namespace ceilsim {

struct StabilityOptions {
  double max_distance = 0.01;  // m between the predicted and the re-detected point
  // Largest DescriptorDistance (landmark_association.h) after rotating by the motion;
  // infinity = position only. Noise-born descriptors point anywhere, so this does most of the
  // filtering when noise landmarks are dense.
  double max_descriptor_distance = 0.3;
  void Validate(const std::string& what) const;
};

// The landmarks of `first` with a landmark of `second` within max_distance of
// second_from_first * point and a descriptor that agrees. Order is kept.
std::vector<Landmark> FilterStableLandmarks(const std::vector<Landmark>& first,
                                            const std::vector<Landmark>& second,
                                            const Eigen::Isometry3d& second_from_first,
                                            const StabilityOptions& options = {});

// Detects in both measurements with `options` and filters the first's landmarks.
std::vector<Landmark> DetectStableLandmarks(const Measurement& first, const Measurement& second,
                                            const Eigen::Isometry3d& second_from_first,
                                            const DetectorOptions& options,
                                            const StabilityOptions& stability = {});

}  // namespace ceilsim
