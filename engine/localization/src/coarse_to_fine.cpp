#include "ceilsim/localization/coarse_to_fine.h"

#include <cmath>
#include <cstdlib>

#include "ceilsim/core/error.h"
#include "ceilsim/localization/voxel_downsample.h"

namespace ceilsim::localization {
namespace {

double ParseLength(const std::string& text, const std::string& what, const std::string& all) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw InputError(what + " '" + all + "': '" + text + "' is not a number of metres");
  return v;
}

}  // namespace

std::vector<PyramidLevel> ParsePyramidLevels(const std::string& text, const std::string& what) {
  if (text == "none") return {};
  std::vector<PyramidLevel> out;
  size_t begin = 0;
  while (begin <= text.size()) {
    const size_t comma = text.find(',', begin);
    const std::string item =
        text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    const size_t colon = item.find(':');
    if (colon == std::string::npos)
      throw InputError(what + " '" + text + "': '" + item + "' is not VOXEL:DISTANCE");
    PyramidLevel l;
    l.voxel = ParseLength(item.substr(0, colon), what, text);
    l.max_correspondence_distance = ParseLength(item.substr(colon + 1), what, text);
    if (l.voxel < 0.0)
      throw InputError(what + " '" + text + "': voxel " + item.substr(0, colon) + " is negative");
    if (!(l.max_correspondence_distance > 0.0))
      throw InputError(what + " '" + text + "': distance " + item.substr(colon + 1) +
                       " is not > 0");
    out.push_back(l);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return out;
}

CoarseToFineResult RegisterCoarseToFine(const std::vector<Eigen::Vector3d>& source,
                                        const RegistrationTarget& target,
                                        const Eigen::Isometry3d& T_init,
                                        const std::vector<PyramidLevel>& levels,
                                        const RegistrationOptions& options) {
  if (levels.empty()) throw InputError("coarse-to-fine registration: no level");
  CoarseToFineResult out;
  Eigen::Isometry3d pose = T_init;
  int iterations = 0;
  for (const PyramidLevel& l : levels) {
    const std::vector<Eigen::Vector3d> points =
        l.voxel > 0.0 ? VoxelDownsample(source, l.voxel) : source;
    RegistrationOptions o = options;
    o.convergence.max_correspondence_distance = l.max_correspondence_distance;
    const RegistrationResult r = Register(points, target, pose, o);
    pose = r.pose;
    iterations += r.iterations;
    out.levels.push_back(r);
    out.source_sizes.push_back(points.size());
  }
  out.result = out.levels.back();
  out.result.iterations = iterations;
  return out;
}

}  // namespace ceilsim::localization
