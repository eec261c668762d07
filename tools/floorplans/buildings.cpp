#include "buildings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

namespace ceilsim::buildings {
namespace {

constexpr double kMargin = 1.0;  // m of unknown around the building, as a SLAM map has

double Uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (double(rng() >> 5) / double(1u << 27));  // portable: no std distribution
}

// Draws in metres, building frame: the building's outer rectangle is [0, w] x [0, h].
class Drawing {
 public:
  Drawing(Building& b, double w, double h, double res) : b_(b) {
    b.resolution = res;
    b.origin_x = -kMargin;
    b.origin_y = -kMargin;
    b.cols = int(std::lround((w + 2 * kMargin) / res));
    b.rows = int(std::lround((h + 2 * kMargin) / res));
    b.cells.assign(size_t(b.cols) * size_t(b.rows), kUnknown);
    b.outline = {0, 0, w, h};
  }
  // Cells whose centres lie in [x0, x1) x [y0, y1) metres.
  void Fill(double x0, double y0, double x1, double y1, uint8_t v) {
    const int i0 = std::max(0, Col(x0)), i1 = std::min(b_.cols, Col(x1));
    const int j0 = std::max(0, Row(y0)), j1 = std::min(b_.rows, Row(y1));
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) b_.at(i, j) = v;
  }
  int Col(double x) const { return int(std::ceil((x - b_.origin_x) / b_.resolution - 0.5)); }
  int Row(double y) const { return int(std::ceil((y - b_.origin_y) / b_.resolution - 0.5)); }
  // The floor inside an outer wall of thickness t.
  void Shell(double t) {
    const auto& o = b_.outline;
    Fill(o[0], o[1], o[2], o[3], kOccupied);
    Fill(o[0] + t, o[1] + t, o[2] - t, o[3] - t, kFree);
  }
  // An interior wall (kept for the one-cell gaps) and the doors cut after every wall.
  void Wall(double x0, double y0, double x1, double y1) {
    Fill(x0, y0, x1, y1, kOccupied);
    walls_.push_back({x0, y0, x1, y1});
  }
  void VWall(double x, double y0, double y1, double t) { Wall(x - t / 2, y0, x + t / 2, y1); }
  void HWall(double y, double x0, double x1, double t) { Wall(x0, y - t / 2, x1, y + t / 2); }
  void Door(double x0, double y0, double x1, double y1) { doors_.push_back({x0, y0, x1, y1}); }
  // A solid thing seen from outside only: occupied faces, unknown inside.
  void Solid(double x0, double y0, double x1, double y1) { solids_.push_back({x0, y0, x1, y1}); }

