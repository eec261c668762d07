// The built-in tour of the default apartment (docs/world.md has the layout): through every
// room and door, around both pillars, clear of the hump, the pit and the teacup.
#include <cmath>

#include "ceilsim/core/pose.h"
#include "ceilsim/sim/scenario.h"

namespace ceilsim {
namespace {

struct Waypoint {
  double x, y;
};

// Robot radius 0.2 m: every leg keeps >= 0.3 m from walls, pillars and the teacup.
constexpr Waypoint kTour[] = {
    {1.5, 2.8},                                      // SW room, start
    {4.3, 2.8}, {4.5, 2.0}, {5.8, 2.0},              // east door into SE
    {6.5, 3.2}, {9.2, 3.2}, {9.2, 0.8}, {6.2, 0.8},  // round the SE room and square pillar
    {6.2, 2.6}, {7.5, 3.9}, {7.5, 5.2},              // thin-wall door into NE
    {9.2, 5.2}, {9.2, 7.3}, {6.0, 7.3}, {5.8, 6.0},  // round the NE room, north of the pit
    {4.4, 6.0}, {3.9, 7.3}, {1.0, 7.3}, {0.8, 5.0},  // west door into NW, round the pillar
    {2.5, 4.7}, {2.5, 3.4},                          // south door into SW
    {0.7, 3.4}, {0.6, 1.8}, {0.6, 0.6}, {1.6, 0.5},
    {4.2, 0.6}, {4.2, 2.8},  // round SW, clear of teacup
    {2.0, 2.8},
};

}  // namespace

PlanarPose DefaultTourStart() { return {kTour[0].x, kTour[0].y, 0.0}; }

std::vector<Motion> DefaultTour(const Scenario& s) {
  std::vector<Motion> m;
  double yaw = DefaultTourStart().yaw;
  const size_t n = sizeof(kTour) / sizeof(kTour[0]);
  for (size_t i = 1; i < n; ++i) {
    const double dx = kTour[i].x - kTour[i - 1].x, dy = kTour[i].y - kTour[i - 1].y;
    const double heading = std::atan2(dy, dx);
    const double turn = WrapAngle(heading - yaw);
    if (std::abs(turn) > 1e-9) m.push_back({Motion::Kind::kTurn, turn, {}});
    m.push_back({Motion::Kind::kDrive, std::hypot(dx, dy), {}});
    yaw = heading;
  }
  return SplitMotions(m, s.max_step_distance, s.max_step_turn);
}

std::vector<Motion> SplitMotions(const std::vector<Motion>& motions, double max_distance,
                                 double max_turn) {
  std::vector<Motion> out;
  for (const Motion& m : motions) {
    const double limit = m.kind == Motion::Kind::kDrive  ? max_distance
                         : m.kind == Motion::Kind::kTurn ? max_turn
                                                         : 0.0;
    if (limit <= 0.0 || std::abs(m.value) <= limit) {
      out.push_back(m);
      continue;
    }
    const int parts = int(std::ceil(std::abs(m.value) / limit - 1e-9));
    for (int k = 0; k < parts; ++k) out.push_back({m.kind, m.value / parts, m.target});
  }
  return out;
}

}  // namespace ceilsim
