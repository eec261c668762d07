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
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "ply\nformat binary_little_endian 1.0\ncomment ceilsim\nelement vertex "
      << cloud.points.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (has_n) out << "property float nx\nproperty float ny\nproperty float nz\n";
  if (has_c) out << "property uint count\n";
  out << "end_header\n";
  std::vector<char> buf;
  const size_t stride = 12 + (has_n ? 12 : 0) + (has_c ? 4 : 0);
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
  }
  out.write(buf.data(), std::streamsize(buf.size()));
  file.Commit();
}

PointCloud ReadPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::string line;
  std::getline(in, line);
  if (line != "ply") throw InputError(path + ": not a PLY file");
  size_t count = 0;
  bool binary_le = false, in_vertex = false, seen_vertex = false;
  struct Prop {
    std::string name;
    int size;
    bool is_float, is_double, is_uint;
  };
  std::vector<Prop> props;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      std::string fmt;
      ls >> fmt;
      binary_le = fmt == "binary_little_endian";
      if (!binary_le)
        throw InputError(path + ": PLY format '" + fmt +
                         "' is not supported (binary_little_endian only)");
    } else if (word == "element") {
      std::string name;
      ls >> name;
      in_vertex = name == "vertex";
      if (in_vertex) {
        ls >> count;
        seen_vertex = true;
      } else if (!seen_vertex) {
        throw InputError(path + ": element '" + name + "' before vertex is not supported");
      }
    } else if (word == "property" && in_vertex) {
      std::string type, name;
      ls >> type >> name;
      if (type == "list") throw InputError(path + ": list property in vertex is not supported");
      Prop p{name, 0, false, false, false};
      if (type == "float" || type == "float32")
        p = {name, 4, true, false, false};
      else if (type == "double" || type == "float64")
        p = {name, 8, false, true, false};
      else if (type == "uint" || type == "uint32" || type == "int" || type == "int32")
        p = {name, 4, false, false, true};
      else if (type == "uchar" || type == "uint8" || type == "char" || type == "int8")
        p = {name, 1, false, false, false};
      else if (type == "ushort" || type == "uint16" || type == "short" || type == "int16")
        p = {name, 2, false, false, false};
      else
        throw InputError(path + ": property type '" + type + "' is not supported");
      props.push_back(p);
    } else if (word == "end_header") {
      break;
    }
  }
  if (!binary_le || !seen_vertex)
    throw InputError(path + ": PLY header lacks format or vertex element");
  if (count > (size_t(1) << 31))
    throw InputError(path + ": vertex count " + std::to_string(count) + " is too large");
  int off[7] = {-1, -1, -1, -1, -1, -1, -1};
  const char* names[7] = {"x", "y", "z", "nx", "ny", "nz", "count"};
  size_t stride = 0;
  std::vector<int> offsets;
  for (const Prop& p : props) {
    for (int k = 0; k < 7; ++k)
      if (p.name == names[k]) off[k] = int(stride);
    offsets.push_back(int(stride));
    stride += size_t(p.size);
  }
  if (off[0] < 0 || off[1] < 0 || off[2] < 0)
    throw InputError(path + ": PLY vertex lacks x, y or z");
  auto prop_of = [&](int k) -> const Prop& {
    for (size_t i = 0; i < props.size(); ++i)
      if (offsets[i] == off[k]) return props[i];
    return props[0];
  };
  std::vector<char> buf(stride * count);
  in.read(buf.data(), std::streamsize(buf.size()));
  if (!in)
    throw InputError(path + ": PLY data is truncated (" + std::to_string(count) +
                     " vertices expected)");
  auto value = [&](const char* rec, int k) -> double {
    const Prop& p = prop_of(k);
    if (p.is_float) {
      float f;
      std::memcpy(&f, rec + off[k], 4);
      return f;
    }
    if (p.is_double) {
      double d;
      std::memcpy(&d, rec + off[k], 8);
      return d;
    }
    if (p.is_uint) {
      uint32_t u;
      std::memcpy(&u, rec + off[k], 4);
      return u;
    }
    throw InputError(path + ": property '" + p.name + "' has an unsupported type");
  };
  PointCloud cloud;
  const bool has_n = off[3] >= 0 && off[4] >= 0 && off[5] >= 0;
  const bool has_c = off[6] >= 0;
  cloud.points.resize(count);
  if (has_n) cloud.normals.resize(count);
  if (has_c) cloud.counts.resize(count);
  for (size_t i = 0; i < count; ++i) {
    const char* rec = buf.data() + i * stride;
    cloud.points[i] = {value(rec, 0), value(rec, 1), value(rec, 2)};
    if (has_n) cloud.normals[i] = {value(rec, 3), value(rec, 4), value(rec, 5)};
    if (has_c) cloud.counts[i] = uint32_t(value(rec, 6));
  }
  return cloud;
}

}  // namespace ceilsim