  // Cuts doors, draws solids, then makes it look like a SLAM map: ragged faces (dents and bumps
  // of one cell), one-cell gaps through interior walls, speckle in the open.
  void Finish(std::mt19937& rng, double speckle_per_m2) {
    for (const auto& d : doors_) Fill(d[0], d[1], d[2], d[3], kFree);
    const double r = b_.resolution;
    for (const auto& s : solids_) {
      Fill(s[0], s[1], s[2], s[3], kOccupied);
      Fill(s[0] + 2 * r, s[1] + 2 * r, s[2] - 2 * r, s[3] - 2 * r, kUnknown);
    }
    // One-cell gaps through interior walls, away from the walls' ends and the doors.
    for (const auto& w : walls_) {
      const bool vertical = w[3] - w[1] > w[2] - w[0];
      const double len = vertical ? w[3] - w[1] : w[2] - w[0];
      const int n = int(len / 12.0 + Uniform(rng, 0.0, 1.0));
      for (int k = 0; k < n; ++k) {
        const double s = Uniform(rng, 1.0, std::max(1.0, len - 1.0));
        const double x = vertical ? (w[0] + w[2]) / 2 : w[0] + s,
                     y = vertical ? w[1] + s : (w[1] + w[3]) / 2;
        if (NearDoor(x, y, 1.0)) continue;
        // Walk across the wall from its middle; a gap opens only where free lies on both sides
        // within 8 cells (not at a junction with another wall).
        const int c = Col(x), rw = Row(y), si = vertical ? 1 : 0, sj = vertical ? 0 : 1;
        auto occupied = [&](int i, int j) {
          return i >= 0 && j >= 0 && i < b_.cols && j < b_.rows && b_.at(i, j) == kOccupied;
        };
        if (!occupied(c, rw)) continue;
        int lo = 0, hi = 0;
        while (lo < 8 && occupied(c - (lo + 1) * si, rw - (lo + 1) * sj)) ++lo;
        while (hi < 8 && occupied(c + (hi + 1) * si, rw + (hi + 1) * sj)) ++hi;
        auto free_at = [&](int t) {
          const int i = c + t * si, j = rw + t * sj;
          return i >= 0 && j >= 0 && i < b_.cols && j < b_.rows && b_.at(i, j) == kFree;
        };
        const bool opened = lo < 8 && hi < 8 && free_at(-lo - 1) && free_at(hi + 1);
        if (opened)
          for (int t = -lo; t <= hi; ++t) b_.at(c + t * si, rw + t * sj) = kFree;
        b_.through_gaps += opened;
      }
    }
    // Ragged faces: a face cell (occupied, a free 4-neighbour) is dented (made free) when the
    // cell behind it stays occupied, or a free cell in front of a face is bumped (occupied).
    const std::vector<uint8_t> before = b_.cells;
    std::vector<uint8_t> keep(before.size(), 0);
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    auto idx = [&](int i, int j) { return size_t(j) * size_t(b_.cols) + size_t(i); };
    for (int j = 2; j < b_.rows - 2; ++j)
      for (int i = 2; i < b_.cols - 2; ++i) {
        if (before[idx(i, j)] != kOccupied) continue;
        for (int k = 0; k < 4; ++k) {
          if (before[idx(i + di[k], j + dj[k])] != kFree) continue;
          const size_t back = idx(i - di[k], j - dj[k]), back2 = idx(i - 2 * di[k], j - 2 * dj[k]);
          const double u = Uniform(rng, 0.0, 1.0);
          const double x = b_.origin_x + (i + 0.5) * r, y = b_.origin_y + (j + 0.5) * r;
          if (NearDoor(x, y, 0.3)) break;
          if (u < 0.05 && !keep[idx(i, j)] && before[back] == kOccupied && before[back2] != kFree) {
            b_.at(i, j) = kFree;
            keep[back] = 1;
          } else if (u > 0.95) {
            b_.at(i + di[k], j + dj[k]) = kOccupied;
          } else if (u > 0.93 && before[back] != kFree) {
            b_.at(i, j) = kUnknown;  // a missed face cell: filled either way
          }
          break;
        }
      }
    // Speckle: single occupied cells in the open (chair legs, noise), off the doors.
    const auto& o = b_.outline;
    const int n = int(speckle_per_m2 * (o[2] - o[0]) * (o[3] - o[1]));
    for (int k = 0; k < n; ++k) {
      const double x = Uniform(rng, o[0], o[2]), y = Uniform(rng, o[1], o[3]);
      if (NearDoor(x, y, 0.8)) continue;
      const int i = Col(x), j = Row(y);
      if (i > 0 && j > 0 && i < b_.cols && j < b_.rows && b_.at(i, j) == kFree)
        b_.at(i, j) = kOccupied;
    }
  }

 private:
  bool NearDoor(double x, double y, double d) const {
    for (const auto& q : doors_)
      if (x > q[0] - d && x < q[2] + d && y > q[1] - d && y < q[3] + d) return true;
    return false;
  }
  Building& b_;
  std::vector<std::array<double, 4>> walls_, doors_, solids_;
};

