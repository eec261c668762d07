#include "ceilsim/eval/trajectory_error.h"

#include <algorithm>
#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/eval/umeyama.h"

namespace ceilsim::eval {
namespace {

struct Associated {
  std::vector<Eigen::Isometry3d> truth, est;
};

Associated AssociateOrThrow(const std::vector<StampedPose>& truth, const std::vector<StampedPose>& est,
                            const AssociationOptions& options) {
  if (!(options.max_difference > 0.0) || !std::isfinite(options.max_difference))
    throw InputError("max_difference = " + std::to_string(options.max_difference) + " s is invalid (> 0)");
  Associated a;
  for (const auto& [i, j] : Associate(truth, est, options)) {
    a.truth.push_back(truth[i].pose);
    a.est.push_back(est[j].pose);
  }
  if (a.truth.empty())
    throw InputError("no poses associate between the truth (" + std::to_string(truth.size()) +
                     " poses) and the estimate (" + std::to_string(est.size()) +
                     " poses) within max_difference " + std::to_string(options.max_difference) + " s");
  return a;
}

// Umeyama alignment of the estimate's positions onto the truth's.
Eigen::Matrix4d AlignmentOf(const Associated& a, Alignment align) {
  if (align == Alignment::kNone) return Eigen::Matrix4d::Identity();
  if (a.truth.size() < 3)
    throw InputError("alignment " + std::string(AlignmentName(align)) + " needs at least 3 associated poses, got " +
                     std::to_string(a.truth.size()));
  std::vector<Eigen::Vector3d> src, dst;
  for (size_t k = 0; k < a.truth.size(); ++k) {
    src.push_back(a.est[k].translation());
    dst.push_back(a.truth[k].translation());
  }
  return Umeyama(src, dst, align == Alignment::kSim3);
}

// Applies a similarity T = [sR t] to a pose: rotation R * R_p, translation sR t_p + t.
Eigen::Isometry3d Apply(const Eigen::Matrix4d& T, const Eigen::Isometry3d& p, double scale) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const Eigen::Matrix3d sR = T.topLeftCorner<3, 3>();
  out.linear() = sR / scale * p.linear();
  out.translation() = sR * p.translation() + T.topRightCorner<3, 1>();
  return out;
}

double ScaleOf(const Eigen::Matrix4d& T) { return std::cbrt(T.topLeftCorner<3, 3>().determinant()); }

// angle = acos((tr R - 1) / 2), computed as 2 atan2(|q.vec|, |q.w|) from the quaternion:
// acos loses half the digits near 0 (1e-8 rad of noise on an identity).
double RotationAngle(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

}  // namespace

Alignment ParseAlignment(const std::string& text, const std::string& what) {
  if (text == "none") return Alignment::kNone;
  if (text == "se3") return Alignment::kSe3;
  if (text == "sim3") return Alignment::kSim3;
  throw InputError(what + ": '" + text + "' is not an alignment (se3, sim3 or none)");
}

const char* AlignmentName(Alignment a) {
  switch (a) {
    case Alignment::kNone: return "none";
    case Alignment::kSe3: return "se3";
    case Alignment::kSim3: return "sim3";
  }
  return "?";
}

ErrorStats Summarise(std::vector<double> e) {
  ErrorStats s;
  s.count = e.size();
  if (e.empty()) return s;
  double sum = 0.0, sum2 = 0.0;
  for (double v : e) {
    sum += v;
    sum2 += v * v;
  }
  const double n = double(e.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(sum2 / n);
  s.std = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));  // population std, as evo
  std::sort(e.begin(), e.end());
  s.min = e.front();
  s.max = e.back();
  s.median = e.size() % 2 ? e[e.size() / 2] : 0.5 * (e[e.size() / 2 - 1] + e[e.size() / 2]);
  return s;
}

