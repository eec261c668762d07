#include "ceilsim/sensor/range_camera.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/core/parallel_chunks.h"
#include "ceilsim/sensor/exact_caster.h"
#include "ceilsim/sensor/march_caster.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
  // Items are independent, so the result does not depend on which thread takes which. The
  // threads are the calling thread's kept pool (parallel_chunks.h).
  std::atomic<int> next{0};
  parallel::LocalPool().Run(size_t(t), [&](size_t) {
    for (int i; (i = next.fetch_add(1)) < n;) fn(i);
  });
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

// Where in the image voxel objects can be seen: for each object's box, a rectangle of
// continuous image coordinates (uc, rc) (pixel (u, row)'s centre is (u + 0.5, row + 0.5))
// holding the image of every point of the box in front of the camera, grown by a pixel for
// rounding. A ray whose image point lies outside every rectangle misses every box, so
// CastObjects would return kNoHit for it; skipping the call changes no pixel.
// Each side comes from a plane through the camera centre (docs/sensor.md "Objects behind the
// camera"): in body coordinates q = (x forward, y left, z up), uc >= U for every point of the
// box with x > 0 when (W/2 - U) x - f y >= 0 at its 8 corners (the box is convex), i.e. U is at
// most uc(q) of each corner in front and at least the same expression of each corner behind.
// The tightest such U is the least uc over the front corners, when that is not below the
// greatest over the corners behind; otherwise that side is unbounded. The same for the other
// three sides. A box with every corner behind the camera is never hit; one with a corner on
// the camera plane (|x| <= 1e-6 |q|) is tested at every pixel.
class ObjectWindow {
 public:
  ObjectWindow(const World& world, const Pose& pose, const PixelRays& rays,
               const CameraIntrinsics& K) {
    const Eigen::Matrix3d Rt = rays.R().transpose();
    const double f = rays.focal();
    for (const VoxelObject& ob : world.objects) {
      // Per side: [least over front corners, greatest over corners behind].
      double u_front_lo = kNoHit, u_front_hi = -kNoHit, u_back_lo = kNoHit, u_back_hi = -kNoHit;
      double r_front_lo = kNoHit, r_front_hi = -kNoHit, r_back_lo = kNoHit, r_back_hi = -kNoHit;
      bool front = false, on_plane = false;
      const Eigen::Vector3d lo = ob.position, hi = ob.Max();
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                                     c & 4 ? hi.z() : lo.z());
        const Eigen::Vector3d q = Rt * (corner - pose.position);  // body frame: x forward
        if (std::abs(q.x()) <= 1e-6 * q.norm()) {
          on_plane = true;
          continue;
        }
        const double uc = K.width / 2.0 - f * q.y() / q.x();
        const double rc = K.height / 2.0 - f * q.z() / q.x();
        if (q.x() > 0.0) {
          front = true;
          u_front_lo = std::min(u_front_lo, uc), u_front_hi = std::max(u_front_hi, uc);
          r_front_lo = std::min(r_front_lo, rc), r_front_hi = std::max(r_front_hi, rc);
        } else {
          u_back_lo = std::min(u_back_lo, uc), u_back_hi = std::max(u_back_hi, uc);
          r_back_lo = std::min(r_back_lo, rc), r_back_hi = std::max(r_back_hi, rc);
        }
      }
      if (on_plane) {
        everywhere_ = true;
        continue;
      }
      if (!front) continue;  // wholly behind the camera: no pixel ray meets it
      // Lower side: U = least front value, valid when >= every value behind (none: valid).
      const double u0 = u_front_lo >= u_back_hi ? u_front_lo - 1.0 : -kNoHit;
      const double u1 = u_front_hi <= u_back_lo ? u_front_hi + 1.0 : kNoHit;
      const double r0 = r_front_lo >= r_back_hi ? r_front_lo - 1.0 : -kNoHit;
      const double r1 = r_front_hi <= r_back_lo ? r_front_hi + 1.0 : kNoHit;
      rects_.push_back({u0, u1, r0, r1});
    }
  }
  // Whether a ray through image point (uc, rc) may meet an object's box.
  bool Contains(double uc, double rc) const {
    if (everywhere_) return true;
    for (const Rect& q : rects_)
      if (uc >= q.u0 && uc <= q.u1 && rc >= q.r0 && rc <= q.r1) return true;
    return false;
  }
  bool Empty() const { return !everywhere_ && rects_.empty(); }
  // The rows [*row0, *row1) of pixel column u whose centres (u + 0.5, row + 0.5) Contains
  // may accept (a superset: the union's bounding interval), for an image of H rows.
  void ColumnRows(int u, int H, int* row0, int* row1) const {
    if (everywhere_) {
      *row0 = 0, *row1 = H;
      return;
    }
    double lo = kNoHit, hi = -kNoHit;
    const double uc = u + 0.5;
    for (const Rect& q : rects_)
      if (uc >= q.u0 && uc <= q.u1) lo = std::min(lo, q.r0), hi = std::max(hi, q.r1);
    // rc = row + 0.5 in [lo, hi]  <=>  row in [lo - 0.5, hi - 0.5]
    *row0 = lo > hi ? 0 : int(std::max(0.0, std::floor(lo - 0.5)));
    *row1 = lo > hi ? 0 : int(std::min(double(H), std::floor(hi - 0.5) + 1.0));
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

// The wall faces of every 2-D ray an image can cast, by azimuth (docs/sensor.md "Sharing
// work", lateral noise and "Tilted frames by azimuth"). A ray's wall face depends only on its
// horizontal direction. A ray's key is the diamond angle of that direction turned so that the
// camera's backward azimuth is 0 (the keys of an image do not wrap round). The key range the
// image, grown by `margin` pixels, can reach is cut into buckets narrower than 180 degrees, a
// 2-D ray is traced at each bucket boundary, and a bucket whose boundary rays stop at
// different faces is halved (one more 2-D trace) down to about a pixel's width. By the
// shared-face lemma, every ray whose key lies in a piece whose two boundary rays stop at the
// same face of the same cell (or on the same face line, WallHit::SameFaceLine) stops at that
// face too; a ray in an unresolved piece, or outside the range, is traced on its own.
class AzimuthFaces {
 public:
  struct Piece {
    double end;  // keys up to `end` (from the previous piece's end)
    bool shared;
    WallHit face;
    int bucket = 0;                    // set when the bucket is built
    bool first = false, last = false;  // the bucket's first / last piece
  };

  AzimuthFaces(const World& world, const ExactCaster& caster, const Eigen::Vector3d& o,
               const PixelRays& rays, const CameraIntrinsics& K, double margin)
      : caster_(caster), o_(o) {
    const Eigen::Matrix3d& R = rays.R();
    const int W = K.width, H = K.height;
    const double forward = std::atan2(R(1, 0), R(0, 0));
    c_ = std::cos(forward), s_ = std::sin(forward);
    // Over a rectangle of the image plane the azimuth is extreme at a corner unless the
    // rectangle holds the zenith's or the nadir's image, when every azimuth occurs.
    const double half_w = W / 2.0 + margin, half_h = H / 2.0 + margin, f = rays.focal();
    bool all_round = false;
    for (double up : {1.0, -1.0}) {
      const Eigen::Vector3d v = R.transpose() * Eigen::Vector3d(0.0, 0.0, up);  // body axes
      all_round = all_round || (v.x() > 0.0 && std::abs(f * v.y() / v.x()) <= half_w &&
                                std::abs(f * v.z() / v.x()) <= half_h);
    }
    kmin_ = 0.0, kmax_ = 4.0;
    if (!all_round) {
      kmin_ = 4.0, kmax_ = 0.0;
      for (double a : {-half_w, half_w})
        for (double b : {-half_h, half_h}) {
          const double k = Key(R * Eigen::Vector3d(f, a, b));
          kmin_ = std::min(kmin_, k), kmax_ = std::max(kmax_, k);
        }
    }
    // At least 3 buckets: each at most 4/3 key units wide, under 180 degrees (2 units).
    buckets_ = int(std::min(4096.0, W + 2.0 * margin));
    width_ = (kmax_ - kmin_) / buckets_;
    inv_width_ = width_ > 0.0 ? 1.0 / width_ : 0.0;
    bound_.resize(size_t(buckets_) + 1);
    for (int j = 0; j <= buckets_; ++j) bound_[size_t(j)] = kmin_ + width_ * j;
    bound_[size_t(buckets_)] = kmax_;
    depth_ = int(std::ceil(std::log2(std::max(2, H)))) + 1;  // down to ~ a pixel
    scale_ = world.scale;
    // Buckets are cut into pieces when a ray first needs them, by whichever thread gets there
    // first (the others wait): a bucket's pieces are a pure function of its two boundary keys,
    // so the image does not depend on who built them, and the frame needs no parallel phase
    // of its own. Buckets no ray falls in are never traced.
    pieces_ = std::vector<std::vector<Piece>>(size_t(buckets_));
    state_ = std::vector<std::atomic<int>>(size_t(buckets_));
  }
  AzimuthFaces(const AzimuthFaces&) = delete;
  AzimuthFaces& operator=(const AzimuthFaces&) = delete;

  // Whether every key from piece a's to piece b's lies in a shared piece on one face line
  // (then every ray between stops on that line, at ExactCaster::FaceDistance): the same
  // piece, or a the last piece of its bucket, b the first of its, and each bucket between
  // one shared piece on the line.
  bool SameLine(const Piece* a, const Piece* b) const {
    if (!a || !b) return false;
    if (a == b) return true;
    if (!a->shared || !b->shared || a->face.axis == 2 || a->face.axis != b->face.axis ||
        a->face.coord != b->face.coord)
      return false;
    if (a->bucket > b->bucket) std::swap(a, b);
    if (a->bucket == b->bucket || !a->last || !b->first) return false;
    for (int j = a->bucket + 1; j < b->bucket; ++j) {
      const std::vector<Piece>& list = Bucket(j);
      if (list.size() != 1 || !list[0].shared || list[0].face.axis != a->face.axis ||
          list[0].face.coord != a->face.coord)
        return false;
    }
    return true;
  }

  // The shared piece holding the 3-D ray d's key, or nullptr (vertical ray, outside the key
  // range, or an unresolved piece: trace the ray on its own).
  const Piece* Find(const Eigen::Vector3d& d) const {
    if (d.x() == 0.0 && d.y() == 0.0) return nullptr;
    const double k = Key(d);
    if (!(k >= kmin_ && k <= kmax_ && width_ > 0.0)) return nullptr;
    int j = std::min(buckets_ - 1, int((k - kmin_) * inv_width_));
    while (j > 0 && k < bound_[size_t(j)]) --j;  // now bound[j] <= k <= bound[j + 1]
    while (j + 1 < buckets_ && k > bound_[size_t(j) + 1]) ++j;
    const std::vector<Piece>& list = Bucket(j);
    // Most buckets are one piece; else the first ending at or past k.
    const Piece* piece = list.data();
    if (list.size() > 1)
      piece = &*std::lower_bound(list.begin(), list.end() - 1, k,
                                 [](const Piece& q, double key) { return q.end < key; });
    return piece->shared ? piece : nullptr;
  }

 private:
  double Key(const Eigen::Vector3d& d) const {  // d not vertical
    return DiamondAngle(-(c_ * d.x() + s_ * d.y()), -(c_ * d.y() - s_ * d.x()));
  }
  WallHit TraceKey(double k) const {  // the 2-D ray whose key is k
    const Eigen::Vector2d e = DiamondDirection(k);
    return caster_.TraceWalls(o_.x(), o_.y(), -(c_ * e.x() - s_ * e.y()),
                              -(s_ * e.x() + c_ * e.y()), kNoHit);
  }

  // Bucket j's pieces in key order: a 2-D ray traced at each boundary, a bucket whose
  // boundary rays stop at different faces halved (one more trace) down to depth_ halvings.
  const std::vector<Piece>& Bucket(int j) const {
    std::atomic<int>& state = state_[size_t(j)];
    if (state.load(std::memory_order_acquire) == 2) return pieces_[size_t(j)];
    int idle = 0;
    if (state.compare_exchange_strong(idle, 1, std::memory_order_acq_rel)) {
      std::vector<Piece>& list = pieces_[size_t(j)];
      Split(bound_[size_t(j)], bound_[size_t(j) + 1], TraceKey(bound_[size_t(j)]),
            TraceKey(bound_[size_t(j) + 1]), depth_, &list);
      // Neighbouring shared pieces on one face line become one: ExactCaster::FaceDistance
      // reads only the line (axis, coordinate), so every ray gets the distance it had, and a
      // column's bisection finds more of its rows in one piece.
      size_t kept = 0;
      for (size_t i = 1; i < list.size(); ++i) {
        Piece& last = list[kept];
        const Piece& next = list[i];
        if (last.shared && next.shared && last.face.axis != 2 && next.face.axis == last.face.axis &&
            next.face.coord == last.face.coord)
          last.end = next.end;
        else
          list[++kept] = next;
      }
      if (!list.empty()) list.resize(kept + 1);
      for (size_t i = 0; i < list.size(); ++i)
        list[i].bucket = j, list[i].first = i == 0, list[i].last = i + 1 == list.size();
      state.store(2, std::memory_order_release);
      return list;
    }
    while (state.load(std::memory_order_acquire) != 2) std::this_thread::yield();
    return pieces_[size_t(j)];
  }
  void Split(double k0, double k1, const WallHit& h0, const WallHit& h1, int left,
             std::vector<Piece>* list) const {
    if (h0.SameFace(h1) || h0.SameFaceLine(h1, scale_)) return list->push_back({k1, true, h0});
    const double km = 0.5 * (k0 + k1);
    if (left == 0 || !(km > k0 && km < k1)) return list->push_back({k1, false, WallHit{}});
    const WallHit hm = TraceKey(km);
    Split(k0, km, h0, hm, left - 1, list);
    Split(km, k1, hm, h1, left - 1, list);
  }

  const ExactCaster& caster_;
  Eigen::Vector3d o_;
  double c_ = 1.0, s_ = 0.0;
  double kmin_ = 0.0, kmax_ = 0.0, width_ = 0.0, inv_width_ = 0.0;
  int buckets_ = 1, depth_ = 1;
  double scale_ = 1.0;
  std::vector<double> bound_;
  mutable std::vector<std::vector<Piece>> pieces_;
  mutable std::vector<std::atomic<int>> state_;  // per bucket: 0 not built, 1 building, 2 built
};

// A batch of pixel rays (one image column of a tilted camera, or one row of jittered rays),
// two rays at a time where SSE2 is there (any x86-64):
// the same IEEE operations in the same order as the scalar code (PixelRays::Dir,
// ExactCaster::Planes, ExactCaster::FaceDistance; SSE2 has no fused multiply-add to contract
// into), so the numbers are the scalar ones bit for bit, two divisions and square roots for
// the price of one.
class RayBatch {
 public:
  struct Frame {
    const PixelRays* rays;
    Eigen::Vector3d o;
    double ceiling_gap, floor_gap;  // ceiling - oz, floor_min - oz
    double x_lo, x_hi, y_lo, y_hi;  // the free square around the camera, shrunk
    bool flat;                      // flat floor: Planes includes the floor
    // Height-map floor: the square around the camera's cell where every cell's floor is
    // World::floor (or a wall), shrunk (empty: none), World::floor - oz, oz > floor_max.
    double fx_lo = 0.0, fx_hi = 0.0, fy_lo = 0.0, fy_hi = 0.0, floor_gap0 = 0.0;
    bool above_band = false;
  };
  void Resize(int n) {
    for (std::vector<double>* v : {&dx_, &dy_, &dz_, &plane_, &num_, &den_, &floor_})
      v->resize(size_t(n) + 1);
    free_.resize(size_t(n) + 1);
    has_.resize(size_t(n) + 1);
    floor_done_.resize(size_t(n) + 1);
  }
  // The column's rays, their plane distances, and which may reach a wall before the ceiling or
  // the lowest floor (docs/sensor.md "Rows that need no wall").
  void Rays(const Frame& fr, int u, int H) {
    const PixelRays& rays = *fr.rays;
    const double f = rays.focal(), a = rays.half_width() - (u + 0.5), ffaa = f * f + a * a;
    const double hh = rays.half_height();
    int row = 0;
#if defined(__SSE2__)
    const Eigen::Matrix3d& R = rays.R();
    const __m128d one = _mm_set1_pd(1.0), zero = _mm_setzero_pd(), inf = _mm_set1_pd(kNoHit);
    const __m128d vf = _mm_set1_pd(f), va = _mm_set1_pd(a), vffaa = _mm_set1_pd(ffaa);
    const __m128d vhh = _mm_set1_pd(hh), half = _mm_set1_pd(0.5);
    const __m128d cg = _mm_set1_pd(fr.ceiling_gap), fg = _mm_set1_pd(fr.floor_gap);
    const __m128d ox = _mm_set1_pd(fr.o.x()), oy = _mm_set1_pd(fr.o.y());
    const __m128d xlo = _mm_set1_pd(fr.x_lo), xhi = _mm_set1_pd(fr.x_hi);
    const __m128d ylo = _mm_set1_pd(fr.y_lo), yhi = _mm_set1_pd(fr.y_hi);
    const __m128d flat = fr.flat ? _mm_castsi128_pd(_mm_set1_epi32(-1)) : zero;
    __m128d r[3][3];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) r[i][k] = _mm_set1_pd(R(i, k));
    for (; row + 1 < H; row += 2) {
      const __m128d b = _mm_sub_pd(vhh, _mm_add_pd(_mm_set_pd(double(row + 1), double(row)), half));
      const __m128d inv = _mm_div_pd(one, _mm_sqrt_pd(_mm_add_pd(vffaa, _mm_mul_pd(b, b))));
      const __m128d x = _mm_mul_pd(vf, inv), y = _mm_mul_pd(va, inv), z = _mm_mul_pd(b, inv);
      auto first = [&](int i) {  // (R(i,0) x + R(i,1) y) + R(i,2) z
        return _mm_add_pd(_mm_add_pd(_mm_mul_pd(r[i][0], x), _mm_mul_pd(r[i][1], y)),
                          _mm_mul_pd(r[i][2], z));
      };
      const __m128d dx = first(0), dy = first(1);
      const __m128d dz = _mm_add_pd(_mm_mul_pd(r[2][0], x),
                                    _mm_add_pd(_mm_mul_pd(r[2][1], y), _mm_mul_pd(r[2][2], z)));
      const __m128d inv_dz = _mm_div_pd(one, dz);
      const __m128d up = _mm_mul_pd(cg, inv_dz), down = _mm_mul_pd(fg, inv_dz);
      const __m128d gt = _mm_cmpgt_pd(dz, zero), lt = _mm_cmplt_pd(dz, zero);
      auto select = [](__m128d mask, __m128d a_, __m128d b_) {
        return _mm_or_pd(_mm_and_pd(mask, a_), _mm_andnot_pd(mask, b_));
      };
      const __m128d plane = select(gt, up, select(_mm_and_pd(flat, lt), down, inf));
      const __m128d bound = select(gt, up, select(lt, down, inf));
      const __m128d px = _mm_add_pd(ox, _mm_mul_pd(bound, dx));
      const __m128d py = _mm_add_pd(oy, _mm_mul_pd(bound, dy));
      const __m128d in = _mm_and_pd(_mm_and_pd(_mm_cmpgt_pd(px, xlo), _mm_cmplt_pd(px, xhi)),
                                    _mm_and_pd(_mm_cmpgt_pd(py, ylo), _mm_cmplt_pd(py, yhi)));
      _mm_storeu_pd(&dx_[size_t(row)], dx);
      _mm_storeu_pd(&dy_[size_t(row)], dy);
      _mm_storeu_pd(&dz_[size_t(row)], dz);
      _mm_storeu_pd(&plane_[size_t(row)], plane);
      const int m = _mm_movemask_pd(in);
      free_[size_t(row)] = uint8_t(m & 1);
      free_[size_t(row) + 1] = uint8_t(m >> 1);
    }
#endif
    for (; row < H; ++row) {
      const double b = hh - (row + 0.5);
      const double inv = 1.0 / std::sqrt(ffaa + b * b);
      const Eigen::Vector3d d(rays.Row(0, f * inv, a * inv, b * inv),
                              rays.Row(1, f * inv, a * inv, b * inv),
                              rays.Row(2, f * inv, a * inv, b * inv));
      dx_[size_t(row)] = d.x(), dy_[size_t(row)] = d.y(), dz_[size_t(row)] = d.z();
      const double inv_dz = 1.0 / d.z();
      const double up = fr.ceiling_gap * inv_dz, down = fr.floor_gap * inv_dz;
      plane_[size_t(row)] = d.z() > 0.0 ? up : (fr.flat && d.z() < 0.0 ? down : kNoHit);
      const double bound = d.z() > 0.0 ? up : (d.z() < 0.0 ? down : kNoHit);
      const double px = fr.o.x() + bound * d.x(), py = fr.o.y() + bound * d.y();
      free_[size_t(row)] = px > fr.x_lo && px < fr.x_hi && py > fr.y_lo && py < fr.y_hi;
    }
  }
  // The jittered rays of image row `row`: pixel u's ray is PixelRays::Dir(u + du[u], row +
  // dv[u]), its plane distance ExactCaster::Planes (no free flags).
  void Jittered(const Frame& fr, int row, int W, const double* du, const double* dv) {
    const PixelRays& rays = *fr.rays;
    const double f = rays.focal(), hw = rays.half_width(), hh = rays.half_height();
    int u = 0;
#if defined(__SSE2__)
    const Eigen::Matrix3d& R = rays.R();
    const __m128d one = _mm_set1_pd(1.0), zero = _mm_setzero_pd(), inf = _mm_set1_pd(kNoHit);
    const __m128d vf = _mm_set1_pd(f), vhw = _mm_set1_pd(hw), vhh = _mm_set1_pd(hh);
    const __m128d half = _mm_set1_pd(0.5), vrow = _mm_set1_pd(double(row));
    const __m128d cg = _mm_set1_pd(fr.ceiling_gap), fg = _mm_set1_pd(fr.floor_gap);
    const __m128d flat = fr.flat ? _mm_castsi128_pd(_mm_set1_epi32(-1)) : zero;
    __m128d r[3][3];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) r[i][k] = _mm_set1_pd(R(i, k));
    for (; u + 1 < W; u += 2) {
      const __m128d pu = _mm_add_pd(_mm_set_pd(double(u + 1), double(u)), _mm_loadu_pd(du + u));
      const __m128d pr = _mm_add_pd(vrow, _mm_loadu_pd(dv + u));
      const __m128d a = _mm_sub_pd(vhw, _mm_add_pd(pu, half));
      const __m128d b = _mm_sub_pd(vhh, _mm_add_pd(pr, half));
      const __m128d n2 =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(vf, vf), _mm_mul_pd(a, a)), _mm_mul_pd(b, b));
      const __m128d inv = _mm_div_pd(one, _mm_sqrt_pd(n2));
      const __m128d x = _mm_mul_pd(vf, inv), y = _mm_mul_pd(a, inv), z = _mm_mul_pd(b, inv);
      auto first = [&](int i) {
        return _mm_add_pd(_mm_add_pd(_mm_mul_pd(r[i][0], x), _mm_mul_pd(r[i][1], y)),
                          _mm_mul_pd(r[i][2], z));
      };
      const __m128d dx = first(0), dy = first(1);
      const __m128d dz = _mm_add_pd(_mm_mul_pd(r[2][0], x),
                                    _mm_add_pd(_mm_mul_pd(r[2][1], y), _mm_mul_pd(r[2][2], z)));
      const __m128d inv_dz = _mm_div_pd(one, dz);
      const __m128d gt = _mm_cmpgt_pd(dz, zero), lt = _mm_and_pd(flat, _mm_cmplt_pd(dz, zero));
      const __m128d plane = _mm_or_pd(
          _mm_and_pd(gt, _mm_mul_pd(cg, inv_dz)),
          _mm_andnot_pd(gt,
                        _mm_or_pd(_mm_and_pd(lt, _mm_mul_pd(fg, inv_dz)), _mm_andnot_pd(lt, inf))));
      _mm_storeu_pd(&dx_[size_t(u)], dx);
      _mm_storeu_pd(&dy_[size_t(u)], dy);
      _mm_storeu_pd(&dz_[size_t(u)], dz);
      _mm_storeu_pd(&plane_[size_t(u)], plane);
    }
