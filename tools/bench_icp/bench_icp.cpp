// bench_icp: times scan-to-map ICP on the shared problem (tests/data/icp) and sweeps
// its convergence basin.
//   bench_icp [--data DIR] [--scan NAME] [--voxel M] [--repeat N] [--threads N] [--basin]
// Prints the index build time, then per method the median registration time, errors against
// T_true and, with --basin, the largest yaw / translation offsets from which it converges.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/core/io.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/localization/registration.h"
#include "ceilsim/localization/se3.h"
#include "ceilsim/localization/target_index.h"
#include "ceilsim/localization/transform_file.h"
#include "ceilsim/localization/voxel_downsample.h"

using namespace ceilsim;
using namespace ceilsim::localization;

namespace {

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Success criterion of the basin sweep: within 1 cm and 0.5 deg of the truth (the right
// minimum; point-to-point's accuracy floor here is a few mm, so a tighter bound would test
// accuracy rather than convergence).
bool Success(const Eigen::Isometry3d& est, const Eigen::Isometry3d& truth) {
  const PoseError e = ComparePoses(est, truth);
  return e.translation < 1e-2 && e.rotation < Deg2Rad(0.5);
}

// T_true perturbed by a yaw about the camera centre (world z) and a translation along dir.
Eigen::Isometry3d Perturb(const Eigen::Isometry3d& truth, double yaw, const Eigen::Vector3d& dt) {
  Eigen::Isometry3d T = truth;
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * truth.linear();
  T.translation() += dt;
  return T;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = CEILSIM_ICP_DATA, scan_name = "icp_scan_320x240.ply";
  double voxel = 0.10;
  int repeat = 21, threads = 2;
  bool basin = false;
  int leaf = 20, iterations = 30;
  double yaw_deg = 0.0, shift = 0.0;
  bool custom_init = false;
  double teps = 1e-5, reps = 1e-6, kernel = 0.0, max_distance = 0.5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data") data = next();
    else if (a == "--scan") scan_name = next();
    else if (a == "--voxel") voxel = std::atof(next().c_str());
    else if (a == "--repeat") repeat = std::max(1, std::atoi(next().c_str()));
    else if (a == "--threads") threads = std::max(1, std::atoi(next().c_str()));
    else if (a == "--basin") basin = true;
    else if (a == "--yaw") yaw_deg = std::atof(next().c_str()), custom_init = true;
    else if (a == "--shift") shift = std::atof(next().c_str()), custom_init = true;
    else if (a == "--leaf") leaf = std::atoi(next().c_str());
    else if (a == "--iterations") iterations = std::atoi(next().c_str());
    else if (a == "--teps") teps = std::atof(next().c_str());
    else if (a == "--reps") reps = std::atof(next().c_str());
    else if (a == "--kernel") kernel = std::atof(next().c_str());
    else if (a == "--max-distance") max_distance = std::atof(next().c_str());
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  try {
    const PointCloud map = ReadPly(data + "/icp_map.ply");
    const PointCloud scan = ReadPly(data + "/" + scan_name);
    const Eigen::Isometry3d T_true = ReadTransformFile(data + "/icp_truth.txt", "T_true");
    const Eigen::Isometry3d T_file = ReadTransformFile(data + "/icp_truth.txt", "T_init");
    const Eigen::Vector3d dir = (T_file.translation() - T_true.translation()).normalized();
    const Eigen::Isometry3d T_init =
        custom_init ? Perturb(T_true, Deg2Rad(yaw_deg), shift * dir) : T_file;

    auto t0 = std::chrono::steady_clock::now();
    TargetIndexOptions index_options;
    index_options.leaf_size = leaf;
    const TargetIndex index(map, index_options);
    const double build_ms = Ms(t0);
    std::printf("map %zu points, index built in %.1f ms (tree %.1f ms, normals %.1f ms)\n",
                index.size(), build_ms, index.timing().tree_ms, index.timing().normals_ms);

    std::vector<double> ds_ms;
    std::vector<Eigen::Vector3d> source;
    for (int r = 0; r < repeat; ++r) {
      t0 = std::chrono::steady_clock::now();
      source = voxel > 0 ? VoxelDownsample(scan.points, voxel) : scan.points;
      ds_ms.push_back(Ms(t0));
    }
    std::printf("scan %s: %zu points, voxel %.3f m -> %zu points, downsampling %.2f ms\n",
                scan_name.c_str(), scan.points.size(), voxel, source.size(), Median(ds_ms));

    for (IcpMethod method : {IcpMethod::kPointToPlane, IcpMethod::kPointToPoint}) {
      RegistrationOptions opt;
      opt.method = method;
      opt.threads = threads;
      opt.kernel_scale = kernel;
      opt.convergence.max_iterations = iterations;
      opt.convergence.translation_epsilon = teps;
      opt.convergence.rotation_epsilon = reps;
      opt.convergence.max_correspondence_distance = max_distance;
      std::vector<double> times;
      RegistrationResult res;
      for (int r = 0; r < repeat; ++r) {
        t0 = std::chrono::steady_clock::now();
        res = Register(source, index, T_init, opt);
        times.push_back(Ms(t0));
      }
      const PoseError e = ComparePoses(res.pose, T_true);
      std::printf("%-11s threads %d: median %.2f ms (min %.2f), %d iterations%s, fitness %.4f, "
                  "rmse %.3f mm, error %.4f mm / %.5f deg\n",
                  IcpMethodName(method), threads, Median(times),
                  *std::min_element(times.begin(), times.end()), res.iterations,
                  res.converged ? "" : " (not converged)", res.fitness, res.inlier_rmse * 1e3,
                  e.translation * 1e3, Rad2Deg(e.rotation));
    }

    if (basin) {
      // Offsets applied to T_true: a yaw about the camera centre (world z), a translation along
      // T_init's perturbation direction, and both. Each offset is tried with + and - sign;
      // the basin is the largest offset up to which every tried offset converged (Success).
      for (IcpMethod method : {IcpMethod::kPointToPlane, IcpMethod::kPointToPoint}) {
        for (double tau : {0.5, 1.0, 2.0}) {
          RegistrationOptions opt;
          opt.method = method;
          opt.threads = threads;
          opt.convergence.max_iterations = 100;
          opt.convergence.max_correspondence_distance = tau;
          auto ok = [&](double yaw, double d) {
            return Success(Register(source, index, Perturb(T_true, yaw, d * dir), opt).pose, T_true) &&
                   Success(Register(source, index, Perturb(T_true, -yaw, -d * dir), opt).pose, T_true);
          };
          double yaw_ok = 0, yaw_fail = -1, d_ok = 0, d_fail = -1, combo_ok = 0, combo_fail = -1;
          for (double deg = 5; deg <= 90 && yaw_fail < 0; deg += 5)
            (ok(Deg2Rad(deg), 0) ? yaw_ok : yaw_fail) = deg;
          for (double d = 0.1; d <= 2.0 + 1e-9 && d_fail < 0; d += 0.1)
            (ok(0, d) ? d_ok : d_fail) = d;
          for (double deg = 5; deg <= 90 && combo_fail < 0; deg += 5)
            (ok(Deg2Rad(deg), 0.3) ? combo_ok : combo_fail) = deg;
          std::printf("basin %-11s tau %.1f m: yaw ok to %g deg (fails %g), translation ok to "
                      "%.1f m (fails %.1f), yaw with 0.3 m ok to %g deg (fails %g)\n",
                      IcpMethodName(method), tau, yaw_ok, yaw_fail, d_ok, d_fail, combo_ok,
                      combo_fail);
        }
      }
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "bench_icp: %s\n", e.what());
    return 2;
  }
  return 0;
}
