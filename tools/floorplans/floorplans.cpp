// Generates five floor plans of different shapes from seeds, as world YAML + wall PNG
// (CONVENTIONS.md "The world": white = wall, north up), for the exploration benchmarks:
//   corridor  a long corridor with rooms on both sides
//   hall      an open hall with seeded pillars
//   rooms     a 3 x 3 grid of small rooms joined by doors (a random spanning tree + extras)
//   ring      a loop corridor around a central block with side rooms
//   offices   recursive (BSP) subdivision into offices with a door in every split
// Scale 0.05 m per pixel, walls 0.1 m, doors 1.0 m, ceiling 2.5 m; deterministic for the seed.
#include <stb_image_write.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr double kScale = 0.05, kWall = 0.1, kDoor = 1.0;

struct Plan {
  int cols, rows;
  std::vector<uint8_t> wall;  // iy = 0 south
  std::vector<std::array<double, 4>> doors;  // opened after every wall is drawn
  Plan(double w, double h) : cols(int(w / kScale + 0.5)), rows(int(h / kScale + 0.5)), wall(size_t(cols) * rows, 0) {}
  // Sets cells covering [x0, x1) x [y0, y1) metres.
  void Fill(double x0, double y0, double x1, double y1, uint8_t v) {
    const int i0 = std::max(0, int(x0 / kScale + 0.5)), i1 = std::min(cols, int(x1 / kScale + 0.5));
    const int j0 = std::max(0, int(y0 / kScale + 0.5)), j1 = std::min(rows, int(y1 / kScale + 0.5));
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) wall[size_t(j) * cols + i] = v;
  }
  void Wall(double x0, double y0, double x1, double y1) { Fill(x0, y0, x1, y1, 1); }
  void Door(double x0, double y0, double x1, double y1) { doors.push_back({x0, y0, x1, y1}); }
  void OpenDoors() {
    for (const auto& d : doors) Fill(d[0], d[1], d[2], d[3], 0);
  }
  void Border() {
    const double w = cols * kScale, h = rows * kScale;
    Wall(0, 0, w, kWall);
    Wall(0, h - kWall, w, h);
    Wall(0, 0, kWall, h);
    Wall(w - kWall, 0, w, h);
  }
  // Vertical wall at x from y0 to y1 with a door centred at door_y (no door when < 0).
  void VWall(double x, double y0, double y1, double door_y) {
    Wall(x - kWall / 2, y0, x + kWall / 2, y1);
    if (door_y >= 0) Door(x - kWall / 2, door_y - kDoor / 2, x + kWall / 2, door_y + kDoor / 2);
  }
  void HWall(double y, double x0, double x1, double door_x) {
    Wall(x0, y - kWall / 2, x1, y + kWall / 2);
    if (door_x >= 0) Door(door_x - kDoor / 2, y - kWall / 2, door_x + kDoor / 2, y + kWall / 2);
  }
};

double Uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (double(rng() >> 5) / double(1u << 27));  // portable: no std distribution
}

Plan Corridor(std::mt19937& rng) {
  Plan p(12.0, 7.0);
  p.Border();
  const double y0 = 3.0, y1 = 4.2;  // corridor 1.2 m wide along x
  p.HWall(y0, 0, 12, -1);
  p.HWall(y1, 0, 12, -1);
  for (int side = 0; side < 2; ++side) {
    double x = 0;
    while (x < 11.9) {
      const double w = std::min(12.0 - x, Uniform(rng, 2.2, 3.4));
      if (x > 0) p.VWall(x, side ? y1 : 0, side ? 7.0 : y0, -1);
      const double door = x + Uniform(rng, 0.7, std::max(0.71, w - 0.7));
      if (side) p.Door(door - kDoor / 2, y1 - kWall / 2, door + kDoor / 2, y1 + kWall / 2);
      else p.Door(door - kDoor / 2, y0 - kWall / 2, door + kDoor / 2, y0 + kWall / 2);
      x += w;
    }
  }
  return p;
}

Plan Hall(std::mt19937& rng) {
  Plan p(10.0, 8.0);
  p.Border();
  std::vector<std::pair<double, double>> placed;
  for (int tries = 0; tries < 200 && placed.size() < 7; ++tries) {
    const double x = Uniform(rng, 1.5, 8.5), y = Uniform(rng, 1.5, 6.5);
    bool ok = std::hypot(x - 5.0, y - 4.0) > 1.2;  // keep the middle (the start) clear
    for (auto [a, b] : placed) ok = ok && std::hypot(x - a, y - b) > 2.0;
    if (!ok) continue;
    placed.push_back({x, y});
    const double s = Uniform(rng, 0.3, 0.6);
    p.Wall(x - s / 2, y - s / 2, x + s / 2, y + s / 2);
  }
  return p;
}

