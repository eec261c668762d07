#include "ceilsim/relocalization/scan_agreement.h"

#include <cmath>
#include <string>

#include "ceilsim/core/error.h"

namespace ceilsim::relocalization {
namespace {

void Require(bool ok, const std::string& field, double value, const std::string& rule) {
  if (!ok)
    throw InputError("relocalization.agreement." + field + " = " + std::to_string(value) +
                     ": must be " + rule);
}

Eigen::Vector2d Place(const PlanarPose& pose, const Eigen::Vector2d& b) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * b.x() - s * b.y(), pose.y + s * b.x() + c * b.y()};
}

}  // namespace

void ScanAgreementOptions::Validate() const {
  Require(explained_distance > 0 && std::isfinite(explained_distance), "explained_distance",
          explained_distance, "> 0");
  Require(explained_slope >= 0 && std::isfinite(explained_slope), "explained_slope",
          explained_slope, ">= 0");
  Require(lateral >= 0 && std::isfinite(lateral), "lateral", lateral, ">= 0");
  Require(free_distance > 0 && std::isfinite(free_distance), "free_distance", free_distance, "> 0");
}

bool RayContradicted(const LikelihoodField& field, const SolidCells& solid,
                     const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                     const ScanAgreementOptions& options) {
  const Eigen::Vector2d d = to - from;
  const double length = d.norm();
  if (!(length > 0)) return false;
  const Eigen::Vector2d u = d / length, n(-u.y(), u.x());
  const double step = 0.5 * field.resolution();  // half a cell: no cell is skipped
  auto at = [&](double t) { return from + t * u; };
  double last_free = -1.0;
  for (double t = step; t < length; t += step) {
    const Eigen::Vector2d p = at(t);
    if (field.Distance(p.x(), p.y()) > options.free_distance) last_free = t;
  }
  const int window = int(std::ceil(2.0 * options.lateral / step));  // oblique crossings
  auto side_blocked = [&](double t, double offset) {
    for (int k = -window; k <= window; ++k) {
      const Eigen::Vector2d p = at(t + k * step) + offset * n;
      if (solid.Solid(p.x(), p.y())) return true;
    }
    return false;
  };
  for (double t = step; t < last_free; t += step) {
    const Eigen::Vector2d p = at(t);
    if (!solid.Solid(p.x(), p.y())) continue;
    if (options.lateral == 0 ||
        (side_blocked(t, options.lateral) && side_blocked(t, -options.lateral)))
      return true;
  }
  return false;
}

size_t CountExplained(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& beams,
                      const PlanarPose& pose, const ScanAgreementOptions& options) {
  size_t n = 0;
  for (const Eigen::Vector2d& b : beams) {
    const Eigen::Vector2d e = Place(pose, b);
    n += field.Distance(e.x(), e.y()) <=
         options.explained_distance + options.explained_slope * b.norm();
  }
  return n;
}

ScanAgreement CheckScan(const LikelihoodField& field, const SolidCells& solid,
                        const std::vector<Eigen::Vector2d>& beams, const PlanarPose& pose,
                        const ScanAgreementOptions& options) {
  ScanAgreement a;
  a.beams = beams.size();
  a.explained = CountExplained(field, beams, pose, options);
  const Eigen::Vector2d from(pose.x, pose.y);
  for (const Eigen::Vector2d& b : beams)
    a.contradicted += RayContradicted(field, solid, from, Place(pose, b), options);
  return a;
}

}  // namespace ceilsim::relocalization
