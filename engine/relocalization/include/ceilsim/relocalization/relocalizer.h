#pragma once
// Global relocalization against the robot's OWN map: augmented Monte-Carlo localization
// (Thrun, Burgard & Fox, Probabilistic Robotics, Table 8.3) over (x, y, yaw) with the
// likelihood-field sensor model (ch. 6.4) on a planar scan cut from the range image, low-variance
// resampling (Table 4.4) and random particles when the likelihood collapses (w_fast / w_slow).
// When most of the weight sits in one cluster, ICP (localization::Register, point-to-plane)
// refines the cluster's pose against the map's points and verifies it (fitness, inlier RMSE,
// and the refined pose staying near the cluster); only then the pose is "found".
// z and pitch are known from the sensor mount. The map's free space is derived from the map:
// cells where the floor was observed, at least the robot's radius from the band's obstacles.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ceilsim/core/intrinsics.h"
#include "ceilsim/core/io.h"
#include "ceilsim/localization/registration.h"
#include "ceilsim/localization/target_index.h"
#include "ceilsim/relocalization/likelihood_field.h"
#include "ceilsim/relocalization/scan_agreement.h"
#include "ceilsim/relocalization/scan_beams.h"
#include "ceilsim/relocalization/solid_cells.h"
#include "ceilsim/robot/odometry.h"
#include "ceilsim/robot/robot.h"

namespace ceilsim::relocalization {

struct RelocalizerOptions {
  LikelihoodFieldOptions field;
  ScanBeamOptions beams;
  double robot_radius = 0.2;       // m: particles keep this far from the band's obstacles
  double free_cell = 0.1;          // m: cells of the floor-evidence grid
  double floor_max_z = 0.15;       // m: map points below this height are floor evidence
  int initial_particles = 200000;  // spread over the free space at the start
  int particles = 30000;           // kept after the first resampling
  double effective_beams = 6.0;    // log-likelihood tempering: the scan counts as this many beams
  double motion_distance_sigma = 0.1;  // m per m driven (sample_motion_model, Table 5.6 style)
  double motion_turn_sigma = 0.1;      // rad per rad turned
  double jitter_xy = 0.02;             // m: roughening after resampling
  double jitter_yaw = 0.01;            // rad
  double alpha_slow = 0.05;            // augmented MCL averaging rates, 0 < slow < fast <= 1
  double alpha_fast = 0.5;
  double max_injection = 0.25;          // at most this share of random particles per frame
  double cluster_radius = 0.3;          // m: a cluster around the best hypothesis
  double cluster_yaw = 0.1745;          // rad (10 deg)
  double converge_mass = 0.5;           // weight share in the cluster that triggers the ICP check
  int min_frames = 3;                   // frames before "found" can be declared
  double icp_voxel = 0.05;              // m: scan downsampling for ICP
  double icp_max_correspondence = 0.3;  // m
  double verify_min_fitness = 0.8;
  double verify_max_rmse = 0.04;    // m
  double verify_max_shift = 0.3;    // m: ICP may move the cluster's pose at most this far...
  double verify_max_turn = 0.1745;  // rad: ...and turn it at most this much
  // The refined pose must also agree with the planar scans of ALL frames since the search
  // began (placed by odometry; each frame may turn by up to +-verify_frame_yaw to absorb turn
  // noise): explained and contradicted beams as scan_agreement.h defines them.
  ScanAgreementOptions agreement;
  SolidCellOptions solid;                 // which map cells block a ray
  double verify_min_explained = 0.96;     // share of all those beams that must be explained
  double verify_frame_yaw = 0.0873;       // rad (5 deg), searched in 1 deg steps
  double verify_max_contradicted = 0.05;  // share of them that may be contradicted
  int hypotheses_checked = 4;             // clusters pre-checked per frame; the best one gets ICP
  int threads = 2;                        // result independent of it
  uint64_t seed = 1;
  // Throws InputError naming the field.
  void Validate() const;
};

struct Particle {
  double x = 0.0, y = 0.0, yaw = 0.0;
  double weight = 0.0;  // normalised over the set
};

enum class RelocalizationStatus { kSearching, kFound, kNoData };
const char* ToString(RelocalizationStatus s);

struct RelocalizationStep {
  RelocalizationStatus status = RelocalizationStatus::kNoData;
  PlanarPose estimate;           // the best cluster's mean, or the ICP-refined pose when found
  double cluster_mass = 0.0;     // weight share in the best cluster
  double mean_likelihood = 0.0;  // w_avg: mean over particles of the per-beam geometric mean
  double w_slow = 0.0, w_fast = 0.0;
  bool likelihood_collapsed = false;  // w_fast < w_slow / 2: the scan fits the belief badly
  size_t beams = 0, particles = 0, injected = 0;
  bool icp_run = false;
  localization::RegistrationResult icp;
  double explained = 0.0;     // share of the search's beams explained at the ICP pose
  double contradicted = 0.0;  // share of the search's beams whose ray crosses the map
  std::string message;        // why not found yet (or the ICP figures)
  double compute_ms = 0.0;
};

class Relocalizer {
 public:
  // map: the robot's own map (world frame), with each point's observation count (PointMap's
  // ToCloud) or without counts. Builds the likelihood field, the solid cells, the free space
  // and the ICP target once. Throws InputError on bad options or a map without points in the band.
  Relocalizer(const PointCloud& map, double sensor_height, double sensor_pitch,
              const RelocalizerOptions& options = {});
  Relocalizer(const std::vector<Eigen::Vector3d>& map_points, double sensor_height,
              double sensor_pitch, const RelocalizerOptions& options = {});
  ~Relocalizer();
  Relocalizer(Relocalizer&&) noexcept;
  Relocalizer& operator=(Relocalizer&&) noexcept;