void Warehouse(Building& b, std::mt19937& rng) {
  const double W = 32.0, H = 52.0, t = 0.2;
  Drawing d(b, W, H, 0.05);
  d.Shell(t);
  // A small office in the south-east corner, the loading floor along the south wall.
  d.VWall(26.0, t, 6.0, 0.1);
  d.HWall(6.0, 26.0, W - t, 0.1);
  d.Door(25.9, 2.0, 26.1, 3.0);
  b.rooms.push_back({26.05, t, W - t, 5.95});
  b.rooms.push_back({t, t, 25.95, 8.0});
  for (int k = 0; k < 7; ++k) {  // pallets on the loading floor
    const double x = Uniform(rng, 1.0, 23.0), y = Uniform(rng, 1.0, 6.0);
    d.Solid(x, y, x + 1.2, y + 1.0);
  }
  // Racks: double rows 2.2 m deep along y, 2.8 m aisles, a cross aisle in the middle.
  const double y0 = 10.0, y1 = H - 3.0, gap0 = 28.0 + Uniform(rng, -1.0, 1.0), gap1 = gap0 + 3.0;
  double x = 3.0;
  for (int k = 0; x + 2.2 < W - 1.5; ++k, x += 5.0) {
    d.Solid(x, y0, x + 2.2, gap0);
    d.Solid(x, gap1, x + 2.2, y1);
    // the aisle west of this rack, both halves
    b.corridors.push_back({x - 2.8, y0, x, y1});
    b.rooms.push_back({x - 2.8, y0, x, gap0});
    b.rooms.push_back({x - 2.8, gap1, x, y1});
  }
  b.corridors.push_back({t, gap0, W - t, gap1});
  b.rooms.push_back({t, y1, W - t, H - t});
  // Pillars between the rack rows' ends and along the walls.
  for (int k = 0; k < 6; ++k) {
    const double px = Uniform(rng, 2.0, 29.0), py = Uniform(rng, 7.0, 9.0);
    d.Solid(px, py, px + 0.4, py + 0.4);
  }
  d.Finish(rng, 0.01);
}

void Office(Building& b, std::mt19937& rng) {
  const double W = 44.0, H = 22.0, t = 0.16, iw = 0.12, door = 0.9;
  Drawing d(b, W, H, 0.04);
  d.Shell(t);
  // Corridors c1 y in [6, 8], c2 y in [14, 16], joined at both ends by x in [t, 2] / [42, W-t].
  d.HWall(6.0, t, W - t, iw);
  d.HWall(16.0, t, W - t, iw);
  d.HWall(8.0, 2.0, 42.0, iw);
  d.HWall(14.0, 2.0, 42.0, iw);
  d.HWall(11.0, 2.0, 42.0, iw);
  d.VWall(2.0, 8.0, 14.0, iw);
  d.VWall(42.0, 8.0, 14.0, iw);
  // The corridor walls 6 and 16 open onto the corridors themselves: cut them where the
  // corridors are (they are the rooms' walls only). Rows of rooms: (y0, y1, door wall y).
  b.corridors = {{t, 6.06, W - t, 7.94},
                 {t, 14.06, W - t, 15.94},
                 {t, 8.06, 1.94, 13.94},
                 {42.06, 8.06, W - t, 13.94}};
  // the end connectors are open to both corridors: the walls at 8 and 14 stop at x = 2 / 42
  struct Row {
    double y0, y1, door_y;
  };
  const Row rows[] = {{t, 6.0, 6.0}, {8.0, 11.0, 8.0}, {11.0, 14.0, 14.0}, {16.0, H - t, 16.0}};
  for (const Row& r : rows) {
    const bool wide = r.y0 < 1 || r.y1 > H - 1;
    const double xa = wide ? t : 2.0, xb = wide ? W - t : 42.0;
    double x = xa;
    while (x < xb - 0.5) {
      double w = Uniform(rng, 3.0, 4.5);
      if (xb - (x + w) < 3.0) w = xb - x;
      const double xe = x + w;
      if (xe < xb - 0.01) d.VWall(xe, r.y0, r.y1, iw);
      const double dx = Uniform(rng, x + 0.4, xe - 0.4 - door);
      d.Door(dx, r.door_y - iw, dx + door, r.door_y + iw);
      b.rooms.push_back({x + iw, r.y0 + iw, xe - iw, r.y1 - iw});
      // A desk against the wall opposite the door.
      const double desk_y = r.door_y == r.y0 ? r.y1 - iw / 2 - 0.7 : r.y0 + iw / 2;
      const double desk_x = Uniform(rng, x + 0.3, xe - 1.7);
      d.Solid(desk_x, desk_y, desk_x + 1.4, desk_y + 0.7);
      x = xe;
    }
  }
  d.Finish(rng, 0.01);
}

