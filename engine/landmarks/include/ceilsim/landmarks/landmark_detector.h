#pragma once
// The one entry point: smooth the range image (optional), then run the chosen detector.
#include <string>
#include <vector>

#include "ceilsim/core/intrinsics.h"
#include "ceilsim/landmarks/crease_detector.h"
#include "ceilsim/landmarks/landmark.h"
#include "ceilsim/landmarks/range_smoothing.h"
#include "ceilsim/landmarks/report_detector.h"

namespace ceilsim {

enum class DetectorMethod {
  kReport,  // the Ceilbot report's cross-product detector
  kCrease,  // two-sided plane fits, vertical creases only, non-maximum suppressed
};
DetectorMethod ParseDetectorMethod(const std::string& text, const std::string& what);
const char* ToString(DetectorMethod m);

// The defaults are the recommended detector: kCrease after a 3x3 median that keeps depth jumps
// (docs/landmarks.md has the measured precision and recall). FaithfulReport() is the report's
// detector exactly as the report ran it.
struct DetectorOptions {
  DetectorMethod method = DetectorMethod::kCrease;
  SmoothingOptions smoothing{Smoothing::kMedian, 3, 1.0, 0.1};  // applied first, either method
  ReportOptions report;        // kReport only
  CreaseOptions crease;        // kCrease only
  // Threads for the smoothing and the crease detector's rows (0 = every core); the landmarks
  // do not depend on the count.
  int threads = 0;
  // Throws InputError naming `what` and the field.
  void Validate(const std::string& what) const;
  // kReport, no smoothing, step 1, unit vectors, threshold 0.5.
  static DetectorOptions FaithfulReport();
};

// Landmarks of one measurement, body frame. Pure function of (m, options).
std::vector<Landmark> DetectLandmarks(const Measurement& m, const DetectorOptions& options);

}  // namespace ceilsim
