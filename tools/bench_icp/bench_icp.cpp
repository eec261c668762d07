// bench_icp: times scan-to-map ICP on the shared problem (/work/shared/data/icp) and sweeps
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

// Success criterion of the basin sweep: within 1 mm and 0.05 deg of the truth.
bool Success(const Eigen::Isometry3d& est, const Eigen::Isometry3d& truth) {
  const PoseError e = ComparePoses(est, truth);
  return e.translation < 1e-3 && e.rotation < Deg2Rad(0.05);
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
  std::string data = "/work/shared/data/icp", scan_name = "icp_scan_320x240.ply";
  double voxel = 0.10;
  int repeat = 21, threads = 2;
  bool basin = false;
  int leaf = 20, iterations = 30;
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
    const Eigen::Isometry3d T_init = ReadTransformFile(data + "/icp_truth.txt", "T_init");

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
      // Yaw sweep (translation error 0) and translation sweep (along T_init's perturbation
      // direction, yaw 0), both with the default options (max correspondence 0.5 m).
      const Eigen::Vector3d dir = (T_init.translation() - T_true.translation()).normalized();
      for (IcpMethod method : {IcpMethod::kPointToPlane, IcpMethod::kPointToPoint}) {
        RegistrationOptions opt;
        opt.method = method;
        opt.threads = threads;
        opt.convergence.max_iterations = 100;
        std::printf("basin %s, yaw (deg, + and -):", IcpMethodName(method));
        for (double deg = 5; deg <= 90; deg += 5) {
          const bool p = Success(Register(source, index, Perturb(T_true, Deg2Rad(deg), {}), opt).pose, T_true);
          const bool m = Success(Register(source, index, Perturb(T_true, -Deg2Rad(deg), {}), opt).pose, T_true);
          std::printf(" %g:%c%c", deg, p ? '+' : '.', m ? '+' : '.');
        }
        std::printf("\nbasin %s, translation (m, +dir and -dir):", IcpMethodName(method));
        for (double d = 0.1; d <= 1.5 + 1e-9; d += 0.1) {
          const bool p = Success(Register(source, index, Perturb(T_true, 0, d * dir), opt).pose, T_true);
          const bool m = Success(Register(source, index, Perturb(T_true, 0, -d * dir), opt).pose, T_true);
          std::printf(" %.1f:%c%c", d, p ? '+' : '.', m ? '+' : '.');
        }
        std::printf("\nbasin %s, yaw + 0.3 m combined:", IcpMethodName(method));
        for (double deg = 5; deg <= 60; deg += 5) {
          const bool p = Success(Register(source, index, Perturb(T_true, Deg2Rad(deg), 0.3 * dir), opt).pose, T_true);
          std::printf(" %g:%c", deg, p ? '+' : '.');
        }
        std::printf("\n");
      }
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "bench_icp: %s\n", e.what());
    return 2;
  }
  return 0;
}
