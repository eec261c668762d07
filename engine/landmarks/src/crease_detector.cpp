#include "ceilsim/landmarks/crease_detector.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <numeric>

#include "ceilsim/core/error.h"
#include "ceilsim/core/parallel_chunks.h"

namespace ceilsim {

void CreaseOptions::Validate(const std::string& what) const {
  auto fail = [&](const std::string& field, double value, const std::string& need) {
    throw InputError(what + ": crease " + field + " = " + std::to_string(value) +
                     " is invalid (" + need + ")");
  };
  auto finite_nonneg = [](double v) { return v >= 0.0 && std::isfinite(v); };
  if (window_cols < 2 || window_cols > 32) fail("window_cols", window_cols, "2..32 pixels");
  if (!finite_nonneg(window_width)) fail("window_width", window_width, ">= 0 m");
  if (min_window_cols < 2 || min_window_cols > window_cols)
    fail("min_window_cols", min_window_cols, "2..window_cols pixels");
  if (!(max_invalid_fraction >= 0.0 && max_invalid_fraction < 1.0))
    fail("max_invalid_fraction", max_invalid_fraction, "0..1");
  if (!(max_incidence > 0.0 && max_incidence < 1.5708))
    fail("max_incidence", max_incidence, "0..pi/2 rad");
  if (silhouette_gap < 0 || silhouette_gap > 8)
    fail("silhouette_gap", silhouette_gap, "0..8 pixels");
  if (min_support < 0 || min_support > 8) fail("min_support", min_support, "0..8 neighbours");
  if (window_half_rows < 1 || window_half_rows > 16)
    fail("window_half_rows", window_half_rows, "1..16 pixels");
  if (!(min_angle > 0.0 && min_angle < 3.1)) fail("min_angle", min_angle, "0..3.1 rad");
  if (!finite_nonneg(planar_rms)) fail("planar_rms", planar_rms, ">= 0 m");
  if (!finite_nonneg(planar_rms_r2)) fail("planar_rms_r2", planar_rms_r2, ">= 0 m/m^2");
  if (!finite_nonneg(edge_pixels)) fail("edge_pixels", edge_pixels, ">= 0 pixels");
  if (!finite_nonneg(max_jump)) fail("max_jump", max_jump, ">= 0 m");
  if (!finite_nonneg(max_jump_relative)) fail("max_jump_relative", max_jump_relative, ">= 0");
  if (!gravity.allFinite()) fail("gravity", gravity.norm(), "finite");
  if (!(max_tilt >= 0.0 && max_tilt <= 1.5708)) fail("max_tilt", max_tilt, "0..pi/2 rad");
  if (!(max_range > 0.0) || !std::isfinite(max_range)) fail("max_range", max_range, "> 0 m");
  if (nms_radius < 0 || nms_radius > 64) fail("nms_radius", nms_radius, "0..64 pixels");
  if (!(cluster_distance > 0.0) || !std::isfinite(cluster_distance))
    fail("cluster_distance", cluster_distance, "> 0 m");
  if (min_cluster_rows < 1) fail("min_cluster_rows", min_cluster_rows, ">= 1");
  if (!finite_nonneg(min_cluster_length)) fail("min_cluster_length", min_cluster_length, ">= 0 m");
  if (!finite_nonneg(band_height)) fail("band_height", band_height, ">= 0 m");
}

namespace {

// Summed-area table (Crow 1984) of the point moments n, sum p, sum p p^T, so that every
// window's plane fit costs O(1) whatever its size.
struct MomentTable {
  static constexpr int kChannels = 10;
  int width = 0, height = 0;
  std::vector<std::array<double, kChannels>> sums;  // (width+1) x (height+1)

