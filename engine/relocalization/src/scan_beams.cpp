#include "ceilsim/relocalization/scan_beams.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include "ceilsim/core/pose.h"

namespace ceilsim::relocalization {
namespace {

uint64_t Key2(const Eigen::Vector2d& p, double voxel) {
  const int64_t ix = int64_t(std::floor(p.x() / voxel)), iy = int64_t(std::floor(p.y() / voxel));
  return (uint64_t(ix + (int64_t(1) << 31)) << 32) | uint64_t(uint32_t(iy + (int64_t(1) << 31)));
}

}  // namespace

std::vector<Eigen::Vector2d> ScanBeams(const Measurement& m, double sensor_pitch,
                                       const ScanBeamOptions& options) {
  Pose mount;
  mount.pitch = sensor_pitch;
  const Eigen::Matrix3d R = mount.Rotation();  // level base <- camera body
  const CameraIntrinsics& K = m.intrinsics;
  const int step = std::max(1, options.pixel_step);
  std::vector<Eigen::Vector2d> pts;
  std::unordered_set<uint64_t> seen;
  for (int row = step / 2; row < m.range.height; row += step)
    for (int u = step / 2; u < m.range.width; u += step) {
      const float r = m.range.at(u, row);
      if (!(r > 0) || !std::isfinite(r)) continue;
      const Eigen::Vector3d p = R * (double(r) * K.UnitRay(u, row));
      if (p.z() < -options.band.below || p.z() > options.band.above) continue;
      const Eigen::Vector2d q(p.x(), p.y());
      if (seen.insert(Key2(q, options.voxel)).second) pts.push_back(q);
    }
  return SpreadOverBearing(pts, options.max_beams);
}

std::vector<Eigen::Vector2d> SpreadOverBearing(const std::vector<Eigen::Vector2d>& pts,
                                               int max_beams) {
  if (int(pts.size()) <= max_beams) return pts;
  std::vector<std::pair<double, size_t>> by_bearing(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) by_bearing[i] = {std::atan2(pts[i].y(), pts[i].x()), i};
  std::sort(by_bearing.begin(), by_bearing.end());
  std::vector<Eigen::Vector2d> out;
  out.reserve(size_t(max_beams));
  const double stride = double(pts.size()) / max_beams;
  for (int k = 0; k < max_beams; ++k)
    out.push_back(pts[by_bearing[size_t((k + 0.5) * stride)].second]);
  return out;
}

std::vector<Eigen::Vector2d> MapFootprint(const std::vector<Eigen::Vector3d>& map_points,
                                          double sensor_height, const HeightBand& band) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector3d& p : map_points)
    if (p.z() >= sensor_height - band.below && p.z() <= sensor_height + band.above)
      out.emplace_back(p.x(), p.y());
  return out;
}

}  // namespace ceilsim::relocalization
