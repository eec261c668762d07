#pragma once
// Analytic range images for the landmark tests: every pixel's RANGE is the exact ray/plane
// (or ray/segment) intersection along the core pinhole ray (CONVENTIONS.md), so the true
// corners are known to the last bit. Test-only: the engine never renders.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "ceilsim/core/intrinsics.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/core/random.h"

namespace ceilsim::test {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Distance along the unit world ray (origin o, direction d) to the first filled point.
using RayCast = std::function<double(const Eigen::Vector3d& o, const Eigen::Vector3d& d)>;

// The plane n.x = b bounds free space {n.x < b}: distance at which the ray leaves it.
inline double Leave(const Eigen::Vector3d& n, double b, const Eigen::Vector3d& o,
                    const Eigen::Vector3d& d) {
  const double nd = n.dot(d);
  return nd > 1e-12 ? (b - n.dot(o)) / nd : kNoHit;
}

// A room bounded by planes n_i.x = b_i, free space the intersection of n_i.x < b_i (a CONCAVE
// corner wherever two walls meet).
struct Plane {
  Eigen::Vector3d n;
  double b;
};
inline RayCast ConvexRoom(std::vector<Plane> planes) {
  return [planes](const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    double t = kNoHit;
    for (const Plane& p : planes) t = std::min(t, Leave(p.n, p.b, o, d));
    return t;
  };
}

// A solid wedge {a1.x >= b1 and a2.x >= b2} (a CONVEX corner) inside a room of planes.
inline RayCast WedgeInRoom(Plane a1, Plane a2, std::vector<Plane> room) {
  const RayCast walls = ConvexRoom(std::move(room));
  return [a1, a2, walls](const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    double enter = 0.0;
    for (const Plane& a : {a1, a2}) {
      const double ad = a.n.dot(d), ao = a.n.dot(o);
      if (ao >= a.b) continue;  // already inside this half-space
      if (ad <= 1e-12) return walls(o, d);
      enter = std::max(enter, (a.b - ao) / ad);
    }
    return std::min(enter, walls(o, d));
  };
}

// A room whose walls are the closed polygon `poly` (counter-clockwise, free space inside)
// between floor and ceiling heights.
inline RayCast PolygonRoom(std::vector<Eigen::Vector2d> poly, double floor, double ceiling) {
  return [poly, floor, ceiling](const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    double t = std::min(Leave({0, 0, -1}, -floor, o, d), Leave({0, 0, 1}, ceiling, o, d));
    for (size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
      const Eigen::Vector2d e = b - a, q = a - o.head<2>();
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const double s = (q.x() * e.y() - q.y() * e.x()) / den;  // along the ray
      const double w = (q.x() * d.y() - q.y() * d.x()) / den;  // along the edge
      if (s > 0.0 && w >= 0.0 && w <= 1.0) t = std::min(t, s);
    }
    return t;
  };
}

// Renders the RANGE image seen from `pose`: 0 where nothing is hit within max_range.
inline Measurement Render(const CameraIntrinsics& K, const Pose& pose, const RayCast& cast) {
  Measurement m{K, ImageF(K.width, K.height, 0.0f)};
  const Eigen::Matrix3d R = pose.Rotation();
  for (int row = 0; row < K.height; ++row)
    for (int u = 0; u < K.width; ++u) {
      const double t = cast(pose.position, R * K.UnitRay(u, row));
      if (t >= K.min_range && t <= K.max_range) m.range.at(u, row) = float(t);
    }
  return m;
}

// Adds seeded Gaussian noise of `sigma` metres to every valid pixel.
inline void AddNoise(Measurement* m, double sigma, uint64_t seed) {
  for (size_t i = 0; i < m->range.data.size(); ++i)
    if (m->range.data[i] > 0.0f)
      m->range.data[i] += float(sigma * Gaussian(seed, 1, i));
}

// Kinect-like corruption by hand (the values of SensorNoise::Kinect, docs/sensor.md), so
// that the landmark tests need no sensor module:
// - lateral jitter: each pixel's ray passes through its centre moved by a seeded Gaussian of
//   sigma_px pixels in u and in row, which makes depth borders ragged from row to row;
inline Measurement RenderJittered(const CameraIntrinsics& K, const Pose& pose, const RayCast& cast,
                                  double sigma_px, uint64_t seed) {
  Measurement m{K, ImageF(K.width, K.height, 0.0f)};
  const Eigen::Matrix3d R = pose.Rotation();
  for (int row = 0; row < K.height; ++row)
    for (int u = 0; u < K.width; ++u) {
      const uint64_t i = uint64_t(row) * uint64_t(K.width) + uint64_t(u);
      const Eigen::Vector3d ray =
          K.Ray(u + sigma_px * Gaussian(seed, 11, i), row + sigma_px * Gaussian(seed, 12, i));
      const double t = cast(pose.position, R * ray.normalized());
      if (t >= K.min_range && t <= K.max_range) m.range.at(u, row) = float(t);
    }
  return m;
}
// - flying pixels: a pixel farther than a 4-neighbour by more than `threshold` is dropped with
//   probability 1/2, else blended uniformly between the two ranges;
inline void AddFlyingPixels(Measurement* m, double threshold, uint64_t seed) {
  const ImageF src = m->range;
  const int W = src.width, H = src.height;
  for (int row = 0; row < H; ++row)
    for (int u = 0; u < W; ++u) {
      const float far = src.at(u, row);
      if (!(far > 0.0f)) continue;
      float near = far;
      for (const auto& [du, dr] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
        if (u + du < 0 || u + du >= W || row + dr < 0 || row + dr >= H) continue;
        const float q = src.at(u + du, row + dr);
        if (q > 0.0f && far - q > threshold) near = std::min(near, q);
      }
      if (near == far) continue;
      const uint64_t i = uint64_t(row) * uint64_t(W) + uint64_t(u);
      m->range.at(u, row) =
          Uniform01(seed, 13, i) < 0.5 ? 0.0f : float(near + Uniform01(seed, 14, i) * (far - near));
    }
}
// - axial Gaussian on depth z, sigma 1.2 mm + 1.9 mm/m^2 (z - 0.4)^2 (Nguyen et al. 2012),
//   disparity quantisation (1/z in steps of 0.00285 /m: 2.6 cm depth steps at 3 m) and 1 %
//   dropout.
inline void AddKinectDepthNoise(Measurement* m, uint64_t seed) {
  const CameraIntrinsics& K = m->intrinsics;
  for (int row = 0; row < K.height; ++row)
    for (int u = 0; u < K.width; ++u) {
      float& r = m->range.at(u, row);
      if (!(r > 0.0f)) continue;
      const uint64_t i = uint64_t(row) * uint64_t(K.width) + uint64_t(u);
      const double cos_axis = K.UnitRay(u, row).x();  // depth = range * cos
      double z = double(r) * cos_axis;
      z += (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4)) * Gaussian(seed, 15, i);
      const double q = 0.00285;
      z = 1.0 / (std::round((1.0 / z) / q) * q);
      r = Uniform01(seed, 16, i) < 0.01 ? 0.0f : float(z / cos_axis);
    }
}

// Horizontal distance from a world point to the vertical line through (x, y).
inline double DistanceToVertical(const Eigen::Vector3d& p, const Eigen::Vector2d& xy) {
  return (p.head<2>() - xy).norm();
}

}  // namespace ceilsim::test
