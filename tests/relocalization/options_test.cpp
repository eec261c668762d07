#include <gtest/gtest.h>

#include <functional>

#include "ceilsim/core/error.h"
#include "ceilsim/relocalization/relocalizer.h"

namespace ceilsim::relocalization {
namespace {

std::string ErrorOf(const std::function<void(RelocalizerOptions&)>& change) {
  RelocalizerOptions o;
  change(o);
  try {
    o.Validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RelocalizerOptionsTest, DefaultsAreValid) {
  EXPECT_EQ(ErrorOf([](RelocalizerOptions&) {}), "");
}

TEST(RelocalizerOptionsTest, EachBadValueNamesItsField) {
  const struct {
    std::function<void(RelocalizerOptions&)> change;
    const char* field;
  } cases[] = {
      {[](RelocalizerOptions& o) { o.particles = 0; }, "relocalization.particles = 0"},
      {[](RelocalizerOptions& o) { o.initial_particles = -5; },
       "relocalization.initial_particles = -5"},
      {[](RelocalizerOptions& o) { o.robot_radius = -0.2; }, "relocalization.robot_radius"},
      {[](RelocalizerOptions& o) { o.alpha_fast = 0.01; }, "relocalization.alpha_fast"},
      {[](RelocalizerOptions& o) { o.unique_margin = -1; }, "relocalization.unique_margin"},
      {[](RelocalizerOptions& o) { o.beams.max_beams = 2; }, "relocalization.beams.max_beams"},
      {[](RelocalizerOptions& o) { o.verify_max_rmse = 0; }, "relocalization.verify_max_rmse"},
      {[](RelocalizerOptions& o) { o.field.z_rand = 0; }, "relocalization.likelihood_field.z_rand"},
      {[](RelocalizerOptions& o) { o.threads = 0; }, "relocalization.threads"},
      {[](RelocalizerOptions& o) { o.free_reach = -0.1; }, "relocalization.free_reach = -0.1"},
      {[](RelocalizerOptions& o) { o.sustained_margin = -0.01; },
       "relocalization.sustained_margin"},
      {[](RelocalizerOptions& o) { o.prior_radius = -1.0; }, "relocalization.prior_radius = -1"},
      {[](RelocalizerOptions& o) { o.prior_turn = 4.0; }, "relocalization.prior_turn = 4"},
  };
  for (const auto& c : cases) {
    const std::string msg = ErrorOf(c.change);
    EXPECT_NE(msg.find(c.field), std::string::npos)
        << "want '" << c.field << "', got '" << msg << "'";
  }
}

TEST(RelocalizerOptionsTest, AMapWithoutPointsInTheBandIsRefused) {
  // Only floor points (z = 0) and a sensor at 0.6 m: nothing in [0.25, 0.95].
  std::vector<Eigen::Vector3d> floor = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(Relocalizer(floor, 0.6, 0.0), InputError);
}

}  // namespace
}  // namespace ceilsim::relocalization
