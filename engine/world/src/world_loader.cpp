#include "ceilsim/world/world_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "ceilsim/core/error.h"
#include "ceilsim/core/image_limits.h"
#include "gray_image.h"

namespace ceilsim {
namespace {

std::string Describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    default: return "nothing";
  }
}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The keys of one YAML map, read with messages "<file>: <field>: <what is wrong>". Keys not
// in `known` become warnings.
class Fields {
 public:
  Fields(const YAML::Node& map, std::string file, std::string prefix, std::set<std::string> known,
         std::vector<std::string>* warnings)
      : map_(map), file_(std::move(file)), prefix_(std::move(prefix)) {
    if (!map.IsMap())
      throw InputError(file_ + ": " + (prefix_.empty() ? "the file" : prefix_.substr(0, prefix_.size() - 1)) +
                       ": expected a map of keys, found " + Describe(map));
    for (const auto& kv : map) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (!known.count(key)) warnings->push_back(file_ + ": unknown key '" + prefix_ + key + "' ignored");
    }
  }

  std::string Where(const std::string& key) const { return file_ + ": " + prefix_ + key; }
  bool Has(const std::string& key) const { return bool(map_[key]); }
  YAML::Node Node(const std::string& key) const {
    const YAML::Node n = map_[key];
    if (!n) throw InputError(Where(key) + ": required key is missing");
    return n;
  }
  double Number(const std::string& key, std::optional<double> fallback = std::nullopt) const {
    if (!Has(key) && fallback) return *fallback;
    return AsNumber(Node(key), Where(key));
  }
  std::string Text(const std::string& key) const {
    const YAML::Node n = Node(key);
    if (!n.IsScalar() || n.Scalar().empty()) throw InputError(Where(key) + ": expected a file name, found " + Describe(n));
    return n.Scalar();
  }
  bool Flag(const std::string& key) const {
    const YAML::Node n = Node(key);
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      if (s == "0" || s == "false") return false;
      if (s == "1" || s == "true") return true;
    }
    throw InputError(Where(key) + ": expected 0 or 1, found " + Describe(n));
  }

  static double AsNumber(const YAML::Node& n, const std::string& where) {
    if (n.IsScalar()) {
      try {
        const double v = n.as<double>();
        if (std::isfinite(v)) return v;
      } catch (const YAML::BadConversion&) {
      }
    }
    throw InputError(where + ": expected a finite number, found " + Describe(n));
  }
  // A list of exactly `count` numbers.
  static std::vector<double> AsNumbers(const YAML::Node& n, size_t count, const std::string& where,
                                       const std::string& shape) {
    if (!n.IsSequence() || n.size() != count)
      throw InputError(where + ": expected a list " + shape + ", found " + Describe(n) +
                       (n.IsSequence() ? " of " + std::to_string(n.size()) + " items" : ""));
    std::vector<double> v;
    for (size_t i = 0; i < count; ++i) v.push_back(AsNumber(n[i], where + "[" + std::to_string(i) + "]"));
    return v;
  }

 private:
  YAML::Node map_;
  std::string file_, prefix_;
};

detail::GrayImage ReadImage(const FileReader& read, const std::string& where, const std::string& relative) {
  const std::optional<std::vector<uint8_t>> bytes = read(relative);
  if (!bytes) throw InputError(where + ": cannot read image file '" + relative + "'");
  if (const auto size = detail::PeekSize(*bytes)) {
    const std::string problem = ImageHeaderProblem(*bytes, size->width, size->height);
    if (!problem.empty()) throw InputError(where + ": '" + relative + "' " + problem);
  }
  std::string why;
  std::optional<detail::GrayImage> img = detail::DecodeGray(*bytes, &why);
  if (!img) throw InputError(where + ": '" + relative + "' is not an image stb_image can read (" + why + ")");
  return std::move(*img);
}

std::string SizeText(const detail::GrayImage& img) {
  return std::to_string(img.width) + "x" + std::to_string(img.height) + " pixels";
}

