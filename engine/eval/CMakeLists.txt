# Simulator-side scoring against ground truth: trajectories (ATE/RPE as the TUM RGB-D benchmark
# and evo), true corners of the world for landmark scoring, map accuracy and completeness.
ceilsim_engine_module(NAME eval
  SOURCES src/association.cpp src/umeyama.cpp src/trajectory_error.cpp src/true_corners.cpp
          src/visible_corners.cpp src/landmark_score.cpp src/map_score.cpp src/seen_surface.cpp
  DEPS ceilsim_world ceilsim_core)
