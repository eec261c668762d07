world: default              # "default" or a world YAML (docs/world.md); ROS map_server YAML too
seed: 1                     # every random source derives from it
camera:
  width: 320                # pixels
  height: 240
  hfov_deg: 60              # horizontal field of view
  min_range: 0.4            # m; nearer hits are no data (0)
  max_range: 8              # m; no hit within it is no data (0) (Kinect-class)
  method: exact             # exact | march
  step: 0.01                # m, march only
  threads: 0                # 0 = all cores; output identical for any count
noise: kinect               # none | kinect | a mapping of stages (docs/sensor.md):
#  preset: kinect           #   start from a preset, then override:
#  axial: true
#  axial_a: 0.0012          #   sigma(z) = a + b (z - c)^2
#  axial_b: 0.0019
#  axial_c: 0.4
#  lateral: true
#  lateral_sigma_px: 0.8
#  quantize: true
#  dropout: true
#  dropout_probability: 0.01
#  edges: true              #   missing / flying pixels at depth discontinuities
odometry:                   # or "none"
  distance_sigma: 0.05      # sigma per metre driven
  turn_sigma_deg_per_rad: 2 # sigma per radian turned
  yaw_bias_deg_per_m: 0.5   # constant yaw error per metre driven
map:
  cell_size: 0.1            # m, L
  threshold: 0.02           # m, merge radius r
  weighted: true
  merge_across_borders: true
  remerge: true             # merge an averaged point again until none is within r
  near_filter: preaverage   # none | drop (critical distance) | preaverage
localization:
  mode: icp                 # odometry | icp | landmarks | both
  method: point2plane       # point2plane | point2point
  frame_to_frame: false     # register against the previous frame instead of the map
  downsample: 0.05          # m, voxel size of the scan
  map_voxel: 0.03           # m, voxel of the target: the centroid of each map voxel
  max_correspondence: 0.1   # m
  max_range: 5.0            # m, only nearer points register (Kinect axial sigma < 4.2 cm)
  rebuild_every: 10         # frames between rebuilds of the target from refined centroids
  min_fitness: 0.3          # a registration below it is refused; the robot keeps odometry
  max_rmse: 0.05            # m, above it a registration is refused, widened by the scan's noise:
  rmse_noise_sigmas: 3      #   limit sqrt(max_rmse^2 + (k * RMS sigma(z) of the scan)^2); 0 = max_rmse
  prior_sigma_translation: 0.01  # m: odometry prior in the ICP objective (one step's error)
  prior_sigma_rotation: 0.005    # rad
  residual_sigma: 0.01      # m: a point residual's sigma
  prior_effective_points: 0   # the scan counts as points/this against the prior; 0 = as one point
  motion_prior: true        # ICP's odometry prior from a propagated covariance (docs/localization.md);
                            #   false = the fixed prior above (prior_sigma_*, prior_effective_points)
  motion_distance_sigma: 0.05       # the robot's belief of its odometry: sigma per metre driven,
  motion_turn_sigma_deg_per_rad: 2  #   per radian turned,
  motion_yaw_deg_per_m: 0.5         #   and yaw drift per metre
  scan_information_share: 0.3       # share of the scan's points counted as independent
  calibrate_yaw_drift: true # learn the odometry's yaw drift per metre from ICP's corrections
  yaw_drift_prior_m: 2      #   shrunk towards 0 by this many metres of evidence
  planar: true              # sensor height and tilt are known: register x, y, yaw only
  source_centroids: true    # scan voxels averaged (false: first point of each voxel)
  max_normal_angle_deg: 30  # a scan voxel's PCA normal and its partner's may differ this much; 0 = no check
  max_source_variation: 0   # scan voxels more creased than this (less the noise) are left out; 0 = keep all
  edge_margin_px: 2         # pixels this near a depth discontinuity do not register; -1 = keep all
  degeneracy_threshold: 5   # directions with less information stay at the odometry prediction; 0 = off
  depth_weighting: true     # weigh points by 1 / sigma(z)^2, the robot's belief of its sensor:
  depth_sigma_a: 0.0012     #   sigma(z) = a + b (z - c)^2 (m, 1/m, m; Kinect v1)
  depth_sigma_b: 0.0019
  depth_sigma_c: 0.4
  normal_neighbours: 20     # k of the target's PCA normals
  project_to_surface: true  # target points moved onto their neighbourhood's plane
  max_surface_variation: 0.1  # target points on creases/corners get no plane; 0 = off
  crease_noise_factor: 1    # the crease test discounts this x the sensor model's sigma(z)^2; 0 = none
  smooth_radius_deg: 0.65   # edge-aware box filter of the range image before registration, radius
                            #   as an angle (3 px at 320 px / 60 deg, 2 px at 160 px); 0 = off, e.g.
                            #   for a sensor that does not quantise (docs/localization.md)
  smooth_tolerance_steps: 1.5 # neighbours within this many disparity steps c r^2 + 3 sigma(r)
  depth_quant_coefficient: 0.00285 # c, 1/m: the robot's belief of its sensor's quantisation
  pose_graph: false         # keyframe pose graph with loop closure (docs/localization.md); off:
                            #   measured worse than scan-to-map ICP alone on the default tour
  keyframe_distance: 0.3    # m travelled, or
  keyframe_turn_deg: 10     #   degrees turned, since the last keyframe make a keyframe
  loop_min_travel: 4        # m of path before a keyframe may close a loop on an older one
  loop_radius: 2.5          # m: older keyframes this near form the loop closure's submap
  front_end_edges: true     # graph chain edges from the front end's motion (false: local submap ICP)
  rebuild_shift: 0.005      # m: an optimization moving a keyframe more rebuilds the ICP target
robot:
  radius: 0.2               # m; a drive stops this far from a wall (a bump)
  start: [1.5, 2.8, 0]      # x, y (m), yaw (deg): true pose = the robot's first belief
  sensor_height: 0.6        # m; anywhere between floor and ceiling
  sensor_pitch_deg: 0
  max_step_distance: 0.1    # m; longer drives are split, one measurement per part
  max_step_turn_deg: 10
steps_per_second: 10        # UI play speed and TUM timestamps
trajectory: tour            # "tour" (default world only) or a list of motions:
#  - {drive: 1.5}           #   metres (negative = back)
#  - {turn: 90}             #   degrees, counter-clockwise
#  - {height: 2.3}          #   sensor height, m (a ceiling robot looks down from 2.3 m)
#  - {pitch: -30}           #   sensor pitch, degrees (positive looks up)
#  - {measure: true}        #   measure without moving
#  - {kidnap: [3, 6, 180]}  #   move the true pose without telling the robot
#  - {lost: true}           #   tell the robot it is lost
