// draw_world: draws the default apartment (docs/world.md "The default world") into
// assets/default/: walls.png, floor.png, teacup/NN.png and world.yaml.
// Usage: draw_world [output_dir]   (default: <source>/assets/default)
// Every wall is drawn in whole pixels (s = 0.025 m), so its metre coordinates are exact.
#include <stb_image_write.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace {

constexpr double kScale = 0.025;          // metres per pixel
constexpr int kCols = 400, kRows = 320;   // 10 x 8 m
// Height map: gray g -> min + g * (max - min) / 255 with step d = 2^-11 m, so that
// max - min = 255 d and the flat level g = 128 gives min + 128 d = 0 exactly in floating point.
constexpr double kStep = 1.0 / 2048.0;
constexpr double kHeightMin = -128 * kStep;  // -0.0625
constexpr double kHeightMax = 127 * kStep;   // 0.06201171875
constexpr int kFlatGray = 128;
constexpr double kVoxel = 0.01;

// A grid indexed like World::wall: iy = 0 at the south edge; written with row j = rows-1-iy.
struct Grid {
  int cols, rows;
  std::vector<unsigned char> v;
  Grid(int c, int r, unsigned char fill) : cols(c), rows(r), v(size_t(c) * r, fill) {}
  unsigned char& at(int ix, int iy) { return v[size_t(iy) * cols + ix]; }
  // Sets cells ix in [x0, x1), iy in [y0, y1) (pixel units).
  void Rect(int x0, int x1, int y0, int y1, unsigned char value) {
    for (int iy = y0; iy < y1; ++iy)
      for (int ix = x0; ix < x1; ++ix) at(ix, iy) = value;
  }
  bool WritePng(const std::string& path) const {
    std::vector<unsigned char> img(v.size());
    for (int iy = 0; iy < rows; ++iy)
      for (int ix = 0; ix < cols; ++ix)
        img[size_t(rows - 1 - iy) * cols + ix] = v[size_t(iy) * cols + ix];
    return stbi_write_png(path.c_str(), cols, rows, 1, img.data(), cols) != 0;
  }
};

int Px(double metres) { return int(std::lround(metres / kScale)); }

Grid DrawWalls() {
  const unsigned char W = 255, E = 0;
  Grid g(kCols, kRows, E);
  const int t = Px(0.1);  // outer walls 0.1 m thick
  g.Rect(0, kCols, 0, t, W);
  g.Rect(0, kCols, kRows - t, kRows, W);
  g.Rect(0, t, 0, kRows, W);
  g.Rect(kCols - t, kCols, 0, kRows, W);
  // Vertical wall x in [5.0, 5.1), doors y in [1.5, 2.5) and [5.5, 6.5).
  g.Rect(Px(5.0), Px(5.1), 0, kRows, W);
  g.Rect(Px(5.0), Px(5.1), Px(1.5), Px(2.5), E);
  g.Rect(Px(5.0), Px(5.1), Px(5.5), Px(6.5), E);
  // Horizontal wall y in [4.0, 4.1) from x = 0 to 5.0, door x in [2.0, 3.0).
  g.Rect(0, Px(5.0), Px(4.0), Px(4.1), W);
  g.Rect(Px(2.0), Px(3.0), Px(4.0), Px(4.1), E);
  // Thin one-pixel wall y in [4.5, 4.525) from x = 5.1 to 10, door x in [7.0, 8.0).
  g.Rect(Px(5.1), kCols, Px(4.5), Px(4.525), W);
  g.Rect(Px(7.0), Px(8.0), Px(4.5), Px(4.525), E);
  // Square pillar x in [7.5, 7.9), y in [1.5, 1.9).
  g.Rect(Px(7.5), Px(7.9), Px(1.5), Px(1.9), W);
  // Round pillar, radius 0.25 m, centre (2.5, 6.0): every cell whose centre lies within it.
  for (int iy = 0; iy < kRows; ++iy)
    for (int ix = 0; ix < kCols; ++ix)
      if (std::hypot((ix + 0.5) * kScale - 2.5, (iy + 0.5) * kScale - 6.0) <= 0.25) g.at(ix, iy) = W;
  return g;
}

