#include "ceilsim/sensor/range_camera.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/sensor/exact_caster.h"
#include "ceilsim/sensor/march_caster.h"

namespace ceilsim {

CastMethod ParseCastMethod(const std::string& text, const std::string& what) {
  if (text == "exact") return CastMethod::kExact;
  if (text == "march") return CastMethod::kMarch;
  throw InputError(what + ": method '" + text + "' is not one of exact, march");
}

const char* ToString(CastMethod m) { return m == CastMethod::kExact ? "exact" : "march"; }

void CameraOptions::Validate(const std::string& what) const {
  intrinsics.Validate(what);
  if (!(march_step > 0.0) || !std::isfinite(march_step) || march_step > 1.0)
    throw InputError(what + ": march_step = " + std::to_string(march_step) + " is invalid (0 < step <= 1 m)");
  if (threads < 0 || threads > 256)
    throw InputError(what + ": threads = " + std::to_string(threads) + " is invalid (0..256, 0 = all)");
  noise.Validate(what);
}

PixelRays::PixelRays(const Pose& pose, const CameraIntrinsics& K)
    : R_(pose.Rotation()), f_(K.Focal()), half_w_(K.width / 2.0), half_h_(K.height / 2.0) {}

void ParallelFor(int n, int threads, const std::function<void(int)>& fn) {
  int t = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  t = std::min(t, std::max(1, n));
  if (t == 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  // Items are independent, so the result does not depend on which thread takes which.
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i; (i = next.fetch_add(1)) < n;) fn(i);
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < t; ++k) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
}

double CastRay(const World& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
               double max_range, CastMethod method, double march_step) {
  if (method == CastMethod::kMarch) return MarchRay(world, origin, dir, max_range, march_step);
  const double t = ExactCaster(world).Cast(origin, dir, max_range);
  return t == kNoHit ? 0.0 : t;
}

namespace {

float Clip(double t, const CameraIntrinsics& K) {
  return (t <= K.max_range && t >= K.min_range && t > 0.0) ? float(t) : 0.0f;
}

// Where in the image voxel objects can be seen: for each object's box, the rectangle of
// continuous image coordinates (uc, rc) (pixel (u, row)'s centre is (u + 0.5, row + 0.5))
// that holds its 8 corners' projections, grown by a pixel for rounding. A ray whose image
// point lies outside every rectangle misses every box, so CastObjects would return kNoHit for
// it; skipping the call changes no pixel. When a corner is not in front of the camera the
// box's projection is unbounded and every pixel tests it.
class ObjectWindow {
 public:
  ObjectWindow(const World& world, const Pose& pose, const PixelRays& rays,
               const CameraIntrinsics& K) {
    const Eigen::Matrix3d Rt = rays.R().transpose();
    for (const VoxelObject& ob : world.objects) {
      double u0 = kNoHit, u1 = -kNoHit, r0 = kNoHit, r1 = -kNoHit;
      const Eigen::Vector3d lo = ob.position, hi = ob.Max();
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                                     c & 4 ? hi.z() : lo.z());
        const Eigen::Vector3d q = Rt * (corner - pose.position);  // body frame: x forward
        if (!(q.x() > 1e-6 * q.norm())) everywhere_ = true;
        const double uc = K.width / 2.0 - rays.focal() * q.y() / q.x();
        const double rc = K.height / 2.0 - rays.focal() * q.z() / q.x();
        u0 = std::min(u0, uc), u1 = std::max(u1, uc), r0 = std::min(r0, rc), r1 = std::max(r1, rc);
      }
      rects_.push_back({u0 - 1.0, u1 + 1.0, r0 - 1.0, r1 + 1.0});
    }
  }
  // Whether a ray through image point (uc, rc) may meet an object's box.
  bool Contains(double uc, double rc) const {
    if (everywhere_) return true;
    for (const Rect& q : rects_)
      if (uc >= q.u0 && uc <= q.u1 && rc >= q.r0 && rc <= q.r1) return true;
    return false;
  }

 private:
  struct Rect {
    double u0, u1, r0, r1;
  };
  std::vector<Rect> rects_;
  bool everywhere_ = false;
};

