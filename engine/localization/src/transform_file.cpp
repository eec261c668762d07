#include "ceilsim/localization/transform_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/localization/se3.h"

namespace ceilsim::localization {
namespace {

// Numbers of one line, comments stripped; throws on a token that is not a number.
std::vector<double> Numbers(std::string line, const std::string& where) {
  if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
  for (char& ch : line)
    if (ch == ',' || ch == '\t' || ch == '\r') ch = ' ';
  std::istringstream in(line);
  std::vector<double> out;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(v))
      throw InputError(where + ": '" + token + "' is not a number");
    out.push_back(v);
  }
  return out;
}

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

}  // namespace

Eigen::Isometry3d ReadTransformFile(const std::string& path, const std::string& block) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  size_t first = 0;
  bool named = false;
  for (size_t i = 0; i < lines.size(); ++i)
    if (Trim(lines[i]) == block) {
      first = i + 1;
      named = true;
      break;
    }
  std::vector<double> v;
  for (size_t i = first; i < lines.size() && (!named || v.size() < 16); ++i) {
    if (named && v.empty() && Trim(lines[i]).empty()) continue;
    const std::vector<double> row = Numbers(lines[i], path + ":" + std::to_string(i + 1));
    if (named && row.empty() && !Trim(lines[i]).empty() && Trim(lines[i])[0] != '#') break;
    v.insert(v.end(), row.begin(), row.end());
  }
  if (v.size() != 16)
    throw InputError(path + ": expected 16 numbers" + (named ? " after '" + block + "'" : "") +
                     " (a 4x4 row-major matrix), found " + std::to_string(v.size()));
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[size_t(4 * r + c)];
  if (std::abs(m(3, 0)) > 1e-9 || std::abs(m(3, 1)) > 1e-9 || std::abs(m(3, 2)) > 1e-9 ||
      std::abs(m(3, 3) - 1.0) > 1e-9)
    throw InputError(path + ": last row of the matrix is not 0 0 0 1");
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double err = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > 1e-6 || R.determinant() < 0.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", err);
    throw InputError(path + ": the 3x3 block is not a rotation (|R R^T - I| = " + buf + ")");
  }
  return Orthonormalize(m);
}

std::string FormatTransform(const Eigen::Isometry3d& T) {
  std::string out;
  char buf[64];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof buf, c ? " %.12f" : "%.12f", T.matrix()(r, c));
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace ceilsim::localization
