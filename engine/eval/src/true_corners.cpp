#include "ceilsim/eval/true_corners.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace ceilsim::eval {
namespace {

int NeedCells(double min_edge, double cell) {
  return std::max(2, int(std::ceil(min_edge / cell - 1e-9)));
}

// Class of grid vertex (vx, vy) from its 2x2 cells: 1 wall cell = convex, 3 = concave, 2
// diagonal = both corners of two wall cells that touch at the vertex, else none.
enum class VertexClass { kNone, kConvex, kConcave, kDiagonal };

VertexClass ClassifyVertex(const World& w, int vx, int vy) {
  std::array<bool, 4> wall;
  int n = 0;
  for (int q = 0; q < 4; ++q) {
    wall[q] = w.IsWall(vx - 1 + (q & 1), vy - 1 + (q >> 1));
    n += wall[q];
  }
  if (n == 1) return VertexClass::kConvex;
  if (n == 3) return VertexClass::kConcave;
  if (n == 2 && wall[0] == wall[3]) return VertexClass::kDiagonal;
  return VertexClass::kNone;
}

// Wall corners: vertex (vx, vy) sits at the grid's south-west corner of cell (vx, vy).
void WallCorners(const World& w, const TrueCornerOptions& o, std::vector<TrueCorner>* out) {
  const int need = NeedCells(o.min_edge, w.scale);
  // Straight run, in cells, of the boundary edge leaving the vertex along axis (0 = x, 1 = y)
  // with sign s: the two cells either side of each unit edge keep the first edge's pattern.
  // Counts up to `need`; a shorter run ends at the vertex where the pattern changes, always
  // another corner vertex (one side's cell flips: convex, concave or diagonal).
  auto run = [&](int vx, int vy, int axis, int s) {
    auto pattern = [&](int m) {
      const int along = s > 0 ? m : -1 - m;
      if (axis == 0) return std::array<bool, 2>{w.IsWall(vx + along, vy - 1), w.IsWall(vx + along, vy)};
      return std::array<bool, 2>{w.IsWall(vx - 1, vy + along), w.IsWall(vx, vy + along)};
    };
    const auto first = pattern(0);
    int m = 1;
    while (m < need && pattern(m) == first) ++m;
    return m;
  };
  // A short edge is a staircase step unless it is an END CAP: the boundary turns the same way
  // at both its ends (convex-convex: a thin wall's end face; concave-concave: a thin slot's
  // back), i.e. it turns back on itself. A step of a digitised curve or slant joins a convex
  // to a concave vertex; a diagonal vertex continues the wall into the touching cell, so an
  // edge to or from one is never a cap.
  auto staircase_edge = [&](int vx, int vy, VertexClass here, int axis, int s) {
    const int m = run(vx, vy, axis, s);
    if (m >= need) return false;
    if (here == VertexClass::kDiagonal) return true;
    const VertexClass there =
        axis == 0 ? ClassifyVertex(w, vx + s * m, vy) : ClassifyVertex(w, vx, vy + s * m);
    return there != here;
  };
  for (int vy = 0; vy <= w.rows; ++vy) {
    for (int vx = 0; vx <= w.cols; ++vx) {
      const VertexClass cls = ClassifyVertex(w, vx, vy);
      if (cls == VertexClass::kNone) continue;
      // Quadrants: index q = (sy > 0) * 2 + (sx > 0), cell (vx + (sx-1)/2, vy + (sy-1)/2).
      std::array<bool, 4> wall;
      for (int q = 0; q < 4; ++q) wall[q] = w.IsWall(vx - 1 + (q & 1), vy - 1 + (q >> 1));
      std::vector<std::pair<int, CornerKind>> odd;  // (quadrant of the odd cell, kind)
      for (int q = 0; q < 4; ++q) {
        if (cls == VertexClass::kConcave && !wall[q]) odd.emplace_back(q, CornerKind::kConcave);
        if (cls != VertexClass::kConcave && wall[q]) odd.emplace_back(q, CornerKind::kConvex);
      }
      double floor_z = -1e300;
      for (int q = 0; q < 4; ++q)
        if (!wall[q]) floor_z = std::max(floor_z, w.FloorAt(vx - 1 + (q & 1), vy - 1 + (q >> 1)));
      const Eigen::Vector2d xy = w.origin + w.scale * Eigen::Vector2d(vx, vy);
      for (const auto& [q, kind] : odd) {
        const int sx = (q & 1) ? 1 : -1, sy = (q >> 1) ? 1 : -1;
        TrueCorner c;
        c.bottom = {xy.x(), xy.y(), floor_z};
        c.top = {xy.x(), xy.y(), w.ceiling};
        c.kind = kind;
        c.source = CornerSource::kWall;
        // Convex: free space lies away from the wall cell; concave: towards the free cell.
        const double toward = kind == CornerKind::kConvex ? -1.0 : 1.0;
        c.free_direction = toward * Eigen::Vector2d(sx, sy).normalized();
        c.staircase = staircase_edge(vx, vy, cls, 0, sx) || staircase_edge(vx, vy, cls, 1, sy);
        c.vertex = {vx, vy, 0};
        if (!c.staircase || o.keep_staircase) out->push_back(c);
      }
    }
  }
}

// Object corners: vertex (i, j, k) at the minimum corner of voxel (i, j, k).
void ObjectCorners(const VoxelObject& obj, int index, const TrueCornerOptions& o, std::vector<TrueCorner>* out) {
  const int need = NeedCells(o.object_min_edge, obj.voxel);
  const std::array<int, 3> size{obj.nx, obj.ny, obj.nz};
  auto filled = [&](const std::array<int, 3>& v) { return obj.Filled(v[0], v[1], v[2]); };
  auto run = [&](const std::array<int, 3>& v, int axis, int s) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    auto pattern = [&](int m) {
      std::array<bool, 4> p;
      for (int b = 0; b < 4; ++b) {
        std::array<int, 3> c = v;
        c[axis] += s > 0 ? m : -1 - m;
        c[a1] += (b & 1) - 1;
        c[a2] += (b >> 1) - 1;
        p[b] = filled(c);
      }
      return p;
    };
    const auto first = pattern(0);
    int m = 1;
    while (m < need && pattern(m) == first) ++m;
    return m;
  };
  for (int k = 0; k <= size[2]; ++k)
    for (int j = 0; j <= size[1]; ++j)
      for (int i = 0; i <= size[0]; ++i) {
        int n = 0;
        std::array<bool, 8> f;
        for (int q = 0; q < 8; ++q) {
          f[q] = filled({i - 1 + (q & 1), j - 1 + ((q >> 1) & 1), k - 1 + (q >> 2)});
          n += f[q];
        }
        if (n != 1 && n != 7) continue;
        int q = 0;
        while (f[q] != (n == 1)) ++q;
        const std::array<int, 3> s{(q & 1) ? 1 : -1, ((q >> 1) & 1) ? 1 : -1, (q >> 2) ? 1 : -1};
        TrueCorner c;
        c.bottom = c.top = obj.position + obj.voxel * Eigen::Vector3d(i, j, k);
        c.kind = n == 1 ? CornerKind::kConvex : CornerKind::kConcave;
        c.source = CornerSource::kObject;
        c.vertex = {i, j, k};
        c.object = index;
        const std::array<int, 3> v{i, j, k};
        c.staircase = run(v, 0, s[0]) < need || run(v, 1, s[1]) < need || run(v, 2, s[2]) < need;
        if (!c.staircase || o.keep_staircase) out->push_back(c);
      }
}

}  // namespace

std::vector<TrueCorner> ExtractTrueCorners(const World& world, const TrueCornerOptions& options) {
  std::vector<TrueCorner> out;
  WallCorners(world, options, &out);
  if (options.objects)
    for (size_t i = 0; i < world.objects.size(); ++i) ObjectCorners(world.objects[i], int(i), options, &out);
  return out;
}

double DistanceToCorner(const TrueCorner& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = c.top - c.bottom;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - c.bottom).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (c.bottom + t * d)).norm();
}

}  // namespace ceilsim::eval
