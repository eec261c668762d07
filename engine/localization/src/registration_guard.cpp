#include "ceilsim/localization/registration_guard.h"

#include <cmath>
#include <cstdio>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {

void RegistrationGuardOptions::Validate() const {
  if (!(min_fitness >= 0.0 && min_fitness <= 1.0))
    throw InputError("min_fitness: " + std::to_string(min_fitness) + " not in [0, 1]");
  if (!(max_inlier_rmse > 0.0) || !std::isfinite(max_inlier_rmse))
    throw InputError("max_inlier_rmse: " + std::to_string(max_inlier_rmse) +
                     " is not a length > 0");
}

GuardVerdict CheckRegistration(const RegistrationResult& result,
                               const RegistrationGuardOptions& options) {
  options.Validate();
  char buf[96];
  if (!(result.fitness >= options.min_fitness)) {
    std::snprintf(buf, sizeof buf, "fitness %.3f < %.3f", result.fitness, options.min_fitness);
    return {false, buf};
  }
  if (!(result.inlier_rmse <= options.max_inlier_rmse)) {
    std::snprintf(buf, sizeof buf, "inlier RMSE %.4f m > %.4f m", result.inlier_rmse,
                  options.max_inlier_rmse);
    return {false, buf};
  }
  if (options.require_convergence && !result.converged)
    return {false, "did not converge in " + std::to_string(result.iterations) + " iterations"};
  return {true, ""};
}

}  // namespace ceilsim::localization
