#include "ceilsim/landmarks/landmark_detector.h"

#include "ceilsim/core/error.h"

namespace ceilsim {

DetectorMethod ParseDetectorMethod(const std::string& text, const std::string& what) {
  if (text == "report") return DetectorMethod::kReport;
  if (text == "crease") return DetectorMethod::kCrease;
  throw InputError(what + ": detector '" + text + "' is not one of report, crease");
}

const char* ToString(DetectorMethod m) {
  switch (m) {
    case DetectorMethod::kReport: return "report";
    case DetectorMethod::kCrease: return "crease";
  }
  return "?";
}

void DetectorOptions::Validate(const std::string& what) const {
  smoothing.Validate(what);
  report.Validate(what);
  crease.Validate(what);
}

DetectorOptions DetectorOptions::FaithfulReport() {
  DetectorOptions o;
  o.method = DetectorMethod::kReport;
  o.smoothing = SmoothingOptions{};
  o.report = ReportOptions{};
  return o;
}

std::vector<Landmark> DetectLandmarks(const Measurement& m, const DetectorOptions& options) {
  Measurement smoothed{m.intrinsics, SmoothRange(m.range, options.smoothing, options.threads)};
  switch (options.method) {
    case DetectorMethod::kReport: return DetectReportLandmarks(smoothed, options.report);
    case DetectorMethod::kCrease:
      return DetectCreaseLandmarks(smoothed, options.crease, options.threads);
  }
  return {};
}

}  // namespace ceilsim
