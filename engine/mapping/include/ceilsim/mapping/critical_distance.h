#pragma once
// The critical distance d_c of a range camera for a merge radius r (docs/mapping.md
// "Critical distance"): the range at which the points of two neighbouring pixels are r apart.
#include "ceilsim/core/intrinsics.h"

namespace ceilsim {

// The angle between two neighbouring pixel rays placed symmetrically about the optical axis:
// delta = 2 atan(1 / (2 f)). It is the largest angle between neighbouring rays anywhere in a
// pinhole image (the angle per unit of image plane, f / (f^2 + rho^2), falls off the axis).
double CentralPixelAngle(const CameraIntrinsics& K);

// d_c = r / (2 sin(delta / 2)) = r sqrt(f^2 + 1/4): two rays delta apart reach points r apart
// at this range (chord of a circle of radius d_c). Nearer than d_c, every pair of neighbouring
// pixels seeing a surface square-on is closer than r. Throws InputError for r <= 0.
double CriticalDistance(const CameraIntrinsics& K, double r);

}  // namespace ceilsim
