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

struct DetectorOptions {
  DetectorMethod method = DetectorMethod::kCrease;
  SmoothingOptions smoothing;  // applied first, for either method
  ReportOptions report;        // kReport only
  CreaseOptions crease;        // kCrease only
  // Throws InputError naming `what` and the field.
  void Validate(const std::string& what) const;
};

// Landmarks of one measurement, body frame. Pure function of (m, options).
std::vector<Landmark> DetectLandmarks(const Measurement& m, const DetectorOptions& options);

}  // namespace ceilsim
