#include "ceilsim/core/intrinsics.h"

#include <cmath>
#include <string>

#include "ceilsim/core/error.h"
#include "ceilsim/core/unit_ray_table.h"

namespace ceilsim {

double CameraIntrinsics::Focal() const { return (width / 2.0) / std::tan(hfov / 2.0); }

Eigen::Vector3d CameraIntrinsics::Ray(double u, double row) const {
  return {Focal(), width / 2.0 - (u + 0.5), height / 2.0 - (row + 0.5)};
}

Eigen::Vector3d CameraIntrinsics::UnitRay(int u, int row) const { return Ray(u, row).normalized(); }

void CameraIntrinsics::Validate(const std::string& what) const {
  auto fail = [&](const std::string& field, const std::string& value, const std::string& need) {
    throw InputError(what + ": " + field + " = " + value + " is invalid (" + need + ")");
  };
  if (width < 1 || width > 8192) fail("width", std::to_string(width), "1..8192 pixels");
  if (height < 1 || height > 8192) fail("height", std::to_string(height), "1..8192 pixels");
  const double deg = hfov * 180.0 / 3.14159265358979323846;
  if (!(deg > 1.0 && deg < 179.0)) fail("hfov", std::to_string(deg), "1..179 degrees");
  if (!(min_range >= 0.0)) fail("min_range", std::to_string(min_range), ">= 0 m");
  if (!(max_range > min_range) || !std::isfinite(max_range))
    fail("max_range", std::to_string(max_range), "finite and > min_range");
}

ImageF RangeToDepth(const CameraIntrinsics& K, const ImageF& range) {
  ImageF depth(range.width, range.height, 0.0f);
  for (int row = 0; row < range.height; ++row)
    for (int u = 0; u < range.width; ++u)
      depth.at(u, row) = float(double(range.at(u, row)) * K.UnitRay(u, row).x());
  return depth;
}

ImageF DepthToRange(const CameraIntrinsics& K, const ImageF& depth) {
  ImageF range(depth.width, depth.height, 0.0f);
  for (int row = 0; row < depth.height; ++row)
    for (int u = 0; u < depth.width; ++u)
      range.at(u, row) = float(double(depth.at(u, row)) / K.UnitRay(u, row).x());
  return range;
}

std::vector<Eigen::Vector3d> BackProject(const Measurement& m) { return BackProject(m, nullptr); }

std::vector<Eigen::Vector3d> BackProject(const Measurement& m, std::vector<int>* pixel_index) {
  UnitRayTable rays;
  return BackProject(m, rays, pixel_index);
}

const std::vector<Eigen::Vector3d>& UnitRayTable::Rays(const CameraIntrinsics& K) {
  if (K.width == width_ && K.height == height_ && K.hfov == hfov_ &&
      rays_.size() == size_t(K.width) * size_t(K.height))
    return rays_;
  // UnitRay(u, row) = Ray(u, row).normalized(), with Focal() computed once: the same doubles.
  const double f = K.Focal();
  rays_.resize(size_t(K.width) * size_t(K.height));
  for (int row = 0; row < K.height; ++row)
    for (int u = 0; u < K.width; ++u)
      rays_[size_t(row) * size_t(K.width) + size_t(u)] =
          Eigen::Vector3d(f, K.width / 2.0 - (u + 0.5), K.height / 2.0 - (row + 0.5)).normalized();
  width_ = K.width;
  height_ = K.height;
  hfov_ = K.hfov;
  return rays_;
}

std::vector<Eigen::Vector3d> BackProject(const Measurement& m, UnitRayTable& table,
                                         std::vector<int>* pixel_index) {
  std::vector<Eigen::Vector3d> points;
  if (pixel_index) pixel_index->clear();
  if (m.range.width != m.intrinsics.width || m.range.height != m.intrinsics.height) {
    // An image of another size than the intrinsics': the rays per pixel, as before the table.
    points.reserve(m.range.data.size());
    for (int row = 0; row < m.range.height; ++row)
      for (int u = 0; u < m.range.width; ++u) {
        const float r = m.range.at(u, row);
        if (!(r > 0.0f)) continue;
        points.push_back(double(r) * m.intrinsics.UnitRay(u, row));
        if (pixel_index) pixel_index->push_back(row * m.range.width + u);
      }
    return points;
  }
  const std::vector<Eigen::Vector3d>& rays = table.Rays(m.intrinsics);
  const float* range = m.range.data.data();
  const size_t n = m.range.data.size();
  points.reserve(n);
  if (pixel_index) pixel_index->reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const float r = range[i];
    if (!(r > 0.0f)) continue;
    points.push_back(double(r) * rays[i]);
    if (pixel_index) pixel_index->push_back(int(i));
  }
  return points;
}

}  // namespace ceilsim