// Wall grid from an image: iy = 0 is the image's bottom row (CONVENTIONS.md).
template <class IsWall>
void SetWalls(World& w, const detail::GrayImage& img, IsWall is_wall) {
  w.cols = img.width;
  w.rows = img.height;
  w.wall.assign(size_t(w.cols) * w.rows, 0);
  for (int iy = 0; iy < w.rows; ++iy)
    for (int ix = 0; ix < w.cols; ++ix)
      w.wall[size_t(iy) * w.cols + ix] = is_wall(size_t(w.rows - 1 - iy) * w.cols + ix) ? 1 : 0;
}

void CheckFreeSpace(const World& w, const std::string& where, const std::string& image) {
  if (std::find(w.wall.begin(), w.wall.end(), uint8_t(0)) == w.wall.end())
    throw InputError(where + ": '" + image + "' has no free pixel: the world has no free space");
}

void ReadFloorHeightMap(World& w, const YAML::Node& node, const std::string& name, const FileReader& read) {
  const Fields f(node, name, "floor_heightmap.", {"image", "min", "max"}, &w.warnings);
  const std::string file = f.Text("image");
  const double lo = f.Number("min"), hi = f.Number("max");
  if (lo > hi)
    throw InputError(f.Where("min") + ": min " + FormatNumber(lo) + " is above max " + FormatNumber(hi));
  const detail::GrayImage img = ReadImage(read, f.Where("image"), file);
  if (img.width != w.cols || img.height != w.rows)
    w.warnings.push_back(name + ": floor_heightmap.image '" + file + "' is " + SizeText(img) +
                         ", stretched onto the " + std::to_string(w.cols) + "x" + std::to_string(w.rows) +
                         " wall grid");
  // Gray g -> lo + g * (hi - lo) / 255. Nearest-neighbour resampling: the height-map pixel
  // holding the centre of each wall cell, both images spanning the same extent.
  const double step = (hi - lo) / 255.0;
  w.floor_offset.assign(size_t(w.cols) * w.rows, 0.0f);
  for (int iy = 0; iy < w.rows; ++iy) {
    const int from_bottom = std::min(img.height - 1, int((iy + 0.5) * img.height / w.rows));
    const int row = img.height - 1 - from_bottom;
    for (int ix = 0; ix < w.cols; ++ix) {
      const int col = std::min(img.width - 1, int((ix + 0.5) * img.width / w.cols));
      w.floor_offset[size_t(iy) * w.cols + ix] = float(lo + img.at(col, row) * step);
    }
  }
}

// The most voxels all objects of a world may have together (one byte each).
constexpr long long kMaxObjectVoxels = 1LL << 27;

VoxelObject ReadObject(const YAML::Node& node, const std::string& name, const std::string& prefix,
                       const FileReader& read, std::vector<std::string>* warnings,
                       long long* voxels_so_far) {
  const Fields f(node, name, prefix, {"slices", "voxel", "position"}, warnings);
  VoxelObject o;
  o.voxel = f.Number("voxel");
  if (o.voxel <= 0) throw InputError(f.Where("voxel") + ": must be > 0, found " + FormatNumber(o.voxel));
  const std::vector<double> p = Fields::AsNumbers(f.Node("position"), 3, f.Where("position"), "[x, y, z] of numbers");
  o.position = Eigen::Vector3d(p[0], p[1], p[2]);
  const YAML::Node slices = f.Node("slices");
  if (!slices.IsSequence() || slices.size() == 0)
    throw InputError(f.Where("slices") + ": expected a non-empty list of image files, found " + Describe(slices) +
                     (slices.IsSequence() ? " (empty)" : ""));
  std::string first;
  for (size_t k = 0; k < slices.size(); ++k) {
    const std::string where = f.Where("slices") + "[" + std::to_string(k) + "]";
    if (!slices[k].IsScalar()) throw InputError(where + ": expected a file name, found " + Describe(slices[k]));
    const std::string file = slices[k].Scalar();
    const detail::GrayImage img = ReadImage(read, where, file);
    if (k == 0) {
      o.nx = img.width;
      o.ny = img.height;
      o.nz = int(slices.size());
      *voxels_so_far += (long long)o.nx * o.ny * o.nz;
      if (*voxels_so_far > kMaxObjectVoxels)
        throw InputError(f.Where("slices") + ": " + std::to_string(o.nz) + " slices of " +
                         SizeText(img) + " bring the objects to " +
                         std::to_string(*voxels_so_far) + " voxels, above the limit of " +
                         std::to_string(kMaxObjectVoxels));
      o.filled.assign(size_t(o.nx) * o.ny * o.nz, 0);
      o.source = name + ": " + prefix.substr(0, prefix.size() - 1) + " (" + file + ")";
      first = file;
    } else if (img.width != o.nx || img.height != o.ny) {
      throw InputError(where + ": '" + file + "' is " + SizeText(img) + " but slice 0 '" + first + "' is " +
                       std::to_string(o.nx) + "x" + std::to_string(o.ny) + " pixels");
    }
    for (int iy = 0; iy < o.ny; ++iy)
      for (int ix = 0; ix < o.nx; ++ix)
        o.filled[(k * o.ny + iy) * o.nx + ix] = img.at(ix, o.ny - 1 - iy) >= 128 ? 1 : 0;
  }
  return o;
}

