#pragma once
// Decides whether a registration "collapsed" so the caller keeps its odometry pose instead.
// A result is refused when too few source points found a partner (fitness) or the partners
// are too far apart on average (inlier RMSE), or when the solver failed to converge and the
// caller asked for convergence.
#include <string>

#include "ceilsim/localization/registration.h"

namespace ceilsim::localization {

struct RegistrationGuardOptions {
  double min_fitness = 0.5;      // share of source points with an inlier partner
  double max_inlier_rmse = 0.05;  // metres
  bool require_convergence = false;
  void Validate() const;  // throws InputError naming the field
};

struct GuardVerdict {
  bool accepted = false;
  std::string reason;  // empty when accepted, else e.g. "fitness 0.12 < 0.50"
};

GuardVerdict CheckRegistration(const RegistrationResult& result,
                               const RegistrationGuardOptions& options = {});

// True when CheckRegistration refuses the result.
inline bool RegistrationCollapsed(const RegistrationResult& result,
                                  const RegistrationGuardOptions& options = {}) {
  return !CheckRegistration(result, options).accepted;
}

}  // namespace ceilsim::localization
