#pragma once
// The simulated world (CONVENTIONS.md "The world"): a 2.5-D wall grid filled from below the
// floor to above the ceiling, a floor height map, and voxel objects. Everything outside the
// grid, below the floor and above the ceiling is filled.
//
// Grid cell (ix, iy) covers x in [ox + ix*s, ox + (ix+1)*s) and y in [oy + iy*s, oy + (iy+1)*s),
// iy = 0 at the SOUTH edge (the image's bottom row). Only the simulation and the sensor see
// this type: the robot, mapping and localization targets do not link it.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace ceilsim {

struct VoxelObject {
  int nx = 0, ny = 0, nz = 0;       // voxels along x, y, z (z = slice index, bottom first)
  double voxel = 0.01;              // side, metres
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // minimum corner, world frame
  std::vector<uint8_t> filled;      // index (k * ny + iy) * nx + ix; iy = 0 at the south edge
  std::string source;               // where it came from, for messages

  bool Filled(int ix, int iy, int k) const {
    return ix >= 0 && iy >= 0 && k >= 0 && ix < nx && iy < ny && k < nz &&
           filled[(size_t(k) * ny + iy) * nx + ix] != 0;
  }
  Eigen::Vector3d Max() const { return position + voxel * Eigen::Vector3d(nx, ny, nz); }
};

class World {
 public:
  // --- Data, set by the loaders; call Finalize() after changing it. ---
  int cols = 0, rows = 0;                        // grid size in cells
  double scale = 0.025;                          // metres per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // world x, y of the grid's south-west corner
  double floor = 0.0, ceiling = 2.5;             // metres
  std::vector<uint8_t> wall;                     // cols*rows, index iy*cols+ix, 1 = wall
  std::vector<float> floor_offset;               // empty, or cols*rows metres added to `floor`
  std::vector<VoxelObject> objects;
  std::string source = "<memory>";               // file it was loaded from, for messages
  std::vector<std::string> warnings;             // non-fatal validation messages

  // --- Derived by Finalize(). ---
  // Chebyshev distance, in cells, from each cell to the nearest wall cell, where every cell
  // outside the grid counts as wall: 0 on a wall cell, 1 next to one. Used to skip empty space.
  std::vector<uint16_t> clearance;
  double floor_min = 0.0, floor_max = 0.0;       // lowest / highest floor surface anywhere
  // For a height-map floor (floor_min < floor_max; empty otherwise): Chebyshev distance, in
  // cells, from each cell to the nearest free cell whose floor is not at `floor` (walls and
  // the outside count as flat). The sensor crosses flat floor squares with it in one step.
  std::vector<uint16_t> flat_floor_clearance;

  // Recomputes the derived data; throws InputError when the world has no free space.
  void Finalize();

  // --- Queries. ---
  bool InGrid(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < cols && iy < rows; }
  bool IsWall(int ix, int iy) const { return !InGrid(ix, iy) || wall[size_t(iy) * cols + ix]; }
  // Floor surface height of the cell (floor + offset); the cell must be in the grid.
  double FloorAt(int ix, int iy) const {
    return floor_offset.empty() ? floor : floor + floor_offset[size_t(iy) * cols + ix];
  }
  // Cell holding a world point (may be outside the grid).
  Eigen::Vector2i CellOf(double x, double y) const;
  Eigen::Vector2d CellMin(int ix, int iy) const { return origin + scale * Eigen::Vector2d(ix, iy); }
  Eigen::Vector2d Extent() const { return scale * Eigen::Vector2d(cols, rows); }
  // True where the point is filled: a wall, outside the grid, at or below the floor surface,
  // at or above the ceiling, or inside a filled voxel.
  bool Occupied(const Eigen::Vector3d& p) const;
  // Free floor area in m^2 (cells that are not wall).
  double FreeArea() const;
  // Unsigned distance from p to the boundary of the filled set (walls as their cell squares,
  // the floor surface, the ceiling, filled voxels), searched up to `max_search` metres; returns
  // max_search when nothing is nearer. Used to score maps against the true surface.
  double SurfaceDistance(const Eigen::Vector3d& p, double max_search = 0.5) const;
};

}  // namespace ceilsim
