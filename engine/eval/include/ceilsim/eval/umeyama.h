#pragma once
// Least-squares similarity between point sets, Umeyama (1991), "Least-squares estimation of
// transformation parameters between two point patterns", IEEE PAMI 13(4).
#include <Eigen/Core>
#include <vector>

namespace ceilsim::eval {

// Returns T (4x4) minimising sum |dst_i - (s R src_i + t)|^2, with s = 1 unless with_scale.
// T's top-left block is s R. Needs src.size() == dst.size() >= 3 (asserts); points that are
// all collinear give a valid but non-unique rotation.
Eigen::Matrix4d Umeyama(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                        bool with_scale);

}  // namespace ceilsim::eval
