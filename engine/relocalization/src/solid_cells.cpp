#include "ceilsim/relocalization/solid_cells.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "ceilsim/core/error.h"

namespace ceilsim::relocalization {

void SolidCellOptions::Validate() const {
  if (min_observations < 1)
    throw InputError("relocalization.solid.min_observations = " + std::to_string(min_observations) +
                     ": must be >= 1");
  if (!(share > 0 && share <= 1))
    throw InputError("relocalization.solid.share = " + std::to_string(share) +
                     ": must be in (0, 1]");
}

SolidCells::SolidCells(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
                       const std::vector<uint32_t>& observations, const SolidCellOptions& options)
    : origin_(field.origin()),
      inv_res_(1.0 / field.resolution()),
      cols_(field.cols()),
      rows_(field.rows()) {
  options.Validate();
  const bool weighed = !observations.empty();
  if (weighed && observations.size() != points.size())
    throw InputError("relocalization: " + std::to_string(observations.size()) +
                     " observation counts for " + std::to_string(points.size()) + " map points");
  uint32_t need = weighed ? uint32_t(options.min_observations) : 0u;
  if (weighed &&
      std::none_of(observations.begin(), observations.end(), [&](uint32_t c) { return c >= need; }))
    need = 0;
  std::vector<uint32_t> count(size_t(cols_) * size_t(rows_), 0);
  for (size_t i = 0; i < points.size(); ++i) {
    if (weighed && observations[i] < need) continue;
    const int c = Cell(points[i].x(), points[i].y());
    if (c >= 0) ++count[size_t(c)];
  }
  // Evidence-weighted median: the point number of the cell that holds the median counted point.
  std::vector<uint32_t> held;
  uint64_t total = 0;
  for (uint32_t c : count)
    if (c) held.push_back(c), total += c;
  std::sort(held.begin(), held.end());
  uint64_t acc = 0;
  uint32_t typical = 1;
  for (uint32_t c : held)
    if ((acc += c) * 2 >= total) {
      typical = c;
      break;
    }
  threshold_ = std::max(1, int(std::ceil(options.share * double(typical))));
  solid_.assign(count.size(), 0);
  for (size_t i = 0; i < count.size(); ++i)
    if (count[i] >= uint32_t(threshold_)) solid_[i] = 1, ++solid_count_;
}

std::vector<Eigen::Vector2d> SolidCells::Centres() const {
  std::vector<Eigen::Vector2d> out;
  const double res = 1.0 / inv_res_;
  for (int iy = 0; iy < rows_; ++iy)
    for (int ix = 0; ix < cols_; ++ix)
      if (solid_[size_t(iy) * cols_ + ix])
        out.push_back(origin_ + res * Eigen::Vector2d(ix + 0.5, iy + 0.5));
  return out;
}

}  // namespace ceilsim::relocalization
