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
#include "ceilsim/relocalization/density_field.h"
#include "ceilsim/relocalization/likelihood_field.h"
#include "ceilsim/relocalization/scan_agreement.h"
#include "ceilsim/relocalization/scan_beams.h"
#include "ceilsim/relocalization/solid_cells.h"
#include "ceilsim/relocalization/sustained_lead.h"
#include "ceilsim/robot/odometry.h"
#include "ceilsim/robot/robot.h"

namespace ceilsim::relocalization {

struct RelocalizerOptions {
  LikelihoodFieldOptions field;
  ScanBeamOptions beams;
  double robot_radius = 0.2;  // m: particles keep half of it from the solid cells
  double free_cell = 0.1;     // m: cells of the floor-evidence grid
  // m: free space reaches this far (4-neighbour path over cells clear of the solid cells) from
  // the floor evidence: the floor of a corner the mapping passed by was never in view.
  double free_reach = 1.0;
  double floor_max_z = 0.15;       // m: map points below this height are floor evidence
  int initial_particles = 100000;  // spread over the free space at the start
  int particles = 30000;           // kept after the first resampling
  double effective_beams = 6.0;    // log-likelihood tempering: the scan counts as this many beams
  // Annealing: the filter's k-th frame weighs with sigma_hit = anneal_sigma[k-1] while there
  // are such entries (a particle 0.15 m / 5 deg from the truth must survive the first frames,
  // when particles are sparse; the refinement below finds the exact pose), then field.sigma_hit.
  std::vector<double> anneal_sigma = {0.4, 0.3, 0.2};
  // Negative information in the filter's weights: a free-space probe of a beam (two on every
  // 2nd beam longer than probe_min_range) that lands in a solid cell multiplies the
  // likelihood by probe_hit (tempered like a beam). scan_agreement.h does it thoroughly for
  // the hypotheses; the probes keep the filter's weight off places the scans contradict.
  double probe_hit = 0.2;
  double probe_min_range = 0.6;        // m
  double motion_distance_sigma = 0.1;  // m per m driven (sample_motion_model, Table 5.6 style)
  double motion_turn_sigma = 0.05;     // rad per rad turned
  double jitter_xy = 0.02;             // m: roughening after resampling
  double jitter_yaw = 0.01;            // rad
  double alpha_slow = 0.05;            // augmented MCL averaging rates, 0 < slow < fast <= 1
  double alpha_fast = 0.5;
  double max_injection = 0.25;  // at most this share of random particles per frame
  double cluster_radius = 0.3;  // m: a cluster around a hypothesis
  double cluster_yaw = 0.1745;  // rad (10 deg)
  int min_frames = 3;           // frames before "found" can be declared
  // From min_frames on, every frame: up to `hypotheses_checked` clusters of at least
  // `min_cluster_mass` are refined by a correlative search (Olson 2009, "Real-time correlative
  // scan matching") of ALL the search's planar scans on the likelihood field, within
  // +-refine_radius and +-refine_turn, and scored by their agreement with those scans:
  // score = explained share - contradiction_weight x contradicted share (scan_agreement.h).
  int hypotheses_checked = 8;
  double min_cluster_mass = 0.005;
  double refine_radius = 0.15;  // m
  double refine_turn = 0.0524;  // rad (3 deg)
  double contradiction_weight = 2.0;
  // The best must be UNIQUE: every hypothesis farther than distinct_distance or distinct_turn
  // from it scores at least unique_margin less (else the scans seen so far fit two places,
  // e.g. rooms that are 180-degree images of each other, and the search goes on).
  double unique_margin = 0.05;
  // ...or the same place (within distinct_distance and distinct_turn of the previous frame's
  // best, moved by the odometry) led by at least sustained_margin in the previous frame and
  // leads by it again: two consecutive frames' scores, each over all the scans so far, agree
  // (sustained_lead.h).
  double sustained_margin = 0.03;
  // ...and hold at least this share of the filter's weight (within cluster_radius and
  // cluster_yaw): else the weight is spread over places no hypothesis stands for, and the
  // truth may be among them.
  double found_min_mass = 0.1;
  // ...and the camera must have looked over this much of the circle during the search (its
  // field of view at each frame's odometry heading; 5 deg bins): rooms that are images of each
  // other differ in places a part of the view may miss (measured on the default apartment:
  // after 6 frames of 36-degree turns, 240 deg, wrong places still won). The robot must look
  // around: turn in place.
  double found_min_view = 5.236;   // rad (300 deg)
  double distinct_distance = 0.5;  // m
  double distinct_turn = 0.349;    // rad (20 deg)
  // Agreement uses a denser planar scan than the filter: this many beams per frame.
  int verify_beams = 180;
  // Each frame of the search may turn by up to +-verify_frame_yaw (0.5 deg steps) against the
  // odometry, to absorb turn noise; explained and contradicted as scan_agreement.h defines them.
  // The tweaks are relative to the current frame, so the range must hold the turn error
  // accumulated over the whole search: 9 turns of 36 deg under the default odometry noise
  // (2 deg per rad) drift by 3.8 deg (1 sigma): +-5 deg would cut the first frame off in about
  // 1 of 5 ten-frame searches (19 %, the Gaussian tail).
  ScanAgreementOptions agreement;
  // A beam is explained by a map point seen >= solid.min_observations times (when the map has
  // observation counts), not by any point: see Relocalizer's constructor for why.
  bool explain_by_repeated = true;
  SolidCellOptions solid;                 // which map cells block a ray
  DensityFieldOptions density;            // for the final refinement of the best
  double verify_frame_yaw = 0.1745;       // rad (10 deg)
  double verify_min_explained = 0.9;      // share of the search's beams explained...
  double verify_max_contradicted = 0.08;  // ...and at most this share contradicted
  // Then ICP (planar point-to-plane, localization::Register) of the current frame against the
  // map from the refined pose, degeneracy-aware (directions the frame does not constrain stay
  // at the refined pose), must converge with:
  double icp_voxel = 0.05;                 // m: scan downsampling for ICP
  double icp_degeneracy_threshold = 20.0;  // RegistrationOptions::degeneracy_threshold
  double icp_max_range = 4.0;              // m: farther points are noisier and left out
  double icp_max_correspondence = 0.3;     // m, then a second ICP from its result with:
  double icp_fine_correspondence = 0.1;    // m (fitness and RMSE are this second one's)
  double verify_min_fitness = 0.8;
  double verify_max_rmse = 0.07;    // m
  double verify_max_shift = 0.3;    // m: ICP may move the refined pose at most this far...
  double verify_max_turn = 0.1745;  // rad: ...and turn it at most this much
  // Consistency with the robot's own belief (SetPrior: the estimate when it became lost, moved
  // by the odometry). From min_frames on, the best place within prior_radius / prior_turn of
  // the belief is refined on the search's scans (BestNearPrior). When its scans are NOT
  // contradicted there (<= verify_max_contradicted of the beams) the robot may well be where
  // it believes: a place beyond the belief is not taken however well it scores (repeated
  // racks, identical rooms, a partial map that holds an image of the truth better than the
  // truth's own surroundings); the near place is taken when it agrees (explained >=
  // verify_min_explained, the view, and ICP as below), else the search goes on. Only when the
  // belief is contradicted (the robot cannot be there: a kidnap) may the search go global.
  double prior_radius = 1.5;  // m
  double prior_turn = 0.524;  // rad (30 deg)
  int threads = 2;            // result independent of it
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
  PlanarPose estimate;           // the best hypothesis, or the ICP-refined pose when found
  PlanarPose refined;            // the best hypothesis (before ICP)
  PlanarPose icp_pose;           // ICP's result from it (when icp_run)
  double cluster_mass = 0.0;     // weight share in the best cluster
  double mean_likelihood = 0.0;  // w_avg: mean over particles of the per-beam geometric mean
  double w_slow = 0.0, w_fast = 0.0;
  bool likelihood_collapsed = false;  // w_fast < w_slow / 2: the scan fits the belief badly
  size_t beams = 0, particles = 0, injected = 0;
  bool icp_run = false;
  localization::RegistrationResult icp;
  double explained = 0.0;     // share of the search's beams explained at the ICP pose
  double contradicted = 0.0;  // share of the search's beams whose ray crosses the map
  double view = 0.0;          // rad: the circle the camera has looked over
  double filter_ms = 0.0, hypotheses_ms = 0.0, icp_ms = 0.0;  // parts of compute_ms
  int hypotheses = 0;                                         // refined and scored this frame
  double best_score = 0.0;                                    // the best hypothesis's score...
  double runner_up_score = 0.0;     // ...and the best distinct other's (-1 when there is none)
  PlanarPose runner_up;             // that distinct other (when there is one)
  bool lead_held = false;           // the best's place led by sustained_margin this and last frame
  bool near_prior_checked = false;  // the belief's surroundings were scored this frame:
  PlanarPose near_prior;            // their best place
  ScanAgreement near_prior_agreement;
  bool prior_held = false;  // the belief was not contradicted: nothing beyond it was taken
  std::string message;      // why not found yet (or the ICP figures)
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
  // Forgets the prior.
  void Reset(uint64_t seed);
  // The robot's belief of its pose at the next Update's frame (after Reset, before the first
  // Update): see RelocalizerOptions::prior_radius. Without it the search is global.
  void SetPrior(const PlanarPose& belief);
  bool has_prior() const { return has_prior_; }
  const PlanarPose& prior() const { return prior_; }  // moved by the odometry to the last frame
  // The best place within prior_radius / prior_turn of the prior at the last frame: a 0.1 m /
  // 2 deg lattice on the search's likelihood, the 3 best distinct ones refined (RefineByScans)
  // and scored like the hypotheses; *agreement their agreement. Needs a prior and a frame.
  PlanarPose BestNearPrior(ScanAgreement* agreement) const;
  // One frame: moves the particles by the odometry since the previous Update (ignored on the
  // first), weighs them by the measurement, checks convergence (and ICP), resamples.
  RelocalizationStep Update(const Measurement& m, const OdometryReading& since_last);