void ReadFloorCeiling(World& w, const Fields& f) {
  w.floor = f.Number("floor", 0.0);
  w.ceiling = f.Number("ceiling", 2.5);
  if (w.ceiling <= w.floor)
    throw InputError(f.Where("ceiling") + ": ceiling " + FormatNumber(w.ceiling) + " must be above floor " +
                     FormatNumber(w.floor));
}

// The optional `objects` list of a world file (ceilsim's own or, as ceilsim's extension, a ROS one).
void ReadObjects(World& w, const Fields& f, const std::string& name, const FileReader& read) {
  if (f.Has("objects")) {
    const YAML::Node objects = f.Node("objects");
    if (!objects.IsSequence()) throw InputError(f.Where("objects") + ": expected a list, found " + Describe(objects));
    long long voxels = 0;
    for (size_t i = 0; i < objects.size(); ++i) {
      const VoxelObject& o = w.objects.emplace_back(
          ReadObject(objects[i], name, "objects[" + std::to_string(i) + "].", read, &w.warnings, &voxels));
      const Eigen::Vector3d hi = o.Max();
      const Eigen::Vector2d lo = w.origin, top = w.origin + w.Extent();
      const std::string what = name + ": objects[" + std::to_string(i) + "]";
      if (std::find(o.filled.begin(), o.filled.end(), uint8_t(1)) == o.filled.end())
        w.warnings.push_back(what + ": no filled voxel (every slice is black)");
      if (o.position.x() < lo.x() || o.position.y() < lo.y() || hi.x() > top.x() || hi.y() > top.y())
        w.warnings.push_back(what + ": extends outside the wall grid (" + FormatNumber(lo.x()) + ".." +
                             FormatNumber(top.x()) + " x " + FormatNumber(lo.y()) + ".." + FormatNumber(top.y()) +
                             " m), where everything is filled anyway");
    }
  }
}

World LoadCeilsim(const YAML::Node& root, const std::string& name, const FileReader& read) {
  World w;
  w.source = name;
  const Fields f(root, name, "", {"walls", "scale", "floor", "ceiling", "floor_heightmap", "objects"}, &w.warnings);
  const std::string walls = f.Text("walls");
  w.scale = f.Number("scale", 0.025);
  if (w.scale <= 0) throw InputError(f.Where("scale") + ": must be > 0, found " + FormatNumber(w.scale));
  ReadFloorCeiling(w, f);
  const detail::GrayImage img = ReadImage(read, f.Where("walls"), walls);
  SetWalls(w, img, [&](size_t i) { return img.gray[i] >= 128; });  // threshold at 50 %
  CheckFreeSpace(w, f.Where("walls"), walls);
  if (f.Has("floor_heightmap")) ReadFloorHeightMap(w, f.Node("floor_heightmap"), name, read);
  ReadObjects(w, f, name, read);
  return w;
}