void CorridorBuilding(Building& b, std::mt19937& rng) {
  const double W = 72.0, H = 12.0, t = 0.2, iw = 0.1, door = 1.0;
  Drawing d(b, W, H, 0.05);
  d.Shell(t);
  const double c0 = 5.0, c1 = 7.0;  // the corridor: y in [5, 7], the building's length
  d.HWall(c0, t, W - t, iw);
  d.HWall(c1, t, W - t, iw);
  b.corridors.push_back({t, c0 + iw / 2, W - t, c1 - iw / 2});
  for (int side = 0; side < 2; ++side) {
    const double y0 = side ? c1 : t, y1 = side ? H - t : c0, wall_y = side ? c1 : c0;
    double x = t;
    while (x < W - t - 0.5) {
      double w = Uniform(rng, 3.5, 6.0);
      if (W - t - (x + w) < 3.5) w = W - t - x;
      const double xe = x + w;
      if (xe < W - t - 0.01) d.VWall(xe, y0, y1, iw);
      const double dx = Uniform(rng, x + 0.4, xe - 0.4 - door);
      d.Door(dx, wall_y - iw, dx + door, wall_y + iw);
      b.rooms.push_back({x + iw, y0 + iw, xe - iw, y1 - iw});
      if (Uniform(rng, 0, 1) < 0.6) {  // a cupboard against the outer wall
        const double cx = Uniform(rng, x + 0.3, xe - 1.5);
        const double cy = side ? H - t - 0.6 : t;
        d.Solid(cx, cy, cx + 1.2, cy + 0.6);
      }
      x = xe;
    }
  }
  d.Finish(rng, 0.01);
}

void OpenHall(Building& b, std::mt19937& rng) {
  const double W = 36.0, H = 34.0, t = 0.25;
  Drawing d(b, W, H, 0.05);
  d.Shell(t);
  // Pillars on a jittered 8 m lattice, none within 2 m of the middle.
  for (double px = 6.0; px < W - 3.0; px += 8.0)
    for (double py = 5.0; py < H - 3.0; py += 8.0) {
      const double x = px + Uniform(rng, -1.0, 1.0), y = py + Uniform(rng, -1.0, 1.0);
      if (std::hypot(x - W / 2, y - H / 2) < 2.0) continue;
      const double s = Uniform(rng, 0.4, 0.7);
      d.Solid(x - s / 2, y - s / 2, x + s / 2, y + s / 2);
    }
  // Machines and crates along the walls.
  for (int k = 0; k < 8; ++k) {
    const int side = int(rng() % 4);
    const double u = Uniform(rng, 3.0, (side % 2 ? H : W) - 5.0), l = Uniform(rng, 1.0, 2.5);
    if (side == 0) d.Solid(u, t, u + l, t + 1.0);
    if (side == 1) d.Solid(W - t - 1.0, u, W - t, u + l);
    if (side == 2) d.Solid(u, H - t - 1.0, u + l, H - t);
    if (side == 3) d.Solid(t, u, t + 1.0, u + l);
  }
  for (int qx = 0; qx < 2; ++qx)
    for (int qy = 0; qy < 2; ++qy)
      b.rooms.push_back({qx ? W / 2 : t, qy ? H / 2 : t, qx ? W - t : W / 2, qy ? H - t : H / 2});
  d.Finish(rng, 0.004);
}

