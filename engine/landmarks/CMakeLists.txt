# Landmarks: corner detectors on the robot's own range images, landmark tracking and a
# RANSAC rigid fit from landmark matches. Links only ceilsim_core: it never sees the world.
ceilsim_engine_module(NAME landmarks
  SOURCES src/landmark_detector.cpp src/range_smoothing.cpp src/report_detector.cpp
          src/crease_detector.cpp src/stability_filter.cpp src/landmark_association.cpp
          src/landmark_tracker.cpp src/landmark_pose.cpp
  DEPS ceilsim_core)
