#include "ceilsim/mapping/point_map_options.h"

#include <cmath>
#include <sstream>

#include "ceilsim/core/error.h"

namespace ceilsim {

namespace {
std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

PointMapOptions PointMapOptions::Plain() {
  PointMapOptions o;
  o.method = MapMethod::kReport;
  o.weighted = false;
  o.merge_across_borders = false;
  o.remerge = false;
  o.near_filter = NearFilter::kNone;
  return o;
}

void PointMapOptions::Validate(const std::string& what) const {
  auto fail = [&](const std::string& field, const std::string& value, const std::string& need) {
    throw InputError(what + ": " + field + " = " + value + " is invalid (" + need + ")");
  };
  if (!(cell_size > 0.0) || !std::isfinite(cell_size))
    fail("cell_size", Num(cell_size), "finite and > 0 m");
  if (!(threshold > 0.0) || !std::isfinite(threshold))
    fail("threshold", Num(threshold), "finite and > 0 m");
  if (threshold > cell_size)
    fail("threshold", Num(threshold), "<= cell_size = " + Num(cell_size) + " m");
  if (search_subdivision < 0 || search_subdivision > 64)
    fail("search_subdivision", std::to_string(search_subdivision), "0 (automatic) .. 64");
  if (near_filter != NearFilter::kNone && near_filter != NearFilter::kDrop &&
      near_filter != NearFilter::kPreaverage)
    fail("near_filter", std::to_string(int(near_filter)), "none, drop or preaverage");
  if (method != MapMethod::kReport && method != MapMethod::kFused)
    fail("method", std::to_string(int(method)), "report or fused");
  const FusedMapOptions& f = fused;
  if (!(f.surfel_size > 0.0) || !std::isfinite(f.surfel_size))
    fail("surfel_size", Num(f.surfel_size), "finite and > 0 m");
  if (f.surfel_size > cell_size)
    fail("surfel_size", Num(f.surfel_size), "<= cell_size = " + Num(cell_size) + " m");
  if (!(f.gate_sigmas > 0.0) || !std::isfinite(f.gate_sigmas) || f.gate_sigmas > 100.0)
    fail("gate_sigmas", Num(f.gate_sigmas), "> 0 and <= 100");
  if (!(f.max_normal_angle >= 0.0 && f.max_normal_angle <= 3.14159265358979323846))
    fail("max_normal_angle_deg", Num(f.max_normal_angle * 180.0 / 3.14159265358979323846),
         "0 .. 180");
  if (!(f.max_incidence > 0.0 && f.max_incidence < 3.14159265358979323846 / 2.0))
    fail("max_incidence_deg", Num(f.max_incidence * 180.0 / 3.14159265358979323846),
         "> 0 and < 90");
  if (f.normal_stride < 1 || f.normal_stride > 16)
    fail("normal_stride", std::to_string(f.normal_stride), "1 .. 16 pixels");
  if (f.confirm_frames < 1 || f.confirm_frames > 255)
    fail("confirm_frames", std::to_string(f.confirm_frames), "1 .. 255");
  if (f.timeout_frames < 1 || f.timeout_frames > 30000)
    fail("timeout_frames", std::to_string(f.timeout_frames), "1 .. 30000");
  if (!(f.keep_max_sigma >= 0.0 && f.keep_max_sigma <= 1.0))
    fail("keep_max_sigma", Num(f.keep_max_sigma), "0 .. 1 m");
  if (f.threads < 0 || f.threads > 256)
    fail("threads", std::to_string(f.threads), "0 (all cores) .. 256");
  const SensorBelief& b = f.sensor;
  auto belief = [&](const char* field, double v, double hi) {
    if (!(v >= 0.0 && v <= hi)) fail(std::string("sensor.") + field, Num(v), "0 .. " + Num(hi));
  };
  belief("axial_a", b.axial_a, 1.0);
  belief("axial_b", b.axial_b, 1.0);
  belief("axial_c", b.axial_c, 10.0);
  belief("lateral_px", b.lateral_px, 10.0);
  belief("quant_coefficient", b.quant_coefficient, 1.0);
  belief("min_sigma", b.min_sigma, 1.0);
  if (method == MapMethod::kFused && !(b.min_sigma > 0.0) &&
      !(b.axial_a > 0.0 || b.axial_b > 0.0 || b.lateral_px > 0.0 || b.quant_coefficient > 0.0))
    fail("sensor.min_sigma", Num(b.min_sigma), "> 0 when the rest of the belief is 0");
}

int PointMapOptions::ResolvedSubdivision() const {
  if (search_subdivision > 0) return search_subdivision;
  // Largest n with L/n >= 4r: a query reaches 2r around the new point (point_map.cpp), so it
  // meets at most 2 voxels per axis. Measured against n = 2, 3, 5 in docs/mapping.md.
  const int n = int(std::floor(cell_size / (4.0 * threshold) * (1.0 + 1e-12)));
  return n < 1 ? 1 : (n > 64 ? 64 : n);
}

const char* ToString(NearFilter f) {
  switch (f) {
    case NearFilter::kNone:
      return "none";
    case NearFilter::kDrop:
      return "drop";
    case NearFilter::kPreaverage:
      return "preaverage";
  }
  return "?";
}

const char* ToString(MapMethod m) {
  switch (m) {
    case MapMethod::kReport:
      return "report";
    case MapMethod::kFused:
      return "fused";
  }
  return "?";
}

MapMethod ParseMapMethod(const std::string& text, const std::string& what) {
  if (text == "report") return MapMethod::kReport;
  if (text == "fused") return MapMethod::kFused;
  throw InputError(what + ": method = '" + text + "' is invalid (report or fused)");
}

NearFilter ParseNearFilter(const std::string& text, const std::string& what) {
  if (text == "none") return NearFilter::kNone;
  if (text == "drop") return NearFilter::kDrop;
  if (text == "preaverage") return NearFilter::kPreaverage;
  throw InputError(what + ": near_filter = '" + text + "' is invalid (none, drop or preaverage)");
}

}  // namespace ceilsim
