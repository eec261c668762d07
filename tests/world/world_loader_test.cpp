// ceilsim world YAML: tiny worlds written to a temporary folder, values worked out by hand.
#include "ceilsim/world/world_loader.h"

#include <gtest/gtest.h>

#include "ceilsim/core/error.h"
#include "world_files.h"

namespace ceilsim {
namespace {

using test::WorldFiles;

// 5x5, scale 1 m. Pixel (col 3, row 3) is wall: it is cell (3, 1) because rows count from the
// top and iy from the bottom (iy = rows - 1 - row).
const std::vector<std::string> kFiveByFive = {
    "#####",
    "#...#",
    "#.#.#",
    "#..##",
    "#####",
};

TEST(WorldLoader, WallPixelsLandInTheirCellsWithYFlipped) {
  WorldFiles f;
  f.Png("walls.png", kFiveByFive);
  const World w = LoadWorld(f.Text("world.yaml", "walls: walls.png\nscale: 1.0\n"));
  EXPECT_EQ(w.cols, 5);
  EXPECT_EQ(w.rows, 5);
  EXPECT_DOUBLE_EQ(w.scale, 1.0);
  EXPECT_DOUBLE_EQ(w.floor, 0.0);
  EXPECT_DOUBLE_EQ(w.ceiling, 2.5);
  EXPECT_TRUE(w.warnings.empty());
  EXPECT_TRUE(w.IsWall(3, 1));   // pixel col 3, row 3
  EXPECT_FALSE(w.IsWall(3, 3));  // pixel col 3, row 1
  EXPECT_TRUE(w.IsWall(2, 2));
  EXPECT_FALSE(w.IsWall(1, 1));
  // Occupied() at cell centres, 1 m above the floor.
  EXPECT_TRUE(w.Occupied({3.5, 1.5, 1.0}));
  EXPECT_FALSE(w.Occupied({3.5, 3.5, 1.0}));
  EXPECT_FALSE(w.Occupied({1.5, 1.5, 1.0}));
  EXPECT_TRUE(w.Occupied({2.5, 2.5, 1.0}));
  EXPECT_TRUE(w.Occupied({0.5, 2.5, 1.0}));
  // Outside the grid is filled.
  EXPECT_TRUE(w.Occupied({-0.5, 2.5, 1.0}));
  EXPECT_TRUE(w.Occupied({5.5, 2.5, 1.0}));
  EXPECT_TRUE(w.Occupied({2.5, -0.5, 1.0}));
  EXPECT_TRUE(w.Occupied({2.5, 5.5, 1.0}));
  // Below (and at) the floor, above (and at) the ceiling.
  EXPECT_TRUE(w.Occupied({1.5, 1.5, -0.01}));
  EXPECT_TRUE(w.Occupied({1.5, 1.5, 0.0}));
  EXPECT_FALSE(w.Occupied({1.5, 1.5, 0.01}));
  EXPECT_FALSE(w.Occupied({1.5, 1.5, 2.49}));
  EXPECT_TRUE(w.Occupied({1.5, 1.5, 2.5}));
  EXPECT_TRUE(w.Occupied({1.5, 1.5, 2.6}));
  // Free cells of 1 m^2: (1,1) (2,1) (1,2) (3,2) (1,3) (2,3) (3,3) = 7.
  EXPECT_DOUBLE_EQ(w.FreeArea(), 7.0);
}

TEST(WorldLoader, ScaleFloorCeilingAndThreshold) {
  WorldFiles f;
  // Gray 127 is free, 128 is wall (threshold at 50 %).
  f.Gray("walls.png", {{127, 128, 0}, {255, 127, 200}});
  const World w = LoadWorld(f.Text("w.yaml", "walls: walls.png\nscale: 0.5\nfloor: 0.2\nceiling: 1.2\n"));
  EXPECT_EQ(w.cols, 3);
  EXPECT_EQ(w.rows, 2);
  EXPECT_DOUBLE_EQ(w.Extent().x(), 1.5);
  EXPECT_DOUBLE_EQ(w.Extent().y(), 1.0);
  // Top row (iy = 1): 127 128 0; bottom row (iy = 0): 255 127 200.
  EXPECT_FALSE(w.IsWall(0, 1));
  EXPECT_TRUE(w.IsWall(1, 1));
  EXPECT_FALSE(w.IsWall(2, 1));
  EXPECT_TRUE(w.IsWall(0, 0));
  EXPECT_FALSE(w.IsWall(1, 0));
  EXPECT_TRUE(w.IsWall(2, 0));
  EXPECT_TRUE(w.Occupied({0.25, 0.75, 0.19}));
  EXPECT_FALSE(w.Occupied({0.25, 0.75, 0.21}));
  EXPECT_FALSE(w.Occupied({0.25, 0.75, 1.19}));
  EXPECT_TRUE(w.Occupied({0.25, 0.75, 1.21}));
}

TEST(WorldLoader, HeightMapGrayToMetres) {
  WorldFiles f;
  f.Png("walls.png", {".....", ".....", ".....", ".....", "....."});
  // min -0.1, max 0.155: 1 mm per gray level, gray 100 = 0.
  f.Gray("floor.png", {{0, 100, 255, 100, 100},
                       {100, 100, 100, 100, 100},
                       {100, 100, 150, 100, 100},
                       {100, 100, 100, 100, 100},
                       {50, 100, 100, 100, 200}});
  const World w = LoadWorld(f.Text("w.yaml",
                                   "walls: walls.png\nscale: 1\n"
                                   "floor_heightmap: {image: floor.png, min: -0.1, max: 0.155}\n"));
  ASSERT_EQ(w.floor_offset.size(), 25u);
  EXPECT_NEAR(w.FloorAt(0, 4), -0.1, 1e-7);   // top-left pixel
  EXPECT_NEAR(w.FloorAt(2, 4), 0.155, 1e-7);  // top row, gray 255
  EXPECT_NEAR(w.FloorAt(1, 4), 0.0, 1e-7);
  EXPECT_NEAR(w.FloorAt(2, 2), 0.05, 1e-7);   // gray 150
  EXPECT_NEAR(w.FloorAt(0, 0), -0.05, 1e-7);  // bottom-left, gray 50
  EXPECT_NEAR(w.FloorAt(4, 0), 0.1, 1e-7);    // bottom-right, gray 200
  EXPECT_NEAR(w.floor_min, -0.1, 1e-7);
  EXPECT_NEAR(w.floor_max, 0.155, 1e-7);
  // The floor surface is the boundary of the filled set: a hump at (2.5, 2.5) 5 cm high.
  EXPECT_TRUE(w.Occupied({2.5, 2.5, 0.049}));
  EXPECT_FALSE(w.Occupied({2.5, 2.5, 0.051}));
  EXPECT_FALSE(w.Occupied({0.5, 4.5, -0.099}));
  EXPECT_TRUE(w.Occupied({0.5, 4.5, -0.101}));
}

TEST(WorldLoader, HeightMapIsStretchedNearestNeighbour) {
  WorldFiles f;
  f.Png("walls.png", {".....", ".....", ".....", ".....", "....."});
  // 2x1 map onto 5 columns: cell centres x = 0.5, 1.5 fall in pixel 0; 2.5, 3.5, 4.5 in pixel 1.
  f.Gray("floor.png", {{0, 255}});
  const World w = LoadWorld(f.Text("w.yaml",
                                   "walls: walls.png\nscale: 1\n"
                                   "floor_heightmap:\n  image: floor.png\n  min: 0\n  max: 0.51\n"));
  for (int iy = 0; iy < 5; ++iy) {
    EXPECT_FLOAT_EQ(w.FloorAt(0, iy), 0.0f);
    EXPECT_FLOAT_EQ(w.FloorAt(1, iy), 0.0f);
    EXPECT_FLOAT_EQ(w.FloorAt(2, iy), 0.51f);
    EXPECT_FLOAT_EQ(w.FloorAt(4, iy), 0.51f);
  }
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("stretched"), std::string::npos) << w.warnings[0];
}

TEST(WorldLoader, VoxelObjectSlicesAndPosition) {
  WorldFiles f;
  f.Png("walls.png", {".....", ".....", ".....", ".....", "....."});
  // Slice 0 (bottom): top-left pixel -> voxel (0, 1, 0). Slice 1: bottom-right -> (2, 0, 1).
  f.Png("obj/0.png", {"#..", "..."});
  f.Png("obj/1.png", {"...", "..#"});
  const World w = LoadWorld(f.Text("w.yaml",
                                   "walls: walls.png\nscale: 1\nobjects:\n"
                                   "  - slices: [obj/0.png, obj/1.png]\n    voxel: 0.1\n"
                                   "    position: [1.0, 2.0, 0.5]\n"));
  ASSERT_EQ(w.objects.size(), 1u);
  const VoxelObject& o = w.objects[0];
  EXPECT_EQ(o.nx, 3);
  EXPECT_EQ(o.ny, 2);
  EXPECT_EQ(o.nz, 2);
  EXPECT_DOUBLE_EQ(o.voxel, 0.1);
  EXPECT_TRUE(o.position.isApprox(Eigen::Vector3d(1.0, 2.0, 0.5)));
  EXPECT_TRUE(o.Filled(0, 1, 0));
  EXPECT_TRUE(o.Filled(2, 0, 1));
  EXPECT_EQ(std::count(o.filled.begin(), o.filled.end(), 1), 2);
  EXPECT_TRUE(w.Occupied({1.05, 2.15, 0.55}));
  EXPECT_TRUE(w.Occupied({1.25, 2.05, 0.65}));
  EXPECT_FALSE(w.Occupied({1.05, 2.05, 0.55}));
  EXPECT_FALSE(w.Occupied({1.05, 2.15, 0.65}));
  EXPECT_FALSE(w.Occupied({0.95, 2.15, 0.55}));  // just west of the object
}

TEST(WorldLoader, ObjectWarnings) {
  WorldFiles f;
  f.Png("walls.png", {"...", "..."});
  f.Png("empty.png", {"..", ".."});
  f.Png("cube.png", {"##", "##"});
  const World w = LoadWorld(f.Text("w.yaml",
                                   "walls: walls.png\nscale: 1\nobjects:\n"
                                   "  - {slices: [empty.png], voxel: 0.1, position: [1, 1, 0]}\n"
                                   "  - {slices: [cube.png], voxel: 0.5, position: [2.5, 1, 0]}\n"));
  ASSERT_EQ(w.warnings.size(), 2u);
  EXPECT_NE(w.warnings[0].find("objects[0]: no filled voxel"), std::string::npos) << w.warnings[0];
  EXPECT_NE(w.warnings[1].find("objects[1]: extends outside the wall grid"), std::string::npos) << w.warnings[1];
}

TEST(WorldLoader, UnknownKeysAreWarnings) {
  WorldFiles f;
  f.Png("walls.png", {"..", ".."});
  f.Png("floor.png", {"..", ".."});
  const std::string path = f.Text("world.yaml",
                                  "walls: walls.png\ncolour: red\n"
                                  "floor_heightmap: {image: floor.png, min: 0, max: 0.1, smooth: 1}\n");
  const World w = LoadWorld(path);
  ASSERT_EQ(w.warnings.size(), 2u);
  EXPECT_EQ(w.warnings[0], path + ": unknown key 'colour' ignored");
  EXPECT_EQ(w.warnings[1], path + ": unknown key 'floor_heightmap.smooth' ignored");
}

TEST(WorldLoader, FromTextUsesTheReader) {
  WorldFiles f;
  f.Png("walls.png", {"#.", ".."});
  std::vector<std::string> asked;
  const World w = LoadWorldFromText("walls: walls.png\nscale: 2\n", "memory.yaml", [&](const std::string& rel) {
    asked.push_back(rel);
    std::ifstream in(f.Path(rel), std::ios::binary);
    return std::optional<std::vector<uint8_t>>(
        std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
  });
  ASSERT_EQ(asked, std::vector<std::string>{"walls.png"});
  EXPECT_EQ(w.source, "memory.yaml");
  EXPECT_TRUE(w.IsWall(0, 1));
  EXPECT_DOUBLE_EQ(w.FreeArea(), 12.0);
}

// Each bad input throws InputError whose message names the file, the field and the value.
void ExpectError(const WorldFiles& f, const std::string& yaml, const std::vector<std::string>& parts) {
  const std::string path = f.Text("bad.yaml", yaml);
  try {
    LoadWorld(path);
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

TEST(WorldLoader, BadInputsNameFileFieldAndValue) {
  WorldFiles f;
  f.Png("walls.png", {"#####", "#...#", "#####"});
  f.Png("a.png", {"##", "##"});
  f.Png("b.png", {"###", "###"});
  f.Png("full.png", {"##", "##"});
  f.Text("garbage.png", "this is not a PNG");
  const std::string obj = "objects:\n  - slices: [a.png]\n    voxel: 0.01\n    position: [0, 0, 0]\n";
  ExpectError(f, "walls: nothere.png\n", {"walls", "'nothere.png'"});
  ExpectError(f, "walls: garbage.png\n", {"walls", "'garbage.png'", "not an image"});
  ExpectError(f, "scale: 1\n", {"walls", "missing"});
  ExpectError(f, "walls: walls.png\nscale: -1\n", {"scale", "-1"});
  ExpectError(f, "walls: walls.png\nscale: 0\n", {"scale", "0"});
  ExpectError(f, "walls: walls.png\nscale: abc\n", {"scale", "'abc'"});
  ExpectError(f, "walls: [a.png, b.png]\n", {"walls", "a list"});
  ExpectError(f, "walls: walls.png\nfloor: 1.0\nceiling: 0.5\n", {"ceiling", "0.5", "1"});
  ExpectError(f, "walls: walls.png\nfloor: 1.0\nceiling: 1.0\n", {"ceiling", "1"});
  ExpectError(f, "walls: walls.png\nfloor: [1]\n", {"floor", "a list"});
  ExpectError(f, "walls: walls.png\nfloor_heightmap: {image: a.png, min: 0.2, max: 0.1}\n",
              {"floor_heightmap.min", "0.2", "0.1"});
  ExpectError(f, "walls: walls.png\nfloor_heightmap: {image: nothere.png, min: 0, max: 0.1}\n",
              {"floor_heightmap.image", "'nothere.png'"});
  ExpectError(f, "walls: walls.png\nfloor_heightmap: {image: a.png, max: 0.1}\n", {"floor_heightmap.min", "missing"});
  ExpectError(f, "walls: walls.png\nfloor_heightmap: 5\n", {"floor_heightmap", "'5'"});
  ExpectError(f, "walls: walls.png\nceiling: 0.5\nfloor_heightmap: {image: a.png, min: 0, max: 0.6}\n",
              {"floor_heightmap", "0.6", "0.5"});
  ExpectError(f, "walls: full.png\n", {"walls", "'full.png'", "no free"});
  ExpectError(f, "walls: walls.png\nobjects: 3\n", {"objects", "'3'"});
  ExpectError(f, "walls: walls.png\nobjects:\n  - slices: [a.png, b.png]\n    voxel: 0.01\n    position: [0, 0, 0]\n",
              {"objects[0].slices[1]", "'b.png'", "3x2", "2x2"});
  ExpectError(f, "walls: walls.png\nobjects:\n  - slices: []\n    voxel: 0.01\n    position: [0, 0, 0]\n",
              {"objects[0].slices", "empty"});
  ExpectError(f, "walls: walls.png\nobjects:\n  - slices: [a.png, nothere.png]\n    voxel: 0.01\n    position: [0, 0, 0]\n",
              {"objects[0].slices[1]", "'nothere.png'"});
  ExpectError(f, "walls: walls.png\nobjects:\n  - slices: [a.png]\n    voxel: 0\n    position: [0, 0, 0]\n",
              {"objects[0].voxel", "0"});
  ExpectError(f, "walls: walls.png\nobjects:\n  - slices: [a.png]\n    voxel: -0.5\n    position: [0, 0, 0]\n",
              {"objects[0].voxel", "-0.5"});
  ExpectError(f, "walls: walls.png\nobjects:\n  - slices: [a.png]\n    voxel: 0.01\n    position: [1, 2]\n",
              {"objects[0].position", "2 items"});
  ExpectError(f, "walls: walls.png\nobjects:\n  - slices: [a.png]\n    voxel: 0.01\n    position: [1, x, 2]\n",
              {"objects[0].position[1]", "'x'"});
  ExpectError(f, "walls: walls.png\nobjects:\n  - slices: [a.png]\n    voxel: 0.01\n    position: here\n",
              {"objects[0].position", "'here'"});
  ExpectError(f, "walls: walls.png\nobjects:\n  - slices: [a.png]\n    voxel: 0.01\n", {"objects[0].position", "missing"});
  ExpectError(f, "walls: walls.png\n" + obj + "  - 7\n", {"objects[1]", "'7'"});
  ExpectError(f, "walls: walls.png\nscale: [0.1\n", {"not valid YAML"});
  ExpectError(f, "- walls.png\n", {"a list"});
}

// An image header claiming more than kMaxImagePixels is refused before it is decoded: a PGM
// of 14 bytes must not make the loader allocate 10 GB.
TEST(WorldLoader, ImagesAboveTheSizeLimitAreRefusedUnread) {
  WorldFiles f;
  f.Text("huge.pgm", "P5\n100000 100000\n255\n\x01\x02");
  ExpectError(f, "walls: huge.pgm\n",
              {"walls: 'huge.pgm' is 100000x100000 pixels, above the limit of 67108864 pixels "
               "(8192 x 8192)"});
  // The same for a ROS map's image, and one pixel over the limit (8193 x 8192).
  f.Text("over.pgm", "P5\n8193 8192\n255\n\x01");
  ExpectError(f,
              "image: over.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
              "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
              {"image: 'over.pgm' is 8193x8192 pixels, above the limit"});
}

// Found by fuzz_world_yaml (fuzz/corpus/world_yaml/crash-heightmap-without-height): a floor
// height map "P5\n3 " decodes to 3 x 0 pixels and was then read out of bounds.
TEST(WorldLoader, ImagesWithoutPixelsAreRefused) {
  WorldFiles f;
  f.Png("walls.png", {"#####", "#...#", "#####"});
  f.Text("flat.pgm", "P5\n3 ");
  ExpectError(f, "walls: walls.png\nfloor_heightmap: {image: flat.pgm, min: 0, max: 0.1}\n",
              {"floor_heightmap.image: 'flat.pgm' is 3x0 pixels: it has no pixel"});
  ExpectError(f, "walls: flat.pgm\n", {"walls: 'flat.pgm' is 3x0 pixels: it has no pixel"});
  // A PGM header with no data is not decoded into memory that was never written.
  f.Text("empty.pgm", "P5 4096 4096 255\n");
  ExpectError(f, "walls: empty.pgm\n",
              {"walls: 'empty.pgm' is 4096x4096 pixels by its header, more than its 17 bytes can "
               "hold (at least 16777233)"});
}

// Found by fuzz_world_yaml (fuzz/corpus/world_yaml/timeout-png-chunk-overclaim): a PNG whose
// IDAT claims about 2 GB made stb_image allocate it (> 10 s under ASan). Each chunk must fit.
TEST(WorldLoader, PngChunkClaimingMoreThanTheFileIsRefusedUnread) {
  WorldFiles f;
  f.Text("over.png",
         std::string("\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00"
                     "\x03\x00\x00\x00\x02\x10\x00\x00\x00\x00\xe8\x8f\xe5\x85\x72\x00\x00\x16\x49"
                     "\x44\x41\x54\x78\x9c\x63\x60\x60\x10\xee\x30\xb8\x9c\x63\x60\x60\x10\xee\x30"
                     "\xb8\x35\xc0\xc0\xf8\xff\x3f\x03\x03\x00\x15\x7d\x03\x9f\xf2\xe8\x14\xc6\xae"
                     "\x42\x60\x82",
                     79));
  ExpectError(f, "walls: over.png\n",
              {"walls: 'over.png' has a PNG chunk 'IDAT' at byte 33 that claims 1912602646 bytes, "
               "more than the 34 the file holds after it"});
}

// Objects together may hold at most 2^27 voxels (128 MiB); found from the first slice's size.
TEST(WorldLoader, ObjectVoxelsAboveTheLimitAreRefused) {
  WorldFiles f;
  f.Png("walls.png", {"#####", "#...#", "#####"});
  std::vector<std::vector<int>> big(2048, std::vector<int>(2048, 0));
  f.Gray("s.png", big);  // 4 Mi pixels: 32 slices are 2^27 voxels, 33 are one slice too many
  std::string slices32 = "[s.png", slices33;
  for (int k = 1; k < 32; ++k) slices32 += ", s.png";
  slices33 = slices32 + ", s.png]";
  slices32 += "]";
  ExpectError(f,
              "walls: walls.png\nobjects:\n  - slices: " + slices33 +
                  "\n    voxel: 0.01\n    position: [0, 0, 0]\n",
              {"objects[0].slices: 33 slices of 2048x2048 pixels bring the objects to 138412032 "
               "voxels, above the limit of 134217728"});
  // Two objects of 17 and 16 slices: the second brings the total past the limit.
  std::string s17 = "[s.png", s16 = "[s.png";
  for (int k = 1; k < 17; ++k) s17 += ", s.png";
  for (int k = 1; k < 16; ++k) s16 += ", s.png";
  ExpectError(f,
              "walls: walls.png\nobjects:\n  - slices: " + s17 +
                  "]\n    voxel: 0.01\n    position: [0, 0, 0]\n  - slices: " + s16 +
                  "]\n    voxel: 0.01\n    position: [0, 0, 0]\n",
              {"objects[1].slices: 16 slices", "138412032 voxels"});
}

TEST(WorldLoader, MissingWorldFile) {
  WorldFiles f;
  try {
    LoadWorld(f.Path("nothere.yaml"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(f.Path("nothere.yaml")), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ceilsim
