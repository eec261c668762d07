#include "ceilsim/sensor/exact_caster.h"

#include <algorithm>
#include <cmath>

namespace ceilsim {

namespace {

// int(std::floor(x)) for |x| < 2^31, without the rounding-mode dance SSE2 needs for floor:
// truncation, minus one where that rounded up (x negative with a fraction).
inline int FloorInt(double x) {
  const int i = int(x);
  return i - (double(i) > x);
}

}  // namespace

ExactCaster::ExactCaster(const World& world, bool accelerate_floor)
    : w_(world), flat_(world.floor_min == world.floor_max), inv_scale_(1.0 / world.scale) {
  // World::Finalize computed the flat-floor clearance (Chebyshev distance from the cells whose
  // floor differs from World::floor, walls and the outside counting as flat).
  if (accelerate_floor && !flat_ && world.flat_floor_clearance.size() == world.wall.size())
    flat_clearance_ = world.flat_floor_clearance.data();
}

bool ExactCaster::StartsFilled(const Eigen::Vector3d& o) const {
  const Eigen::Vector2i c = w_.CellOf(o.x(), o.y());
  if (w_.IsWall(c.x(), c.y())) return true;
  return o.z() <= w_.FloorAt(c.x(), c.y()) || o.z() >= w_.ceiling;
}

WallHit ExactCaster::TraceWalls(double ox, double oy, double dx, double dy, double t_max) const {
  const double s = w_.scale, gx = w_.origin.x(), gy = w_.origin.y();
  int ix = FloorInt((ox - gx) / s), iy = FloorInt((oy - gy) / s);
  if (w_.IsWall(ix, iy)) return {0.0, 2, 0.0, ix, iy, false};
  const int sx = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : 0);
  const int sy = dy > 0.0 ? 1 : (dy < 0.0 ? -1 : 0);
  if (sx == 0 && sy == 0) return {};
  const double inv_dx = 1.0 / dx, inv_dy = 1.0 / dy;
  const int cols = w_.cols;
  const uint16_t* clearance = w_.clearance.data();
  for (;;) {
    // Cells within Chebyshev distance r of (ix, iy) are free: leave that square in one step
    // (r = 0 is the plain cell-by-cell walk).
    const int r = int(clearance[size_t(iy) * cols + ix]) - 1;
    double tx = kNoHit, ty = kNoHit, bx = 0.0, by = 0.0;
    if (sx != 0) {
      bx = gx + double(sx > 0 ? ix + r + 1 : ix - r) * s;
      tx = (bx - ox) * inv_dx;
    }
    if (sy != 0) {
      by = gy + double(sy > 0 ? iy + r + 1 : iy - r) * s;
      ty = (by - oy) * inv_dy;
    }
    WallHit h;
    if (tx < ty) {
      h = {tx, 0, bx, 0, 0, false};
      ix += sx * (r + 1);
      if (r > 0) iy = std::clamp(FloorInt((oy + tx * dy - gy) / s), iy - r, iy + r);
    } else if (ty < tx) {
      h = {ty, 1, by, 0, 0, false};
      iy += sy * (r + 1);
      if (r > 0) ix = std::clamp(FloorInt((ox + ty * dx - gx) / s), ix - r, ix + r);
    } else {
      // Through the square's corner exactly: the corner belongs to all four cells around it,
      // so either side cell being wall stops the ray there (closed walls).
      h = {tx, 0, bx, 0, 0, true};
      const int nx = ix + sx * (r + 1), ny = iy + sy * (r + 1);
      const bool side = w_.IsWall(nx, iy + sy * r) || w_.IsWall(ix + sx * r, ny);
      ix = nx;
      iy = ny;
      if (side) return h.t > t_max ? WallHit{} : h;
    }
    if (h.t > t_max) return {};
    if (w_.IsWall(ix, iy)) {
      h.ix = ix, h.iy = iy;
      h.along = h.axis == 0 ? oy + h.t * dy : ox + h.t * dx;
      h.axis_ray = sx == 0 || sy == 0;
      return h;
    }
  }
}

