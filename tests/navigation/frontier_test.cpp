#include "ceilsim/navigation/frontier.h"

#include <gtest/gtest.h>

namespace ceilsim {
namespace {

// Top row is y = 5. Two unknown pockets: (1..2, 3..4) and (5..6, 1).
const std::vector<std::string> kTwoPockets = {
    "########",  // y = 5
    "#??....#",  // y = 4
    "#??....#",  // y = 3
    "#......#",  // y = 2
    "#....??#",  // y = 1
    "########",  // y = 0
};

TEST(FrontierTest, TwoPocketsGiveTwoFrontiersWithKnownCells) {
  const OccupancyGrid g = OccupancyGrid::FromText(kTwoPockets, 0.1);
  const std::vector<Frontier> f = FindFrontiers(g);
  ASSERT_EQ(f.size(), 2u);
  // Scan order is south row first: the lower pocket's frontier comes first. Its free cells
  // with an unknown 4-neighbour: (4,1) west of it, (5,2) and (6,2) above it, 8-connected.
  ASSERT_EQ(f[0].cells.size(), 3u);
  std::vector<GridCell> a = f[0].cells;
  auto has = [](const std::vector<GridCell>& v, GridCell c) { return std::find(v.begin(), v.end(), c) != v.end(); };
  EXPECT_TRUE(has(a, {4, 1}));
  EXPECT_TRUE(has(a, {5, 2}));
  EXPECT_TRUE(has(a, {6, 2}));
  // Upper pocket: (1,2), (2,2) below it, (3,3), (3,4) east of it; (2,2)-(3,3) join diagonally.
  ASSERT_EQ(f[1].cells.size(), 4u);
  const std::vector<GridCell> b = f[1].cells;
  for (GridCell c : {GridCell{1, 2}, GridCell{2, 2}, GridCell{3, 3}, GridCell{3, 4}}) EXPECT_TRUE(has(b, c));
  // Centroid of (4,1), (5,2), (6,2): cell centres (0.45, 0.15), (0.55, 0.25), (0.65, 0.25).
  EXPECT_NEAR(f[0].centroid.x(), 0.55, 1e-12);
  EXPECT_NEAR(f[0].centroid.y(), 0.65 / 3, 1e-12);
  EXPECT_NEAR(f[1].Length(0.1), 0.4, 1e-12);
}

TEST(FrontierTest, MinimumSizeDropsSmallFrontiers) {
  const OccupancyGrid g = OccupancyGrid::FromText(kTwoPockets, 0.1);
  const std::vector<Frontier> f = FindFrontiers(g, 4);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].cells.size(), 4u);
}

TEST(FrontierTest, ClosedRoomHasNoFrontierAndOccupiedCellsAreNeverFrontier) {
  const OccupancyGrid g = OccupancyGrid::FromText({"#####", "#...#", "#.#.#", "#####"}, 0.1);
  EXPECT_TRUE(FindFrontiers(g).empty());
  const OccupancyGrid h = OccupancyGrid::FromText({"#?#", "#.#", "###"}, 0.1);
  EXPECT_FALSE(IsFrontierCell(h, {0, 2}));  // occupied next to unknown
  EXPECT_TRUE(IsFrontierCell(h, {1, 1}));
  EXPECT_EQ(FindFrontiers(h).size(), 1u);
}

}  // namespace
}  // namespace ceilsim
