#pragma once
// A planar pose graph (Grisetti, Kuemmerle, Stachniss & Burgard 2010, "A tutorial on
// graph-based SLAM"): nodes are poses (x, y, yaw), edges relative-pose measurements with an
// information matrix; Gauss-Newton on the sum of squared Mahalanobis errors, the normal
// equations solved sparse (Eigen SimplicialLDLT). Node 0 is held (the known start: the gauge).
#include <Eigen/Core>
#include <vector>

namespace ceilsim::localization {

struct Pose2 {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

// The pose of b in a's frame, and its inverse operation.
Pose2 Between(const Pose2& a, const Pose2& b);
Pose2 Compose(const Pose2& a, const Pose2& relative);

struct PoseGraphEdge {
  int from = 0, to = 0;
  Pose2 measurement;            // pose of `to` in the frame of `from`
  Eigen::Matrix3d information;  // inverse covariance of (x, y, yaw) of the measurement
  bool robust = false;          // Cauchy kernel (loop closures that may be wrong)
};

struct PoseGraphOptions {
  int max_iterations = 20;
  double epsilon = 1e-9;      // stop when the step's largest entry (m or rad) is below this
  double cauchy_scale = 3.0;  // robust edges: weight 1 / (1 + chi2 / c^2), chi2 Mahalanobis
};

struct PoseGraphResult {
  int iterations = 0;
  double initial_chi2 = 0.0, final_chi2 = 0.0;  // sum of e^T Omega e (robust edges unweighted)
  bool solved = true;  // false: the normal equations were singular (a node without edges)
};

class PoseGraph {
 public:
  int AddNode(const Pose2& initial);  // returns its index
  // Throws std::invalid_argument for an unknown node, from == to, or an information matrix
  // that is not symmetric positive semi-definite and finite.
  void AddEdge(const PoseGraphEdge& edge);
  PoseGraphResult Optimize(const PoseGraphOptions& options = {});
  // Error of one edge at the current nodes: (x, y, yaw) in the measurement's frame.
  Eigen::Vector3d EdgeError(const PoseGraphEdge& edge) const;

  const std::vector<Pose2>& nodes() const { return nodes_; }
  void SetNode(int i, const Pose2& p) { nodes_.at(size_t(i)) = p; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  size_t size() const { return nodes_.size(); }

 private:
  double Chi2(const PoseGraphOptions& options, bool weighted) const;
  std::vector<Pose2> nodes_;
  std::vector<PoseGraphEdge> edges_;
};

}  // namespace ceilsim::localization