// Level camera: every pixel of column u shares the column's horizontal direction, so the wall
// grid is traversed once per column and each pixel only takes the distance to the column's
// wall face, its planes, the floor band and the objects the column's footprint crosses.
void RenderLevelExact(const World& world, const Pose& pose, const CameraIntrinsics& K, int threads,
                      ImageF* out) {
  const ExactCaster caster(world);
  const PixelRays rays(pose, K);
  const Eigen::Vector3d o = pose.position;
  if (caster.StartsFilled(o)) return;
  const int W = K.width, H = K.height;
  // Work items are blocks of kBlock columns, written back row by row (contiguous stores).
  constexpr int kBlock = 8;
  ParallelFor((W + kBlock - 1) / kBlock, threads, [&](int block) {
    std::vector<float> column(static_cast<size_t>(H) * kBlock);
    const int u0 = block * kBlock, u1 = std::min(W, u0 + kBlock);
    for (int u = u0; u < u1; ++u) {
      float* value = column.data() + size_t(u - u0) * H;
      const Eigen::Vector3d dc = rays.R() * Eigen::Vector3d(rays.focal(), W / 2.0 - (u + 0.5), 0.0);
      const double horizontal = std::sqrt(dc.x() * dc.x() + dc.y() * dc.y());
      // A unit pixel ray covers at most max_range horizontally: t_column <= max_range / |dc_xy|.
      const double column_max = K.max_range / horizontal * (1.0 + 1e-9);
      const WallHit wall = caster.TraceWalls(o.x(), o.y(), dc.x(), dc.y(), column_max);
      std::vector<ExactCaster::FloorRun> runs;
      if (!caster.FlatFloor()) runs = caster.FloorRuns(o.x(), o.y(), dc.x(), dc.y(), column_max);
      bool objects = false;
      for (size_t i = 0; i < world.objects.size(); ++i)
        objects = objects || caster.FootprintCrossed(i, o.x(), o.y(), dc.x(), dc.y());
      for (int row = 0; row < H; ++row) {
        double inv_norm;
        const Eigen::Vector3d d = rays.Dir(u, row, &inv_norm);
        double best = caster.Planes(o, d);
        if (objects) best = std::min(best, caster.CastObjects(o, d, std::min(best, K.max_range)));
        if (wall.t != kNoHit) best = std::min(best, ExactCaster::FaceDistance(wall, o, d));
        if (!caster.FlatFloor()) {
          // t along the column's direction dc per t along the unit pixel ray d: |d_xy| / |dc_xy|
          // = (|(f, a)| / |(f, a, b)|) / |(f, a)| (only used to start the run search).
          const double column_scale = inv_norm;
          best = std::min(best, caster.FloorFromRuns(runs, column_scale, o, d, std::min(best, K.max_range)));
        }
        value[row] = Clip(best, K);
      }
    }
    for (int row = 0; row < H; ++row)
      for (int u = u0; u < u1; ++u) out->data[size_t(row) * W + u] = column[size_t(u - u0) * H + row];
  });
}

// Any pose: the pixels of one image column have horizontal directions on one 2-D line, so
// their azimuths are monotone down the column. Trace the end rows; where two traced rows
// stop at the same face of the same cell, every row between them does too (WallHit::SameFace)
// and only takes its distance to that face; elsewhere trace the middle row and recurse.
void RenderColumnsBisect(const World& world, const Pose& pose, const CameraIntrinsics& K, int threads,
                         ImageF* out) {
  const ExactCaster caster(world, /*accelerate_floor=*/true);
  const PixelRays rays(pose, K);
  const Eigen::Vector3d o = pose.position;
  if (caster.StartsFilled(o)) return;
  const int W = K.width, H = K.height;
  const ObjectWindow objects(world, pose, rays, K);
  ParallelFor(W, threads, [&](int u) {
    // Per-thread buffers, kept between columns and frames (no allocation per column).
    thread_local std::vector<WallHit> hit;
    thread_local std::vector<Eigen::Vector3d> dir;
    thread_local std::vector<std::pair<int, int>> spans;
    hit.resize(size_t(H));
    dir.resize(size_t(H));
    for (int row = 0; row < H; ++row) dir[size_t(row)] = rays.Dir(u, row);
    auto trace = [&](int row) {
      const Eigen::Vector3d& d = dir[size_t(row)];
      hit[size_t(row)] = caster.TraceWalls(o.x(), o.y(), d.x(), d.y(), kNoHit);
    };
    trace(0);
    if (H > 1) trace(H - 1);
    spans.assign(1, {0, H - 1});
    while (!spans.empty()) {
      const auto [r0, r1] = spans.back();
      spans.pop_back();
      if (r1 - r0 <= 1) continue;
      if (hit[size_t(r0)].SameFace(hit[size_t(r1)]) ||
          hit[size_t(r0)].SameFaceLine(hit[size_t(r1)], world.scale)) {
        for (int r = r0 + 1; r < r1; ++r) hit[size_t(r)] = hit[size_t(r0)];
        continue;
      }
      const int m = (r0 + r1) / 2;
      trace(m);
      spans.push_back({r0, m});
      spans.push_back({m, r1});
    }
    for (int row = 0; row < H; ++row) {
      const Eigen::Vector3d& d = dir[size_t(row)];
      double best = caster.Planes(o, d);
      if (objects.Contains(u + 0.5, row + 0.5))
        best = std::min(best, caster.CastObjects(o, d, std::min(best, K.max_range)));
      const WallHit& h = hit[size_t(row)];
      if (h.t != kNoHit) best = std::min(best, ExactCaster::FaceDistance(h, o, d));
      if (!caster.FlatFloor())
        best = std::min(best, caster.WalkFloor(o, d, std::min(best, K.max_range)));
      out->data[size_t(row) * W + u] = Clip(best, K);
    }
  });
}

