#pragma once
// Coarse-to-fine registration: a voxel pyramid over the source. Each level downsamples the
// source to one point per voxel (VoxelDownsample) and registers with its own correspondence
// distance, starting from the previous level's pose. A coarse level with a wide radius pulls
// a start that is decimetres off into the basin of the fine level (a few hundred points: cheap),
// which then only refines (Rusinkiewicz & Levoy 2001 discuss such multi-resolution schedules).
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ceilsim/localization/registration.h"

namespace ceilsim::localization {

struct PyramidLevel {
  double voxel = 0.1;                        // m, source voxel; 0 = every point
  double max_correspondence_distance = 0.5;  // m
};

// The levels as "VOXEL:DISTANCE,VOXEL:DISTANCE,..." (metres), or "none" for no level. Throws
// InputError naming `what` on anything else (a voxel < 0, a distance <= 0).
std::vector<PyramidLevel> ParsePyramidLevels(const std::string& text, const std::string& what);

struct CoarseToFineResult {
  RegistrationResult result;               // of the last level; iterations summed over all
  std::vector<RegistrationResult> levels;  // each level's own result, in order
  std::vector<size_t> source_sizes;        // each level's downsampled source size
};

// Registers `source` at each level in order (options' max_correspondence_distance replaced by
// the level's), the last level's result being the answer. No level: throws InputError.
CoarseToFineResult RegisterCoarseToFine(const std::vector<Eigen::Vector3d>& source,
                                        const RegistrationTarget& target,
                                        const Eigen::Isometry3d& T_init,
                                        const std::vector<PyramidLevel>& levels,
                                        const RegistrationOptions& options = {});

}  // namespace ceilsim::localization
