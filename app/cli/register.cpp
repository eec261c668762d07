// `ceilsim register --source S.ply --target T.ply [--init FILE] [--method point2plane|point2point]
//  [--threads N] [--repeat N] [--voxel M] [--max-distance M] [--max-iterations N]
//  [--coarse V:D,...]`:
// scan-to-map ICP (engine/localization). Prints T(target <- source) row-major, fitness, inlier
// RMSE, iterations and the median wall time of the registration (coarse levels, then the
// fine one) alone over --repeat runs; the
// target's search structure is built once and timed on its own line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "ceilsim/localization/coarse_to_fine.h"
#include "ceilsim/localization/registration.h"
#include "ceilsim/localization/registration_guard.h"
#include "ceilsim/localization/target_index.h"
#include "ceilsim/localization/transform_file.h"
#include "ceilsim/localization/voxel_downsample.h"
#include "cli/verb.h"

namespace ceilsim::cli {
namespace {

using namespace ceilsim::localization;
using Clock = std::chrono::steady_clock;

struct RegisterArgs {
  std::string source, target, init, method = "point2plane";
  int threads = 2, repeat = 1, max_iterations = 30;
  double voxel = 0.10, max_distance = 0.5;
  // Coarser levels registered first (docs/localization.md "Convergence basin"); "none" = off.
  std::string coarse = "0.4:1.0";
};

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

int RunRegister(const RegisterArgs& a) {
  RegistrationOptions options;
  options.method = ParseIcpMethod(a.method, "--method");
  options.threads = a.threads;
  options.convergence.max_iterations = a.max_iterations;
  options.convergence.max_correspondence_distance = a.max_distance;
  options.Validate();
  if (a.repeat < 1 || a.repeat > 10000)
    throw InputError("--repeat: " + std::to_string(a.repeat) + " not in 1..10000");
  if (a.voxel < 0.0) throw InputError("--voxel: " + std::to_string(a.voxel) + " is negative");
  const Eigen::Isometry3d T_init =
      a.init.empty() ? Eigen::Isometry3d::Identity() : ReadTransformFile(a.init, "T_init");
  const PointCloud source_cloud = ReadPly(a.source);
  const PointCloud target_cloud = ReadPly(a.target);
  if (source_cloud.points.empty()) throw InputError(a.source + ": no points");
  if (target_cloud.points.empty()) throw InputError(a.target + ": no points");

  TargetIndexOptions index_options;
  index_options.threads = a.threads;
  index_options.compute_normals = options.method == IcpMethod::kPointToPlane;
  auto t0 = Clock::now();
  const TargetIndex index(target_cloud, index_options);
  const double build_ms = MsSince(t0);

  t0 = Clock::now();
  const std::vector<Eigen::Vector3d> source =
      a.voxel > 0.0 ? VoxelDownsample(source_cloud.points, a.voxel) : source_cloud.points;
  const double downsample_ms = MsSince(t0);

  // The pyramid: the coarse levels on the full source, then the fine level on `source`.
  const std::vector<PyramidLevel> coarse = ParsePyramidLevels(a.coarse, "--coarse");
  std::vector<double> times;
  RegistrationResult r;
  CoarseToFineResult pyramid;
  for (int i = 0; i < a.repeat; ++i) {
    t0 = Clock::now();
    Eigen::Isometry3d start = T_init;
    if (!coarse.empty()) {
      pyramid = RegisterCoarseToFine(source_cloud.points, index, T_init, coarse, options);
      start = pyramid.result.pose;
    }
    r = Register(source, index, start, options);
    if (!coarse.empty()) r.iterations += pyramid.result.iterations;
    times.push_back(MsSince(t0));
  }
  std::sort(times.begin(), times.end());
  const double median = times.size() % 2
                            ? times[times.size() / 2]
                            : 0.5 * (times[times.size() / 2 - 1] + times[times.size() / 2]);
  const GuardVerdict verdict = CheckRegistration(r);

  std::printf("method: %s, threads %d, max correspondence %.3f m\n", IcpMethodName(options.method),
              options.threads, options.convergence.max_correspondence_distance);
  std::printf("target: %zu points, index built in %.1f ms (tree %.1f ms, normals %.1f ms%s)\n",
              index.size(), build_ms, index.timing().tree_ms, index.timing().normals_ms,
              target_cloud.normals.empty() ? ", estimated by PCA" : ", from the file");
  std::printf("source: %zu points -> %zu (voxel %.3f m, %.2f ms)\n", source_cloud.points.size(),
              source.size(), a.voxel, downsample_ms);
  for (size_t l = 0; l < pyramid.levels.size(); ++l)
    std::printf(
        "coarse level %zu: voxel %.3f m, %zu points, max correspondence %.3f m: %d iterations, "
        "fitness %.6f\n",
        l + 1, coarse[l].voxel, pyramid.source_sizes[l], coarse[l].max_correspondence_distance,
        pyramid.levels[l].iterations, pyramid.levels[l].fitness);
  std::printf("pose (T target<-source, row-major):\n%s", FormatTransform(r.pose).c_str());
  std::printf("fitness: %.6f\n", r.fitness);
  std::printf("inlier_rmse: %.6f m\n", r.inlier_rmse);
  std::printf("iterations: %d (%s)\n", r.iterations, r.converged ? "converged" : "not converged");
  std::printf("registration: median %.3f ms over %d runs\n", median, a.repeat);
  std::printf("guard: %s\n",
              verdict.accepted ? "accepted" : ("refused, " + verdict.reason).c_str());
  return 0;
}

const VerbRegistration kRegister{Verb{
    "register",
    [](CLI::App& sub) -> std::function<int()> {
      auto a = std::make_shared<RegisterArgs>();
      sub.add_option("--source", a->source, "Scan to align (PLY, points in the source frame)")
          ->required();
      sub.add_option("--target", a->target, "Map to align to (PLY; normals used when present)")
          ->required();
      sub.add_option("--init", a->init,
                     "Initial T(target<-source): a file with a 'T_init' block of 16 numbers "
                     "(as icp_truth.txt) or only 16 numbers, row-major (default identity)");
      sub.add_option("--method", a->method, "point2plane (default) or point2point");
      sub.add_option("--threads", a->threads, "Threads (result identical for any count)");
      sub.add_option("--repeat", a->repeat, "Run the registration N times; report the median");
      sub.add_option("--voxel", a->voxel, "Source voxel downsampling, metres (0 = none)");
      sub.add_option("--max-distance", a->max_distance, "Max correspondence distance, metres");
      sub.add_option("--max-iterations", a->max_iterations, "Gauss-Newton iteration cap");
      sub.add_option("--coarse", a->coarse,
                     "Coarse levels registered first, VOXEL:DISTANCE,... in metres (the source "
                     "downsampled to VOXEL, correspondences within DISTANCE), or none")
          ->capture_default_str();
      return [a] { return RunRegister(*a); };
    },
    "Align a scan to a map by ICP (point-to-plane or point-to-point) and time it"}};

}  // namespace
}  // namespace ceilsim::cli