  MomentTable(const std::vector<Eigen::Vector3d>& points, const std::vector<uint8_t>& valid,
              int w, int h)
      : width(w), height(h), sums(size_t(w + 1) * size_t(h + 1)) {
    for (auto& s : sums) s.fill(0.0);
    for (int row = 0; row < h; ++row) {
      std::array<double, kChannels> line{};
      for (int u = 0; u < w; ++u) {
        const size_t i = size_t(row) * size_t(w) + size_t(u);
        if (valid[i]) {
          const Eigen::Vector3d& p = points[i];
          const std::array<double, kChannels> m{1.0,         p.x(),       p.y(),      p.z(),
                                                p.x() * p.x(), p.x() * p.y(), p.x() * p.z(),
                                                p.y() * p.y(), p.y() * p.z(), p.z() * p.z()};
          for (int c = 0; c < kChannels; ++c) line[size_t(c)] += m[size_t(c)];
        }
        auto& out = sums[Index(u + 1, row + 1)];
        const auto& up = sums[Index(u + 1, row)];
        for (int c = 0; c < kChannels; ++c) out[size_t(c)] = up[size_t(c)] + line[size_t(c)];
      }
    }
  }
  size_t Index(int u, int row) const { return size_t(row) * size_t(width + 1) + size_t(u); }
  // Moments over columns [u0, u1], rows [r0, r1] (inclusive).
  std::array<double, kChannels> Box(int u0, int u1, int r0, int r1) const {
    std::array<double, kChannels> s{};
    const auto& a = sums[Index(u1 + 1, r1 + 1)];
    const auto& b = sums[Index(u0, r1 + 1)];
    const auto& c = sums[Index(u1 + 1, r0)];
    const auto& d = sums[Index(u0, r0)];
    for (int k = 0; k < kChannels; ++k)
      s[size_t(k)] = a[size_t(k)] - b[size_t(k)] - c[size_t(k)] + d[size_t(k)];
    return s;
  }
};

// Integer summed-area table for counting flagged pixels in a box.
struct CountTable {
  int width = 0;
  std::vector<int> sums;
  CountTable(const std::vector<uint8_t>& flag, int w, int h)
      : width(w), sums(size_t(w + 1) * size_t(h + 1), 0) {
    for (int row = 0; row < h; ++row) {
      int line = 0;
      for (int u = 0; u < w; ++u) {
        line += flag[size_t(row) * size_t(w) + size_t(u)];
        sums[Index(u + 1, row + 1)] = sums[Index(u + 1, row)] + line;
      }
    }
  }
  size_t Index(int u, int row) const { return size_t(row) * size_t(width + 1) + size_t(u); }
  int Box(int u0, int u1, int r0, int r1) const {
    return sums[Index(u1 + 1, r1 + 1)] - sums[Index(u0, r1 + 1)] - sums[Index(u1 + 1, r0)] +
           sums[Index(u0, r0)];
  }
};

struct Plane {
  Eigen::Vector3d centroid, normal;  // normal faces the camera (origin)
  double rms = 0.0;
};

// Total least-squares plane of a window from its moments: the normal is the eigenvector of the
// smallest eigenvalue of the covariance (Hoppe et al. 1992); sqrt of that eigenvalue is the RMS
// distance of the points from the plane.
Plane FitPlane(const std::array<double, MomentTable::kChannels>& s) {
  const double n = s[0];
  Plane p;
  p.centroid = Eigen::Vector3d(s[1], s[2], s[3]) / n;
  Eigen::Matrix3d C;
  C << s[4], s[5], s[6], s[5], s[7], s[8], s[6], s[8], s[9];
  C = C / n - p.centroid * p.centroid.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);  // closed form (Smith 1961): ~10x faster than the iterative solver
  p.normal = es.eigenvectors().col(0);
  if (p.normal.dot(p.centroid) > 0.0) p.normal = -p.normal;
  p.rms = std::sqrt(std::max(es.eigenvalues()(0), 0.0));
  return p;
}

// Whether two windows' FitPlane normals provably fold by less than `max_fold` (rad), from
// their moments and any unit vector n, without an eigen solve (docs/landmarks.md "Coplanar
// windows without a fit"). For a window's covariance C with eigenvalues l0 <= l1 <= l2 and
// unit eigenvector e0 of l0: q = n^T C n >= l0 (n.e0)^2 + l1 (1 - (n.e0)^2) >= l1 sin^2 t,
// t the angle between n and the line of e0, and c1 (the sum of C's principal 2x2 minors)
// = l0 l1 + l0 l2 + l1 l2 <= q tr + l1 tr gives l1 >= c1 / tr - q, so
// sin^2 t <= q / (c1 / tr - q). FitPlane turns e0 towards the camera (normal . centroid <= 0):
// when n . centroid < 0 and cos t |n . c| > sin t |c| that is the side within t of n. Both
// windows then have normals within t_a and t_b of n, so they fold by at most t_a + t_b.
// Every bound is asked with a wide margin (the gap l1 - l0 at least 1e-6 tr, |n . c| 1e-6 |c|
// beyond the side test, a fold bound 1e-3 rad under max_fold) for the rounding of these sums
// and of the solver.
bool FoldsLess(const std::array<double, MomentTable::kChannels>& a,
               const std::array<double, MomentTable::kChannels>& b, const Eigen::Vector3d& n,
               double max_fold) {
  auto within = [&n](const std::array<double, MomentTable::kChannels>& s, double* angle) {
    const double count = s[0];
    if (!(count >= 3.0)) return false;
    const Eigen::Vector3d c = Eigen::Vector3d(s[1], s[2], s[3]) / count;
    const double xx = s[4] / count - c.x() * c.x(), xy = s[5] / count - c.x() * c.y();
    const double xz = s[6] / count - c.x() * c.z(), yy = s[7] / count - c.y() * c.y();
    const double yz = s[8] / count - c.y() * c.z(), zz = s[9] / count - c.z() * c.z();
    const double tr = xx + yy + zz;
    if (!(tr > 0.0)) return false;
    const double q = std::max(0.0, n.x() * (xx * n.x() + xy * n.y() + xz * n.z()) +
                                       n.y() * (xy * n.x() + yy * n.y() + yz * n.z()) +
                                       n.z() * (xz * n.x() + yz * n.y() + zz * n.z()));
    const double c1 = xx * yy - xy * xy + xx * zz - xz * xz + yy * zz - yz * yz;
    const double l1 = c1 / tr - q;  // a lower bound of the middle eigenvalue
    if (!(l1 - q >= 1e-6 * tr)) return false;
    const double sin2 = q / l1;
    if (!(sin2 < 0.25)) return false;  // t < 30 deg
    const double sin_t = std::sqrt(sin2), cos_t = std::sqrt(1.0 - sin2);
    const double nc = n.dot(c);
    if (!(nc < 0.0 && cos_t * -nc > (sin_t + 1e-6) * c.norm())) return false;
    *angle = std::asin(std::min(1.0, sin_t));
    return true;
  };
  double ta = 0.0, tb = 0.0;
  return within(a, &ta) && within(b, &tb) && ta + tb < max_fold - 1e-3;
}

// Score of a silhouette candidate: the hidden face's fold is unknown; a right angle is typical.
constexpr double kSilhouetteScore = 1.5707963267948966;

struct Candidate {
  int u = 0, row = 0;
  Eigen::Vector3d point, direction;
  Eigen::Vector3d left_normal, right_normal;
  double angle = 0.0;
  bool convex = false;
};

int FindRoot(std::vector<int>& parent, int i) {
  while (parent[size_t(i)] != i) {
    parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
    i = parent[size_t(i)];
  }
  return i;
}

// Drops every valid pixel that fewer than `min_support` of its 8 neighbours agree with (range
// within the jump tolerance): flying pixels blended between two surfaces and rays that the
// lateral jitter threw onto the other surface. Their neighbours on either side stay.
ImageF RemoveUnsupported(const ImageF& range, const CreaseOptions& o) {
  ImageF out = range;
  if (o.min_support <= 0) return out;
  const int W = range.width, H = range.height;
  for (int row = 0; row < H; ++row)
    for (int u = 0; u < W; ++u) {
      const float r = range.at(u, row);
      if (!(r > 0.0f && std::isfinite(r))) continue;
      const double tol = o.max_jump + o.max_jump_relative * r;
      int support = 0;
      for (int dr = -1; dr <= 1; ++dr)
        for (int du = -1; du <= 1; ++du) {
          const int v = u + du, q = row + dr;
          if ((du == 0 && dr == 0) || v < 0 || q < 0 || v >= W || q >= H) continue;
          const float s = range.at(v, q);
          support += s > 0.0f && std::isfinite(s) && std::abs(double(s) - r) <= tol;
        }
      if (support < o.min_support) out.at(u, row) = 0.0f;
    }
  return out;
}

}  // namespace

