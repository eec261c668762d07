#pragma once
// Timestamp association of two trajectories, as the TUM RGB-D benchmark's associate.py
// (Sturm et al. 2012): every pair (a, b) with |a.t - (b.t + offset)| < max_difference is a
// candidate; candidates are taken greedily by increasing time difference, each pose used at
// most once. The result is sorted by the first trajectory's timestamp.
#include <utility>
#include <vector>

#include "ceilsim/core/io.h"

namespace ceilsim::eval {

struct AssociationOptions {
  double max_difference = 0.02;  // seconds, > 0
  double offset = 0.0;           // seconds added to the second trajectory's timestamps
};

// Index pairs (i into `first`, j into `second`).
std::vector<std::pair<size_t, size_t>> Associate(const std::vector<StampedPose>& first,
                                                 const std::vector<StampedPose>& second,
                                                 const AssociationOptions& options = {});

}  // namespace ceilsim::eval
