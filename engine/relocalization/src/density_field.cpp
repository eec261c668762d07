#include "ceilsim/relocalization/density_field.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "ceilsim/core/error.h"

namespace ceilsim::relocalization {
namespace {

void Require(bool ok, const std::string& field, double value, const std::string& rule) {
  if (!ok)
    throw InputError("relocalization.density." + field + " = " + std::to_string(value) +
                     ": must be " + rule);
}

}  // namespace

void DensityFieldOptions::Validate() const {
  Require(resolution > 0 && std::isfinite(resolution), "resolution", resolution, "> 0");
  Require(sigma > 0 && std::isfinite(sigma), "sigma", sigma, "> 0");
  Require(floor > 0 && floor <= 1, "floor", floor, "in (0, 1]");
}

DensityField::DensityField(const std::vector<Eigen::Vector2d>& points,
                           const DensityFieldOptions& options)
    : options_(options) {
  options_.Validate();
  if (points.empty()) throw InputError("relocalization: the map has no points in the height band");
  const double res = options_.resolution, pad = 4.0 * options_.sigma + res;
  Eigen::Vector2d lo = points[0], hi = points[0];
  for (const Eigen::Vector2d& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  origin_ = ((lo.array() - pad) / res).floor() * res;
  inv_res_ = 1.0 / res;
  cols_ = int(std::floor((hi.x() + pad - origin_.x()) / res)) + 1;
  rows_ = int(std::floor((hi.y() + pad - origin_.y()) / res)) + 1;
  std::vector<double> d(size_t(cols_) * size_t(rows_), 0.0);
  for (const Eigen::Vector2d& p : points) {
    const int ix = int((p.x() - origin_.x()) * inv_res_),
              iy = int((p.y() - origin_.y()) * inv_res_);
    d[size_t(iy) * cols_ + ix] += 1.0;
  }
  // Separable Gaussian blur, rows then columns.
  const int half = int(std::ceil(3.0 * options_.sigma / res));
  std::vector<double> k(size_t(2 * half + 1));
  for (int i = -half; i <= half; ++i)
    k[size_t(i + half)] =
        std::exp(-0.5 * (i * res) * (i * res) / (options_.sigma * options_.sigma));
  std::vector<double> t(d.size(), 0.0);
  for (int y = 0; y < rows_; ++y)
    for (int x = 0; x < cols_; ++x) {
      double s = 0.0;
      for (int i = std::max(-half, -x); i <= std::min(half, cols_ - 1 - x); ++i)
        s += k[size_t(i + half)] * d[size_t(y) * cols_ + x + i];
      t[size_t(y) * cols_ + x] = s;
    }
  double peak = 0.0;
  for (int y = 0; y < rows_; ++y)
    for (int x = 0; x < cols_; ++x) {
      double s = 0.0;
      for (int i = std::max(-half, -y); i <= std::min(half, rows_ - 1 - y); ++i)
        s += k[size_t(i + half)] * t[size_t(y + i) * cols_ + x];
      d[size_t(y) * cols_ + x] = s;
      peak = std::max(peak, s);
    }
  log_d_.resize(d.size());
  for (size_t c = 0; c < d.size(); ++c) log_d_[c] = float(std::log(d[c] / peak + options_.floor));
}

double DensityField::LogDensity(double x, double y) const {
  const double fx = (x - origin_.x()) * inv_res_ - 0.5, fy = (y - origin_.y()) * inv_res_ - 0.5;
  if (!(fx >= 0 && fy >= 0 && fx < cols_ - 1 && fy < rows_ - 1)) return std::log(options_.floor);
  const int ix = int(fx), iy = int(fy);
  const double ax = fx - ix, ay = fy - iy;
  const float* p = &log_d_[size_t(iy) * cols_ + ix];
  return (1 - ay) * ((1 - ax) * p[0] + ax * p[1]) + ay * ((1 - ax) * p[cols_] + ax * p[cols_ + 1]);
}

}  // namespace ceilsim::relocalization
