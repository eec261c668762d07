#include "ceilsim/navigation/ray_vote.h"

#include <algorithm>
#include <cmath>

namespace ceilsim {

RayVote VoteSquare(const std::deque<RayFrame>& frames, const Eigen::Vector2d& lo, double side,
                   double z_lo, double z_hi, double beyond) {
  RayVote v;
  const double x0 = lo.x(), y0 = lo.y(), x1 = x0 + side, y1 = y0 + side;
  for (const RayFrame& f : frames)
    for (const Eigen::Vector3f& p : f.points) {
      if (!p.allFinite() || p.z() < z_lo || p.z() > z_hi) continue;
      if (p.x() < x0 || p.x() >= x1 || p.y() < y0 || p.y() >= y1) continue;
      v.max_hit_z = v.hits == 0 ? p.z() : std::max(v.max_hit_z, p.z());
      ++v.hits;
    }
  if (v.hits == 0) return v;
  for (const RayFrame& f : frames) {
    const double sx = f.sensor.x(), sy = f.sensor.y(), sz = f.sensor.z();
    for (const Eigen::Vector3f& p : f.points) {
      if (!p.allFinite()) continue;
      const double dx = p.x() - sx, dy = p.y() - sy;
      // Quick reject: the segment's box misses the square.
      if (std::max(sx, double(p.x())) < x0 || std::min(sx, double(p.x())) > x1 ||
          std::max(sy, double(p.y())) < y0 || std::min(sy, double(p.y())) > y1)
        continue;
      // Slabs (Kay and Kajiya 1986): the segment's parameters inside the square.
      double t_in = 0.0, t_out = 1e300;
      bool miss = false;
      auto slab = [&](double s, double d, double a, double b) {
        if (std::abs(d) < 1e-12) {
          if (s < a || s > b) miss = true;
          return;
        }
        double ta = (a - s) / d, tb = (b - s) / d;
        if (ta > tb) std::swap(ta, tb);
        t_in = std::max(t_in, ta);
        t_out = std::min(t_out, tb);
      };
      slab(sx, dx, x0, x1);
      slab(sy, dy, y0, y1);
      if (miss || t_in >= t_out || t_out >= 1.0) continue;
      if ((1.0 - t_out) * std::hypot(dx, dy) < beyond) continue;
      const double z = sz + 0.5 * (t_in + t_out) * (double(p.z()) - sz);
      if (z <= v.max_hit_z) ++v.passes;
    }
  }
  return v;
}

}  // namespace ceilsim