#endif
    for (; u < W; ++u) {
      const Eigen::Vector3d d = rays.Dir(u + du[u], row + dv[u]);
      dx_[size_t(u)] = d.x(), dy_[size_t(u)] = d.y(), dz_[size_t(u)] = d.z();
      const double inv_dz = 1.0 / d.z();
      plane_[size_t(u)] = d.z() > 0.0 ? fr.ceiling_gap * inv_dz
                                      : (fr.flat && d.z() < 0.0 ? fr.floor_gap * inv_dz : kNoHit);
    }
  }
  Eigen::Vector3d Dir(int row) const {
    return {dx_[size_t(row)], dy_[size_t(row)], dz_[size_t(row)]};
  }
  bool Free(int row) const { return free_[size_t(row)] != 0; }
  // Row `row` stops at face h (nullptr: no face or none needed).
  void SetFace(int row, const WallHit* h, const Eigen::Vector3d& o) {
    const bool has = h && h->t != kNoHit;
    has_[size_t(row)] = has;
    // ExactCaster::FaceDistance = (coord - o[axis]) * (1 / d[axis]), 0 for axis 2.
    num_[size_t(row)] = has && h->axis != 2 ? h->coord - o[h->axis] : 0.0;
    den_[size_t(row)] =
        has && h->axis != 2 ? (h->axis == 0 ? dx_[size_t(row)] : dy_[size_t(row)]) : 1.0;
  }
  // Height-map floor, for rays 0..n-1 of the batch: the floor hit WalkFloor returns, where it
  // can be had without the walk (docs/sensor.md "Floor hits near the camera"): a descending
  // ray whose hit of the plane z = World::floor lies in the flat square around the camera
  // (shrunk by a margin) crosses only flat cells (or walls, whose faces are nearer) from the
  // camera to that point, so WalkFloor returns (floor - oz) / dz for it (from the one-step case
  // or the walk, the same division); a rising ray above the floor band returns kNoHit at once.
  // FloorDone(i) says whether ray i's floor is settled; Floor(i) is then its candidate.
  void FlatFloorNearCamera(const Frame& fr, int n) {
    int i = 0;
#if defined(__SSE2__)
    const __m128d zero = _mm_setzero_pd(), inf = _mm_set1_pd(kNoHit);
    const __m128d gap = _mm_set1_pd(fr.floor_gap0);
    const __m128d ox = _mm_set1_pd(fr.o.x()), oy = _mm_set1_pd(fr.o.y());
    const __m128d xlo = _mm_set1_pd(fr.fx_lo), xhi = _mm_set1_pd(fr.fx_hi);
    const __m128d ylo = _mm_set1_pd(fr.fy_lo), yhi = _mm_set1_pd(fr.fy_hi);
    const __m128d above = fr.above_band ? _mm_castsi128_pd(_mm_set1_epi32(-1)) : zero;
    for (; i + 1 < n; i += 2) {
      const __m128d dz = _mm_loadu_pd(&dz_[size_t(i)]);
      const __m128d t = _mm_div_pd(gap, dz);
      const __m128d px = _mm_add_pd(ox, _mm_mul_pd(t, _mm_loadu_pd(&dx_[size_t(i)])));
      const __m128d py = _mm_add_pd(oy, _mm_mul_pd(t, _mm_loadu_pd(&dy_[size_t(i)])));
      const __m128d in =
          _mm_and_pd(_mm_cmplt_pd(dz, zero),
                     _mm_and_pd(_mm_and_pd(_mm_cmpgt_pd(px, xlo), _mm_cmplt_pd(px, xhi)),
                                _mm_and_pd(_mm_cmpgt_pd(py, ylo), _mm_cmplt_pd(py, yhi))));
      const __m128d rising = _mm_and_pd(above, _mm_cmpge_pd(dz, zero));
      _mm_storeu_pd(&floor_[size_t(i)], _mm_or_pd(_mm_and_pd(in, t), _mm_andnot_pd(in, inf)));
      const int m = _mm_movemask_pd(_mm_or_pd(in, rising));
      floor_done_[size_t(i)] = uint8_t(m & 1);
      floor_done_[size_t(i) + 1] = uint8_t(m >> 1);
    }
#endif
    for (; i < n; ++i) {
      const double dz = dz_[size_t(i)], t = fr.floor_gap0 / dz;
      const double px = fr.o.x() + t * dx_[size_t(i)], py = fr.o.y() + t * dy_[size_t(i)];
      const bool in = dz < 0.0 && px > fr.fx_lo && px < fr.fx_hi && py > fr.fy_lo && py < fr.fy_hi;
      floor_[size_t(i)] = in ? t : kNoHit;
      floor_done_[size_t(i)] = in || (fr.above_band && dz >= 0.0);
    }
  }
  bool FloorDone(int i) const { return floor_done_[size_t(i)] != 0; }
  // best = min(plane, face distance) of each row, into best[row]; with `floors`, also the
  // settled floor candidates of FlatFloorNearCamera (kNoHit where not settled).
  void PlanesAndFaces(int H, double* best, bool floors = false) const {
    int row = 0;
#if defined(__SSE2__)
    const __m128d one = _mm_set1_pd(1.0), inf = _mm_set1_pd(kNoHit);
    for (; row + 1 < H; row += 2) {
      const __m128d t = _mm_mul_pd(_mm_loadu_pd(&num_[size_t(row)]),
                                   _mm_div_pd(one, _mm_loadu_pd(&den_[size_t(row)])));
      const __m128d has = _mm_castsi128_pd(
          _mm_set_epi64x(has_[size_t(row) + 1] ? -1 : 0, has_[size_t(row)] ? -1 : 0));
      const __m128d face = _mm_or_pd(_mm_and_pd(has, t), _mm_andnot_pd(has, inf));
      // std::min(plane, face) = face < plane ? face : plane = minpd(face, plane)
      __m128d b = _mm_min_pd(face, _mm_loadu_pd(&plane_[size_t(row)]));
      if (floors) b = _mm_min_pd(_mm_loadu_pd(&floor_[size_t(row)]), b);
      _mm_storeu_pd(&best[row], b);
    }
#endif
    for (; row < H; ++row) {
      best[row] = plane_[size_t(row)];
      if (has_[size_t(row)])
        best[row] = std::min(best[row], num_[size_t(row)] * (1.0 / den_[size_t(row)]));
      if (floors) best[row] = std::min(best[row], floor_[size_t(row)]);
    }
  }

 private:
  std::vector<double> dx_, dy_, dz_, plane_, num_, den_, floor_;
  std::vector<uint8_t> free_, has_, floor_done_;
};

