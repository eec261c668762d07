#include "ceilsim/mapping/critical_distance.h"

#include <cmath>
#include <sstream>

#include "ceilsim/core/error.h"

namespace ceilsim {

double CentralPixelAngle(const CameraIntrinsics& K) { return 2.0 * std::atan(0.5 / K.Focal()); }

double CriticalDistance(const CameraIntrinsics& K, double r) {
  if (!(r > 0.0) || !std::isfinite(r)) {
    std::ostringstream s;
    s << "critical distance: threshold = " << r << " is invalid (finite and > 0 m)";
    throw InputError(s.str());
  }
  // Chord of two rays delta apart at range d: 2 d sin(delta / 2) = r.
  return r / (2.0 * std::sin(0.5 * CentralPixelAngle(K)));
}

}  // namespace ceilsim
