#include "ceilsim/landmarks/report_detector.h"

#include <Eigen/Geometry>
#include <cassert>
#include <cmath>

#include "ceilsim/core/error.h"

namespace ceilsim {

void ReportOptions::Validate(const std::string& what) const {
  if (step < 1 || step > 64)
    throw InputError(what + ": report step = " + std::to_string(step) +
                     " is invalid (1..64 pixels)");
  if (!(threshold >= 0.0) || !std::isfinite(threshold))
    throw InputError(what + ": report threshold = " + std::to_string(threshold) +
                     " is invalid (>= 0)");
}

std::vector<Landmark> DetectReportLandmarks(const Measurement& m, const ReportOptions& options) {
  const ImageF& range = m.range;
  assert(range.width == m.intrinsics.width && range.height == m.intrinsics.height);
  auto point = [&](int u, int row) -> Eigen::Vector3d {
    return double(range.at(u, row)) * m.intrinsics.UnitRay(u, row);
  };
  auto valid = [&](int u, int row) { return range.at(u, row) > 0.0f; };
  auto direction = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to) -> Eigen::Vector3d {
    Eigen::Vector3d d = to - from;
    if (!options.keep_scale) d.normalize();
    return d;
  };

  std::vector<Landmark> out;
  const int s = options.step;
  for (int row = s; row + s < range.height; ++row) {
    for (int u = s; u + s < range.width; ++u) {
      if (!valid(u, row) || !valid(u - s, row) || !valid(u + s, row) || !valid(u, row - s) ||
          !valid(u, row + s))
        continue;
      const Eigen::Vector3d p = point(u, row);
      const Eigen::Vector3d h = direction(p, point(u - s, row)).cross(direction(p, point(u + s, row)));
      const Eigen::Vector3d v = direction(p, point(u, row - s)).cross(direction(p, point(u, row + s)));
      const double hn = h.norm(), vn = v.norm();
      if (hn > options.threshold && vn > options.threshold) {
        Landmark l;
        l.u = u;
        l.row = row;
        l.point = p;
        l.descriptor = {h, v};
        l.score = std::min(hn, vn);
        out.push_back(l);
      }
    }
  }
  return out;
}

}  // namespace ceilsim