// The flat square around the camera for RayBatch::FlatFloorNearCamera (height-map floors).
void FlatSquare(const World& world, const Eigen::Vector3d& o, RayBatch::Frame* fr) {
  fr->floor_gap0 = world.floor - o.z();
  fr->above_band = o.z() > world.floor_max;
  fr->fx_lo = fr->fx_hi = fr->fy_lo = fr->fy_hi = 0.0;  // empty
  if (world.flat_floor_clearance.size() != world.wall.size()) return;
  const Eigen::Vector2i cell = world.CellOf(o.x(), o.y());
  const int c = world.flat_floor_clearance[size_t(cell.y()) * world.cols + cell.x()];
  if (c < 1) return;  // the camera's own cell is not flat
  const double margin = 1e-6 * world.scale;
  const double x_lo = world.origin.x() + double(cell.x() - (c - 1)) * world.scale + margin;
  const double x_hi = world.origin.x() + double(cell.x() + c) * world.scale - margin;
  const double y_lo = world.origin.y() + double(cell.y() - (c - 1)) * world.scale + margin;
  const double y_hi = world.origin.y() + double(cell.y() + c) * world.scale - margin;
  if (!(o.x() > x_lo && o.x() < x_hi && o.y() > y_lo && o.y() < y_hi)) return;
  fr->fx_lo = x_lo, fr->fx_hi = x_hi, fr->fy_lo = y_lo, fr->fy_hi = y_hi;
}

