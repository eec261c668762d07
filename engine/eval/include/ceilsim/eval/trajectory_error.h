#pragma once
// Trajectory scores as the TUM RGB-D benchmark (Sturm et al. 2012, IROS, "A benchmark for the
// evaluation of RGB-D SLAM systems") and evo (Grupp 2017) compute them. Poses are TUM
// StampedPose (world <- camera optical frame). See docs/evaluation.md for the definitions.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "ceilsim/core/io.h"
#include "ceilsim/eval/association.h"

namespace ceilsim::eval {

// How the estimate is aligned to the truth before scoring (Umeyama over associated positions).
enum class Alignment { kNone, kSe3, kSim3 };
// "none" | "se3" | "sim3"; throws InputError naming `what` otherwise.
Alignment ParseAlignment(const std::string& text, const std::string& what);
const char* AlignmentName(Alignment a);

// Summary of a set of non-negative errors.
struct ErrorStats {
  double rmse = 0.0, mean = 0.0, median = 0.0, max = 0.0, min = 0.0, std = 0.0;
  size_t count = 0;
};
ErrorStats Summarise(std::vector<double> errors);

struct AteResult {
  ErrorStats translation;           // metres, |t_truth - t(T * est)| per associated pose
  size_t associated = 0;            // associated pose pairs
  Eigen::Matrix4d alignment = Eigen::Matrix4d::Identity();  // T applied to the estimate
  double scale = 1.0;               // scale of `alignment` (1 unless kSim3)
  std::vector<double> errors;       // per associated pair, in association order
};

// Associates, aligns (est to truth) and scores. Throws InputError when fewer than one pair
// associates (or fewer than 3 for an alignment).
AteResult ComputeAte(const std::vector<StampedPose>& truth, const std::vector<StampedPose>& est,
                     Alignment align, const AssociationOptions& association = {});

struct RpeOptions {
  double delta = 1.0;      // metres of travelled distance along the TRUTH, > 0
  // false: evo's default, consecutive non-overlapping segments (a new pair each time the
  // accumulated path reaches delta). true: evo --all_pairs, every i paired with the j whose
  // path length from i is closest to delta, kept when within rel_tol * delta of it.
  bool all_pairs = false;
  double rel_tol = 0.1;
  Alignment align = Alignment::kNone;  // only kSim3 changes RPE (it rescales the estimate)
  AssociationOptions association;
};

struct RpeResult {
  ErrorStats translation;      // metres: |trans(E_ij)| per pair
  ErrorStats rotation;         // degrees: angle(E_ij) per pair
  double translation_per_metre = 0.0;  // mean over pairs of |trans(E_ij)| / path_ij (m/m)
  double rotation_per_metre = 0.0;     // mean over pairs of angle(E_ij) / path_ij (deg/m)
  size_t pairs = 0;
  size_t associated = 0;
};

// E_ij = inv(inv(Q_i) Q_j) * (inv(P_i) P_j), Q = truth, P = estimate (evo's RPE). Throws
// InputError when nothing associates or no pair spans delta.
RpeResult ComputeRpe(const std::vector<StampedPose>& truth, const std::vector<StampedPose>& est,
                     const RpeOptions& options = {});

}  // namespace ceilsim::eval
