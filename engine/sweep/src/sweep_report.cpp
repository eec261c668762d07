#include "ceilsim/sweep/sweep_report.h"

#include <cstdio>
#include <cstdlib>

namespace ceilsim::sweep {
namespace {

// A long number shows 6 significant digits; the full value (as in the CSV) is its tooltip.
std::string HtmlCell(const std::string& c) {
  char* end = nullptr;
  const double v = c.size() > 10 ? std::strtod(c.c_str(), &end) : 0.0;
  if (c.size() <= 10 || end != c.c_str() + c.size()) return "<td>" + HtmlEscape(c) + "</td>";
  char s[32];
  std::snprintf(s, sizeof s, "%.6g", v);
  return "<td title=\"" + c + "\">" + s + "</td>";
}

std::string HtmlTable(const Table& t) {
  std::string s = "<table>\n<tr>";
  for (const std::string& h : t.header) s += "<th>" + HtmlEscape(h) + "</th>";
  s += "</tr>\n";
  for (const auto& row : t.rows) {
    s += "<tr>";
    for (const std::string& c : row) s += HtmlCell(c);
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

}  // namespace

std::string Base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = unsigned((unsigned char)bytes[i]) << 16 |
                       unsigned((unsigned char)bytes[i + 1]) << 8 | (unsigned char)bytes[i + 2];
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = unsigned((unsigned char)bytes[i]) << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v =
        unsigned((unsigned char)bytes[i]) << 16 | unsigned((unsigned char)bytes[i + 1]) << 8;
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

std::string HtmlEscape(const std::string& text) {
  std::string s;
  for (char c : text) {
    switch (c) {
      case '&':
        s += "&amp;";
        break;
      case '<':
        s += "&lt;";
        break;
      case '>':
        s += "&gt;";
        break;
      case '"':
        s += "&quot;";
        break;
      default:
        s += c;
    }
  }
  return s;
}

std::string ReportHtml(const std::string& title, const Table& summary, const Table& results,
                       const std::vector<ReportImage>& images) {
  std::string s =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + HtmlEscape(title) +
      "</title>\n<style>body{font-family:sans-serif;margin:1em}table{border-collapse:collapse;"
      "font-size:12px}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
      "th{background:#eee}img{margin:4px;border:1px solid #ddd}.scroll{overflow:auto;"
      "max-height:40em}</style></head><body>\n<h1>" +
      HtmlEscape(title) + "</h1>\n<h2>Summary over seeds</h2>\n<div class=\"scroll\">" +
      HtmlTable(summary) + "</div>\n<h2>Plots</h2>\n<div>\n";
  for (const ReportImage& im : images)
    s += "<img title=\"" + HtmlEscape(im.title) + "\" alt=\"" + HtmlEscape(im.title) +
         "\" src=\"data:image/png;base64," + Base64(im.png) + "\">\n";
  s += "</div>\n<h2>Runs</h2>\n<div class=\"scroll\">" + HtmlTable(results) +
       "</div>\n</body></html>\n";
  return s;
}

}  // namespace ceilsim::sweep
