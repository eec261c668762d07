#pragma once
// A 2-D occupancy grid built from the robot's own data (docs/navigation.md "Grid"):
// - obstacles: measured points whose height above the floor lies in [obstacle_min_height,
//   obstacle_max_height] (the robot's height band), min_hits observations per cell, each hit
//   moved half a cell further along its ray (the surface's far side is what blocks); and,
//   optionally, the robot's map points in the band (SetObstaclesFromMap);
// - free: cells crossed by a measured ray while the ray is inside the band (2-D Bresenham from
//   the estimated sensor position to each point's footprint), and the robot's own footprint.
// A cell is kOccupied when it holds enough obstacle evidence (obstacles win over free),
// kFree when a ray crossed it, kUnknown otherwise. The grid starts at an extent around an
// origin and, with `grow`, grows (by whole cells, in steps of grow_margin) to hold every ray
// and footprint it is given, up to max_cells a side; cells outside it are unknown.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ceilsim {

struct OccupancyGridOptions {
  double resolution = 0.05;   // m, cell side
  double half_extent = 25.0;  // m, the grid covers the start +- half_extent at first
  // Grow to hold what is inserted (docs/navigation.md "Grid"): a building larger than the first
  // extent is mapped whole. A growth adds at least grow_margin beyond what is needed, so it is
  // rare; what lies beyond max_cells a side (from the first extent) is dropped. Off here (a
  // hand-made grid keeps its cells); the explorer turns it on (ExploreOptions::grid).
  bool grow = false;
  double grow_margin = 10.0;  // m
  int max_cells = 6000;       // a side: 300 m at 5 cm, 650 MB of cells
  double floor_z = 0.0;       // m, the floor the robot stands on
  // The band: above the default world's 5 cm hump (plus noise), below the 7 cm teacup's top,
  // and up to the robot's height (sensor at 0.6 m plus its housing).
  double obstacle_min_height = 0.06;  // m above floor_z
  double obstacle_max_height = 0.75;  // m above floor_z
  int min_hits = 2;                   // observations (map point counts) making a cell occupied
  // Ray hits are outvoted when more than pass_ratio times as many rays crossed the cell below
  // its highest hit (flying pixels and noise in a doorway; a real obstacle stops such rays,
  // and rays passing above a low obstacle do not count against it).
  double pass_ratio = 1.0;
  // Throws InputError naming `what` and the field.
  void Validate(const std::string& what = "grid") const;
};

enum class CellState : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

struct GridCell {
  int x = 0, y = 0;
  bool operator==(const GridCell&) const = default;
};

class OccupancyGrid {
 public:
  // The grid is centred on `centre` (world x, y). Throws InputError on bad options.
  OccupancyGrid(const OccupancyGridOptions& options, const Eigen::Vector2d& centre);
  // A hand-made grid: cols x rows cells, south-west corner at `origin`; every cell unknown.
  OccupancyGrid(const OccupancyGridOptions& options, const Eigen::Vector2d& origin, int cols,
                int rows);
  // Parses a hand-drawn grid, top row = north: '.' free, '#' occupied, '?' unknown.
  static OccupancyGrid FromText(const std::vector<std::string>& rows, double resolution = 0.05);

  // Marks the cells along each ray free (from `sensor` to each world point, clipped to the
  // band heights [floor_z, floor_z + obstacle_max_height]); points in the band add one hit to
  // the cell half a cell beyond them along the ray (kept for good).
  void InsertRays(const Eigen::Vector3d& sensor, const std::vector<Eigen::Vector3d>& points);
  // Replaces the map layer of obstacle evidence by the map's points in the band (each weighted
  // by its count). A cell is occupied when either layer reaches min_hits. Map points carry no
  // ray, so a wall face on a cell border also occupies the free cell in front (docs).
  void SetObstaclesFromMap(const std::vector<Eigen::Vector3d>& positions,
                           const std::vector<uint32_t>& counts);
  // Marks every cell whose centre is within `radius` of (x, y) free (the robot stands there).
  void MarkDiscFree(double x, double y, double radius);
  // Sets a cell's evidence directly (tests, hand-made grids).
  void Set(GridCell c, CellState s);
  // Grows the grid (when `grow` is on) so that the world box [lo, hi] lies inside it. Cells
  // keep their world position; their indices move by the shift (see total_shift()).
  void EnsureContains(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
  // How many cells the grid has grown by towards -x and -y since it was made: a cell (x, y)
  // of an earlier grid is (x + dx, y + dy) now, with d = total_shift() now - then.
  GridCell total_shift() const { return shift_; }
  int growths() const { return growths_; }
  // The bounding box of the cells whose evidence changed since the last TakeDirty() (empty when
  // lo > hi); clears it. The planner's incremental updates start from it.
  std::pair<GridCell, GridCell> TakeDirty();
  // Marks a cell occupied for good, whatever the rays say (a bump, an obstacle seen up close):
  // no later evidence frees it.
  void MarkObstacle(GridCell c);

  CellState State(GridCell c) const;
  CellState StateAt(double x, double y) const { return State(CellOf(x, y)); }
  bool InGrid(GridCell c) const { return c.x >= 0 && c.y >= 0 && c.x < cols_ && c.y < rows_; }
  GridCell CellOf(double x, double y) const;
  Eigen::Vector2d Centre(GridCell c) const;
  size_t Index(GridCell c) const { return size_t(c.y) * size_t(cols_) + size_t(c.x); }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  double resolution() const { return options_.resolution; }
  const Eigen::Vector2d& origin() const { return origin_; }
  const OccupancyGridOptions& options() const { return options_; }
  // Bounding box of every cell that was ever touched (empty when lo > hi).
  GridCell touched_lo() const { return lo_; }
  GridCell touched_hi() const { return hi_; }
  size_t CountState(CellState s) const;

 private:
  void Touch(GridCell c);
  void Grow(GridCell lo, GridCell hi);
  void MarkFree(GridCell c);

  OccupancyGridOptions options_;
  Eigen::Vector2d origin_;
  int cols_ = 0, rows_ = 0;
  std::vector<uint8_t> seen_free_, fixed_;
  std::vector<uint32_t> map_hits_, ray_hits_, passes_;
  std::vector<float> max_hit_z_;
  GridCell lo_{1 << 30, 1 << 30}, hi_{-1, -1};
  GridCell dirty_lo_{1 << 30, 1 << 30}, dirty_hi_{-1, -1};
  GridCell shift_{0, 0};
  int growths_ = 0;
};

}  // namespace ceilsim
