#include <cstring>
#include <fstream>
#include <sstream>

#include "ceilsim/core/atomic_file.h"
#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"

namespace ceilsim {

void WritePly(const std::string& path, const PointCloud& cloud) {
  const bool has_n = !cloud.normals.empty();
  const bool has_c = !cloud.counts.empty();
  if (has_n && cloud.normals.size() != cloud.points.size())
    throw InputError(path + ": normals and points differ in number");
  if (has_c && cloud.counts.size() != cloud.points.size())
    throw InputError(path + ": counts and points differ in number");
  const bool has_r = !cloud.radii.empty(), has_f = !cloud.confidences.empty(),
             has_s = !cloud.sigmas.empty();
  if ((has_r && cloud.radii.size() != cloud.points.size()) ||
      (has_f && cloud.confidences.size() != cloud.points.size()) ||
      (has_s && cloud.sigmas.size() != cloud.points.size()))
    throw InputError(path + ": surfel properties and points differ in number");
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "ply\nformat binary_little_endian 1.0\ncomment ceilsim\nelement vertex "
      << cloud.points.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (has_n) out << "property float nx\nproperty float ny\nproperty float nz\n";
  if (has_c) out << "property uint count\n";
  if (has_r) out << "property float radius\n";
  if (has_f) out << "property float confidence\n";
  if (has_s) out << "property float sigma\n";
  out << "end_header\n";
  std::vector<char> buf;
  const size_t stride =
      12 + (has_n ? 12 : 0) + (has_c ? 4 : 0) + (has_r ? 4 : 0) + (has_f ? 4 : 0) + (has_s ? 4 : 0);
  buf.resize(stride * cloud.points.size());
  char* p = buf.data();
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    float xyz[3] = {float(cloud.points[i].x()), float(cloud.points[i].y()),
                    float(cloud.points[i].z())};
    std::memcpy(p, xyz, 12);
    p += 12;
    if (has_n) {
      float n[3] = {float(cloud.normals[i].x()), float(cloud.normals[i].y()),
                    float(cloud.normals[i].z())};
      std::memcpy(p, n, 12);
      p += 12;
    }
    if (has_c) {
      std::memcpy(p, &cloud.counts[i], 4);
      p += 4;
    }
    for (const std::vector<float>* v : {&cloud.radii, &cloud.confidences, &cloud.sigmas})
      if (!v->empty()) {
        std::memcpy(p, &(*v)[i], 4);
        p += 4;
      }
  }
  out.write(buf.data(), std::streamsize(buf.size()));
  file.Commit();
}

}  // namespace ceilsim