  bool found() const { return found_; }
  PlanarPose best() const { return best_; }
  const std::vector<Particle>& hypotheses() const { return particles_; }
  // The refined hypotheses kept after the last Update, best score first.
  const std::vector<PlanarPose>& tracked() const { return tracked_; }
  const LikelihoodField& field() const { return field_; }
  const LikelihoodField& explain_field() const { return explain_field_; }  // the agreement's
  const SolidCells& solid() const { return solid_; }
  // The planar scans of every frame of this search placed at `now` (the current frame's pose)
  // by the odometry, each frame turned by its best yaw tweak: how many beams are explained and
  // contradicted. For diagnostics (a simulator can ask it at the true pose).
  ScanAgreement AgreementOfSearch(const PlanarPose& now) const;
  // The same, frame by frame (oldest first).
  std::vector<ScanAgreement> AgreementPerFrame(const PlanarPose& now) const;
  bool InFreeSpace(double x, double y) const;  // in a free cell of the map
  size_t free_cells() const { return free_cells_.size(); }
  double free_area() const;  // m^2
  double build_ms() const { return build_ms_; }
  int frames() const { return frames_; }
  void SetSensorMount(double height, double pitch);

 private:
  void SpreadUniform(size_t count, std::vector<Particle>* out);
  Particle RandomFreeParticle();
  void ApplyMotion(const OdometryReading& odo);
  std::vector<double> ScanLogLikelihoods(const LikelihoodField& field,
                                         const std::vector<Eigen::Vector2d>& beams) const;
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
  LikelihoodField explain_field_;          // of the band points seen repeatedly (agreement)
  std::vector<LikelihoodField> annealed_;  // one per anneal_sigma
  SolidCells solid_;
  DensityField density_;
  std::vector<Eigen::Vector2d> free_cells_;  // south-west corners
  std::unique_ptr<localization::TargetIndex> target_;
  std::vector<Particle> particles_;
  struct Seen {  // a frame's planar scans and its pose in the search's odometry frame
    std::vector<Eigen::Vector2d> beams;  // the filter's
    std::vector<Eigen::Vector2d> dense;  // verify_beams of them, for the agreement

