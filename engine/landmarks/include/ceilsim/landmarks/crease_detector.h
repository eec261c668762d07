#pragma once
// ceilsim's own detector: vertical creases (wall corners, convex and concave, and the vertical
// edges of objects) found by fitting a plane to a window on each side of every pixel, with
// border rejection and non-maximum suppression (docs/landmarks.md "Crease detector").
//
// For pixel (u,row): PCA planes (Hoppe et al. 1992) of the windows columns [u-w, u-1] and
// [u+1, u+w], rows [row-h, row+h]. A crease candidate when both windows are complete (no
// invalid pixel) and have no depth jump (Steder et al. 2011: shadow borders are not corners),
// are planar, fold by at least min_angle, the pixel lies on both planes, and the crease line
// n_l x n_r is within max_tilt of the gravity axis. A silhouette candidate when only one side is
// continuous, that side is a planar, upright face seen not too obliquely, and the other side
// lies beyond the face's plane (or has no data). Candidates are thinned to row maxima, chained into
// clusters down the image, and each cluster gives one landmark per height band (points on the
// cluster's fitted line at heights k * band_height along -gravity) or one per cluster.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "ceilsim/core/intrinsics.h"
#include "ceilsim/landmarks/landmark.h"

namespace ceilsim {

struct CreaseOptions {
  int window_cols = 6;        // w: columns in each side window, at least
  // ... and at least this wide on the surface: w = max(window_cols, ceil(window_width f / r)),
  // capped at 32, so that near walls the windows still span more than one 2.5 cm wall step.
  double window_width = 0.1;   // m; 0 = off
  // A side window shrinks (down to min_window_cols) to stop short of a depth jump or a hole,
  // so that a corner next to an occlusion (a door jamb's narrow end face) is still seen.
  int min_window_cols = 3;
  // Largest share of a window that may be dropped-out pixels (sensor dropout is sparse; a
  // window of mostly holes is a border and rejected).
  double max_invalid_fraction = 0.1;
  int window_half_rows = 4;   // h: the windows span 2h+1 rows
  double min_angle = 0.785;   // rad (45 deg): smallest fold between the two face normals
  // Largest RMS distance of a window's points from its plane: planar_rms + planar_rms_r2 * r^2
  // (r = the pixel's range; the r^2 term follows depth noise, Nguyen et al. 2012).
  double planar_rms = 0.004;      // m
  double planar_rms_r2 = 0.0025;  // m per m^2
  // The pixel must lie within edge_pixels pixel footprints (r / f) plus the planar tolerance of
  // both planes; rejects occlusion borders, where the near pixel is far off the far plane.
  double edge_pixels = 3.0;
  // Depth jump between horizontally adjacent window pixels that rejects the pixel.
  double max_jump = 0.05;           // m
  double max_jump_relative = 0.04;  // times the range
  // Gravity in the body frame (level camera: (0,0,-1)). The crease must be within max_tilt of
  // this axis, which rejects wall/floor and wall/ceiling junctions. Zero vector = any direction.
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -1.0);
  double max_tilt = 0.35;     // rad (~20 deg)
  // Silhouettes: a vertical wall face that ends at a jump to something farther (the near side
  // of an occlusion border) is a convex corner whose second face is hidden. The face must be
  // seen at no more than max_incidence from its normal (a curved object's silhouette is grazing).
  bool silhouettes = true;
  double max_incidence = 1.22;  // rad (~70 deg)
  // Columns between a silhouette's face window and its border pixel: with lateral ray jitter
  // the border is ragged by a pixel or two from row to row, and a window that touches it in
  // any of its rows would be rejected. 0 = the window ends at the border pixel.
  int silhouette_gap = 2;
  // Before anything else, a valid pixel that fewer than min_support of its 8 neighbours agree
  // with (range within the jump tolerance) is dropped: flying pixels between two surfaces and
  // rays jittered onto the other surface. 0 = off.
  int min_support = 0;
  // m: pixels further away are not considered: depth noise grows as r^2 and with Kinect noise
  // detections beyond ~6 m were mostly wrong (precision 0.76 -> 0.81 on the tour at 6 m).
  double max_range = 6.0;
  int nms_radius = 4;         // pixels: a candidate must be the best in [u - r, u + r] of its row
  // m: largest sideways step between candidates chained within 3 rows and 3 columns, plus the
  // planar tolerance at the candidate's range
  double cluster_distance = 0.05;
  int min_cluster_rows = 5;   // clusters spanning fewer rows are dropped
  // m: clusters shorter along their line are dropped. Wall corners run floor to ceiling; lower
  // it (e.g. 0.1) to keep the vertical edges of small objects (at some cost in precision
  // under Kinect noise: 0.25 m gave precision 0.79 instead of 0.89 on the tour).
  double min_cluster_length = 0.5;
  double band_height = 0.25;  // m; 0 = one landmark per cluster (at its middle)
  // Skips the two plane fits of a pixel whose side windows provably fold by less than
  // min_angle (docs/landmarks.md "Coplanar windows without a fit"): the same landmarks, fewer
  // eigen solves. Off only to test that.
  bool skip_coplanar = true;
  void Validate(const std::string& what) const;
};

// What the candidate scan did (for tests and benchmarks): pixels whose two side windows were
// both usable, plane fits computed, and pixels whose fits skip_coplanar spared.
struct CreaseStats {
  size_t crease_pixels = 0, fits = 0, coplanar_skips = 0;
};

// Runs on m.range as given (no smoothing). Rows are scanned on `threads` threads (0 = every
// core); the landmarks do not depend on the count.
std::vector<Landmark> DetectCreaseLandmarks(const Measurement& m, const CreaseOptions& options,
                                            int threads = 1, CreaseStats* stats = nullptr);

}  // namespace ceilsim