double ExactCaster::WalkFloor(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  // The part of the ray inside the band [floor_min, floor_max]: outside it no floor is hit
  // (above) or every floor is (below).
  const double oz = o.z(), dz = d.z();
  double t0 = 0.0;
  if (oz > w_.floor_max) {
    if (dz >= 0.0) return kNoHit;
    t0 = (w_.floor_max - oz) / dz;
  }
  const double gx = w_.origin.x(), gy = w_.origin.y();
  if (dz < 0.0) {
    // The common case in one step, with two divisions instead of seven: a descending ray whose
    // floor hit lies in the flat square around its band-entry cell. It returns what the walk
    // (WalkFloorCells) returns, bit for bit (docs/sensor.md "Floor hit in one step"):
    // * t1 = min(t_max, (floor_min - oz) / dz) and every (f - oz) / dz with f >= floor_min is
    //   at most (floor_min - oz) / dz (a correctly rounded division is monotone), so the walk's
    //   tests against t1 are tests against t_max;
    // * the entry cell is the walk's own floor((px - gx) / s) whenever the cell coordinate,
    //   here taken with a multiplication, is more than 1e-9 cells from an integer;
    // * the walk's first square exit t_out is at least tf when the hit point lies inside the
    //   square by 1e-9 cells (1e-11 m; rounding is below 1e-13 m), so it returns tf there.
    // Anything else (near a cell boundary, a wall cell, the hit outside the square) takes the walk.
    // (oz < floor_min only for an origin under every floor: the walk gives t1 < 0 = t0.)
    if (t0 > t_max || oz < w_.floor_min) return kNoHit;
    const double px = o.x() + t0 * d.x(), py = o.y() + t0 * d.y();
    const double qx = (px - gx) * inv_scale_, qy = (py - gy) * inv_scale_;
    const int ix = FloorInt(qx), iy = FloorInt(qy);
    constexpr double kEps = 1e-9;
    if (qx - ix > kEps && qx - ix < 1.0 - kEps && qy - iy > kEps && qy - iy < 1.0 - kEps &&
        !w_.IsWall(ix, iy)) {
      const double f = w_.FloorAt(ix, iy);
      if (oz + t0 * dz <= f) return t0;
      const int r =
          flat_clearance_ ? std::max(0, int(flat_clearance_[size_t(iy) * w_.cols + ix]) - 1) : 0;
      const double tf = (f - oz) / dz;
      const double ex = (o.x() + tf * d.x() - gx) * inv_scale_;
      const double ey = (o.y() + tf * d.y() - gy) * inv_scale_;
      if (ex > ix - r + kEps && ex < ix + r + 1 - kEps && ey > iy - r + kEps &&
          ey < iy + r + 1 - kEps)
        return tf <= t_max ? tf : kNoHit;
    }
  }
  return WalkFloorCells(o, d, t_max);
}

