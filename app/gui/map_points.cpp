#include "gui/map_points.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "ceilsim/core/random.h"

namespace ceilsim::gui {

namespace {
// Position quantised to 1 mm and hashed; uniform in [0, 1).
double PointHash(const Eigen::Vector3d& p) {
  const auto q = [](double v) { return uint64_t(int64_t(std::llround(v * 1000.0))); };
  return double(Hash3(q(p.x()), q(p.y()), q(p.z())) >> 11) * 0x1.0p-53;
}
}  // namespace

bool KeepPoint(const Eigen::Vector3d& p, double fraction) { return fraction >= 1.0 || PointHash(p) < fraction; }

float SigmaConfidence(double sigma) {
  if (!(sigma > 0)) return 0.0f;
  return float(std::clamp(std::log(0.03 / sigma) / std::log(30.0), 0.0, 1.0));
}

DisplayPoints MakeDisplayPoints(const std::vector<MapPoint>& points, size_t max_points,
                                bool with_normals, double normal_radius) {
  DisplayPoints d;
  d.total = points.size();
  const double fraction = points.size() <= max_points ? 1.0 : double(max_points) / points.size();
  d.xyz.reserve(std::min(points.size(), max_points + max_points / 8) * 3);
  float zmin = 1e30f, zmax = -1e30f;
  std::vector<float> own;  // the points' own normals (zero: none)
  bool all_own = true;
  for (const MapPoint& m : points) {
    if (!KeepPoint(m.position, fraction)) continue;
    for (int k = 0; k < 3; ++k) d.xyz.push_back(float(m.position[k]));
    for (int k = 0; k < 3; ++k) own.push_back(float(m.normal[k]));
    all_own = all_own && m.normal.squaredNorm() > 0;
    d.confidence.push_back(SigmaConfidence(m.sigma));
    d.count.push_back(float(m.count));
    d.max_count = std::max(d.max_count, m.count);
    zmin = std::min(zmin, float(m.position.z()));
    zmax = std::max(zmax, float(m.position.z()));
  }
  if (!d.count.empty()) {
    d.z_min = zmin;
    d.z_max = std::max(zmax, zmin + 0.01f);
  }
  d.normal.assign(d.xyz.size(), 0.0f);
  if (with_normals && all_own) {
    d.normal = std::move(own);
    return d;
  }
  if (!with_normals || d.size() < 3) return d;
  // Neighbours through a hash grid of side normal_radius.
  const double inv = 1.0 / normal_radius;
  const auto key = [](int64_t i, int64_t j, int64_t k) {
    return (uint64_t(i + (1 << 20)) << 42) ^ (uint64_t(j + (1 << 20)) << 21) ^ uint64_t(k + (1 << 20));
  };
  std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
  grid.reserve(d.size() / 4 + 16);
  const auto cell = [&](size_t i, int64_t c[3]) {
    for (int k = 0; k < 3; ++k) c[k] = int64_t(std::floor(d.xyz[i * 3 + k] * inv));
  };
  for (size_t i = 0; i < d.size(); ++i) {
    int64_t c[3];
    cell(i, c);
    grid[key(c[0], c[1], c[2])].push_back(uint32_t(i));
  }
  const double r2 = normal_radius * normal_radius;
  for (size_t i = 0; i < d.size(); ++i) {
    int64_t c[3];
    cell(i, c);
    const Eigen::Vector3d p(d.xyz[i * 3], d.xyz[i * 3 + 1], d.xyz[i * 3 + 2]);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int n = 0;
    for (int64_t a = -1; a <= 1; ++a)
      for (int64_t b = -1; b <= 1; ++b)
        for (int64_t e = -1; e <= 1; ++e) {
          auto it = grid.find(key(c[0] + a, c[1] + b, c[2] + e));
          if (it == grid.end()) continue;
          for (uint32_t j : it->second) {
            const Eigen::Vector3d q(d.xyz[j * 3], d.xyz[j * 3 + 1], d.xyz[j * 3 + 2]);
            if ((q - p).squaredNorm() > r2) continue;
            sum += q;
            outer += q * q.transpose();
            ++n;
          }
        }
    if (own[i * 3] != 0 || own[i * 3 + 1] != 0 || own[i * 3 + 2] != 0) {
      for (int k = 0; k < 3; ++k) d.normal[i * 3 + k] = own[i * 3 + k];
      continue;
    }
    if (n < 3) continue;
    const Eigen::Vector3d mean = sum / n;
    const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(cov);
    Eigen::Vector3d nrm = es.eigenvectors().col(0);
    if (nrm.z() < 0 || (nrm.z() == 0 && nrm.x() < 0)) nrm = -nrm;  // one sign for both sides
    for (int k = 0; k < 3; ++k) d.normal[i * 3 + k] = float(nrm[k]);
  }
  return d;
}

std::vector<Eigen::Vector3f> Decimate(const std::vector<Eigen::Vector3d>& points, size_t max_points) {
  const double fraction = points.size() <= max_points ? 1.0 : double(max_points) / points.size();
  std::vector<Eigen::Vector3f> out;
  out.reserve(std::min(points.size(), max_points + max_points / 8));
  for (const Eigen::Vector3d& p : points)
    if (KeepPoint(p, fraction)) out.push_back(p.cast<float>());
  return out;
}

}  // namespace ceilsim::gui
