#pragma once
// The registration target: a map (or a previous scan) with normals and a nearest-neighbour
// search structure (a nanoflann KD-tree, Blanco & Rai 2014). Built once and reused by every
// Register() call; rebuild or extend it as the map grows. Build time is reported separately
// from registration time.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "ceilsim/core/io.h"
#include "ceilsim/localization/registration_target.h"

namespace ceilsim::localization {

struct TargetIndexOptions {
  int leaf_size = 20;           // KD-tree leaf size (nanoflann leaf_max_size; 20 measured fastest)
  bool compute_normals = true;  // estimate normals by PCA when the cloud has none
  int normal_neighbours = 10;   // k of the k-nearest-neighbour PCA
  // After the PCA normals, each new point moves onto the plane of its neighbourhood (through
  // the neighbours' centroid, along the normal): one moving-least-squares step of degree 1
  // (Alexa et al. 2003, "Computing and rendering point set surfaces"). A noisy surface sampled
  // as voxel centroids forms grid-aligned sheets a voxel apart, which make ICP snap to the
  // grid; projected, they collapse to one surface.
  bool project_to_surface = false;
  // Points whose neighbourhood's surface variation (PcaNormal) exceeds this sit on a crease or
  // a corner, where a PCA normal mixes two planes and biases point-to-plane ICP: they get a
  // zero normal (no plane constraint) and are not projected. 0 = keep every normal.
  double max_surface_variation = 0.0;
  int threads = 2;  // threads for normal estimation (result independent of it)
  // Throws InputError naming the field when a value is out of range.
  void Validate() const;
};

// Measured cost of the last Build()/Add(), milliseconds.
struct TargetIndexTiming {
  double tree_ms = 0.0;
  double normals_ms = 0.0;
};

class TargetIndex : public RegistrationTarget {
 public:
  TargetIndex();
  explicit TargetIndex(const TargetIndexOptions& options);  // empty, built later
  // Builds from a cloud's points and, when given (one per point), its normals.
  explicit TargetIndex(const PointCloud& cloud, const TargetIndexOptions& options = {});
  TargetIndex(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals,
              const TargetIndexOptions& options = {});
  ~TargetIndex() override;
  TargetIndex(TargetIndex&&) noexcept;
  TargetIndex& operator=(TargetIndex&&) noexcept;

  // Replaces the target. `normals` is empty or one per point; empty -> PCA normals when
  // options.compute_normals. Non-finite points are dropped. `noise_variances` (m^2, empty or
  // one per point) is each point's expected positional noise variance: the crease test
  // (max_surface_variation) subtracts the neighbourhood's mean from the PCA's smallest
  // eigenvalue, so a noisy plane is not taken for a crease.
  void Build(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals = {},
             std::vector<double> noise_variances = {});
  // Appends points (e.g. a registered scan moved into the map frame) and rebuilds the tree.
  // Points added without normals get PCA normals computed over the whole grown map.
  // `noise_variances` as in Build(); when the target has them, added points need them too.
  void Add(const std::vector<Eigen::Vector3d>& points,
           const std::vector<Eigen::Vector3d>& normals = {},
           const std::vector<double>& noise_variances = {});

  const std::vector<Eigen::Vector3d>& points() const override { return points_; }
  const std::vector<Eigen::Vector3d>& normals() const override { return normals_; }
  const TargetIndexTiming& timing() const { return timing_; }
  const TargetIndexOptions& options() const { return options_; }

  // Index of the nearest point strictly closer than max_distance, or -1; writes its squared
  // distance. Thread-safe (const).
  int64_t Nearest(const Eigen::Vector3d& query, double max_distance,
                  double* squared_distance) const override;
  // The k nearest points (fewer when the target is smaller), nearest first.
  std::vector<size_t> KNearest(const Eigen::Vector3d& query, int k) const;

 private:
  struct Tree;
  void RebuildTree();
  void EstimateNormalsFrom(size_t first);

  TargetIndexOptions options_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector3d> normals_;
  std::vector<double> variances_;  // empty or one per point
  std::unique_ptr<Tree> tree_;
  TargetIndexTiming timing_;
};

// PCA normal of a neighbourhood: the eigenvector of the smallest eigenvalue of the
// covariance (Hoppe et al. 1992, "Surface reconstruction from unorganized points").
// Zero vector when fewer than 3 points. The sign is arbitrary (point-to-plane ignores it).
// When `surface_variation` is given it receives lambda0 / (lambda0 + lambda1 + lambda2) of the
// covariance (Pauly, Gross & Kobbelt 2002): 0 on a plane, about 1/3 at a corner. With a
// `noise_variance` (m^2, the points' expected noise along any direction) the eigenvalues are
// taken per point and lambda0 less that variance (clamped at 0) enters the ratio: a plane
// sampled with that noise scores about 0, whatever the noise.
Eigen::Vector3d PcaNormal(const std::vector<Eigen::Vector3d>& points,
                          const std::vector<size_t>& neighbours,
                          double* surface_variation = nullptr, double noise_variance = 0.0);

}  // namespace ceilsim::localization