double ExactCaster::WalkFloorCells(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                   double t_max) const {
  const double oz = o.z(), dz = d.z();
  double t0 = 0.0, t1 = t_max;
  if (oz > w_.floor_max) {
    if (dz >= 0.0) return kNoHit;
    t0 = (w_.floor_max - oz) / dz;
  }
  const double s = w_.scale, gx = w_.origin.x(), gy = w_.origin.y();
  if (dz < 0.0) t1 = std::min(t1, (w_.floor_min - oz) / dz);
  if (dz > 0.0) t1 = std::min(t1, (w_.floor_max - oz) / dz);
  if (t0 > t1) return kNoHit;
  const double px = o.x() + t0 * d.x(), py = o.y() + t0 * d.y();
  int ix = FloorInt((px - gx) / s), iy = FloorInt((py - gy) / s);
  const int sx = d.x() > 0.0 ? 1 : (d.x() < 0.0 ? -1 : 0);
  const int sy = d.y() > 0.0 ? 1 : (d.y() < 0.0 ? -1 : 0);
  const double inv_dx = 1.0 / d.x(), inv_dy = 1.0 / d.y();
  double t_in = t0;
  for (;;) {
    if (w_.IsWall(ix, iy)) return kNoHit;  // walls are TraceWalls' business
    // Cells within Chebyshev distance r are all at World::floor: cross that square at once.
    const int r =
        flat_clearance_ ? std::max(0, int(flat_clearance_[size_t(iy) * w_.cols + ix]) - 1) : 0;
    const double tx = sx != 0 ? (gx + double(sx > 0 ? ix + r + 1 : ix - r) * s - o.x()) * inv_dx : kNoHit;
    const double ty = sy != 0 ? (gy + double(sy > 0 ? iy + r + 1 : iy - r) * s - o.y()) * inv_dy : kNoHit;
    const double t_out = std::min(tx, ty);
    const double f = w_.FloorAt(ix, iy);
    if (oz + t_in * dz <= f) return t_in;  // the step's vertical face, at cell entry
    if (dz < 0.0) {
      const double tf = (f - oz) / dz;  // the cell's horizontal surface
      if (tf <= t_out) return tf <= t1 ? tf : kNoHit;
    }
    if (t_out > t1) return kNoHit;
    t_in = std::max(t_in, t_out);
    if (tx < ty) {
      ix += sx * (r + 1);
      if (r > 0) iy = std::clamp(FloorInt((o.y() + tx * d.y() - gy) / s), iy - r, iy + r);
    } else if (ty < tx) {
      iy += sy * (r + 1);
      if (r > 0) ix = std::clamp(FloorInt((o.x() + ty * d.x() - gx) / s), ix - r, ix + r);
    } else {
      ix += sx * (r + 1), iy += sy * (r + 1);
    }
  }
}

std::vector<ExactCaster::FloorRun> ExactCaster::FloorRuns(double ox, double oy, double dx, double dy,
                                                           double t_max) const {
  std::vector<FloorRun> runs;
  const double s = w_.scale, gx = w_.origin.x(), gy = w_.origin.y();
  int ix = int(std::floor((ox - gx) / s)), iy = int(std::floor((oy - gy) / s));
  if (w_.IsWall(ix, iy)) return runs;
  const int sx = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : 0);
  const int sy = dy > 0.0 ? 1 : (dy < 0.0 ? -1 : 0);
  const double inv_dx = 1.0 / dx, inv_dy = 1.0 / dy;
  runs.push_back({WallHit{0.0, 2, 0.0, ix, iy, false}, w_.FloorAt(ix, iy)});
  for (;;) {
    const double bx = sx != 0 ? gx + double(ix + (sx > 0)) * s : 0.0;
    const double by = sy != 0 ? gy + double(iy + (sy > 0)) * s : 0.0;
    const double tx = sx != 0 ? (bx - ox) * inv_dx : kNoHit;
    const double ty = sy != 0 ? (by - oy) * inv_dy : kNoHit;
    WallHit face;
    if (tx < ty) face = {tx, 0, bx, 0, 0, false}, ix += sx;
    else if (ty < tx) face = {ty, 1, by, 0, 0, false}, iy += sy;
    else face = {tx, 0, bx, 0, 0, true}, ix += sx, iy += sy;
    if (face.t > t_max || w_.IsWall(ix, iy)) {
      runs.push_back({face, kNoHit});  // the end of the last run
      return runs;
    }
    const double f = w_.FloorAt(ix, iy);
    if (f != runs.back().floor) runs.push_back({face, f});
  }
}

double ExactCaster::FloorFromRuns(const std::vector<FloorRun>& runs, double column_scale, const Eigen::Vector3d& o,
                                  const Eigen::Vector3d& d, double t_max) const {
  // As WalkFloor: only the part of the ray inside the floor band can meet a floor.
  const double oz = o.z(), dz = d.z();
  double t0 = 0.0, t1 = t_max;
  if (oz > w_.floor_max) {
    if (dz >= 0.0) return kNoHit;
    t0 = (w_.floor_max - oz) / dz;
  }
  if (dz < 0.0) t1 = std::min(t1, (w_.floor_min - oz) / dz);
  if (dz > 0.0) t1 = std::min(t1, (w_.floor_max - oz) / dz);
  if (t0 > t1 || runs.size() < 2) return kNoHit;
  // First run that may hold t0 (searched in the column's parameter, one run of slack).
  const double tc = t0 * column_scale;
  size_t k = size_t(std::upper_bound(runs.begin() + 1, runs.end() - 1, tc,
                                     [](double t, const FloorRun& r) { return t < r.entry.t; }) -
                    runs.begin()) - 1;
  if (k > 0) --k;
  for (; k + 1 < runs.size(); ++k) {
    const double t_out = FaceDistance(runs[k + 1].entry, o, d);
    if (t_out < t0) continue;
    const double t_in = std::max(k == 0 ? 0.0 : FaceDistance(runs[k].entry, o, d), t0);
    const double f = runs[k].floor;
    if (oz + t_in * dz <= f) return t_in;
    if (dz < 0.0) {
      const double tf = (f - oz) / dz;
      if (tf <= t_out) return tf <= t1 ? tf : kNoHit;
    }
    if (t_out > t1) return kNoHit;
  }
  return kNoHit;
}

