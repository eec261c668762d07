# Scan-to-map registration (ICP). Links only core, Eigen, nanoflann and std: the robot never
# sees the world, so this module must not link ceilsim_world.
ceilsim_engine_module(NAME localization
  SOURCES src/se3.cpp src/voxel_downsample.cpp src/target_index.cpp src/registration.cpp
          src/adaptive_threshold.cpp src/registration_guard.cpp src/frame_to_frame.cpp
          src/transform_file.cpp src/motion_prior.cpp src/pose_graph.cpp
          src/keyframe_graph.cpp src/range_smoothing.cpp src/point_grid.cpp
          src/voxel_target.cpp src/coarse_to_fine.cpp src/symmetric_eigen3.cpp
  DEPS ceilsim_core Eigen3::Eigen Threads::Threads)
# nanoflann is header-only (libnanoflann-dev: /usr/include/nanoflann.hpp); used only in src/.
