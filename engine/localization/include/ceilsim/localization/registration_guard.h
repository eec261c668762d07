#pragma once
// Decides whether a registration "collapsed" so the caller keeps its odometry pose instead.
// A result is refused when too few source points found a partner (fitness) or the partners
// are too far apart on average (inlier RMSE), or when the solver failed to converge and the
// caller asked for convergence.
#include <string>
#include <vector>

#include "ceilsim/localization/registration.h"

namespace ceilsim::localization {

struct RegistrationGuardOptions {
  double min_fitness = 0.5;       // share of source points with an inlier partner
  double max_inlier_rmse = 0.05;  // metres
  bool require_convergence = false;
  void Validate() const;  // throws InputError naming the field
};

struct GuardVerdict {
  bool accepted = false;
  std::string reason;  // empty when accepted, else e.g. "fitness 0.12 < 0.50"
};

// An inlier RMSE limit that allows for the scan's own noise: sqrt(max_rmse^2 + (k s)^2) with
// s the RMS of the per-point sigmas (far points of a depth camera scatter more, so a correct
// registration's RMSE grows with them). k = 0 or no sigmas: max_rmse. Throws
// std::invalid_argument on a negative or non-finite input.
double NoiseAwareRmseLimit(double max_rmse, double k, const std::vector<double>& sigmas);

GuardVerdict CheckRegistration(const RegistrationResult& result,
                               const RegistrationGuardOptions& options = {});

// True when CheckRegistration refuses the result.
inline bool RegistrationCollapsed(const RegistrationResult& result,
                                  const RegistrationGuardOptions& options = {}) {
  return !CheckRegistration(result, options).accepted;
}

}  // namespace ceilsim::localization