// Raised-cosine bump: height * (1 + cos(pi r / radius)) / 2 inside the radius, 0 outside.
double Bump(double x, double y, double cx, double cy, double radius, double height) {
  const double r = std::hypot(x - cx, y - cy);
  return r >= radius ? 0.0 : height * 0.5 * (1.0 + std::cos(std::numbers::pi * r / radius));
}

Grid DrawFloor() {
  Grid g(kCols, kRows, kFlatGray);
  for (int iy = 0; iy < kRows; ++iy)
    for (int ix = 0; ix < kCols; ++ix) {
      const double x = (ix + 0.5) * kScale, y = (iy + 0.5) * kScale;
      const double h = Bump(x, y, 2.5, 2.0, 0.5, 0.05) + Bump(x, y, 7.5, 6.2, 0.5, -0.05);
      g.at(ix, iy) = (unsigned char)(kFlatGray + std::lround(h / kStep));
    }
  return g;
}

// Teacup, 1 cm voxels: a cup 8 cm across and 7 cm high, walls 1 voxel thick, a bottom, and a
// handle on the +x side. Slices are nx = 10 by ny = 8; slice k covers z in [k, k+1) cm.
std::vector<Grid> DrawTeacup() {
  const int nx = 10, ny = 8, nz = 7;
  std::vector<Grid> slices;
  for (int k = 0; k < nz; ++k) {
    Grid g(nx, ny, 0);
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < 8; ++ix) {
        const double r = std::hypot(ix + 0.5 - 4.0, iy + 0.5 - 4.0);
        if (r <= 3.8 && (k == 0 || r >= 2.6)) g.at(ix, iy) = 255;
      }
    // Handle: arms at k = 1 and k = 5 reaching x = 8..9, the grip at x = 9 between them.
    for (int iy = 3; iy <= 4; ++iy) {
      if (k == 1 || k == 5) g.at(8, iy) = 255;
      if (k >= 1 && k <= 5) g.at(9, iy) = 255;
    }
    slices.push_back(g);
  }
  return slices;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path out = argc > 1 ? fs::path(argv[1]) : fs::path(CEILSIM_SOURCE_DIR) / "assets/default";
  fs::create_directories(out / "teacup");
  bool ok = DrawWalls().WritePng((out / "walls.png").string());
  ok = ok && DrawFloor().WritePng((out / "floor.png").string());
  const std::vector<Grid> cup = DrawTeacup();
  std::string slices;
  for (size_t k = 0; k < cup.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "teacup/%02zu.png", k);
    ok = ok && cup[k].WritePng((out / name).string());
    slices += (k ? ", " : "") + std::string(name);
  }
  std::ofstream yaml(out / "world.yaml");
  char heights[160];
  std::snprintf(heights, sizeof heights, "  min: %.11f  # gray 0\n  max: %.11f   # gray 255; gray 128 = 0 exactly\n",
                kHeightMin, kHeightMax);
  yaml << "# The default apartment (docs/world.md). Generated by tools/draw_world; do not edit.\n"
       << "walls: walls.png   # 400 x 320 px = 10 x 8 m\n"
       << "scale: 0.025\n"
       << "floor: 0.0\n"
       << "ceiling: 2.5\n"
       << "floor_heightmap:\n"
       << "  image: floor.png\n"
       << heights
       << "objects:\n"
       << "  - slices: [" << slices << "]\n"
       << "    voxel: " << kVoxel << "\n"
       << "    position: [1.0, 1.0, 0.0]   # teacup\n";
  ok = ok && bool(yaml);
  if (!ok) {
    std::fprintf(stderr, "draw_world: cannot write into %s\n", out.string().c_str());
    return 1;
  }
  std::printf("draw_world: wrote %s\n", out.string().c_str());
  return 0;
}
