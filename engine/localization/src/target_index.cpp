#include "ceilsim/localization/target_index.h"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <nanoflann.hpp>
#include <string>

#include "ceilsim/core/error.h"
#include "ceilsim/core/parallel_chunks.h"
#include "ceilsim/localization/symmetric_eigen3.h"

namespace ceilsim::localization {
namespace {

struct PointsAdaptor {
  const std::vector<Eigen::Vector3d>* points;
  size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(size_t i, size_t d) const { return (*points)[i][Eigen::Index(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

// A one-nearest result set whose search radius starts at the correspondence threshold, so
// the tree prunes every branch farther than it (nanoflann accepts any result-set type).
class BoundedNearest {
 public:
  using DistanceType = double;
  using IndexType = size_t;
  explicit BoundedNearest(double max_squared) : worst_(max_squared) {}
  size_t size() const { return found_ ? 1 : 0; }
  bool full() const { return true; }
  bool addPoint(double dist, size_t index) {
    if (dist < worst_) {
      worst_ = dist;
      index_ = index;
      found_ = true;
    }
    return true;
  }
  double worstDist() const { return worst_; }
  bool found() const { return found_; }
  size_t index() const { return index_; }

 private:
  double worst_;
  size_t index_ = 0;
  bool found_ = false;
};

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

struct TargetIndex::Tree {
  using Index =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                          PointsAdaptor, 3, size_t>;
  PointsAdaptor adaptor;
  Index index;
  Tree(const std::vector<Eigen::Vector3d>* points, int leaf)
      : adaptor{points},
        index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(size_t(leaf))) {}
};

void TargetIndexOptions::Validate() const {
  if (leaf_size < 1 || leaf_size > 1000)
    throw InputError("target_index.leaf_size: " + std::to_string(leaf_size) + " not in 1..1000");
  if (normal_neighbours < 3 || normal_neighbours > 200)
    throw InputError("target_index.normal_neighbours: " + std::to_string(normal_neighbours) +
                     " not in 3..200");
  if (threads < 1 || threads > 256)
    throw InputError("target_index.threads: " + std::to_string(threads) + " not in 1..256");
}

TargetIndex::TargetIndex() = default;
TargetIndex::TargetIndex(const TargetIndexOptions& options) : options_(options) {
  options_.Validate();
}
TargetIndex::~TargetIndex() = default;
TargetIndex::TargetIndex(TargetIndex&&) noexcept = default;
TargetIndex& TargetIndex::operator=(TargetIndex&&) noexcept = default;

TargetIndex::TargetIndex(const PointCloud& cloud, const TargetIndexOptions& options)
    : TargetIndex(cloud.points, cloud.normals, options) {}

TargetIndex::TargetIndex(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals,
                         const TargetIndexOptions& options)
    : options_(options) {
  options_.Validate();
  Build(std::move(points), std::move(normals));
}

namespace {
void CheckVariances(const std::vector<double>& v, size_t points, const char* what) {
  if (!v.empty() && v.size() != points)
    throw InputError("target: " + std::to_string(v.size()) + " noise variances for " +
                     std::to_string(points) + " " + what);
  for (double x : v)
    if (!(x >= 0.0) || !std::isfinite(x))
      throw InputError("target: noise variance " + std::to_string(x) + " is not finite and >= 0");
}
}  // namespace

void TargetIndex::Build(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals,
                        std::vector<double> noise_variances) {
  if (!normals.empty() && normals.size() != points.size())
    throw InputError("target: " + std::to_string(normals.size()) + " normals for " +
                     std::to_string(points.size()) + " points");
  CheckVariances(noise_variances, points.size(), "points");
  points_.clear();
  normals_.clear();
  variances_.clear();
  timing_ = {};
  points_.reserve(points.size());
  if (!normals.empty()) normals_.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    points_.push_back(points[i]);
    if (!normals.empty())
      normals_.push_back(normals[i].allFinite() ? normals[i] : Eigen::Vector3d::Zero());
    if (!noise_variances.empty()) variances_.push_back(noise_variances[i]);
  }
  RebuildTree();
  if (normals_.empty() && options_.compute_normals) EstimateNormalsFrom(0);
}

void TargetIndex::Add(const std::vector<Eigen::Vector3d>& points,
                      const std::vector<Eigen::Vector3d>& normals,
                      const std::vector<double>& noise_variances) {
  if (!normals.empty() && normals.size() != points.size())
    throw InputError("target: " + std::to_string(normals.size()) + " normals for " +
                     std::to_string(points.size()) + " added points");
  CheckVariances(noise_variances, points.size(), "added points");
  const size_t first = points_.size();
  if (first > 0 && variances_.size() != (noise_variances.empty() ? 0 : first) && !points.empty())
    throw InputError(variances_.empty()
                         ? "target: noise variances added to a target built without them"
                         : "target: points added without noise variances to a target with them");
  const bool had = first == 0 || has_normals();
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    points_.push_back(points[i]);
    if (had && !normals.empty()) normals_.push_back(normals[i]);
    if (!noise_variances.empty()) variances_.push_back(noise_variances[i]);
  }
  timing_ = {};
  RebuildTree();
  if (normals_.size() == points_.size()) return;
  if (had && options_.compute_normals)
    EstimateNormalsFrom(first);  // normals_ holds exactly the first `first` normals
  else
    normals_.clear();
}

void TargetIndex::RebuildTree() {
  const auto t0 = std::chrono::steady_clock::now();
  tree_.reset();
  if (!points_.empty()) tree_ = std::make_unique<Tree>(&points_, options_.leaf_size);
  timing_.tree_ms = MsSince(t0);
}

void TargetIndex::EstimateNormalsFrom(size_t first) {
  const auto t0 = std::chrono::steady_clock::now();
  normals_.resize(points_.size(), Eigen::Vector3d::Zero());
  const int k = options_.normal_neighbours;
  std::vector<Eigen::Vector3d> moved(options_.project_to_surface ? points_.size() - first : 0);
  parallel::ForEachChunk(
      points_.size() - first, 4096, options_.threads, [&](size_t, size_t begin, size_t end) {
        for (size_t i = first + begin; i < first + end; ++i) {
          const std::vector<size_t> nb = KNearest(points_[i], k);
          double variation = 0.0, noise = 0.0;
          if (!variances_.empty()) {
            for (size_t j : nb) noise += variances_[j];
            noise /= double(std::max<size_t>(nb.size(), 1));
          }
          normals_[i] = PcaNormal(points_, nb, &variation, noise);
          if (options_.max_surface_variation > 0.0 && variation > options_.max_surface_variation)
            normals_[i].setZero();  // a crease or corner: no plane
          if (!options_.project_to_surface) continue;
          if (normals_[i].isZero()) {
            moved[i - first] = points_[i];
            continue;
          }
          Eigen::Vector3d mean = Eigen::Vector3d::Zero();
          for (size_t j : nb) mean += points_[j];
          mean /= double(std::max<size_t>(nb.size(), 1));
          const Eigen::Vector3d& n = normals_[i];
          moved[i - first] = points_[i] - n * n.dot(points_[i] - mean);
        }
      });
  if (options_.project_to_surface) {
    for (size_t i = first; i < points_.size(); ++i) points_[i] = moved[i - first];
    timing_.normals_ms = MsSince(t0);
    RebuildTree();
    return;
  }
  timing_.normals_ms = MsSince(t0);
}

int64_t TargetIndex::Nearest(const Eigen::Vector3d& query, double max_distance,
                             double* squared_distance) const {
  if (!tree_) return -1;
  BoundedNearest result(max_distance * max_distance);
  tree_->index.findNeighbors(result, query.data(), nanoflann::SearchParams());
  if (!result.found()) return -1;
  if (squared_distance) *squared_distance = result.worstDist();
  return int64_t(result.index());
}

std::vector<size_t> TargetIndex::KNearest(const Eigen::Vector3d& query, int k) const {
  if (!tree_ || k <= 0) return {};
  const size_t n = std::min(size_t(k), points_.size());
  std::vector<size_t> idx(n);
  std::vector<double> d2(n);
  nanoflann::KNNResultSet<double, size_t> result(n);
  result.init(idx.data(), d2.data());
  tree_->index.findNeighbors(result, query.data(), nanoflann::SearchParams());
  idx.resize(result.size());
  return idx;
}

Eigen::Vector3d PcaNormal(const std::vector<Eigen::Vector3d>& points,
                          const std::vector<size_t>& neighbours, double* surface_variation,
                          double noise_variance) {
  if (surface_variation) *surface_variation = 1.0;
  if (neighbours.size() < 3) return Eigen::Vector3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i : neighbours) mean += points[i];
  mean /= double(neighbours.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i : neighbours) {
    const Eigen::Vector3d d = points[i] - mean;
    cov += d * d.transpose();
  }
  const SymmetricEigen3 es = SmallestEigen(cov);  // closed form (symmetric_eigen3.h)
  if (surface_variation) {
    // Per point (the covariance above is a sum over the neighbours); the noise adds its
    // variance to every eigenvalue, so it is taken from the smallest only where it is known.
    const Eigen::Vector3d l = es.values / double(neighbours.size());
    const double l0 = std::max(0.0, l(0) - noise_variance);
    const double sum = l0 + std::max(0.0, l(1)) + std::max(0.0, l(2));
    *surface_variation = sum > 0.0 ? l0 / sum : 1.0;
  }
  return es.smallest_vector;  // unit
}

}  // namespace ceilsim::localization
