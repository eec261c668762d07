#pragma once
// Exact ray casting in the 2.5-D world (docs/sensor.md "Exact traversal"). The world splits
// into four kinds of surface, each found by its own exact test and the nearest one wins:
//   walls        2-D Amanatides & Woo (1987) walk over the wall grid, jumping through empty
//                space with the Chebyshev clearance (a cell with clearance c has no wall within
//                c-1 cells, so the ray may leave that whole square of cells in one step);
//   ceiling      a plane;
//   floor        a plane when flat, else a cell-by-cell walk over the part of the ray whose
//                height lies in the floor band [floor_min, floor_max];
//   voxel objects  ray/box slab test, then a 3-D Amanatides & Woo walk inside the box.
// Every distance is computed from the ray origin ((boundary - o) * (1 / d)), never accumulated,
// so a hit is exact to a few ulps. Walls are closed at corners: a ray through the exact corner
// of a wall cell hits it.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "ceilsim/world/world.h"

namespace ceilsim {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

// The wall face a 2-D ray stops at: the line x = coord (axis 0) or y = coord (axis 1), reached
// at parameter t; axis 2 = the origin is inside a wall (t = 0); t = kNoHit when none within
// the limit. Any ray with the same horizontal direction stops at the same face, at
// t = (coord - o[axis]) * (1 / d[axis]) (see ExactCaster::FaceDistance).
struct WallHit {
  double t = kNoHit;
  int axis = 0;
  double coord = 0.0;
  int ix = 0, iy = 0;     // the wall cell whose face it is
  bool corner = false;    // stopped exactly at a cell corner (either axis' face)
  double along = 0.0;     // the hit's other coordinate (y on a face x = coord, x on y = coord)
  bool axis_ray = false;  // the 2-D ray was parallel to an axis (dx == 0 or dy == 0)
  // Two 2-D rays from one point that stop at the same face of the same cell: every ray
  // between them stops there too (no wall cell fits inside the triangle they span with the
  // face, which is at most one cell wide). docs/sensor.md "Shared faces".
  bool SameFace(const WallHit& o) const {
    return t != kNoHit && o.t != kNoHit && axis != 2 && !corner && !o.corner && axis == o.axis && coord == o.coord &&
           ix == o.ix && iy == o.iy;
  }
  // The same conclusion for two rays, neither parallel to an axis, that stop on the same face
  // line less than one cell (`cell` metres) apart, in the same or adjacent wall cells: the
  // triangle they span with the line is less than a cell wide along the line at every depth,
  // so a grid cell meeting its inside would cut one of the two rays (docs/sensor.md "Shared
  // face lines"). Every ray between them stops on that line: FaceDistance gives its distance.
  bool SameFaceLine(const WallHit& o, double cell) const {
    return t != kNoHit && o.t != kNoHit && axis != 2 && !corner && !o.corner && !axis_ray &&
           !o.axis_ray && axis == o.axis && coord == o.coord &&
           std::abs(along - o.along) < cell * (1.0 - 1e-9);
  }
};

class ExactCaster {
 public:
  // With `accelerate_floor`, a height-map floor also uses its "flat clearance"
  // (World::flat_floor_clearance: Chebyshev distance, in cells, to the nearest cell whose
  // floor is not at World::floor, computed once by World::Finalize), so WalkFloor can jump
  // through flat floor the way TraceWalls jumps through empty space.
  explicit ExactCaster(const World& world, bool accelerate_floor = false);

  // Distance along the unit ray (o, d) to the first filled point, kNoHit when beyond t_max.
  double Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const;

  // The parts, exposed for the camera's shared-column fast path.
  // True when o itself is filled (wall, outside, on or under the floor, at or above the ceiling).
  bool StartsFilled(const Eigen::Vector3d& o) const;
  // Nearest of the ceiling plane and, for a flat floor, the floor plane; kNoHit if neither.
  double Planes(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    const double inv_dz = 1.0 / d.z();
    if (d.z() > 0.0) return (w_.ceiling - o.z()) * inv_dz;
    if (flat_ && d.z() < 0.0) return (w_.floor_min - o.z()) * inv_dz;
    return kNoHit;
  }
  // 2-D wall traversal of the ray x = o + t d (d need not be unit in 2-D).
  WallHit TraceWalls(double ox, double oy, double dx, double dy, double t_max) const;
  static double FaceDistance(const WallHit& h, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
    if (h.axis == 2) return 0.0;
    return (h.coord - o[h.axis]) * (1.0 / d[h.axis]);
  }
  // Height-map floor (only when !FlatFloor()): first floor surface hit in [0, t_max].
  double WalkFloor(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const;
  // The same, always by the cell walk: WalkFloor takes a descending ray whose hit lies in the
  // flat square around its band entry in one step and this walk otherwise; the tests compare
  // the two bit for bit (ExactCaster.OneStepFloorIsTheWalk).
  double WalkFloorCells(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const;
  // The floor along one 2-D ray, cut into runs of cells of equal floor height, so that every
  // ray in the same vertical plane can take its floor hit from the runs (same result as
  // WalkFloor: run entries are the same faces, t = (coord - o) * (1 / d)).
  struct FloorRun {
    WallHit entry;   // the face the run starts at (entry.t in the 2-D ray's own parameter)
    double floor;    // floor height of every cell in the run
  };
  std::vector<FloorRun> FloorRuns(double ox, double oy, double dx, double dy, double t_max) const;
  double FloorFromRuns(const std::vector<FloorRun>& runs, double column_scale, const Eigen::Vector3d& o,
                       const Eigen::Vector3d& d, double t_max) const;
  // Voxel objects: first filled voxel hit in [0, t_max].
  double CastObjects(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const;
  // Whether the horizontal ray (ox, oy) + t (dx, dy), t >= 0, crosses object i's footprint.
  bool FootprintCrossed(size_t i, double ox, double oy, double dx, double dy) const;

  bool FlatFloor() const { return flat_; }

  const World& world() const { return w_; }

 private:
  const World& w_;
  bool flat_;
  double inv_scale_;  // 1 / World::scale, for decisions with a margin only (never a distance)
  const uint16_t* flat_clearance_ = nullptr;  // World::flat_floor_clearance, or none
};

}  // namespace ceilsim
