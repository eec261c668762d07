#pragma once
// report.html: one self-contained page (no external files) with the sweep's summary and
// results tables and every plot embedded as a base64 PNG data URI.
#include <string>
#include <vector>

#include "ceilsim/sweep/sweep_results.h"

namespace ceilsim::sweep {

// RFC 4648 base64 with padding.
std::string Base64(const std::string& bytes);
std::string HtmlEscape(const std::string& text);

struct ReportImage {
  std::string title;
  std::string png;  // PNG bytes
};
std::string ReportHtml(const std::string& title, const Table& summary, const Table& results,
                       const std::vector<ReportImage>& images);

}  // namespace ceilsim::sweep