// Diamond angle of the 2-D vector (x, y) != 0: a number in [0, 4) that grows with the angle
// from +x counter-clockwise, one unit a quadrant (monotone like atan2, without the cost).
double DiamondAngle(double x, double y) {
  if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

// A 2-D direction whose diamond angle is p (DiamondAngle's inverse, up to rounding).
Eigen::Vector2d DiamondDirection(double p) {
  const double q = std::floor(p), f = p - q;
  switch (int(q) & 3) {
    case 0:
      return {1.0 - f, f};
    case 1:
      return {-f, 1.0 - f};
    case 2:
      return {f - 1.0, -f};
    default:
      return {f, f - 1.0};
  }
}

// Lateral noise with the exact caster (docs/sensor.md "Sharing work", lateral noise). Each
// pixel casts its own jittered ray, so pixels share no column, but a ray's wall face depends
// only on its horizontal direction. A ray's key is the diamond angle of that direction turned
// so that the camera's backward azimuth is 0 (the keys of an image do not wrap round). The
// key range the image can reach is cut into buckets narrower than 180 degrees, a 2-D ray is
// traced at each bucket boundary, and a bucket whose boundary rays stop at different faces is
// halved (one more 2-D trace) down to about a pixel's width. By the shared-face lemma, every
// ray whose key lies in a piece whose two boundary rays stop at the same face of the same
// cell stops at that face too; a ray in an unresolved piece, or outside the range, is traced
// on its own. Each pixel then takes its planes, objects, distance to its face and floor walk
// as ExactCaster::Cast does, with the same formulas: the bytes of casting every jittered ray
// with Cast (RangeCamera.JitteredSharedFacesEqualPerPixel).
void RenderJitteredExact(const World& world, const Pose& pose, const CameraIntrinsics& K,
                         const SensorNoise& noise, uint64_t frame, int threads, ImageF* out) {
  const ExactCaster caster(world, /*accelerate_floor=*/true);
  const Eigen::Vector3d o = pose.position;
  if (caster.StartsFilled(o)) return;
  const PixelRays rays(pose, K);
  const Eigen::Matrix3d& R = rays.R();
  const int W = K.width, H = K.height;
  const double forward = std::atan2(R(1, 0), R(0, 0));
  const double c = std::cos(forward), s = std::sin(forward);
  auto key_of = [&](const Eigen::Vector3d& d) {  // d not vertical
    return DiamondAngle(-(c * d.x() + s * d.y()), -(c * d.y() - s * d.x()));
  };
  auto trace_key = [&](double k) {  // the 2-D ray whose key is k
    const Eigen::Vector2d e = DiamondDirection(k);
    return caster.TraceWalls(o.x(), o.y(), -(c * e.x() - s * e.y()), -(s * e.x() + c * e.y()),
                             kNoHit);
  };

  // The key range: jitter rarely moves a ray more than 4 sigma, so the image grown by that
  // margin. Over a rectangle of the image plane the azimuth is extreme at a corner unless the
  // rectangle holds the zenith's or the nadir's image, when every azimuth occurs.
  const double margin = std::ceil(4.0 * noise.lateral_sigma_px) + 1.0;
  const double half_w = W / 2.0 + margin, half_h = H / 2.0 + margin, f = rays.focal();
  bool all_round = false;
  for (double up : {1.0, -1.0}) {
    const Eigen::Vector3d v = R.transpose() * Eigen::Vector3d(0.0, 0.0, up);  // body axes
    all_round = all_round || (v.x() > 0.0 && std::abs(f * v.y() / v.x()) <= half_w &&
                              std::abs(f * v.z() / v.x()) <= half_h);
  }
  double kmin = 0.0, kmax = 4.0;
  if (!all_round) {
    kmin = 4.0, kmax = 0.0;
    for (double a : {-half_w, half_w})
      for (double b : {-half_h, half_h}) {
        const double k = key_of(R * Eigen::Vector3d(f, a, b));
        kmin = std::min(kmin, k), kmax = std::max(kmax, k);
      }
  }
  // At least 3 buckets: each at most 4/3 key units wide, under 180 degrees (2 units).
  const int buckets = int(std::min(4096.0, W + 2.0 * margin));
  const double width = (kmax - kmin) / buckets;
  std::vector<double> bound(size_t(buckets) + 1);
  for (int j = 0; j <= buckets; ++j) bound[size_t(j)] = kmin + width * j;
  bound[size_t(buckets)] = kmax;
  std::vector<WallHit> bound_hit(bound.size());
  ParallelFor(int(bound.size()), threads,
              [&](int j) { bound_hit[size_t(j)] = trace_key(bound[size_t(j)]); });
  // Pieces of each bucket in key order: keys up to `end` (from the previous piece's end) stop
  // at `face` when `shared`, else each ray there is traced on its own.
  struct Piece {
    double end;
    bool shared;
    WallHit face;
  };
  const int depth = int(std::ceil(std::log2(std::max(2, H)))) + 1;  // down to ~ a pixel
  std::vector<std::vector<Piece>> pieces(static_cast<size_t>(buckets));
  std::function<void(double, double, const WallHit&, const WallHit&, int, std::vector<Piece>*)>
      split = [&](double k0, double k1, const WallHit& h0, const WallHit& h1, int left,
                  std::vector<Piece>* list) {
        if (h0.SameFace(h1) || h0.SameFaceLine(h1, world.scale))
          return list->push_back({k1, true, h0});
        const double km = 0.5 * (k0 + k1);
        if (left == 0 || !(km > k0 && km < k1)) return list->push_back({k1, false, WallHit{}});
        const WallHit hm = trace_key(km);
        split(k0, km, h0, hm, left - 1, list);
        split(km, k1, hm, h1, left - 1, list);
      };
  ParallelFor(buckets, threads, [&](int j) {
    split(bound[size_t(j)], bound[size_t(j) + 1], bound_hit[size_t(j)], bound_hit[size_t(j) + 1],
          depth, &pieces[size_t(j)]);
  });

  const NoiseStream gu(noise, frame, NoiseStage::kLateralU);
  const NoiseStream gv(noise, frame, NoiseStage::kLateralV);
  const ObjectWindow objects(world, pose, rays, K);
  const double inv_width = width > 0.0 ? 1.0 / width : 0.0;
  // Each row in three passes (the jittered rays; their faces; their distances), so that the
  // long chains of each pixel (hash, square root, divisions) overlap with their neighbours'.
  ParallelFor(H, threads, [&](int row) {
    thread_local std::vector<Eigen::Vector3d> dir;
    thread_local std::vector<Eigen::Vector2d> at;  // the jittered image point (uc, rc)
    thread_local std::vector<const Piece*> piece_of;
    dir.resize(size_t(W));
    at.resize(size_t(W));
    piece_of.resize(size_t(W));
    const size_t row0 = size_t(row) * W;
    for (int u = 0; u < W; ++u) {
      const double du = noise.lateral_sigma_px * gu.Gaussian(row0 + u);
      const double dv = noise.lateral_sigma_px * gv.Gaussian(row0 + u);
      dir[size_t(u)] = rays.Dir(u + du, row + dv);
      at[size_t(u)] = {u + du + 0.5, row + dv + 0.5};
    }
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector3d& d = dir[size_t(u)];
      const Piece* piece = nullptr;
      if (d.x() != 0.0 || d.y() != 0.0) {
        const double k = key_of(d);
        if (k >= kmin && k <= kmax && width > 0.0) {
          int j = std::min(buckets - 1, int((k - kmin) * inv_width));
          while (j > 0 && k < bound[size_t(j)]) --j;  // now bound[j] <= k <= bound[j + 1]
          while (j + 1 < buckets && k > bound[size_t(j) + 1]) ++j;
          const std::vector<Piece>& list = pieces[size_t(j)];
          piece = list.data();  // most buckets are one piece; else the first ending at or past k
          if (list.size() > 1)
            piece = &*std::lower_bound(list.begin(), list.end() - 1, k,
                                       [](const Piece& q, double key) { return q.end < key; });
        }
      }
      piece_of[size_t(u)] = piece && piece->shared ? piece : nullptr;
    }
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector3d& d = dir[size_t(u)];
      const Piece* piece = piece_of[size_t(u)];
      const WallHit h = piece ? piece->face : caster.TraceWalls(o.x(), o.y(), d.x(), d.y(), kNoHit);
      double best = caster.Planes(o, d);
      if (objects.Contains(at[size_t(u)].x(), at[size_t(u)].y()))
        best = std::min(best, caster.CastObjects(o, d, std::min(best, K.max_range)));
      if (h.t != kNoHit) best = std::min(best, ExactCaster::FaceDistance(h, o, d));
      if (!caster.FlatFloor())
        best = std::min(best, caster.WalkFloor(o, d, std::min(best, K.max_range)));
      out->data[row0 + u] = Clip(best, K);
    }
  });
}

}  // namespace

