#pragma once
// The cells of the 2-D obstacle map that a ray cannot pass: negative information, which the
// likelihood field ignores. A point map also holds points in free space that a beam would
// wrongly hit: isolated sensor noise and the streaks of mixed pixels behind depth edges
// ("flying pixels"), seen once each, while a wall is seen again and again. So a cell is solid
// only when it holds enough points that were observed at least `min_observations` times.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ceilsim/relocalization/likelihood_field.h"

namespace ceilsim::relocalization {

struct SolidCellOptions {
  int min_observations = 3;  // a point counts when the map merged >= this many observations
  // A cell is solid with >= share x (the evidence-weighted median points of a counted cell)
  // counted points: the typical wall cell, whatever the share of noise cells.
  double share = 0.4;
  // Throws InputError naming the field.
  void Validate() const;
};

class SolidCells {
 public:
  SolidCells() = default;
  // On the grid of `field` (same origin, resolution, size). `points`: 2-D obstacle points;
  // `observations`: each point's observation count, or empty (then every point counts, and
  // min_observations is not used). If no point has min_observations, every point counts.
  SolidCells(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
             const std::vector<uint32_t>& observations, const SolidCellOptions& options);

  bool Solid(double x, double y) const {
    const int c = Cell(x, y);
    return c >= 0 && solid_[size_t(c)] != 0;
  }
  std::vector<Eigen::Vector2d> Centres() const;  // of the solid cells
  int threshold() const { return threshold_; }   // counted points that make a cell solid
  size_t solid_cells() const { return solid_count_; }

 private:
  int Cell(double x, double y) const {
    const double fx = (x - origin_.x()) * inv_res_, fy = (y - origin_.y()) * inv_res_;
    if (!(fx >= 0 && fy >= 0 && fx < cols_ && fy < rows_)) return -1;
    return int(fy) * cols_ + int(fx);
  }
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double inv_res_ = 0.0;
  int cols_ = 0, rows_ = 0;
  std::vector<uint8_t> solid_;
  int threshold_ = 1;
  size_t solid_count_ = 0;
};

}  // namespace ceilsim::relocalization
