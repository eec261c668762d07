#include "ceilsim/sensor/march_caster.h"

#include <algorithm>
#include <cmath>

#include "ceilsim/sensor/exact_caster.h"

namespace ceilsim {

double MarchRay(const World& world, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double max_range, double step) {
  for (long k = 1;; ++k) {
    const double t = double(k) * step;
    if (t > max_range) return 0.0;
    if (world.Occupied(o + t * d)) return t;
  }
}

double MarchCaster::Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range,
                         double step) const {
  const double m = kMargin;
  const double s = w_.scale, gx = w_.origin.x(), gy = w_.origin.y();
  const double inv_dx = 1.0 / d.x(), inv_dy = 1.0 / d.y(), inv_dz = 1.0 / d.z();
  // Where the ray runs within an object's box grown by the margin (samples there are tested,
  // never skipped): the slab test, widened by the margin in t as well.
  struct Span {
    double t0, t1;
  };
  Span spans[8];
  int n_spans = 0;
  bool many_objects = w_.objects.size() > 8;
  if (!many_objects)
    for (const VoxelObject& ob : w_.objects) {
      const Eigen::Vector3d lo = ob.position, hi = ob.Max();
      double t0 = 0.0, t1 = max_range + 1.0;
      for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) {
          if (o[a] < lo[a] - m || o[a] > hi[a] + m) t0 = kNoHit;
          continue;
        }
        double ta = (lo[a] - m - o[a]) / d[a], tb = (hi[a] + m - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
      }
      if (t0 <= t1) spans[n_spans++] = {t0 - m, t1 + m};
    }
  for (long k = 1;;) {
    const double t = double(k) * step;
    if (t > max_range) return 0.0;
    const Eigen::Vector3d p = o + t * d;
    if (w_.Occupied(p)) return t;
    if (many_objects) {  // no skipping past objects' boxes we did not list
      ++k;
      continue;
    }
    // The free box around p: cells within r of p's cell are free and at floor height f.
    const Eigen::Vector2i c = w_.CellOf(p.x(), p.y());
    const size_t ci = size_t(c.y()) * w_.cols + c.x();
    int r = int(w_.clearance[ci]) - 1;
    double f = w_.floor;
    if (w_.floor_min != w_.floor_max) {  // a height map: World::flat_floor_clearance
      const int flat =
          w_.flat_floor_clearance.size() == w_.wall.size() ? w_.flat_floor_clearance[ci] : 0;
      if (flat == 0) {
        r = 0;
        f = w_.FloorAt(c.x(), c.y());
      } else {
        r = std::min(r, flat - 1);
      }
    }
    const double xlo = gx + double(c.x() - r) * s + m, xhi = gx + double(c.x() + r + 1) * s - m;
    const double ylo = gy + double(c.y() - r) * s + m, yhi = gy + double(c.y() + r + 1) * s - m;
    const double zlo = f + m, zhi = w_.ceiling - m;
    // p must lie inside the box with another margin to spare (so its exact ray point does).
    if (!(p.x() > xlo + m && p.x() < xhi - m && p.y() > ylo + m && p.y() < yhi - m &&
          p.z() > zlo + m && p.z() < zhi - m)) {
      ++k;
      continue;
    }
    double exit = kNoHit;
    if (d.x() != 0.0) exit = std::min(exit, ((d.x() > 0.0 ? xhi : xlo) - o.x()) * inv_dx);
    if (d.y() != 0.0) exit = std::min(exit, ((d.y() > 0.0 ? yhi : ylo) - o.y()) * inv_dy);
    if (d.z() != 0.0) exit = std::min(exit, ((d.z() > 0.0 ? zhi : zlo) - o.z()) * inv_dz);
    bool in_span = false;
    for (int j = 0; j < n_spans; ++j) {
      if (t >= spans[j].t0 && t <= spans[j].t1)
        in_span = true;
      else if (spans[j].t0 > t)
        exit = std::min(exit, spans[j].t0);
    }
    if (in_span || !(exit > t)) {
      ++k;
      continue;
    }
    // Every sample with t_k < exit lies in the box: go to the first one at or past it.
    if (exit > max_range) return 0.0;
    long next = long(std::floor(exit / step));
    while (next > k + 1 && double(next - 1) * step >= exit) --next;
    while (double(next) * step < exit) ++next;
    k = std::max(k + 1, next);
  }
}

}  // namespace ceilsim
