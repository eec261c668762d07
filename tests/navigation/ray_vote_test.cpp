#include "ceilsim/navigation/ray_vote.h"

#include <gtest/gtest.h>

#include <limits>

namespace ceilsim {
namespace {

// The square [1.0, 1.1] x [0, 0.1]; band 0.06 .. 0.75 m; a pass must end >= 0.1 m past it.
const Eigen::Vector2d kLo(1.0, 0.0);
constexpr double kSide = 0.1, kZLo = 0.06, kZHi = 0.75;

std::deque<RayFrame> Frames() {
  RayFrame a;
  a.sensor = {0.0f, 0.05f, 0.5f};
  a.points = {
      {1.05f, 0.05f, 0.3f},  // hit
      {1.06f, 0.04f, 0.4f},  // hit: the highest, 0.4 m
      // Through the square from x = 1.0 (t = 1/3) to 1.1 (t = 0.3667), 1.9 m past it, at
      // 0.5 - 0.35 * 0.5 = 0.325 m halfway: a pass.
      {3.0f, 0.05f, 0.0f},
      // Through it at 0.5 + 0.525 * 0.5 = 0.7625 m, above the highest hit: no vote.
      {2.0f, 0.05f, 1.0f},
      // Grazing: it ends 1.15 - 1.1 = 0.05 m past the square (a wall face just beyond).
      {1.15f, 0.05f, 0.3f},
      // Misses: at x = 1.0 it is at y = 0.05 + 0.95 / 3 = 0.367.
      {3.0f, 1.0f, 0.0f},
      // In the square but below the band (floor): neither a hit nor a pass (it ends there).
      {1.02f, 0.02f, 0.02f},
      // No return.
      {std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f},
  };
  // From the south: y = 0 at t = 0.5, y = 0.1 at t = 0.55, 0.9 m past it, at 0.5 - 0.525 * 0.4
  // = 0.29 m halfway: a pass.
  RayFrame b;
  b.sensor = {1.05f, -1.0f, 0.5f};
  b.points = {{1.05f, 1.0f, 0.1f}};
  return {a, b};
}

TEST(RayVoteTest, CountsHitsAndTheRaysThatCrossBelowTheHighestHit) {
  const RayVote v = VoteSquare(Frames(), kLo, kSide, kZLo, kZHi, 0.1);
  EXPECT_EQ(v.hits, 2);
  EXPECT_EQ(v.passes, 2);
  EXPECT_FLOAT_EQ(v.max_hit_z, 0.4f);
}

TEST(RayVoteTest, AGrazingRayCountsOnceItEndsFarEnoughPast) {
  // The grazing ray ends 0.05 m past the square: a pass at beyond 0.04 m, not at 0.06 m.
  EXPECT_EQ(VoteSquare(Frames(), kLo, kSide, kZLo, kZHi, 0.04).passes, 3);
  EXPECT_EQ(VoteSquare(Frames(), kLo, kSide, kZLo, kZHi, 0.06).passes, 2);
}

TEST(RayVoteTest, NoHitNoVote) {
  // The square [1.3, 1.4] x [0, 0.1]: the floor ray crosses it, nothing stands in it.
  const RayVote v = VoteSquare(Frames(), {1.3, 0.0}, kSide, kZLo, kZHi, 0.1);
  EXPECT_EQ(v.hits, 0);
  EXPECT_EQ(v.passes, 0);
  EXPECT_EQ(VoteSquare({}, kLo, kSide, kZLo, kZHi, 0.1).hits, 0);
}

TEST(RayVoteTest, AWallSeenHeadOnIsNotOutvoted) {
  // 21 rays from (0, 0.05, 0.5) end on a wall face at x = 1.08 (in the square), heights 0.1 ..
  // 0.5 m: 21 hits, and no ray goes past the face.
  RayFrame f;
  f.sensor = {0.0f, 0.05f, 0.5f};
  for (int i = 0; i <= 20; ++i) f.points.push_back({1.08f, 0.05f, 0.1f + 0.02f * float(i)});
  const RayVote v = VoteSquare({f}, kLo, kSide, kZLo, kZHi, 0.1);
  EXPECT_EQ(v.hits, 21);
  EXPECT_EQ(v.passes, 0);
  EXPECT_NEAR(v.max_hit_z, 0.5f, 1e-6);
}

}  // namespace
}  // namespace ceilsim
