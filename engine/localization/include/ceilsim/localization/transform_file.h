#pragma once
// Reads a 4x4 rigid transform, row-major, from a text file. Either the file holds a block
// named `block` (a line "T_init" followed by 16 numbers, as tests/data/icp/icp_truth.txt
// writes it), or, when it names no such block, exactly 16 numbers ('#' starts a comment;
// spaces, tabs, commas and newlines separate). The last row must be 0 0 0 1 and the linear
// part a rotation to 1e-6; it is re-orthonormalised. Throws InputError naming the file.
#include <Eigen/Geometry>
#include <string>

namespace ceilsim::localization {

Eigen::Isometry3d ReadTransformFile(const std::string& path, const std::string& block = "T_init");

// The 16 numbers, row-major, "%.12f" each, 4 per line.
std::string FormatTransform(const Eigen::Isometry3d& T);

}  // namespace ceilsim::localization
