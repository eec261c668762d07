#pragma once
// Ground-truth corners of a World, for scoring landmark detectors (docs/evaluation.md).
//
// Wall corners: a grid vertex whose four surrounding cells (outside the grid = wall) hold
// 1 wall cell (a CONVEX corner of the wall, seen from the free side), 3 wall cells (a CONCAVE,
// room-inside corner) or 2 diagonal wall cells (two convex corners at the same vertex, one per
// wall cell). 0, 4 or 2 side-by-side wall cells are not corners. Each is the vertical segment
// from the floor to the ceiling at the vertex.
//
// Object corners: lattice vertices of a voxel object where exactly 1 (convex) or 7 (concave)
// of the 8 surrounding voxels are filled, i.e. where three faces meet; returned as a point
// (bottom == top). Edge and saddle vertices (2..6 filled) are not corners.
//
// Staircases: a digitised curve or slanted wall is a staircase of 1-cell steps. A corner is
// marked `staircase` when one of its edges runs straight for fewer than min_edge (objects:
// object_min_edge) and at least 2 cells; such corners are dropped unless keep_staircase.
// Walls: a short edge that is an END CAP does not count: both its ends are corners of the same
// kind at single-kind vertices (convex-convex: a thin wall's end face; concave-concave: a thin
// slot's back), so the boundary turns back on itself. Steps join a convex to a concave corner,
// and an edge to or from a diagonal vertex is never a cap (the wall goes on into the touching
// cell). Objects keep the plain rule.
#include <Eigen/Core>
#include <vector>

#include "ceilsim/world/world.h"

namespace ceilsim::eval {

enum class CornerKind { kConvex, kConcave };
enum class CornerSource { kWall, kObject };

struct TrueCorner {
  Eigen::Vector3d bottom = Eigen::Vector3d::Zero();  // meets the floor (object: the point)
  Eigen::Vector3d top = Eigen::Vector3d::Zero();     // meets the ceiling (object: == bottom)
  CornerKind kind = CornerKind::kConvex;
  CornerSource source = CornerSource::kWall;
  // Horizontal unit vector from the vertex into the free space, bisecting the free angle
  // (walls only; zero for objects). Tells the two corners of a diagonal vertex apart.
  Eigen::Vector2d free_direction = Eigen::Vector2d::Zero();
  bool staircase = false;  // an edge shorter than min_edge, not an end cap: a curve/slant step
  Eigen::Vector3i vertex = Eigen::Vector3i::Zero();  // grid vertex (ix, iy, 0) or object (ix, iy, k)
  int object = -1;                                   // index into World::objects, or -1
};

struct TrueCornerOptions {
  double min_edge = 0.1;          // metres; a wall corner needs both edges this long (or caps)
  double object_min_edge = 0.02;  // metres; an object corner needs all three edges this long
  bool keep_staircase = false;  // return staircase corners too (marked)
  bool objects = true;          // include voxel-object corners
};

std::vector<TrueCorner> ExtractTrueCorners(const World& world, const TrueCornerOptions& options = {});

// Distance from p to the corner's segment (bottom..top).
double DistanceToCorner(const TrueCorner& c, const Eigen::Vector3d& p);

}  // namespace ceilsim::eval
