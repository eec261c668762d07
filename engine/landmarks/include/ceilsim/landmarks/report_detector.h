#pragma once
// The Ceilbot student report's corner detector, faithfully, plus the neighbour step and the
// keep-scale option the report proposes (docs/landmarks.md).
//
// Per pixel P with 3D point p: a = unit(p_left - p), b = unit(p_right - p),
// c = unit(p_up - p), d = unit(p_down - p); h = a x b, v = c x d. On a flat surface a = -b so
// h = 0; where the surface bends |h| = sin(angle between a and b). A landmark wherever BOTH
// |h| and |v| exceed the threshold; (h, v) is its descriptor. No non-maximum suppression.
#include <string>
#include <vector>

#include "ceilsim/core/intrinsics.h"
#include "ceilsim/landmarks/landmark.h"

namespace ceilsim {

struct ReportOptions {
  int step = 1;             // neighbours are `step` pixels away (the report used 1)
  bool keep_scale = false;  // use the raw difference vectors: |h| = |a||b| sin, in m^2
  double threshold = 0.5;   // on |h| and |v|: unitless (sin) or m^2 with keep_scale
  void Validate(const std::string& what) const;
};

// Runs on m.range as given (no smoothing); pixels with an invalid neighbour are skipped.
std::vector<Landmark> DetectReportLandmarks(const Measurement& m, const ReportOptions& options);

}  // namespace ceilsim
