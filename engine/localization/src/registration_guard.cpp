#include "ceilsim/localization/registration_guard.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ceilsim/core/error.h"

namespace ceilsim::localization {

void RegistrationGuardOptions::Validate() const {
  if (!(min_fitness >= 0.0 && min_fitness <= 1.0))
    throw InputError("min_fitness: " + std::to_string(min_fitness) + " not in [0, 1]");
  if (!(max_inlier_rmse > 0.0) || !std::isfinite(max_inlier_rmse))
    throw InputError("max_inlier_rmse: " + std::to_string(max_inlier_rmse) +
                     " is not a length > 0");
}

double NoiseAwareRmseLimit(double max_rmse, double k, const std::vector<double>& sigmas) {
  if (!(max_rmse >= 0.0) || !std::isfinite(max_rmse) || !(k >= 0.0) || !std::isfinite(k))
    throw std::invalid_argument("NoiseAwareRmseLimit: max_rmse and k must be finite and >= 0");
  if (k == 0.0 || sigmas.empty()) return max_rmse;
  double sum = 0.0;
  for (const double s : sigmas) {
    if (!(s >= 0.0) || !std::isfinite(s))
      throw std::invalid_argument("NoiseAwareRmseLimit: a sigma is negative or not finite");
    sum += s * s;
  }
  const double ks = k * std::sqrt(sum / double(sigmas.size()));
  return std::sqrt(max_rmse * max_rmse + ks * ks);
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