std::vector<Landmark> DetectCreaseLandmarks(const Measurement& m, const CreaseOptions& o,
                                            int threads, CreaseStats* stats) {
  const ImageF cleaned = RemoveUnsupported(m.range, o);
  const ImageF& range = cleaned;
  const int W = range.width, H = range.height;
  assert(W == m.intrinsics.width && H == m.intrinsics.height);
  const double f = m.intrinsics.Focal();
  const size_t N = size_t(W) * size_t(H);

  std::vector<Eigen::Vector3d> points(N, Eigen::Vector3d::Zero());
  std::vector<uint8_t> valid(N, 0), invalid(N, 0), jump(N, 0);
  for (int row = 0; row < H; ++row)
    for (int u = 0; u < W; ++u) {
      const size_t i = size_t(row) * size_t(W) + size_t(u);
      const float r = range.data[i];
      valid[i] = r > 0.0f && std::isfinite(r);
      invalid[i] = !valid[i];
      // CameraIntrinsics::UnitRay(u, row) with the focal length taken once (the same
      // expression: Ray(u, row).normalized()).
      if (valid[i])
        points[i] = double(r) * Eigen::Vector3d(f, m.intrinsics.width / 2.0 - (u + 0.5),
                                                m.intrinsics.height / 2.0 - (row + 0.5))
                                    .normalized();
    }
  // jump[i]: a depth jump between valid pixel i and the next valid pixel to its right, looking
  // past up to kBridge dropped-out pixels (isolated dropouts must not hide a jump).
  constexpr int kBridge = 2;
  for (int row = 0; row < H; ++row)
    for (int u = 0; u + 1 < W; ++u) {
      const size_t i = size_t(row) * size_t(W) + size_t(u);
      if (!valid[i]) continue;
      for (int k = 1; k <= kBridge + 1 && u + k < W; ++k) {
        if (!valid[i + size_t(k)]) continue;
        const double a = range.data[i], b = range.data[i + size_t(k)];
        jump[i] = std::abs(a - b) > o.max_jump + o.max_jump_relative * std::max(a, b);
        break;
      }
    }
  const MomentTable moments(points, valid, W, H);
  const CountTable invalid_count(invalid, W, H), jump_count(jump, W, H);

  const bool use_gravity = o.gravity.norm() > 0.0;
  const Eigen::Vector3d down = use_gravity ? o.gravity.normalized() : Eigen::Vector3d(0, 0, -1);
  const double min_cos_tilt = std::cos(o.max_tilt);
  const int h = o.window_half_rows;
  constexpr int kMaxWindow = 32;

  // 1. Candidates: every pixel that passes the per-pixel tests. Rows are independent: chunks
  // of rows on any number of threads, each into its own list, joined in row order.
  const Eigen::Vector3d up = -down;
  const double min_cos_incidence = std::cos(o.max_incidence);
  const double max_sin_tilt = std::sin(o.max_tilt);
  const int scan_rows = std::max(0, H - 2 * h);
  constexpr size_t kRowsPerChunk = 8;
  std::vector<std::vector<Candidate>> found_in(
      parallel::ChunkCount(size_t(scan_rows), kRowsPerChunk));
  std::vector<CreaseStats> stats_in(found_in.size());
  parallel::ForEachChunk(
      size_t(scan_rows), kRowsPerChunk, parallel::ResolveThreads(threads),
      [&](size_t chunk, size_t k0, size_t k1) {
        std::vector<Candidate>& candidates = found_in[chunk];
        CreaseStats& counted = stats_in[chunk];
        // The planes of the last windows, by first column: a crease's right window is the left one
        // of the pixel w + 1 columns on, and FitPlane is a pure function of the window's moments.
        struct Fitted {
          int u0 = -1, u1 = -1;
          Plane plane;
        };
        std::array<Fitted, 64> fitted;
        for (int row = h + int(k0); row < h + int(k1); ++row) {
          const int r0 = row - h, r1 = row + h;
          for (Fitted& slot : fitted) slot.u0 = -1;
          // The normal of the row's last fitted window: the n of FoldsLess.
          Eigen::Vector3d last_normal = Eigen::Vector3d::Zero();
          auto fit = [&](int u0, int u1) -> const Plane& {
            Fitted& slot = fitted[size_t(u0) & 63];
            if (slot.u0 != u0 || slot.u1 != u1) {
              slot.u0 = u0, slot.u1 = u1, slot.plane = FitPlane(moments.Box(u0, u1, r0, r1));
              if (slot.plane.normal.allFinite()) last_normal = slot.plane.normal;
              ++counted.fits;
            }
            return slot.plane;
          };
          auto cached = [&](int u0, int u1) {
            const Fitted& slot = fitted[size_t(u0) & 63];
            return slot.u0 == u0 && slot.u1 == u1;
          };
          // A side window of `width` columns starting next to the centre is usable when its pixels
          // and the pairs linking them to the centre hold no invalid pixel and no depth jump.
          // Up to max_invalid_fraction of a window may be dropped-out pixels.
          auto few_invalid = [&](int u0, int u1) {
            return invalid_count.Box(u0, u1, r0, r1) <=
                   int(o.max_invalid_fraction * double((u1 - u0 + 1) * (r1 - r0 + 1)));
          };
          auto clear_left = [&](int u, int width) {
            return u - width >= 0 && few_invalid(u - width, u - 1) &&
                   jump_count.Box(u - width, u - 1, r0, r1) == 0;
          };
          auto clear_right = [&](int u, int width) {
            return u + width < W && few_invalid(u + 1, u + width) &&
                   jump_count.Box(u, u + width - 1, r0, r1) == 0;
          };
          // Widest usable window up to w, or 0 when even min_window_cols is not usable.
          auto widest = [&](auto clear, int u, int w) {
            for (int k = w; k >= o.min_window_cols; --k)
              if (clear(u, k)) return k;
            return 0;
          };
          for (int u = 1; u + 1 < W; ++u) {
            const size_t i = size_t(row) * size_t(W) + size_t(u);
            const double r = range.data[i];
            if (!valid[i] || r > o.max_range) continue;
            if (!valid[i - 1] && !valid[i + 1]) continue;
            const int w = std::min(kMaxWindow,
                                   std::max(o.window_cols, int(std::ceil(o.window_width * f / r))));
            const double planar_tol = o.planar_rms + o.planar_rms_r2 * r * r;
            const double edge_tol = o.edge_pixels * r / f + planar_tol;
            const double jump_tol = o.max_jump + o.max_jump_relative * r;
            const Eigen::Vector3d& p = points[i];
            const int wl = widest(clear_left, u, w), wr = widest(clear_right, u, w);

            Candidate c;
            bool found = false;
            // Both windows provably fold by less than min_angle: no crease here, and the
            // fits would change nothing (FitPlane is a pure function of the window).
            const bool coplanar =
                wl > 0 && wr > 0 && o.skip_coplanar && last_normal.squaredNorm() > 0.5 &&
                !(cached(u - wl, u - 1) && cached(u + 1, u + wr)) &&
                FoldsLess(moments.Box(u - wl, u - 1, r0, r1), moments.Box(u + 1, u + wr, r0, r1),
                          last_normal, o.min_angle);
            counted.crease_pixels += wl > 0 && wr > 0;
            counted.coplanar_skips += coplanar;
            if (wl > 0 && wr > 0 && !coplanar) {
              // A crease: both sides continuous with the centre.
              const Plane left = fit(u - wl, u - 1);
              const Plane right = left.rms <= planar_tol ? fit(u + 1, u + wr) : left;
              const bool planar = left.rms <= planar_tol && right.rms <= planar_tol;
              const double angle =
                  planar ? std::acos(std::clamp(left.normal.dot(right.normal), -1.0, 1.0)) : 0.0;
              Eigen::Vector3d dir = left.normal.cross(right.normal);
              if (planar && angle >= o.min_angle) {
                dir.normalize();
                if (dir.dot(down) > 0.0) dir = -dir;
                const bool upright = !use_gravity || std::abs(dir.dot(down)) >= min_cos_tilt;
                const bool on_both = std::abs(left.normal.dot(p - left.centroid)) <= edge_tol &&
                                     std::abs(right.normal.dot(p - right.centroid)) <= edge_tol;
                if (upright && on_both) {
                  // The point of the crease line (intersection of the two planes) nearest to p.
                  Eigen::Matrix3d A;
                  A.row(0) = left.normal.transpose();
                  A.row(1) = right.normal.transpose();
                  A.row(2) = dir.transpose();
                  const Eigen::Vector3d b(left.normal.dot(left.centroid),
                                          right.normal.dot(right.centroid), dir.dot(p));
                  const Eigen::Vector3d x = A.partialPivLu().solve(b);
                  if ((x - p).norm() <= 2.0 * edge_tol) {
                    c.point = x;
                    c.direction = dir;
                    c.left_normal = left.normal;
                    c.right_normal = right.normal;
                    c.angle = angle;
                    // Concave when each face lies on the camera's side of the other's plane.
                    c.convex = right.normal.dot(left.centroid - x) < 0.0;
                    found = true;
                  }
                }
              }
            }
            if (!found && o.silhouettes) {
              // A silhouette: the surface on one side ends at a jump to something farther (or to no
              // data) on the other. The near side of a jump is the object's edge; the far side is a
              // shadow border and never a corner (Steder et al. 2011).
              // The first valid pixel beyond u in direction `step`, skipping up to kBridge
              // dropouts; u + step when there is none (a hole), -1 when the image ends first.
              auto beyond = [&](int step) {
                int other = u + step;
                while (other >= 0 && other < W && std::abs(other - u) <= kBridge + 1 &&
                       !valid[size_t(row) * size_t(W) + size_t(other)])
                  other += step;
                if (other < 0 || other >= W) return -1;
                return std::abs(other - u) > kBridge + 1 ? u + step : other;
              };
              auto ends = [&](int step) {
                const int other = beyond(step);
                if (other < 0) return false;
                const size_t j = size_t(row) * size_t(W) + size_t(other);
                return !valid[j] || std::abs(range.data[j] - r) > jump_tol;
              };
              const bool ends_right = ends(1), ends_left = ends(-1);
              if (ends_right == ends_left) continue;
              const bool face_left = ends_right;
              const int step = face_left ? 1 : -1;
              const int other = beyond(step);
              // The face window stops silhouette_gap columns short of u (the lateral jitter makes
              // the border ragged from row to row); in u's own row the gap must be on the face too.
              const int g = o.silhouette_gap;
              int a = 0, b = 0;  // face window columns [a, b]
              bool usable = false;
              for (int k = w; k >= o.min_window_cols && !usable; --k) {
                a = face_left ? u - g - k : u + g;
                b = face_left ? u - g : u + g + k;
                if (a < 0 || b >= W) continue;
                usable = few_invalid(a, b) && jump_count.Box(a, b - 1, r0, r1) == 0 &&
                         (g == 0 || (face_left ? jump_count.Box(b, u - 1, row, row)
                                               : jump_count.Box(u, a - 1, row, row)) == 0);
              }
              if (!usable) continue;
              const Plane face = fit(a, b);
              if (face.rms > planar_tol) continue;
              const Eigen::Vector3d ray = m.intrinsics.UnitRay(u, row);
              if (std::abs(face.normal.dot(ray)) < min_cos_incidence) continue;  // grazing
              if (use_gravity && std::abs(face.normal.dot(up)) > max_sin_tilt)
                continue;  // not a wall
              const size_t j = size_t(row) * size_t(W) + size_t(other);
              const Eigen::Vector3d other_ray = m.intrinsics.UnitRay(other, row);
              const double nd = face.normal.dot(other_ray);
              if (valid[j]) {
                if (!(std::abs(range.data[j] - r) > jump_tol)) continue;
                // Farther than the face's plane along the neighbour's ray: the face really ends.
                if (nd < 0.0 &&
                    range.data[j] - face.normal.dot(face.centroid) / nd < 0.5 * jump_tol)
                  continue;
              }
              // The edge lies on the face where the rays of the two pixels part: the ray through
              // their common boundary, to within half a pixel.
              const Eigen::Vector3d boundary = m.intrinsics.Ray(face_left ? u + 0.5 : u - 0.5, row);
              const double bd = face.normal.dot(boundary);
              if (!(bd < 0.0)) continue;
              const Eigen::Vector3d x = (face.normal.dot(face.centroid) / bd) * boundary;
              if ((x - p).norm() > 2.0 * edge_tol) continue;
              Eigen::Vector3d dir = up - up.dot(face.normal) * face.normal;
              if (dir.norm() < 1e-6) continue;
              c.point = x;
              c.direction = dir.normalized();
              c.left_normal = face_left ? face.normal : Eigen::Vector3d::Zero();
              c.right_normal = face_left ? Eigen::Vector3d::Zero() : face.normal;
              c.angle = kSilhouetteScore;
              c.convex = true;
              found = true;
            }
            if (!found) continue;
            c.u = u;
            c.row = row;
            candidates.push_back(c);
          }
        }
      });
  if (stats) {
    *stats = {};
    for (const CreaseStats& c : stats_in) {
      stats->crease_pixels += c.crease_pixels;
      stats->fits += c.fits;
      stats->coplanar_skips += c.coplanar_skips;
    }
  }
  std::vector<Candidate> candidates;
  std::vector<int> at(N, -1);  // candidate index per pixel
  for (const std::vector<Candidate>& list : found_in)
    for (const Candidate& c : list) {
      at[size_t(c.row) * size_t(W) + size_t(c.u)] = int(candidates.size());
      candidates.push_back(c);
    }

  // 2. Non-maximum suppression along the row (ties go to the leftmost).
  std::vector<int> kept_at(N, -1);
  std::vector<int> kept;
  for (int ci = 0; ci < int(candidates.size()); ++ci) {
    const Candidate& c = candidates[size_t(ci)];
    bool best = true;
    for (int du = -o.nms_radius; du <= o.nms_radius && best; ++du) {
      const int v = c.u + du;
      if (du == 0 || v < 0 || v >= W) continue;
      const int other = at[size_t(c.row) * size_t(W) + size_t(v)];
      if (other < 0) continue;
      const double s = candidates[size_t(other)].angle;
      if (s > c.angle || (s == c.angle && du < 0)) best = false;
    }
    if (!best) continue;
    kept_at[size_t(c.row) * size_t(W) + size_t(c.u)] = int(kept.size());
    kept.push_back(ci);
  }

  // 3. Chain the row maxima down the image into clusters (union-find).
  std::vector<int> parent(kept.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (int k = 0; k < int(kept.size()); ++k) {
    const Candidate& a = candidates[size_t(kept[size_t(k)])];
    // Noise makes the crease's refined point wander sideways with the depth noise.
    const double ra = a.point.norm();
    const double side_tol = o.cluster_distance + o.planar_rms + o.planar_rms_r2 * ra * ra;
    for (int dr = 1; dr <= 3; ++dr) {
      const int row = a.row + dr;
      if (row >= H) break;
      for (int du = -3; du <= 3; ++du) {
        const int v = a.u + du;
        if (v < 0 || v >= W) continue;
        const int other = kept_at[size_t(row) * size_t(W) + size_t(v)];
        if (other < 0) continue;
        const Candidate& b = candidates[size_t(kept[size_t(other)])];
        const Eigen::Vector3d d = b.point - a.point;
        const Eigen::Vector3d side = d - d.dot(a.direction) * a.direction;
        if (b.convex != a.convex || side.norm() > side_tol) continue;
        parent[size_t(FindRoot(parent, other))] = FindRoot(parent, k);
      }
    }
  }
  std::vector<std::vector<int>> clusters;  // in order of their first member (row-major)
  std::vector<int> cluster_of(kept.size(), -1);
  for (int k = 0; k < int(kept.size()); ++k) {
    const int root = FindRoot(parent, k);
    if (cluster_of[size_t(root)] < 0) {
      cluster_of[size_t(root)] = int(clusters.size());
      clusters.emplace_back();
    }
    clusters[size_t(cluster_of[size_t(root)])].push_back(kept[size_t(k)]);
  }

  // 4. One landmark per height band (or per cluster) on each cluster's fitted line.
  std::vector<Landmark> out;
  for (const auto& members : clusters) {
    const int rows = candidates[size_t(members.back())].row -
                     candidates[size_t(members.front())].row + 1;
    if (rows < o.min_cluster_rows) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero(), dir = Eigen::Vector3d::Zero();
    for (int ci : members) {
      centroid += candidates[size_t(ci)].point;
      dir += candidates[size_t(ci)].direction;
    }
    centroid /= double(members.size());
    dir.normalize();
    std::vector<int> by_height = members;
    auto height = [&](int ci) { return up.dot(candidates[size_t(ci)].point); };
    std::stable_sort(by_height.begin(), by_height.end(),
                     [&](int a, int b) { return height(a) < height(b); });
    double lo_t = 0.0, hi_t = 0.0;
    for (int ci : members) {
      const double t = (candidates[size_t(ci)].point - centroid).dot(dir);
      lo_t = std::min(lo_t, t);
      hi_t = std::max(hi_t, t);
    }
    const double length = hi_t - lo_t;
    if (length < o.min_cluster_length) continue;
    auto emit = [&](int ci, const Eigen::Vector3d& point) {
      const Candidate& c = candidates[size_t(ci)];
      Landmark l;
      l.u = c.u;
      l.row = c.row;
      l.point = point;
      l.descriptor = {c.left_normal, c.right_normal};
      l.score = c.angle;
      l.direction = dir;
      l.convex = c.convex;
      out.push_back(l);
    };
    auto on_line = [&](const Eigen::Vector3d& p) {
      return Eigen::Vector3d(centroid + (p - centroid).dot(dir) * dir);
    };
    const double climb = up.dot(dir);  // height gained per metre along the line
    int emitted = 0;
    if (o.band_height > 0.0 && climb > 0.1) {
      const double lo = height(by_height.front()), hi = height(by_height.back());
      for (double k = std::ceil(lo / o.band_height); k * o.band_height <= hi; k += 1.0) {
        const double level = k * o.band_height;
        const Eigen::Vector3d p = centroid + ((level - up.dot(centroid)) / climb) * dir;
        int nearest = by_height.front();
        for (int ci : by_height)
          if (std::abs(height(ci) - level) < std::abs(height(nearest) - level)) nearest = ci;
        emit(nearest, p);
        ++emitted;
      }
    }
    if (emitted == 0) {
      const int middle = by_height[(by_height.size() - 1) / 2];
      emit(middle, on_line(candidates[size_t(middle)].point));
    }
  }
  return out;
}

}  // namespace ceilsim
