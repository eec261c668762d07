#include "ceilsim/relocalization/sustained_lead.h"

#include <cmath>

#include "ceilsim/core/pose.h"

namespace ceilsim::relocalization {

bool SustainedLead::Observe(const PlanarPose& best, double lead) {
  const bool same_place =
      frames_ > 0 &&
      std::hypot(leader_.x - best.x, leader_.y - best.y) <= options_.distinct_distance &&
      std::abs(WrapAngle(leader_.yaw - best.yaw)) <= options_.distinct_turn;
  held_ = same_place && lead_ >= options_.sustained_margin && lead >= options_.sustained_margin;
  frames_ = same_place ? frames_ + 1 : 1;
  leader_ = best;
  lead_ = lead;
  if (lead > options_.unique_margin) held_ = false;  // settled at once
  return lead > options_.unique_margin || held_;
}

}  // namespace ceilsim::relocalization