void House(Building& b, std::mt19937& rng) {
  const double W = 14.0, H = 11.0, t = 0.2, iw = 0.12, door = 0.85;
  Drawing d(b, W, H, 0.03);
  d.Shell(t);
  const double hx0 = 6.0 + Uniform(rng, -0.3, 0.3), hx1 = hx0 + 1.3;  // the hall, along y
  const double ky = 6.0 + Uniform(rng, -0.4, 0.4);                    // living | kitchen
  const double b1 = 4.0 + Uniform(rng, -0.3, 0.3), b3 = 7.0 + Uniform(rng, -0.3, 0.3);
  const double bx = 10.0 + Uniform(rng, -0.4, 0.4);  // bath | bedroom 2
  d.VWall(hx0, t, H - t, iw);
  d.VWall(hx1, t, H - t, iw);
  d.HWall(ky, t, hx0, iw);
  d.HWall(b1, hx1, W - t, iw);
  d.HWall(b3, hx1, W - t, iw);
  d.VWall(bx, b1, b3, iw);
  auto vdoor = [&](double x, double y) { d.Door(x - iw, y, x + iw, y + door); };
  auto hdoor = [&](double x, double y) { d.Door(x, y - iw, x + door, y + iw); };
  vdoor(hx0, 2.5);       // living
  vdoor(hx0, ky + 1.5);  // kitchen
  hdoor(1.2, ky);        // kitchen | living, wide
  d.Door(2.05, ky - iw, 3.3, ky + iw);
  vdoor(hx1, 1.2);       // bedroom 1
  vdoor(hx1, b1 + 0.8);  // bath
  vdoor(hx1, b3 + 1.5);  // bedroom 3
  hdoor(bx + 1.0, b3);   // bedroom 2 from bedroom 3
  b.corridors.push_back({hx0 + iw / 2, t, hx1 - iw / 2, H - t});
  b.rooms = {{t, t, hx0 - iw / 2, ky - iw / 2},
             {t, ky + iw / 2, hx0 - iw / 2, H - t},
             {hx1 + iw / 2, t, W - t, b1 - iw / 2},
             {hx1 + iw / 2, b1 + iw / 2, bx - iw / 2, b3 - iw / 2},
             {bx + iw / 2, b1 + iw / 2, W - t, b3 - iw / 2},
             {hx1 + iw / 2, b3 + iw / 2, W - t, H - t}};
  auto put = [&](double x, double y, double w, double h, double z, const char* what) {
    // Corners on whole centimetres, sizes in whole 5 cm voxels.
    x = std::round(x / 0.01) * 0.01;
    y = std::round(y / 0.01) * 0.01;
    w = std::round(w / 0.05) * 0.05;
    h = std::round(h / 0.05) * 0.05;
    b.furniture.push_back({x, y, x + w, y + h, std::round(z / 0.05) * 0.05, what});
  };
  const double j = Uniform(rng, -0.3, 0.3);
  put(t + 0.05, 0.8 + j, 0.9, 2.2, 0.45, "sofa");
  put(2.2, 1.6 + j, 0.6, 1.0, 0.40, "coffee table");
  put(hx0 - iw / 2 - 0.45, 4.0, 0.4, 1.5, 0.50, "tv stand");
  put(t + 0.05, H - t - 0.65, 3.5, 0.6, 0.90, "counter");
  put(2.0 + j, ky + 1.4, 1.4, 0.9, 0.75, "table");
  put(W - t - 2.05, t + 0.6, 2.0, 1.6, 0.50, "bed");
  put(bx - iw / 2 - 0.85, b3 - iw / 2 - 1.7, 0.75, 1.6, 0.55, "bath tub");
  put(W - t - 2.05, b1 + iw / 2 + 0.8, 2.0, 1.4, 0.50, "bed");
  put(W - t - 2.05, H - t - 1.7, 2.0, 1.6, 0.50, "bed");
  put(hx1 + iw / 2 + 0.6, H - t - 0.55, 1.2, 0.5, 0.75, "desk");
  d.Finish(rng, 0.02);
}

struct Spec {
  const char* name;
  unsigned seed;
  void (*make)(Building&, std::mt19937&);
  const char* what;
};
const Spec kSpecs[] = {
    {"warehouse", 1301, Warehouse, "a 32 x 52 m warehouse: rack rows, long aisles, a cross aisle"},
    {"office", 1302, Office, "a 44 x 22 m office floor: two corridors, rooms off them"},
    {"corridor", 1303, CorridorBuilding, "a 72 x 12 m building along one 2 m corridor"},
    {"open_hall", 1304, OpenHall, "a 36 x 34 m open hall with sparse pillars"},
    {"house", 1305, House, "a 14 x 11 m furnished house (furniture: low voxel objects)"},
};