// Any pose but a level one (docs/sensor.md "Tilted frames by azimuth"). Each pixel takes its
// wall face from the frame's AzimuthFaces. Down an image column the rays lie in one plane
// through the camera, so their horizontal directions are monotone: where the pieces of two
// rows of a column lie on one face line (AzimuthFaces::SameLine), every row between them stops
// on that line (one key look-up each for a bisection of the rows, not one a row). Rows that cannot reach a wall before the ceiling or
// the lowest floor take no face at all ("Rows that need no wall"): the camera's cell has
// clearance c, so the (2c - 1)-cell square around it holds no wall, and a ray whose 2-D
// footprint up to that bound (the ceiling plane going up, the floor_min plane going down:
// every floor is hit by then) stays inside the square meets a wall face only beyond a nearer
// hit, which min() keeps. Then planes, the face distance (TiltedColumn), objects and the
// floor walk per pixel with ExactCaster::Cast's own formulas: the bytes of casting every ray
// with Cast (min() of the same candidates; each part's limit only drops hits min() would not
// take). Columns go in blocks of kBlock (a cache line of each row per work item).
void RenderTiltedExact(const World& world, const Pose& pose, const CameraIntrinsics& K, int threads,
                       ImageF* out) {
  const ExactCaster caster(world, /*accelerate_floor=*/true);
  const PixelRays rays(pose, K);
  const Eigen::Vector3d o = pose.position;
  if (caster.StartsFilled(o)) return;
  const int W = K.width, H = K.height;
  const AzimuthFaces faces(world, caster, o, rays, K, /*margin=*/1.0);
  const ObjectWindow objects(world, pose, rays, K);
  const bool any_objects = !objects.Empty();
  // The free square around the camera's cell, shrunk by a margin far above rounding.
  RayBatch::Frame fr;
  fr.rays = &rays;
  fr.o = o;
  const Eigen::Vector2i cell = world.CellOf(o.x(), o.y());
  const int c = world.clearance[size_t(cell.y()) * world.cols + cell.x()];  // >= 1: o is free
  const double margin = 1e-6 * world.scale;
  fr.x_lo = world.origin.x() + double(cell.x() - (c - 1)) * world.scale + margin;
  fr.x_hi = world.origin.x() + double(cell.x() + c) * world.scale - margin;
  fr.y_lo = world.origin.y() + double(cell.y() - (c - 1)) * world.scale + margin;
  fr.y_hi = world.origin.y() + double(cell.y() + c) * world.scale - margin;
  if (!(o.x() > fr.x_lo && o.x() < fr.x_hi && o.y() > fr.y_lo && o.y() < fr.y_hi))
    fr.y_hi = fr.y_lo;  // no row skips its wall
  fr.floor_gap = world.floor_min - o.z(), fr.ceiling_gap = world.ceiling - o.z();
  fr.flat = caster.FlatFloor();
  if (!fr.flat) FlatSquare(world, o, &fr);
  constexpr int kBlock = 16;  // 64 bytes of a row
  ParallelFor((W + kBlock - 1) / kBlock, threads, [&](int block) {
    // Per-thread buffers, kept between blocks and frames (no allocation per column).
    thread_local RayBatch column_buffer;
    thread_local std::vector<WallHit> own_buffer;  // rows traced on their own
    thread_local std::vector<int> need_buffer;     // rows that may reach a wall
    thread_local std::vector<const AzimuthFaces::Piece*> piece_buffer;
    thread_local std::vector<double> best_buffer;
    thread_local std::vector<std::pair<int, int>> spans;
    RayBatch& column = column_buffer;
    std::vector<WallHit>& own = own_buffer;
    std::vector<int>& need = need_buffer;
    std::vector<const AzimuthFaces::Piece*>& piece = piece_buffer;
    std::vector<double>& best = best_buffer;
    column.Resize(H);
    own.resize(size_t(H));
    need.resize(size_t(H));
    piece.resize(size_t(H));
    best.resize(size_t(H));
    const int u0 = block * kBlock, u1 = std::min(W, u0 + kBlock);
    for (int u = u0; u < u1; ++u) {
      column.Rays(fr, u, H);
      int n = 0;
      for (int row = 0; row < H; ++row) {
        column.SetFace(row, nullptr, o);
        need[size_t(n)] = row;
        n += !column.Free(row);
      }
      // Key look-ups by bisection of the needed rows.
      auto look = [&](int k) { piece[size_t(k)] = faces.Find(column.Dir(need[size_t(k)])); };
      if (n > 0) look(0);
      if (n > 1) look(n - 1);
      spans.assign(1, {0, n - 1});
      while (n > 2 && !spans.empty()) {
        const auto [k0, k1] = spans.back();
        spans.pop_back();
        if (k1 - k0 <= 1) continue;
        if (faces.SameLine(piece[size_t(k0)], piece[size_t(k1)])) {
          for (int k = k0 + 1; k < k1; ++k) piece[size_t(k)] = piece[size_t(k0)];
          continue;
        }
        const int m = (k0 + k1) / 2;
        look(m);
        spans.push_back({k0, m});
        spans.push_back({m, k1});
      }
      for (int k = 0; k < n; ++k) {
        const int row = need[size_t(k)];
        if (piece[size_t(k)]) {
          column.SetFace(row, &piece[size_t(k)]->face, o);
        } else {
          const Eigen::Vector3d d = column.Dir(row);
          own[size_t(row)] = caster.TraceWalls(o.x(), o.y(), d.x(), d.y(), kNoHit);
          column.SetFace(row, &own[size_t(row)], o);
        }
      }
      if (!fr.flat) column.FlatFloorNearCamera(fr, H);
      column.PlanesAndFaces(H, best.data(), !fr.flat);
      int object_row0 = 0, object_row1 = 0;
      if (any_objects) objects.ColumnRows(u, H, &object_row0, &object_row1);
      for (int row = 0; row < H; ++row) {
        double t = best[size_t(row)];
        if (row >= object_row0 && row < object_row1 && objects.Contains(u + 0.5, row + 0.5))
          t = std::min(t, caster.CastObjects(o, column.Dir(row), std::min(t, K.max_range)));
        if (!fr.flat && !column.FloorDone(row))
          t = std::min(t, caster.WalkFloor(o, column.Dir(row), std::min(t, K.max_range)));
        out->data[size_t(row) * W + u] = Clip(t, K);
      }
    }
  });
}

