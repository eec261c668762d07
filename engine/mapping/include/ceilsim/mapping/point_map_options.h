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

// How the map turns measurements into points (docs/mapping.md).
enum class MapMethod {
  kReport,  // the report's threshold averaging: points within r merge (PointMap's own method)
  kFused,   // surfels fused with weights 1/sigma^2 from the sensor belief (surfel_map.h)
};

// The robot's belief of its range sensor's noise (what it knows from a datasheet), for the
// fused map's weights. The same model as SensorNoise: axial sigma(z) = a + b (z - c)^2 on the
// depth z (Nguyen, Izadi & Lovell 2012), a lateral ray displacement of lateral_px pixels, depth
// steps of quant_coefficient z^2; min_sigma is added in quadrature (a floor when the robot
// believes its sensor noiseless).
struct SensorBelief {
  double axial_a = 0.0012;  // m
  double axial_b = 0.0019;  // 1/m
  double axial_c = 0.4;     // m
  double lateral_px = 0.8;
  double quant_coefficient = 0.00285;  // m per m^2
  double min_sigma = 0.0005;           // m
};

// The fused map's options (map.method: fused).
struct FusedMapOptions {
  // Side of the grid new surfels are binned on (one new surfel per voxel per frame), and the
  // largest surfel radius: 0 < surfel_size <= cell_size.
  double surfel_size = 0.03;  // m
  // A measurement merges into the surfel it projects on when their ranges along the ray differ
  // by at most gate_sigmas times the combined sigma and their normals by max_normal_angle.
  double gate_sigmas = 3.0;
  double max_normal_angle = 1.0471975511965976;  // rad (60 deg)
  // Pixels seen more obliquely than this are not used (their normal and range are unreliable).
  double max_incidence = 1.4835298641951802;  // rad (85 deg)
  // Neighbours used for a pixel's normal: the pixels normal_stride away left/right and up/down.
  int normal_stride = 2;
  // A surfel is confirmed (part of Points()) once merged in confirm_frames distinct frames; a
  // surfel not confirmed within timeout_frames frames of its creation is removed.
  int confirm_frames = 2;
  int timeout_frames = 15;
  // A surfel that times out unconfirmed is kept (confirmed as single-view surface) instead of
  // removed when it is novel (none of its measurements met a surfel within 2 surfel_size along
  // its ray: it covers surface the map did not have), was never seen through, and its sigma is
  // at most keep_max_sigma. Redundant copies of mapped surface and contradicted returns go.
  bool keep_novel = true;
  double keep_max_sigma = 0.015;  // m
  SensorBelief sensor;
  // true: the simulation fills `sensor` from the scenario's camera noise (the robot knows its
  // sensor's model); false: `sensor` as given (scenario key map.sensor).
  bool sensor_from_camera = true;
  // Threads of InsertFrame (0 = all cores). The map's bytes do not depend on it.
  int threads = 0;
};

struct PointMapOptions {
  // The module's default stays the report's method (code that builds a PointMap itself keeps
  // its behaviour); a scenario's default is kFused (DefaultScenario).
  MapMethod method = MapMethod::kReport;
  double cell_size = 0.10;           // L, metres: side of the map's cubic cells
  double threshold = 0.02;           // r, metres: points within r merge; 0 < r <= L
  bool weighted = true;              // average weighted by observation counts
  bool merge_across_borders = true;  // a point also meets points of neighbouring cells
  bool remerge = true;               // merge the averaged point again until none is within r
  NearFilter near_filter = NearFilter::kPreaverage;
  // Search voxels per cell edge: each cell is split into n^3 voxels of side L/n for the
  // neighbour search (1 = scan whole cells, as the report does; 0 = automatic).
  int search_subdivision = 0;
  // map.method: fused (cell_size is its statistics grid; threshold is not used by it).
  FusedMapOptions fused;

  // The seed's plain behaviour: unweighted average, each cell on its own, no re-merge,
  // no near filter (the report's full pipeline is Plain() with near_filter = kDrop).
  // The report's method (method = kReport).
  static PointMapOptions Plain();

  // Throws InputError naming `what`, the field and the value when an option is out of range.
  void Validate(const std::string& what = "mapping") const;
  // The subdivision actually used: search_subdivision, or for 0 the largest n >= 1 with
  // L/n >= 4r (1 for the defaults).
  int ResolvedSubdivision() const;
};

const char* ToString(NearFilter f);
const char* ToString(MapMethod m);
// "report" | "fused"; throws InputError naming `what` otherwise.
MapMethod ParseMapMethod(const std::string& text, const std::string& what);
// "none" | "drop" | "preaverage"; throws InputError naming `what` otherwise.
NearFilter ParseNearFilter(const std::string& text, const std::string& what);

}  // namespace ceilsim
