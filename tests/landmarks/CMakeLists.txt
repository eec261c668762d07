ceilsim_test(NAME landmarks_test
  SOURCES range_smoothing_test.cpp report_detector_test.cpp crease_detector_test.cpp
          stability_filter_test.cpp tracking_test.cpp landmark_pose_test.cpp
  DEPS ceilsim_landmarks)