ImageF RenderRangePerPixel(const World& world, const Pose& pose, const CameraOptions& options) {
  const CameraIntrinsics& K = options.intrinsics;
  ImageF out(K.width, K.height, 0.0f);
  const PixelRays rays(pose, K);
  if (options.method == CastMethod::kMarch) {
    const MarchCaster marcher(world);  // MarchRay's result for every ray, bit for bit
    ParallelFor(K.height, options.threads, [&](int row) {
      for (int u = 0; u < K.width; ++u)
        out.data[size_t(row) * K.width + u] =
            Clip(marcher.Cast(pose.position, rays.Dir(u, row), K.max_range, options.march_step), K);
    });
    return out;
  }
  const ExactCaster caster(world, /*accelerate_floor=*/true);
  ParallelFor(K.height, options.threads, [&](int row) {
    for (int u = 0; u < K.width; ++u)
      out.data[size_t(row) * K.width + u] =
          Clip(caster.Cast(pose.position, rays.Dir(u, row), K.max_range), K);
  });
  return out;
}

ImageF RenderRangeExact(const World& world, const Pose& pose, const CameraOptions& options) {
  const CameraIntrinsics& K = options.intrinsics;
  if (options.method == CastMethod::kExact) {
    ImageF out(K.width, K.height, 0.0f);
    if (PixelRays(pose, K).Level()) RenderLevelExact(world, pose, K, options.threads, &out);
    else RenderColumnsBisect(world, pose, K, options.threads, &out);
    return out;
  }
  return RenderRangePerPixel(world, pose, options);
}

