#include <fstream>
#include <sstream>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"

namespace ceilsim {

void WriteTum(const std::string& path, const std::vector<StampedPose>& trajectory) {
  AtomicFile file(path, false);
  std::ostream& out = file.stream();
  out << "# timestamp tx ty tz qx qy qz qw (camera optical frame in world)\n";
  char buf[256];
  for (const StampedPose& s : trajectory) {
    Eigen::Quaterniond q(s.pose.linear());
    q.normalize();
    const Eigen::Vector3d t = s.pose.translation();
    std::snprintf(buf, sizeof buf, "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", s.timestamp, t.x(),
                  t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    out << buf;
  }
  file.Commit();
}

std::vector<StampedPose> ReadTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::vector<StampedPose> out;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream ls(line);
    double v[8];
    for (double& x : v) ls >> x;
    std::string rest;
    if (!ls || (ls >> rest))
      throw InputError(path + ":" + std::to_string(lineno) +
                       ": expected 'timestamp tx ty tz qx qy qz qw', got '" + line + "'");
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (!(q.norm() > 1e-6))
      throw InputError(path + ":" + std::to_string(lineno) + ": quaternion has zero norm");
    StampedPose s;
    s.timestamp = v[0];
    s.pose.linear() = q.normalized().toRotationMatrix();
    s.pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    out.push_back(s);
  }
  return out;
}

}  // namespace ceilsim
