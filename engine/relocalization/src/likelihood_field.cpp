#include "ceilsim/relocalization/likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ceilsim/core/error.h"

namespace ceilsim::relocalization {
namespace {

void Require(bool ok, const std::string& field, double value, const std::string& rule) {
  if (!ok)
    throw InputError("relocalization.likelihood_field." + field + " = " + std::to_string(value) +
                     ": must be " + rule);
}

}  // namespace

void LikelihoodFieldOptions::Validate() const {
  Require(resolution > 0 && std::isfinite(resolution), "resolution", resolution, "> 0");
  Require(sigma_hit > 0 && std::isfinite(sigma_hit), "sigma_hit", sigma_hit, "> 0");
  Require(z_hit >= 0 && std::isfinite(z_hit), "z_hit", z_hit, ">= 0");
  Require(z_rand > 0 && std::isfinite(z_rand), "z_rand", z_rand, "> 0");
  Require(padding >= 0 && std::isfinite(padding), "padding", padding, ">= 0");
}

std::vector<double> DistanceTransform1D(const std::vector<double>& f) {
  // Lower envelope of the parabolas rooted at (q, f(q)); v = roots, z = boundaries.
  const int n = int(f.size());
  std::vector<double> d(f.size());
  if (n == 0) return d;
  std::vector<int> v(f.size());
  std::vector<double> z(f.size() + 1);
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  auto intersect = [&](int q, int p) {
    return ((f[size_t(q)] + double(q) * q) - (f[size_t(p)] + double(p) * p)) / (2.0 * (q - p));
  };
  for (int q = 1; q < n; ++q) {
    double s = intersect(q, v[size_t(k)]);
    while (s <= z[size_t(k)]) {  // z[0] = -inf ends the loop
      --k;
      s = intersect(q, v[size_t(k)]);
    }
    ++k;
    v[size_t(k)] = q;
    z[size_t(k)] = s;
    z[size_t(k) + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[size_t(k) + 1] < q) ++k;
    const int p = v[size_t(k)];
    d[size_t(q)] = double(q - p) * (q - p) + f[size_t(p)];
  }
  return d;
}

LikelihoodField::LikelihoodField(const std::vector<Eigen::Vector2d>& obstacles,
                                 const LikelihoodFieldOptions& options)
    : options_(options) {
  options_.Validate();
  if (obstacles.empty())
    throw InputError("relocalization: the map has no points in the height band");
  const double res = options_.resolution;
  Eigen::Vector2d lo = obstacles[0], hi = obstacles[0];
  for (const Eigen::Vector2d& p : obstacles) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  origin_ = ((lo.array() - options_.padding) / res).floor() * res;
  inv_res_ = 1.0 / res;
  cols_ = int(std::floor((hi.x() + options_.padding - origin_.x()) / res)) + 1;
  rows_ = int(std::floor((hi.y() + options_.padding - origin_.y()) / res)) + 1;
  const size_t n = size_t(cols_) * size_t(rows_);
  const double big = 1e20;
  std::vector<double> g(n, big);
  for (const Eigen::Vector2d& p : obstacles) g[size_t(Cell(p.x(), p.y()))] = 0.0;
  // Separable: columns, then rows (Felzenszwalb & Huttenlocher 2012, section 2.2).
  std::vector<double> line;
  for (int ix = 0; ix < cols_; ++ix) {
    line.resize(size_t(rows_));
    for (int iy = 0; iy < rows_; ++iy) line[size_t(iy)] = g[size_t(iy) * cols_ + ix];
    const std::vector<double> d = DistanceTransform1D(line);
    for (int iy = 0; iy < rows_; ++iy) g[size_t(iy) * cols_ + ix] = d[size_t(iy)];
  }
  dist_.resize(n);
  log_p_.resize(n);
  const double s2 = 2.0 * options_.sigma_hit * options_.sigma_hit;
  for (int iy = 0; iy < rows_; ++iy) {
    line.assign(g.begin() + ptrdiff_t(size_t(iy) * cols_),
                g.begin() + ptrdiff_t(size_t(iy + 1) * cols_));
    const std::vector<double> d = DistanceTransform1D(line);
    for (int ix = 0; ix < cols_; ++ix) {
      const double dm = std::sqrt(d[size_t(ix)]) * res;
      const size_t c = size_t(iy) * cols_ + ix;
      dist_[c] = float(dm);
      log_p_[c] = float(std::log(options_.z_hit * std::exp(-dm * dm / s2) + options_.z_rand));
    }
  }
  log_outside_ = std::log(options_.z_rand);
}

LikelihoodField LikelihoodField::WithSigma(double sigma_hit) const {
  LikelihoodField f = *this;
  f.options_.sigma_hit = sigma_hit;
  f.options_.Validate();
  const double s2 = 2.0 * sigma_hit * sigma_hit;
  for (size_t c = 0; c < dist_.size(); ++c) {
    const double d = double(dist_[c]);
    f.log_p_[c] = float(std::log(options_.z_hit * std::exp(-d * d / s2) + options_.z_rand));
  }
  return f;
}

double LikelihoodField::Distance(double x, double y) const {
  const int c = Cell(x, y);
  return c < 0 ? std::numeric_limits<double>::infinity() : double(dist_[size_t(c)]);
}

}  // namespace ceilsim::relocalization
