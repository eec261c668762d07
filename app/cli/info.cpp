// `ceilsim info --world FILE|default`: what a world holds and every validation message.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "ceilsim/world/world_loader.h"
#include "cli/verb.h"

namespace ceilsim::cli {
namespace {

int PrintInfo(const std::string& path) {
  const World w = LoadWorldOrDefault(path);
  const Eigen::Vector2d lo = w.origin, hi = w.origin + w.Extent();
  std::printf("world:      %s\n", w.source.c_str());
  std::printf("size:       %d x %d cells\n", w.cols, w.rows);
  std::printf("scale:      %g m per cell\n", w.scale);
  std::printf("extent:     %g x %g m (x %g .. %g, y %g .. %g)\n", w.Extent().x(), w.Extent().y(), lo.x(), hi.x(),
              lo.y(), hi.y());
  std::printf("floor:      %g m\nceiling:    %g m\n", w.floor, w.ceiling);
  if (w.floor_offset.empty()) {
    std::printf("height map: none (flat floor)\n");
  } else {
    std::printf("height map: offset %.4f .. %.4f m (floor surface %.4f .. %.4f m)\n", w.floor_min - w.floor,
                w.floor_max - w.floor, w.floor_min, w.floor_max);
  }
  std::printf("objects:    %zu\n", w.objects.size());
  for (size_t i = 0; i < w.objects.size(); ++i) {
    const VoxelObject& o = w.objects[i];
    const Eigen::Vector3d top = o.Max();
    const long filled = long(std::count(o.filled.begin(), o.filled.end(), uint8_t(1)));
    std::printf("  [%zu] %d x %d x %d voxels of %g m, %ld filled, at (%g, %g, %g) .. (%g, %g, %g): %s\n", i, o.nx,
                o.ny, o.nz, o.voxel, filled, o.position.x(), o.position.y(), o.position.z(), top.x(), top.y(),
                top.z(), o.source.c_str());
  }
  const double total = w.Extent().x() * w.Extent().y();
  std::printf("free area:  %.2f m^2 of %.2f m^2 (%.1f %%)\n", w.FreeArea(), total, 100.0 * w.FreeArea() / total);
  if (w.warnings.empty()) {
    std::printf("warnings: none\n");
  } else {
    std::printf("warnings: %zu\n", w.warnings.size());
    for (const std::string& m : w.warnings) std::printf("  %s\n", m.c_str());
  }
  return 0;
}

const VerbRegistration kInfo{Verb{
    "info",
    [](CLI::App& sub) -> std::function<int()> {
      auto path = std::make_shared<std::string>();
      sub.add_option("--world", *path,
                     "World file (ceilsim or ROS map_server YAML), or 'default' for the built-in apartment")
          ->required();
      return [path] { return PrintInfo(*path); };
    },
    "Print a world's size, scale, extent, floor/ceiling, height map, objects, free area and warnings"}};

}  // namespace
}  // namespace ceilsim::cli