  // Starts a new global search (particles spread over the free space), e.g. when told lost.
  void Reset(uint64_t seed);
  // One frame: moves the particles by the odometry since the previous Update (ignored on the
  // first), weighs them by the measurement, checks convergence (and ICP), resamples.
  RelocalizationStep Update(const Measurement& m, const OdometryReading& since_last);

  bool found() const { return found_; }
  PlanarPose best() const { return best_; }
  const std::vector<Particle>& hypotheses() const { return particles_; }
  const LikelihoodField& field() const { return field_; }
  const SolidCells& solid() const { return solid_; }
  // The planar scans of every frame of this search placed at `now` (the current frame's pose)
  // by the odometry, each frame turned by its best yaw tweak: how many beams are explained and
  // contradicted. For diagnostics (a simulator can ask it at the true pose).
  ScanAgreement AgreementOfSearch(const PlanarPose& now) const;
  size_t free_cells() const { return free_cells_.size(); }
  double free_area() const;  // m^2
  double build_ms() const { return build_ms_; }
  int frames() const { return frames_; }
  void SetSensorMount(double height, double pitch);

 private:
  void SpreadUniform(size_t count, std::vector<Particle>* out);
  Particle RandomFreeParticle();
  void ApplyMotion(const OdometryReading& odo);
  std::vector<double> ScanLogLikelihoods(const std::vector<Eigen::Vector2d>& beams) const;
  struct Cluster {
    PlanarPose pose;
    double mass = 0.0;
  };
  // Up to `count` clusters, heaviest first, each removed before the next is sought.
  std::vector<Cluster> Clusters(int count) const;
  void Resample(size_t count, double inject_share, size_t* injected);

  RelocalizerOptions options_;
  double sensor_height_ = 0.0, sensor_pitch_ = 0.0;
  LikelihoodField field_;
  SolidCells solid_;
  std::vector<Eigen::Vector2d> free_cells_;  // south-west corners
  std::unique_ptr<localization::TargetIndex> target_;
  std::vector<Particle> particles_;
  struct Seen {  // a frame's planar scan and its pose in the search's odometry frame
    std::vector<Eigen::Vector2d> beams;
    PlanarPose odometry;
  };
  std::vector<Seen> history_;
  PlanarPose odometry_;  // integrated since Reset
  Rng rng_{1};
  int frames_ = 0;
  double w_slow_ = 0.0, w_fast_ = 0.0;
  bool found_ = false;
  PlanarPose best_;
  double build_ms_ = 0.0;
};

}  // namespace ceilsim::relocalization