AteResult ComputeAte(const std::vector<StampedPose>& truth, const std::vector<StampedPose>& est,
                     Alignment align, const AssociationOptions& association) {
  const Associated a = AssociateOrThrow(truth, est, association);
  AteResult r;
  r.associated = a.truth.size();
  r.alignment = AlignmentOf(a, align);
  r.scale = ScaleOf(r.alignment);
  const Eigen::Matrix3d sR = r.alignment.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = r.alignment.topRightCorner<3, 1>();
  for (size_t k = 0; k < a.truth.size(); ++k)
    r.errors.push_back((a.truth[k].translation() - (sR * a.est[k].translation() + t)).norm());
  r.translation = Summarise(r.errors);
  return r;
}

RpeResult ComputeRpe(const std::vector<StampedPose>& truth, const std::vector<StampedPose>& est,
                     const RpeOptions& options) {
  if (!(options.delta > 0.0) || !std::isfinite(options.delta))
    throw InputError("delta = " + std::to_string(options.delta) + " m is invalid (> 0)");
  if (!(options.rel_tol >= 0.0 && options.rel_tol < 1.0))
    throw InputError("rel_tol = " + std::to_string(options.rel_tol) + " is invalid (in [0, 1))");
  Associated a = AssociateOrThrow(truth, est, options.association);
  if (options.align != Alignment::kNone) {
    const Eigen::Matrix4d T = AlignmentOf(a, options.align);
    const double s = ScaleOf(T);
    for (Eigen::Isometry3d& p : a.est) p = Apply(T, p, s);
  }
  // Accumulated path length along the truth.
  const size_t n = a.truth.size();
  std::vector<double> path(n, 0.0);
  for (size_t k = 1; k < n; ++k)
    path[k] = path[k - 1] + (a.truth[k].translation() - a.truth[k - 1].translation()).norm();
  std::vector<std::pair<size_t, size_t>> pairs;
  if (options.all_pairs) {
    // evo filters.filter_pairs_by_path(all_pairs=True).
    const double tol = options.rel_tol * options.delta;
    for (size_t i = 0; i + 1 < n; ++i) {
      const double target = path[i] + options.delta;
      auto it = std::lower_bound(path.begin() + long(i) + 1, path.end(), target);
      size_t best = n;
      double best_d = 0.0;
      for (auto c : {it, it == path.begin() + long(i) + 1 ? it : it - 1}) {
        if (c == path.end()) continue;
        const double d = std::abs(*c - target);
        if (best == n || d < best_d) {
          best = size_t(c - path.begin());
          best_d = d;
        }
      }
      if (best < n && best_d <= tol) pairs.emplace_back(i, best);
    }
  } else {
    // evo filters.filter_pairs_by_path(all_pairs=False): ids where the path since the last id
    // reaches delta (the first pose is an id), then consecutive ids.
    std::vector<size_t> ids;
    double current = 0.0;
    for (size_t k = 0; k < n; ++k) {
      if (k > 0) current += path[k] - path[k - 1];
      if (k == 0 || current >= options.delta) {
        ids.push_back(k);
        current = 0.0;
      }
    }
    for (size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
  }
  if (pairs.empty())
    throw InputError("no pose pair of the truth spans delta = " + std::to_string(options.delta) +
                     " m (the truth's path is " + std::to_string(path.back()) + " m long)");
  RpeResult r;
  r.associated = n;
  r.pairs = pairs.size();
  std::vector<double> te, re;
  double per_m_t = 0.0, per_m_r = 0.0;
  for (const auto& [i, j] : pairs) {
    const Eigen::Isometry3d rel_truth = a.truth[i].inverse() * a.truth[j];
    const Eigen::Isometry3d rel_est = a.est[i].inverse() * a.est[j];
    const Eigen::Isometry3d E = rel_truth.inverse() * rel_est;
    const double length = path[j] - path[i];
    te.push_back(E.translation().norm());
    re.push_back(Rad2Deg(RotationAngle(E.linear())));
    per_m_t += te.back() / length;
    per_m_r += re.back() / length;
  }
  r.translation = Summarise(te);
  r.rotation = Summarise(re);
  r.translation_per_metre = per_m_t / double(pairs.size());
  r.rotation_per_metre = per_m_r / double(pairs.size());
  return r;
}

}  // namespace ceilsim::eval
