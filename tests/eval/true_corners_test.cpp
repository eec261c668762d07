#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <tuple>

#include "ceilsim/eval/true_corners.h"
#include "ceilsim/eval/visible_corners.h"

namespace ceilsim::eval {
namespace {

// Builds a world from rows of text, first string = north (top) row; '#' = wall.
World FromText(const std::vector<std::string>& text, double scale) {
  World w;
  w.rows = int(text.size());
  w.cols = int(text[0].size());
  w.scale = scale;
  w.floor = 0.0;
  w.ceiling = 2.5;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  for (int j = 0; j < w.rows; ++j)
    for (int i = 0; i < w.cols; ++i) w.wall[size_t(w.rows - 1 - j) * w.cols + i] = text[j][i] == '#';
  w.Finalize();
  return w;
}

struct Key {
  int vx, vy;
  CornerKind kind;
  bool staircase;
  bool operator<(const Key& o) const {
    return std::tie(vx, vy, kind, staircase) < std::tie(o.vx, o.vy, o.kind, o.staircase);
  }
  bool operator==(const Key& o) const = default;
};

std::vector<Key> Keys(const std::vector<TrueCorner>& cs) {
  std::vector<Key> k;
  for (const auto& c : cs) k.push_back({c.vertex.x(), c.vertex.y(), c.kind, c.staircase});
  std::sort(k.begin(), k.end());
  return k;
}

// iy = 4 .....      The grid's outside counts as wall. Hand count (vertex (vx, vy) at
// iy = 3 .#...      x = vx, y = vy metres; 1 m cells, so min_edge 0.1 m asks for 2 cells):
// iy = 2 ..#..      concave: (0,0) (0,5) (5,5) room corners, (3,0) (5,2) where the block
// iy = 1 ...##      meets the outer wall; convex: the block's (3,2); the single cells (1,3)
// iy = 0 ...##      and (2,2) give 4 each, but (2,3) and (3,2) are diagonal vertices (two
//                   corners each). 9 convex + 5 concave = 14.
// Staircase: cells (1,3), (2,2) and the block touch corner to corner, a 1-cell-thick 45 deg
// slant. Its 1-cell edges that end at a diagonal vertex ((2,3) or (3,2)) are steps: the wall
// goes on into the touching cell there. That marks 7 corners: (1,3) and (2,4) of cell (1,3),
// (2,2) and (3,3) of cell (2,2), and the three single-cell corners at the diagonal vertices
// ((2,3) twice, (3,2) once). Corner (1,4), the slant's free tip, is kept: both its 1-cell edges
// end at single-wall-cell convex corners ((2,4) and (1,3)), where the wall turns back on
// itself (end caps). 7 kept, 7 staircase.
World Bitmap5() { return FromText({".....", ".#...", "..#..", "...##", "...##"}, 1.0); }

TEST(TrueCorners, HandDrawnBitmap) {
  TrueCornerOptions o;
  o.keep_staircase = true;
  const auto all = ExtractTrueCorners(Bitmap5(), o);
  const auto X = CornerKind::kConvex, V = CornerKind::kConcave;
  std::vector<Key> expect = {
      {0, 0, V, false}, {0, 5, V, false}, {5, 5, V, false}, {3, 0, V, false}, {5, 2, V, false},
      {3, 2, X, false},  // the block (3..5, 0..2)
      {3, 2, X, true},   // ... and cell (2,2) at the same, diagonal vertex
      {2, 2, X, true},  {3, 3, X, true},  {2, 3, X, true},  // cell (2,2)
      {2, 3, X, true},  {1, 3, X, true},  {1, 4, X, false}, {2, 4, X, true},  // cell (1,3)
  };
  std::sort(expect.begin(), expect.end());
  EXPECT_EQ(Keys(all), expect);
  for (const auto& c : all) {
    EXPECT_DOUBLE_EQ(c.bottom.x(), c.vertex.x() * 1.0);
    EXPECT_DOUBLE_EQ(c.bottom.y(), c.vertex.y() * 1.0);
    EXPECT_DOUBLE_EQ(c.bottom.z(), 0.0);
    EXPECT_DOUBLE_EQ(c.top.z(), 2.5);
    EXPECT_EQ(c.source, CornerSource::kWall);
  }
  // The room corner (0,0) opens to the north-east. At the diagonal vertex (3,2) the block's
  // cell (3,1) lies to the south-east, so that corner's free side is the north-west.
  for (const auto& c : all) {
    if (c.vertex.x() == 0 && c.vertex.y() == 0) {
      EXPECT_NEAR((c.free_direction - Eigen::Vector2d(1, 1).normalized()).norm(), 0.0, 1e-12);
    }
    if (c.vertex.x() == 3 && c.vertex.y() == 2 && !c.staircase) {
      EXPECT_NEAR((c.free_direction - Eigen::Vector2d(-1, 1).normalized()).norm(), 0.0, 1e-12);
    }
  }
  // Default options drop the 7 staircase corners.
  const auto kept = ExtractTrueCorners(Bitmap5());
  EXPECT_EQ(kept.size(), 7u);
  for (const auto& c : kept) EXPECT_FALSE(c.staircase);
}

// 2.5 cm cells (the default world's), min_edge 0.05 m = 2 cells. A one-cell-thick wall stub
// sticks out of the west wall; a one-cell bump sits on the east wall:
// iy = 6 .......   Hand count (vertex (vx, vy) at 0.025 (vx, vy)):
// iy = 5 .......   room corners (0,0) (7,0) (0,7) (7,7): concave, edges 3 and 7 cells;
// iy = 4 .......   stub roots (0,3) (0,4): concave, edges 3 cells along both walls;
// iy = 3 ###...#   stub ends (3,3) (3,4): convex, 3 cells along the stub and a 1-cell end
// iy = 2 .......     face joining two convex corners: an end cap, so KEPT (as the ends of
// iy = 1 .......     the default world's thin wall at its door);
// iy = 0 .......   bump (6,3) (6,4): convex, end face 1 cell (a cap) but the other edge is a
//                    1-cell step to the concave (7,3) / (7,4): STAIRCASE; (7,3) (7,4): concave,
//                    1-cell edge to a convex corner: STAIRCASE.
// 8 kept + 4 staircase.
TEST(TrueCorners, ThinWallStubEndsAreKept) {
  const World w = FromText({".......", ".......", ".......", "###...#", ".......", ".......", "......."}, 0.025);
  TrueCornerOptions o;
  o.min_edge = 0.05;
  o.keep_staircase = true;
  const auto X = CornerKind::kConvex, V = CornerKind::kConcave;
  std::vector<Key> expect = {
      {0, 0, V, false}, {7, 0, V, false}, {0, 7, V, false}, {7, 7, V, false},  // room
      {0, 3, V, false}, {0, 4, V, false}, {3, 3, X, false}, {3, 4, X, false},  // stub
      {6, 3, X, true},  {6, 4, X, true},  {7, 3, V, true},  {7, 4, V, true},   // bump
  };
  std::sort(expect.begin(), expect.end());
  EXPECT_EQ(Keys(ExtractTrueCorners(w, o)), expect);
  o.keep_staircase = false;
  const auto kept = ExtractTrueCorners(w, o);
  EXPECT_EQ(kept.size(), 8u);
  // The stub's end corners sit at x = 0.075 m, y = 0.075 and 0.1 m, and face east-ish.
  int ends = 0;
  for (const auto& c : kept) {
    if (c.kind != X) continue;
    ++ends;
    EXPECT_NEAR(c.bottom.x(), 0.075, 1e-12);
    EXPECT_TRUE(std::abs(c.bottom.y() - 0.075) < 1e-12 || std::abs(c.bottom.y() - 0.1) < 1e-12);
    EXPECT_GT(c.free_direction.x(), 0.7);
  }
  EXPECT_EQ(ends, 2);
}

// A one-cell-wide SLOT is the same rule seen from the free side: its 1-cell back face joins
// two concave corners (the free space turns back on itself), so they are kept. A slot only one
// cell deep (a notch) is a step: its corners each have a 1-cell edge to a corner of the other
// kind. 2.5 cm cells, min_edge 0.05 m = 2 cells; the wall fills rows 2..4, the room rows 0..1.
// iy = 4 #####   Slot: cells (2,2) (2,3). Room corners (0,0) (5,0) and, where the wall meets
// iy = 3 ##.##   the grid's edge (outside = wall), (0,2) (5,2): concave, 2-cell edges. Mouth
// iy = 2 ##.##   (2,2) (3,2): convex, 2 cells along the slot and along the wall face. Back
// iy = 1 .....   (2,4) (3,4): concave, 2 cells down the slot and the 1-cell back face, a cap.
// iy = 0 .....   8 kept, 0 staircase.
// Notch ("#####", "#####", "##.##", ...): mouth (2,2) (3,2) convex and back (2,3) (3,3)
// concave are joined by 1-cell edges: 4 staircase; the 4 room corners are kept.
TEST(TrueCorners, OneCellSlotBackIsACapButANotchIsAStep) {
  TrueCornerOptions o;
  o.min_edge = 0.05;
  o.keep_staircase = true;
  const auto X = CornerKind::kConvex, V = CornerKind::kConcave;
  const std::vector<Key> room = {{0, 0, V, false}, {5, 0, V, false}, {0, 2, V, false}, {5, 2, V, false}};
  {
    const World w = FromText({"#####", "##.##", "##.##", ".....", "....."}, 0.025);
    std::vector<Key> expect = room;
    expect.insert(expect.end(), {{2, 2, X, false}, {3, 2, X, false}, {2, 4, V, false}, {3, 4, V, false}});
    std::sort(expect.begin(), expect.end());
    EXPECT_EQ(Keys(ExtractTrueCorners(w, o)), expect);
  }
  {
    const World w = FromText({"#####", "#####", "##.##", ".....", "....."}, 0.025);
    std::vector<Key> expect = room;
    expect.insert(expect.end(), {{2, 2, X, true}, {3, 2, X, true}, {2, 3, V, true}, {3, 3, V, true}});
    std::sort(expect.begin(), expect.end());
    EXPECT_EQ(Keys(ExtractTrueCorners(w, o)), expect);
  }
}

// A single free-standing wall cell (a 2.5 cm post) in a 5x5 room: each of its 4 convex corners
// has two 1-cell edges, each an end cap to another convex corner, so all 4 are kept, with the
// room's 4 concave corners. min_edge 0.1 m = 4 cells.
TEST(TrueCorners, SingleCellPostKeepsItsFourCorners) {
  const World w = FromText({".....", ".....", "..#..", ".....", "....."}, 0.025);
  const auto X = CornerKind::kConvex, V = CornerKind::kConcave;
  std::vector<Key> expect = {{0, 0, V, false}, {5, 0, V, false}, {0, 5, V, false}, {5, 5, V, false},
                             {2, 2, X, false}, {3, 2, X, false}, {2, 3, X, false}, {3, 3, X, false}};
  std::sort(expect.begin(), expect.end());
  TrueCornerOptions o;
  o.keep_staircase = true;
  EXPECT_EQ(Keys(ExtractTrueCorners(w, o)), expect);
}

TEST(TrueCorners, RoundPillarDoesNotFlood) {
  // 5 m x 5 m room at 2.5 cm cells, a disc of radius 0.5 m (20 cells) in the middle.
  World w;
  w.cols = w.rows = 200;
  w.scale = 0.025;
  w.wall.assign(200 * 200, 0);
  for (int iy = 0; iy < 200; ++iy)
    for (int ix = 0; ix < 200; ++ix)
      w.wall[size_t(iy) * 200 + ix] = std::hypot(ix + 0.5 - 100, iy + 0.5 - 100) <= 20.0;
  w.Finalize();
  TrueCornerOptions o;
  o.keep_staircase = true;
  const auto all = ExtractTrueCorners(w, o);
  EXPECT_GT(all.size(), 50u);  // the digitised circle has many staircase vertices...
  const auto kept = ExtractTrueCorners(w);
  ASSERT_EQ(kept.size(), 4u);  // ... none of which survive: only the room's 4 corners
  for (const auto& c : kept) {
    EXPECT_EQ(c.kind, CornerKind::kConcave);
    EXPECT_TRUE(c.vertex.x() % 200 == 0 && c.vertex.y() % 200 == 0);
  }
  // Smaller and off-centre discs (radius 2.6 .. 12.7 cells): their flat tops and sides join
  // two convex corners, but the other edge of each is a 1-cell step to a concave corner.
  for (const auto& [r, cx, cy] : std::vector<std::tuple<double, double, double>>{
           {2.6, 30.0, 30.0}, {3.5, 30.3, 29.8}, {5.3, 30.5, 30.5}, {8.0, 29.7, 30.2}, {12.7, 30.0, 30.4}}) {
    World d;
    d.cols = d.rows = 60;
    d.scale = 0.025;
    d.wall.assign(60 * 60, 0);
    int cells = 0;
    for (int iy = 0; iy < 60; ++iy)
      for (int ix = 0; ix < 60; ++ix) {
        const bool in = std::hypot(ix + 0.5 - cx, iy + 0.5 - cy) <= r;
        d.wall[size_t(iy) * 60 + ix] = in;
        cells += in;
      }
    d.Finalize();
    EXPECT_GT(cells, 20) << r;
    EXPECT_EQ(ExtractTrueCorners(d).size(), 4u) << "disc radius " << r << " cells";
  }
}

TEST(TrueCorners, VoxelCubeWithNotch) {
  // 4x4x4 voxels of 5 cm with the 2x2x2 block at the top (+x,+y,+z) corner removed: 7 outer
  // box corners, 3 convex corners around the notch, 1 concave corner at its inside (2,2,2).
  World w = FromText({"....", "....", "....", "...."}, 1.0);
  VoxelObject o;
  o.nx = o.ny = o.nz = 4;
  o.voxel = 0.05;
  o.position = {1.0, 1.0, 0.0};
  o.filled.assign(64, 1);
  for (int k = 2; k < 4; ++k)
    for (int j = 2; j < 4; ++j)
      for (int i = 2; i < 4; ++i) o.filled[(size_t(k) * 4 + j) * 4 + i] = 0;
  w.objects.push_back(o);
  w.Finalize();
  std::vector<std::array<int, 4>> got;
  for (const auto& c : ExtractTrueCorners(w)) {
    if (c.source != CornerSource::kObject) continue;
    EXPECT_EQ(c.object, 0);
    EXPECT_NEAR((c.bottom - (o.position + 0.05 * c.vertex.cast<double>())).norm(), 0.0, 1e-12);
    EXPECT_EQ(c.top, c.bottom);
    got.push_back({c.vertex.x(), c.vertex.y(), c.vertex.z(), c.kind == CornerKind::kConcave});
  }
  std::sort(got.begin(), got.end());
  std::vector<std::array<int, 4>> expect = {
      {0, 0, 0, 0}, {4, 0, 0, 0}, {0, 4, 0, 0}, {4, 4, 0, 0}, {0, 0, 4, 0}, {4, 0, 4, 0}, {0, 4, 4, 0},
      {4, 4, 2, 0}, {2, 4, 4, 0}, {4, 2, 4, 0}, {2, 2, 2, 1}};
  std::sort(expect.begin(), expect.end());
  EXPECT_EQ(got, expect);
}

// Exact range image of an empty box room [0,X]x[0,Y]x[0,H] seen from inside.
ImageF BoxRange(const CameraIntrinsics& K, const Pose& pose, double X, double Y, double H) {
  ImageF img(K.width, K.height, 0.0f);
  const Eigen::Vector3d o = pose.position, hi(X, Y, H);
  for (int row = 0; row < K.height; ++row)
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d d = pose.Rotation() * K.UnitRay(u, row);
      double t = 1e9;
      for (int a = 0; a < 3; ++a) {
        if (d[a] > 1e-12) t = std::min(t, (hi[a] - o[a]) / d[a]);
        if (d[a] < -1e-12) t = std::min(t, -o[a] / d[a]);
      }
      img.at(u, row) = float(t);
    }
  return img;
}

TEST(VisibleCorners, OnlyTheCornerInViewAndNotOccluded) {
  const World w = FromText(std::vector<std::string>(80, std::string(80, '.')), 0.05);  // 4 m x 4 m
  const auto corners = ExtractTrueCorners(w);
  ASSERT_EQ(corners.size(), 4u);
  CameraIntrinsics K;
  K.width = 64;
  K.height = 48;
  K.hfov = Deg2Rad(60.0);  // the corners at (0,4) and (4,0) are 45 degrees off the axis: outside
  Pose pose;
  pose.position = {2.0, 2.0, 1.25};
  pose.yaw = Deg2Rad(45.0);  // looking at the corner (4, 4)
  ImageF range = BoxRange(K, pose, 4.0, 4.0, 2.5);
  VisibilityOptions vo;
  vo.sample_step = 0.05;
  auto vis = VisibleCorners(corners, pose, K, range, vo);
  ASSERT_EQ(vis.size(), 1u);
  EXPECT_EQ(vis[0].corner.vertex, Eigen::Vector3i(80, 80, 0));
  // Samples 0 .. 2.5 m every 5 cm. Vertical half-fov atan(24 / 55.43) = 23.41 degrees; the
  // ends are atan(1.25 / 2.828) = 23.84 degrees off the axis: out of view. 49 remain.
  ASSERT_EQ(vis[0].points.size(), 49u);
  EXPECT_NEAR(vis[0].points.front().z(), 0.05, 1e-12);
  EXPECT_NEAR(vis[0].points.back().z(), 2.45, 1e-12);
  // An occluder 1 m away in front of the lower half of the image hides the lower samples.
  for (int row = K.height / 2; row < K.height; ++row)
    for (int u = 0; u < K.width; ++u) range.at(u, row) = 1.0f;
  vis = VisibleCorners(corners, pose, K, range, vo);
  ASSERT_EQ(vis.size(), 1u);
  EXPECT_LT(vis[0].points.size(), 30u);
  EXPECT_GT(vis[0].points.size(), 15u);
  // The rows from H/2 up are the upper half; neighbourhood r = 1 lets one row of slack through.
  for (const auto& p : vis[0].points) EXPECT_GT(p.z(), 1.25 - 0.1);
  // Fully occluded: nothing visible.
  for (float& r : range.data) r = 1.0f;
  EXPECT_TRUE(VisibleCorners(corners, pose, K, range, vo).empty());
  // Turned around: the corner is behind the camera.
  pose.yaw = Deg2Rad(225.0);
  range = BoxRange(K, pose, 4.0, 4.0, 2.5);
  vis = VisibleCorners(corners, pose, K, range, vo);
  ASSERT_EQ(vis.size(), 1u);
  EXPECT_EQ(vis[0].corner.vertex, Eigen::Vector3i(0, 0, 0));
}

}  // namespace
}  // namespace ceilsim::eval
