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

NearFilter ParseNearFilter(const std::string& text, const std::string& what) {
  if (text == "none") return NearFilter::kNone;
  if (text == "drop") return NearFilter::kDrop;
  if (text == "preaverage") return NearFilter::kPreaverage;
  throw InputError(what + ": near_filter = '" + text + "' is invalid (none, drop or preaverage)");
}

}  // namespace ceilsim