namespace {

// Slab test (Kay & Kajiya 1986): parameter interval of the ray inside the box, empty if tn > tf.
void Slabs(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
           const Eigen::Vector3d& hi, int dims, double* tn, double* tf) {
  *tn = 0.0;
  *tf = kNoHit;
  for (int a = 0; a < dims; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] >= hi[a]) *tn = kNoHit;
      continue;
    }
    const double inv = 1.0 / d[a];
    double t1 = (lo[a] - o[a]) * inv, t2 = (hi[a] - o[a]) * inv;
    if (t1 > t2) std::swap(t1, t2);
    *tn = std::max(*tn, t1);
    *tf = std::min(*tf, t2);
  }
}

}  // namespace

bool ExactCaster::FootprintCrossed(size_t i, double ox, double oy, double dx, double dy) const {
  const VoxelObject& ob = w_.objects[i];
  double tn, tf;
  Slabs({ox, oy, 0.0}, {dx, dy, 0.0}, ob.position, ob.Max(), 2, &tn, &tf);
  return tn <= tf;
}

double ExactCaster::CastObjects(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  double best = kNoHit;
  for (const VoxelObject& ob : w_.objects) {
    double tn, tf;
    Slabs(o, d, ob.position, ob.Max(), 3, &tn, &tf);
    const double limit = std::min({tf, t_max, best});
    if (tn > limit) continue;
    // 3-D Amanatides & Woo walk from the box entry.
    double t = tn;
    int idx[3], step[3], n[3] = {ob.nx, ob.ny, ob.nz};
    double tnext[3];
    for (int a = 0; a < 3; ++a) {
      const double q = (o[a] + t * d[a] - ob.position[a]) / ob.voxel;
      idx[a] = std::clamp(int(std::floor(q)), 0, n[a] - 1);
      step[a] = d[a] > 0.0 ? 1 : (d[a] < 0.0 ? -1 : 0);
      tnext[a] = step[a] == 0 ? kNoHit
                              : (ob.position[a] + double(idx[a] + (step[a] > 0)) * ob.voxel - o[a]) / d[a];
    }
    for (;;) {
      if (ob.Filled(idx[0], idx[1], idx[2])) {
        best = std::min(best, t);
        break;
      }
      const int a = tnext[0] < tnext[1] ? (tnext[0] < tnext[2] ? 0 : 2) : (tnext[1] < tnext[2] ? 1 : 2);
      t = tnext[a];
      if (t > limit) break;
      idx[a] += step[a];
      if (idx[a] < 0 || idx[a] >= n[a]) break;
      tnext[a] = (ob.position[a] + double(idx[a] + (step[a] > 0)) * ob.voxel - o[a]) / d[a];
    }
  }
  return best <= t_max ? best : kNoHit;
}

double ExactCaster::Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  if (StartsFilled(o)) return 0.0;
  double best = std::min(Planes(o, d), kNoHit);
  if (!w_.objects.empty()) best = std::min(best, CastObjects(o, d, std::min(best, t_max)));
  best = std::min(best, TraceWalls(o.x(), o.y(), d.x(), d.y(), std::min(best, t_max)).t);
  if (!flat_) best = std::min(best, WalkFloor(o, d, std::min(best, t_max)));
  return best <= t_max ? best : kNoHit;
}

}  // namespace ceilsim
