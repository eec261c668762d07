#pragma once
// Options of the point map (docs/mapping.md). Plain struct with defaults, validated once when
// the map is built.
#include <string>

namespace ceilsim {

// What happens to points nearer the sensor than the critical distance d_c (critical_distance.h).
enum class NearFilter {
  kNone,        // insert every point
  kDrop,        // the report's critical-distance filter: near points are dropped
  kPreaverage,  // the report's proposed alternative: near points of one frame are averaged
                // on a voxel grid of side r first, so a near surface seen once is kept
};

struct PointMapOptions {
  double cell_size = 0.10;           // L, metres: side of the map's cubic cells
  double threshold = 0.02;           // r, metres: points within r merge; 0 < r <= L
  bool weighted = true;              // average weighted by observation counts
  bool merge_across_borders = true;  // a point also meets points of neighbouring cells
  bool remerge = true;               // merge the averaged point again until none is within r
  NearFilter near_filter = NearFilter::kPreaverage;
  // Search voxels per cell edge: each cell is split into n^3 voxels of side L/n for the
  // neighbour search (1 = scan whole cells, as the report does; 0 = automatic).
  int search_subdivision = 0;

  // The seed's plain behaviour: unweighted average, each cell on its own, no re-merge,
  // no near filter (the report's full pipeline is Plain() with near_filter = kDrop).
  static PointMapOptions Plain();

  // Throws InputError naming `what`, the field and the value when an option is out of range.
  void Validate(const std::string& what = "mapping") const;
  // The subdivision actually used: search_subdivision, or for 0 the largest n >= 1 with
  // L/n >= 4r (1 for the defaults).
  int ResolvedSubdivision() const;
};

const char* ToString(NearFilter f);
// "none" | "drop" | "preaverage"; throws InputError naming `what` otherwise.
NearFilter ParseNearFilter(const std::string& text, const std::string& what);

}  // namespace ceilsim
