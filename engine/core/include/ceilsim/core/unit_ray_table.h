#pragma once
// The unit ray through every pixel's centre, kept per intrinsics: back-projection of one image
// after another without a tangent and a norm per pixel (CameraIntrinsics::UnitRay computes both).
#include <Eigen/Core>
#include <vector>

#include "ceilsim/core/intrinsics.h"

namespace ceilsim {

class UnitRayTable {
 public:
  // Row-major, exactly the vectors UnitRay(u, row) gives for K; recomputed only when width,
  // height or hfov differ from the last call's.
  const std::vector<Eigen::Vector3d>& Rays(const CameraIntrinsics& K);

 private:
  std::vector<Eigen::Vector3d> rays_;
  int width_ = 0, height_ = 0;
  double hfov_ = 0.0;
};

// BackProject (intrinsics.h) with the table's rays for m.intrinsics: the same points, bit for
// bit, and the same pixel indices (row * width + u).
std::vector<Eigen::Vector3d> BackProject(const Measurement& m, UnitRayTable& rays,
                                         std::vector<int>* pixel_index = nullptr);

}  // namespace ceilsim