ImageF RenderRange(const World& world, const Pose& pose, const CameraOptions& options, uint64_t frame) {
  const SensorNoise& noise = options.noise;
  if (!noise.AnyOn()) return RenderRangeExact(world, pose, options);
  const CameraIntrinsics& K = options.intrinsics;
  ImageF range;
  if (noise.lateral) {
    // Lateral noise moves the point where the ray leaves the pixel, so each pixel is re-cast
    // through its jittered position (needs the world: done here, not in ApplyImageNoise).
    range = ImageF(K.width, K.height, 0.0f);
    if (options.method == CastMethod::kExact) {
      RenderJitteredExact(world, pose, K, noise, frame, options.threads, &range);
    } else {
      const PixelRays rays(pose, K);
      const MarchCaster marcher(world);
      const NoiseStream gu(noise, frame, NoiseStage::kLateralU);
      const NoiseStream gv(noise, frame, NoiseStage::kLateralV);
      ParallelFor(K.height, options.threads, [&](int row) {
        for (int u = 0; u < K.width; ++u) {
          const uint64_t index = uint64_t(row) * uint64_t(K.width) + uint64_t(u);
          const double du = noise.lateral_sigma_px * gu.Gaussian(index);
          const double dv = noise.lateral_sigma_px * gv.Gaussian(index);
          const Eigen::Vector3d d = rays.Dir(u + du, row + dv);
          range.data[index] =
              Clip(marcher.Cast(pose.position, d, K.max_range, options.march_step), K);
        }
      });
    }
  } else {
    range = RenderRangeExact(world, pose, options);
  }
  ApplyImageNoise(K, noise, frame, &range, options.threads);
  return range;
}

}  // namespace ceilsim