// Lateral noise with the exact caster (docs/sensor.md "Sharing work", lateral noise). Each
// pixel casts its own jittered ray, so pixels share no column, but a ray's wall face depends
// only on its horizontal direction: AzimuthFaces over the image grown by the jitter (rarely
// more than 4 sigma). Each pixel then takes its planes, objects, distance to its face and
// floor walk as ExactCaster::Cast does, with the same formulas: the bytes of casting every
// jittered ray with Cast (RangeCamera.JitteredSharedFacesEqualPerPixel).
void RenderJitteredExact(const World& world, const Pose& pose, const CameraIntrinsics& K,
                         const SensorNoise& noise, uint64_t frame, int threads, ImageF* out) {
  const ExactCaster caster(world, /*accelerate_floor=*/true);
  const Eigen::Vector3d o = pose.position;
  if (caster.StartsFilled(o)) return;
  const PixelRays rays(pose, K);
  const int W = K.width, H = K.height;
  const double margin = std::ceil(4.0 * noise.lateral_sigma_px) + 1.0;
  const AzimuthFaces faces(world, caster, o, rays, K, margin);
  using Piece = AzimuthFaces::Piece;

  const NoiseStream gu(noise, frame, NoiseStage::kLateralU);
  const NoiseStream gv(noise, frame, NoiseStage::kLateralV);
  const ObjectWindow objects(world, pose, rays, K);
  const bool any_objects = !objects.Empty();
  RayBatch::Frame fr;
  fr.rays = &rays;
  fr.o = o;
  fr.floor_gap = world.floor_min - o.z(), fr.ceiling_gap = world.ceiling - o.z();
  fr.flat = caster.FlatFloor();
  if (!fr.flat) FlatSquare(world, o, &fr);
  // Each row in passes (the jitter; the jittered rays, two at a time; their faces; their
  // distances), so that the long chains of each pixel (hash, square root, divisions) overlap
  // with their neighbours'.
  ParallelFor(H, threads, [&](int row) {
    thread_local RayBatch batch_buffer;
    thread_local std::vector<double> jitter_buffer;  // du for u in [0, W), then dv
    thread_local std::vector<WallHit> own_buffer;
    thread_local std::vector<double> best_buffer;
    RayBatch& batch = batch_buffer;
    std::vector<double>& jitter = jitter_buffer;
    std::vector<WallHit>& own = own_buffer;
    std::vector<double>& best = best_buffer;
    batch.Resize(W);
    jitter.resize(2 * size_t(W));
    own.resize(size_t(W));
    best.resize(size_t(W));
    double* du = jitter.data();
    double* dv = jitter.data() + W;
    const size_t row0 = size_t(row) * W;
    for (int u = 0; u < W; ++u) {
      du[u] = noise.lateral_sigma_px * gu.Gaussian(row0 + u);
      dv[u] = noise.lateral_sigma_px * gv.Gaussian(row0 + u);
    }
    batch.Jittered(fr, row, W, du, dv);
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector3d d = batch.Dir(u);
      const Piece* piece = faces.Find(d);
      if (piece) {
        batch.SetFace(u, &piece->face, o);
      } else {
        own[size_t(u)] = caster.TraceWalls(o.x(), o.y(), d.x(), d.y(), kNoHit);
        batch.SetFace(u, &own[size_t(u)], o);
      }
    }
    if (!fr.flat) batch.FlatFloorNearCamera(fr, W);
    batch.PlanesAndFaces(W, best.data(), !fr.flat);
    for (int u = 0; u < W; ++u) {
      double t = best[size_t(u)];
      // The jittered image point (uc, rc) = (u + du + 0.5, row + dv + 0.5).
      if (any_objects && objects.Contains(u + du[u] + 0.5, row + dv[u] + 0.5))
        t = std::min(t, caster.CastObjects(o, batch.Dir(u), std::min(t, K.max_range)));
      if (!fr.flat && !batch.FloorDone(u))
        t = std::min(t, caster.WalkFloor(o, batch.Dir(u), std::min(t, K.max_range)));
      out->data[row0 + u] = Clip(t, K);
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
    else
      RenderTiltedExact(world, pose, K, options.threads, &out);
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