const Spec& Find(const std::string& name) {
  for (const Spec& s : kSpecs)
    if (name == s.name) return s;
  throw std::invalid_argument("buildings: unknown building '" + name + "'");
}

std::string Num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

bool WritePgm(const std::string& path, int cols, int rows, const std::vector<uint8_t>& gray,
              const std::string& comment) {
  std::ofstream f(path, std::ios::binary);
  f << "P5\n# " << comment << "\n" << cols << " " << rows << "\n255\n";
  f.write(reinterpret_cast<const char*>(gray.data()), std::streamsize(gray.size()));
  if (!f) std::fprintf(stderr, "buildings: cannot write %s\n", path.c_str());
  return bool(f);
}

}  // namespace

const std::vector<std::string>& Names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Spec& s : kSpecs) n.push_back(s.name);
    return n;
  }();
  return names;
}

unsigned DefaultSeed(const std::string& name) { return Find(name).seed; }

Building Make(const std::string& name, unsigned seed) {
  const Spec& s = Find(name);
  Building b;
  b.name = name;
  b.what = s.what;
  b.seed = seed;
  std::mt19937 rng(seed);
  s.make(b, rng);
  return b;
}

bool Write(const Building& b, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  // map_saver's values: 254 free, 0 occupied, 205 unknown (p = 0.196, neither free nor occupied
  // with the usual thresholds 0.196 / 0.65). Row 0 of the image is the top (north).
  std::vector<uint8_t> gray(b.cells.size());
  for (int j = 0; j < b.rows; ++j)
    for (int i = 0; i < b.cols; ++i) {
      const uint8_t c = b.at(i, j);
      gray[size_t(b.rows - 1 - j) * size_t(b.cols) + size_t(i)] = c == kFree       ? 254
                                                                  : c == kOccupied ? 0
                                                                                   : 205;
    }
  if (!WritePgm(dir + "/" + b.name + ".pgm", b.cols, b.rows, gray,
                "CREATOR: ceilsim tools/floorplans buildings " + Num(b.resolution) + " m/pix"))
    return false;
  std::ofstream y(dir + "/" + b.name + ".yaml");
  y << "# " << b.what << " (tools/floorplans buildings, seed " << b.seed
    << "); generated, do not edit.\n"
    << "# " << b.cols << " x " << b.rows << " cells of " << b.resolution << " m, a " << kMargin
    << " m unknown margin around the building\n"
    << "image: " << b.name << ".pgm\nresolution: " << b.resolution << "\norigin: ["
    << Num(b.origin_x) << ", " << Num(b.origin_y)
    << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    << "floor: 0.0\nceiling: 2.5\n";
  if (!b.furniture.empty()) {
    // ceilsim's extension of a map_server file: voxel objects (docs/world.md). One slice image
    // per footprint, repeated for the height in 5 cm voxels.
    const std::string sub = b.name + "_furniture";
    fs::create_directories(dir + "/" + sub, ec);
    y << "objects:\n";
    for (const Box& f : b.furniture) {
      const int nx = int(std::lround((f.x1 - f.x0) / 0.05)),
                ny = int(std::lround((f.y1 - f.y0) / 0.05));
      const int nz = int(std::lround(f.height / 0.05));
      const std::string file = sub + "/" + std::to_string(nx) + "x" + std::to_string(ny) + ".pgm";
      if (!fs::exists(dir + "/" + file) &&
          !WritePgm(dir + "/" + file, nx, ny, std::vector<uint8_t>(size_t(nx) * size_t(ny), 255),
                    "filled"))
        return false;
      y << "  - slices: [";
      for (int k = 0; k < nz; ++k) y << (k ? ", " : "") << file;
      y << "]   # " << f.what << ", " << f.height << " m\n    voxel: 0.05\n    position: ["
        << Num(f.x0) << ", " << Num(f.y0) << ", 0.0]\n";
    }
  }
  if (!y) std::fprintf(stderr, "buildings: cannot write %s/%s.yaml\n", dir.c_str(), b.name.c_str());
  return bool(y);
}

}  // namespace ceilsim::buildings
