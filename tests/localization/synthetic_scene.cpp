#include "synthetic_scene.h"

#include <Eigen/Geometry>

namespace ceilsim::localization::test {
namespace {

// Samples the axis-aligned rectangle origin + a*u + b*v, a in [0, lu], b in [0, lv].
void AddRect(const Eigen::Vector3d& origin, const Eigen::Vector3d& u, double lu,
             const Eigen::Vector3d& v, double lv, const Eigen::Vector3d& n, double spacing,
             SyntheticScene* s) {
  for (double a = 0.5 * spacing; a < lu; a += spacing)
    for (double b = 0.5 * spacing; b < lv; b += spacing) {
      s->points.push_back(origin + a * u + b * v);
      s->normals.push_back(n);
    }
}

// The five visible faces of a box with minimum corner c and size d standing on the floor.
void AddBox(const Eigen::Vector3d& c, const Eigen::Vector3d& d, double spacing, SyntheticScene* s) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  AddRect(c + d.z() * Z, X, d.x(), Y, d.y(), Z, spacing, s);  // top
  AddRect(c, X, d.x(), Z, d.z(), -Y, spacing, s);
  AddRect(c + d.y() * Y, X, d.x(), Z, d.z(), Y, spacing, s);
  AddRect(c, Y, d.y(), Z, d.z(), -X, spacing, s);
  AddRect(c + d.x() * X, Y, d.y(), Z, d.z(), X, spacing, s);
}

}  // namespace

SyntheticScene MakeCornerScene(double spacing) {
  SyntheticScene s;
  const Eigen::Vector3d O = Eigen::Vector3d::Zero(), X = Eigen::Vector3d::UnitX(),
                        Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  AddRect(O, X, 3.0, Y, 3.0, Z, spacing, &s);  // floor
  AddRect(O, Y, 3.0, Z, 2.5, X, spacing, &s);  // wall x = 0
  AddRect(O, X, 3.0, Z, 2.5, Y, spacing, &s);  // wall y = 0
  AddBox({1.0, 0.6, 0.0}, {0.5, 0.4, 0.7}, spacing, &s);
  AddBox({0.4, 1.8, 0.0}, {0.3, 0.6, 1.1}, spacing, &s);
  return s;
}

std::vector<Eigen::Vector3d> InFrame(const std::vector<Eigen::Vector3d>& points,
                                     const Eigen::Isometry3d& T) {
  const Eigen::Isometry3d inv = T.inverse();
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const Eigen::Vector3d& p : points) out.push_back(inv * p);
  return out;
}

}  // namespace ceilsim::localization::test
