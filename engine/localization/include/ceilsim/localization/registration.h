#pragma once
// Scan-to-map registration by ICP: Gauss-Newton on SE(3) with a Geman-McClure robust kernel.
//   point-to-point: r_i = T s_i - q_i                 (Besl & McKay 1992)
//   point-to-plane: r_i = n_i . (T s_i - q_i)         (Chen & Medioni 1992)
// q_i is the target point nearest to T s_i (within max_correspondence_distance), n_i its
// normal. See docs/localization.md for the equations and their sources.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "ceilsim/localization/registration_target.h"
#include "ceilsim/localization/se3.h"
#include "ceilsim/localization/target_index.h"

namespace ceilsim::localization {

enum class IcpMethod { kPointToPoint, kPointToPlane };

// When to stop, and which correspondences count.
struct ConvergenceCriteria {
  int max_iterations = 30;
  double translation_epsilon = 1e-5;  // metres: stop when the step's |rho| is below this...
  double rotation_epsilon = 1e-6;     // radians: ...and its |phi| below this
  // Correspondences farther than this (metres) are dropped; also the inlier radius for
  // fitness and inlier_rmse. KISS-ICP's tau: 3 sigma of AdaptiveThreshold in odometry.
  double max_correspondence_distance = 0.5;
};

struct RegistrationOptions {
  IcpMethod method = IcpMethod::kPointToPlane;
  ConvergenceCriteria convergence;
  // Geman-McClure scale k (metres): IRLS weight (k^2 / (k^2 + r^2))^2. 0 = k = tau / 3 with
  // tau = max_correspondence_distance (measured: converges in fewer steps from a fixed tau
  // than KISS-ICP's k = sigma / 3 = tau / 9, which AdaptiveThreshold::KernelScale() gives).
  double kernel_scale = 0.0;
  // Motion prior: adds sum_k prior_weight[k] * e_k^2 to the objective, e = Log(T T_init^-1)
  // approximated as (t - R R0^T t0, rotation vector of R R0^T) in the world frame, order
  // (x, y, z, rx, ry, rz) like the Gauss-Newton step. Weights are in units of one point's
  // squared residual (m^-2 per m^2 / rad^2). Zero (default) = no prior. It bounds the step
  // along directions the scan does not constrain (a corridor's axis), and with large
  // weights on z, rx, ry it turns ICP into planar (x, y, yaw) registration for a ground robot
  // whose sensor height and tilt are known (Zhang, Kaess & Singh 2016 discuss degeneracy).
  Vector6d prior_weight = Vector6d::Zero();
  // A full motion prior: the same residual e, units and order, weighed by this symmetric
  // positive semi-definite matrix (sum e^T prior_information e), e.g. the inverse covariance
  // a filter propagated from the odometry. When non-zero it replaces prior_weight.
  Matrix6d prior_information = Matrix6d::Zero();
  // Planar registration: only x, y and yaw move (left perturbation in the target frame); z,
  // roll and pitch stay at T_init's. For a ground robot whose sensor height and tilt are known.
  // Point-to-plane pairs whose target normal is within 45 deg of vertical (floor, ceiling)
  // then stay out of the normal equations: they inform only the held z, roll and pitch.
  bool planar = false;
  // Point-to-plane pairs whose source normal (given to Register) and target normal differ by
  // more than this angle (radians) stay out of the normal equations: a floor point nearest a
  // wall's foot, a wall point nearest the next wall at a corner. 0 = no check.
  double max_normal_angle = 0.0;
  // Degeneracy-aware update (Zhang, Kaess & Singh 2016, "On degeneracy of optimization-based
  // state estimation problems"): eigen-directions of the data's information J^T W J over the
  // free degrees of freedom whose eigenvalue is below this (units: weight-1 points per m^2, or
  // per m^2 rad^-2 where rotation mixes in) are held at T_init. 0 = off.
  double degeneracy_threshold = 0.0;
  // Fitness and inlier RMSE of a converged registration from the last iteration's pairs (at
  // the pose before its final step, which moved it less than translation_epsilon and
  // rotation_epsilon) instead of one more correspondence pass at the final pose; a registration
  // that did not converge always gets the final pass. false = always the final pass.
  bool converged_pairs_as_final = false;
  // Threads for correspondence search and normal equations; the result is bit-identical
  // for every value (fixed chunks summed in chunk order).
  int threads = 2;
  // Throws InputError naming the field when a value is out of range.
  void Validate() const;
};

struct RegistrationResult {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // T(target <- source)
  double fitness = 0.0;      // share of source points with a target point within the radius
  double inlier_rmse = 0.0;  // RMS distance (metres) of those inlier pairs, at `pose`
  int iterations = 0;        // Gauss-Newton steps taken
  bool converged = false;    // step fell below both epsilons before max_iterations
  size_t inliers = 0;        // number of inlier pairs behind fitness and inlier_rmse
  // Eigenvalues (ascending) of the data's information over the free degrees of freedom at the
  // last Gauss-Newton step (3 when planar, else 6), and how many were held as degenerate.
  Eigen::VectorXd information_eigenvalues;
  int degenerate_directions = 0;
  // The data's information J^T W J (all six degrees of freedom, rotations about the sensor,
  // units as prior_weight) at the last Gauss-Newton step: with the prior's, the inverse of the
  // estimate's covariance in units of a weight-1 point's variance.
  Matrix6d information = Matrix6d::Zero();
};

// Aligns `source` (points in the source frame) to the target: finds T(target <- source)
// starting from T_init. Point-to-plane needs target normals (TargetIndex computes them unless
// told not to) and throws std::logic_error without them. Never throws on a bad alignment:
// a failed registration comes back with converged = false / low fitness (see RegistrationGuard).
RegistrationResult Register(const std::vector<Eigen::Vector3d>& source,
                            const RegistrationTarget& target, const Eigen::Isometry3d& T_init,
                            const RegistrationOptions& options = {});
// The same with one weight per source point (its inverse residual variance, e.g. from the
// sensor's depth noise model; relative values matter against prior_weight, which is in units
// of a weight-1 point). Empty = every weight 1. Throws std::invalid_argument when the count
// differs from the source's or a weight is negative or not finite.
RegistrationResult Register(const std::vector<Eigen::Vector3d>& source,
                            const std::vector<double>& weights, const RegistrationTarget& target,
                            const Eigen::Isometry3d& T_init, const RegistrationOptions& options);

// The same with a normal per source point (source frame; a zero vector: unknown, no check),
// used by max_normal_angle. Empty = no check. Throws std::invalid_argument on a count mismatch.
RegistrationResult Register(const std::vector<Eigen::Vector3d>& source,
                            const std::vector<double>& weights,
                            const std::vector<Eigen::Vector3d>& source_normals,
                            const RegistrationTarget& target, const Eigen::Isometry3d& T_init,
                            const RegistrationOptions& options);

// Fitness and inlier RMSE of `pose` without moving it (the evaluation Register ends with).
RegistrationResult EvaluateRegistration(const std::vector<Eigen::Vector3d>& source,
                                        const RegistrationTarget& target,
                                        const Eigen::Isometry3d& pose,
                                        double max_correspondence_distance, int threads = 2);

// "point2plane" / "point2point"; throws InputError naming `what` otherwise.
IcpMethod ParseIcpMethod(const std::string& text, const std::string& what);
const char* IcpMethodName(IcpMethod method);

}  // namespace ceilsim::localization