    PlanarPose odometry;
  };
  // Frame k of the search placed by the odometry when the current frame is at `now`.
  PlanarPose FramePose(const Seen& f, const PlanarPose& now) const;
  // Per frame, the yaw tweak (within verify_frame_yaw, 1 deg steps) best fitting the field.
  // free_current: the current frame's tweak is free too (the yaw correction of `now`);
  // on_density: emissions from the density on the dense scans, else the likelihood field.
  std::vector<double> BestTweaks(const PlanarPose& now, bool free_current, bool on_density) const;
  double SearchLogLikelihood(const PlanarPose& now, const std::vector<double>& tweaks) const;
  ScanAgreement AgreementWithTweaks(const PlanarPose& now, const std::vector<double>& tweaks) const;
  // coarse: the full +-refine_radius / refine_turn lattice first, else only the fine one.
  PlanarPose RefineByScans(const PlanarPose& start, bool coarse) const;
  // The best hypothesis, finally: 2 cm / 0.5 deg then 1 cm / 0.25 deg lattices on the density.
  PlanarPose RefineOnDensity(const PlanarPose& start) const;
  std::vector<Seen> history_;
  std::vector<PlanarPose> tracked_;  // the best hypotheses of the last frame
  SustainedLead lead_;               // the best's lead over consecutive frames
  std::vector<uint8_t> looked_;      // 72 bins of 5 deg: where the camera has looked
  PlanarPose odometry_;              // integrated since Reset
  bool has_prior_ = false;
  PlanarPose prior_;
  Rng rng_{1};
  int frames_ = 0;
  double w_slow_ = 0.0, w_fast_ = 0.0;
  bool found_ = false;
  PlanarPose best_;
  double build_ms_ = 0.0;
};

}  // namespace ceilsim::relocalization