Plan Rooms(std::mt19937& rng) {
  Plan p(9.0, 7.5);
  p.Border();
  const int nx = 3, ny = 3;
  const double rw = 9.0 / nx, rh = 7.5 / ny;
  for (int i = 1; i < nx; ++i) p.VWall(i * rw, 0, 7.5, -1);
  for (int j = 1; j < ny; ++j) p.HWall(j * rh, 0, 9.0, -1);
  // Doors: a random spanning tree (randomised Prim over the room grid) plus two extra doors.
  struct Edge { int a, b; };
  std::vector<Edge> edges;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (i + 1 < nx) edges.push_back({j * nx + i, j * nx + i + 1});
      if (j + 1 < ny) edges.push_back({j * nx + i, (j + 1) * nx + i});
    }
  std::vector<int> in(nx * ny, 0);
  in[0] = 1;
  std::vector<size_t> doors;
  while (int(doors.size()) < nx * ny - 1) {
    std::vector<size_t> cand;
    for (size_t e = 0; e < edges.size(); ++e)
      if (in[size_t(edges[e].a)] != in[size_t(edges[e].b)]) cand.push_back(e);
    const size_t e = cand[rng() % cand.size()];
    in[size_t(edges[e].a)] = in[size_t(edges[e].b)] = 1;
    doors.push_back(e);
  }
  for (int extra = 0; extra < 2; ++extra) doors.push_back(rng() % edges.size());
  for (size_t e : doors) {
    const int a = edges[e].a, b = edges[e].b, ai = a % nx, aj = a / nx;
    if (b == a + 1) {
      const double y = aj * rh + Uniform(rng, 0.8, rh - 0.8);
      p.Door((ai + 1) * rw - kWall / 2, y - kDoor / 2, (ai + 1) * rw + kWall / 2, y + kDoor / 2);
    } else {
      const double x = ai * rw + Uniform(rng, 0.8, rw - 0.8);
      p.Door(x - kDoor / 2, (aj + 1) * rh - kWall / 2, x + kDoor / 2, (aj + 1) * rh + kWall / 2);
    }
  }
  return p;
}

Plan Ring(std::mt19937& rng) {
  Plan p(10.0, 8.0);
  p.Border();
  // Central block 4 x 2.4 m, corridor 1.3 m around it, rooms against the outer walls.
  p.Wall(3.0, 2.8, 7.0, 5.2);
  const double inner_x0 = 1.7, inner_x1 = 8.3, inner_y0 = 1.5, inner_y1 = 6.5;
  // The ring's outer side: walls with doors into four side rooms.
  p.HWall(inner_y0, inner_x0, inner_x1, Uniform(rng, 2.5, 7.5));
  p.HWall(inner_y1, inner_x0, inner_x1, Uniform(rng, 2.5, 7.5));
  p.VWall(inner_x0, inner_y0, inner_y1, Uniform(rng, 2.5, 5.5));
  p.VWall(inner_x1, inner_y0, inner_y1, Uniform(rng, 2.5, 5.5));
  // The corner pockets join the side rooms.
  return p;
}

void Split(Plan& p, std::mt19937& rng, double x0, double y0, double x1, double y1, int depth) {
  const double w = x1 - x0, h = y1 - y0;
  if (depth == 0 || (w < 4.0 && h < 4.0)) return;
  const bool vertical = w > h ? true : (h > w ? false : (rng() & 1));
  if (vertical) {
    const double x = x0 + Uniform(rng, 0.4, 0.6) * w;
    p.VWall(x, y0, y1, y0 + Uniform(rng, 0.8, h - 0.8));
    Split(p, rng, x0, y0, x, y1, depth - 1);
    Split(p, rng, x, y0, x1, y1, depth - 1);
  } else {
    const double y = y0 + Uniform(rng, 0.4, 0.6) * h;
    p.HWall(y, x0, x1, x0 + Uniform(rng, 0.8, w - 0.8));
    Split(p, rng, x0, y0, x1, y, depth - 1);
    Split(p, rng, x0, y, x1, y1, depth - 1);
  }
}

Plan Offices(std::mt19937& rng) {
  Plan p(11.0, 8.0);
  p.Border();
  Split(p, rng, 0, 0, 11.0, 8.0, 3);
  return p;
}

bool Write(Plan p, const std::string& dir, const std::string& name, unsigned seed, const std::string& what) {
  p.OpenDoors();
  std::vector<uint8_t> img(p.wall.size());
  for (int j = 0; j < p.rows; ++j)
    for (int i = 0; i < p.cols; ++i) img[size_t(p.rows - 1 - j) * p.cols + i] = p.wall[size_t(j) * p.cols + i] ? 255 : 0;
  const std::string png = dir + "/" + name + ".png";
  if (!stbi_write_png(png.c_str(), p.cols, p.rows, 1, img.data(), p.cols)) {
    std::fprintf(stderr, "floorplans: cannot write %s\n", png.c_str());
    return false;
  }
  std::ofstream y(dir + "/" + name + ".yaml");
  y << "# " << what << " (tools/floorplans, seed " << seed << "); generated, do not edit.\n"
    << "walls: " << name << ".png   # " << p.cols << " x " << p.rows << " px = " << p.cols * kScale << " x "
    << p.rows * kScale << " m\nscale: " << kScale << "\nfloor: 0.0\nceiling: 2.5\n";
  return bool(y);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : std::string(CEILSIM_SOURCE_DIR) + "/assets/floorplans";
  std::filesystem::create_directories(dir);
  struct Spec {
    const char* name;
    unsigned seed;
    Plan (*make)(std::mt19937&);
    const char* what;
  };
  const Spec specs[] = {
      {"corridor", 11, Corridor, "a 12 x 7 m corridor with rooms on both sides"},
      {"hall", 22, Hall, "a 10 x 8 m open hall with pillars"},
      {"rooms", 33, Rooms, "a 9 x 7.5 m grid of 3 x 3 small rooms"},
      {"ring", 44, Ring, "a 10 x 8 m loop corridor around a central block with side rooms"},
      {"offices", 55, Offices, "an 11 x 8 m office floor split recursively"},
  };
  for (const Spec& s : specs) {
    std::mt19937 rng(s.seed);
    if (!Write(s.make(rng), dir, s.name, s.seed, s.what)) return 1;
    std::printf("floorplans: wrote %s/%s.{yaml,png}\n", dir.c_str(), s.name);
  }
  return 0;
}