// ROS map_server (wiki.ros.org/map_server, "YAML format"; nav2_map_server's map_io.cpp):
// p = (255 - gray) / 255, or gray / 255 with negate; occupied if p > occupied_thresh, free if
// p < free_thresh, otherwise unknown. Here only free cells are empty space; unknown is filled.
World LoadRos(const YAML::Node& root, const std::string& name, const FileReader& read) {
  World w;
  w.source = name;
  const Fields f(root, name, "",
                 {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode", "floor",
                  "ceiling", "floor_heightmap", "objects"},
                 &w.warnings);
  const std::string image = f.Text("image");
  w.scale = f.Number("resolution");
  if (w.scale <= 0) throw InputError(f.Where("resolution") + ": must be > 0, found " + FormatNumber(w.scale));
  const std::vector<double> o = Fields::AsNumbers(f.Node("origin"), 3, f.Where("origin"), "[x, y, yaw] of numbers");
  w.origin = Eigen::Vector2d(o[0], o[1]);
  if (o[2] != 0.0)
    w.warnings.push_back(name + ": origin yaw " + FormatNumber(o[2]) +
                         " rad ignored: ceilsim grids are axis-aligned (as in most ROS tools)");
  const bool negate = f.Flag("negate");
  const double occupied = f.Number("occupied_thresh"), free = f.Number("free_thresh");
  if (free < 0 || free > 1)
    throw InputError(f.Where("free_thresh") + ": must be in [0, 1], found " + FormatNumber(free));
  if (occupied < free || occupied > 1)
    throw InputError(f.Where("occupied_thresh") + ": must be in [free_thresh, 1], found " + FormatNumber(occupied));
  std::string mode = "trinary";
  if (f.Has("mode")) {
    const YAML::Node m = f.Node("mode");
    mode = m.IsScalar() ? m.Scalar() : "";
    if (mode != "trinary" && mode != "scale" && mode != "raw")
      throw InputError(f.Where("mode") + ": expected trinary, scale or raw, found " + Describe(m));
  }
  ReadFloorCeiling(w, f);
  const detail::GrayImage img = ReadImage(read, f.Where("image"), image);
  SetWalls(w, img, [&](size_t i) {
    const int g = img.gray[i];
    // raw: the pixel is the occupancy in percent (values above 100 are unknown).
    if (mode == "raw") return g > 100 || !(g / 100.0 < free);
    const double p = negate ? g / 255.0 : (255 - g) / 255.0;
    return !(p < free);  // occupied and unknown are both filled
  });
  CheckFreeSpace(w, f.Where("image"), image);
  // ceilsim's extensions, read as in a ceilsim world file: the height map and voxel objects.
  if (f.Has("floor_heightmap")) ReadFloorHeightMap(w, f.Node("floor_heightmap"), name, read);
  ReadObjects(w, f, name, read);
  return w;
}

}  // namespace

World LoadWorldFromText(const std::string& yaml_text, const std::string& name, const FileReader& read) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(name + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw InputError(name + ": expected a map of keys (walls: ..., scale: ...), found " + Describe(root));
  World w;
  if (root["walls"])
    w = LoadCeilsim(root, name, read);
  else if (root["image"])
    w = LoadRos(root, name, read);
  else
    throw InputError(name + ": walls: required key is missing (or 'image' for a ROS map_server file)");
  w.Finalize();
  return w;
}

World LoadWorld(const std::string& yaml_path) {
  namespace fs = std::filesystem;
  auto slurp = [](const fs::path& p) -> std::optional<std::vector<uint8_t>> {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) return std::nullopt;
    std::ifstream in(p, std::ios::binary);
    if (!in) return std::nullopt;
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return std::nullopt;
    return bytes;
  };
  const std::optional<std::vector<uint8_t>> text = slurp(yaml_path);
  if (!text) throw InputError(yaml_path + ": cannot read the world file");
  const fs::path dir = fs::path(yaml_path).parent_path();
  return LoadWorldFromText(std::string(text->begin(), text->end()), yaml_path,
                           [&](const std::string& relative) { return slurp(dir / relative); });
}

World LoadWorldOrDefault(const std::string& path_or_default) {
  return path_or_default == "default" ? DefaultWorld() : LoadWorld(path_or_default);
}

}  // namespace ceilsim
