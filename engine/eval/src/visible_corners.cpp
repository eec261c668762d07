#include "ceilsim/eval/visible_corners.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace ceilsim::eval {

bool ProjectBody(const CameraIntrinsics& K, const Eigen::Vector3d& p, double* u, double* row) {
  if (!(p.x() > 1e-9)) return false;
  // Inverse of Ray(u, row) = (f, W/2 - (u + 0.5), H/2 - (row + 0.5)) (CONVENTIONS.md).
  const double f = K.Focal();
  *u = K.width / 2.0 - f * p.y() / p.x();
  *row = K.height / 2.0 - f * p.z() / p.x();
  return true;
}

std::vector<VisibleCorner> VisibleCorners(const std::vector<TrueCorner>& corners, const Pose& pose,
                                          const CameraIntrinsics& K, const ImageF& range,
                                          const VisibilityOptions& options) {
  assert(range.width == K.width && range.height == K.height);
  assert(options.sample_step > 0);
  const Eigen::Isometry3d body_from_world = pose.ToIsometry().inverse();
  const Eigen::Vector3d eye = pose.position;
  const int r = std::max(0, options.neighbourhood);
  auto visible = [&](const Eigen::Vector3d& p) {
    const double d = (p - eye).norm();
    if (d < K.min_range || d > K.max_range) return false;
    double uf = 0, rf = 0;
    if (!ProjectBody(K, body_from_world * p, &uf, &rf)) return false;
    if (!(uf >= 0 && uf < K.width && rf >= 0 && rf < K.height)) return false;
    const int u0 = int(std::floor(uf)), r0 = int(std::floor(rf));
    const double tol = options.range_tolerance + options.pixel_slack * d / K.Focal();
    for (int dr = -r; dr <= r; ++dr)
      for (int du = -r; du <= r; ++du) {
        const int u = u0 + du, row = r0 + dr;
        if (u < 0 || row < 0 || u >= range.width || row >= range.height) continue;
        const float m = range.at(u, row);
        if (m > 0.0f && std::abs(double(m) - d) <= tol) return true;
      }
    return false;
  };
  std::vector<VisibleCorner> out;
  for (const TrueCorner& c : corners) {
    VisibleCorner v;
    v.corner = c;
    const double length = (c.top - c.bottom).norm();
    const int n = std::max(1, int(std::ceil(length / options.sample_step - 1e-9)));
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d p = length > 0 ? c.bottom + (c.top - c.bottom) * (double(i) / n) : c.bottom;
      if (visible(p)) v.points.push_back(p);
      if (length == 0) break;
    }
    if (!v.points.empty()) out.push_back(std::move(v));
  }
  return out;
}

std::vector<VisibleCorner> VisibleCorners(const World& world, const Pose& pose, const CameraIntrinsics& K,
                                          const ImageF& range, const VisibilityOptions& options) {
  return VisibleCorners(ExtractTrueCorners(world), pose, K, range, options);
}

}  // namespace ceilsim::eval
