#pragma once
// The likelihood field of a 2-D obstacle map (Thrun, Burgard & Fox, Probabilistic Robotics,
// ch. 6.4, Table 6.3): each grid cell stores the distance d to the nearest obstacle cell and
//   log p(z | d) = log(z_hit * exp(-d^2 / (2 sigma_hit^2)) + z_rand)
// (z_rand stands for z_random / z_max). Distances come from the exact Euclidean distance
// transform of Felzenszwalb & Huttenlocher (2012), "Distance Transforms of Sampled Functions".
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ceilsim::relocalization {

struct LikelihoodFieldOptions {
  double resolution = 0.05;  // metres per cell
  double sigma_hit = 0.15;   // metres
  double z_hit = 1.0;        // weight of the Gaussian around the nearest obstacle
  double z_rand = 0.05;      // weight of the uniform part (per beam floor of the likelihood)
  double padding = 1.0;      // metres of grid around the obstacles' bounding box
  // Throws InputError naming the field when a value is out of range.
  void Validate() const;
};

class LikelihoodField {
 public:
  LikelihoodField() = default;
  // Obstacles are 2-D points (x, y); each marks the cell it falls in. Needs at least one.
  LikelihoodField(const std::vector<Eigen::Vector2d>& obstacles,
                  const LikelihoodFieldOptions& options);

  // Cell index of (x, y), or -1 outside the grid.
  int Cell(double x, double y) const {
    const double fx = (x - origin_.x()) * inv_res_, fy = (y - origin_.y()) * inv_res_;
    if (!(fx >= 0 && fy >= 0 && fx < cols_ && fy < rows_)) return -1;
    return int(fy) * cols_ + int(fx);
  }
  // The same field with another sigma_hit (the distances are kept; throws like Validate).
  LikelihoodField WithSigma(double sigma_hit) const;
  // Distance (metres) from the cell's centre to the nearest obstacle cell's centre; outside
  // the grid: the distance at the nearest border cell is not known, so +infinity.
  double Distance(double x, double y) const;
  // log p(z | d) for an end point at (x, y); outside the grid log(z_rand).
  double LogLikelihood(double x, double y) const {
    const int c = Cell(x, y);
    return c < 0 ? log_outside_ : double(log_p_[size_t(c)]);
  }
  // The same, bilinearly interpolated between the four nearest cell centres (smooth in x, y:
  // what a pose search finer than a cell needs).
  double InterpolatedLogLikelihood(double x, double y) const {
    const double fx = (x - origin_.x()) * inv_res_ - 0.5, fy = (y - origin_.y()) * inv_res_ - 0.5;
    if (!(fx >= 0 && fy >= 0 && fx < cols_ - 1 && fy < rows_ - 1)) return LogLikelihood(x, y);
    const int ix = int(fx), iy = int(fy);
    const double ax = fx - ix, ay = fy - iy;
    const float* p = &log_p_[size_t(iy) * cols_ + ix];
    return (1 - ay) * ((1 - ax) * p[0] + ax * p[1]) +
           ay * ((1 - ax) * p[cols_] + ax * p[cols_ + 1]);
  }
  const float* log_table() const { return log_p_.data(); }
  double log_outside() const { return log_outside_; }

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double resolution() const { return options_.resolution; }
  const Eigen::Vector2d& origin() const { return origin_; }  // south-west corner of cell (0, 0)
  Eigen::Vector2d CellCentre(int ix, int iy) const {
    return origin_ + options_.resolution * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
  double DistanceAtCell(int ix, int iy) const { return double(dist_[size_t(iy) * cols_ + ix]); }
  const LikelihoodFieldOptions& options() const { return options_; }

 private:
  LikelihoodFieldOptions options_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double inv_res_ = 0.0;
  int cols_ = 0, rows_ = 0;
  std::vector<float> dist_;   // metres
  std::vector<float> log_p_;  // log p(z | d)
  double log_outside_ = 0.0;
};

// Exact 1-D squared Euclidean distance transform of f (Felzenszwalb & Huttenlocher 2012,
// Algorithm 1): d(p) = min_q ((p - q)^2 + f(q)). f holds 0 at obstacles and a large value
// elsewhere. Exposed for tests.
std::vector<double> DistanceTransform1D(const std::vector<double>& f);

}  // namespace ceilsim::relocalization
