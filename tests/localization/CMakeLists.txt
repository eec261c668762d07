ceilsim_test(NAME test_localization_basics
  SOURCES se3_test.cpp voxel_downsample_test.cpp target_index_test.cpp point_grid_test.cpp
          voxel_target_test.cpp symmetric_eigen3_test.cpp
          adaptive_threshold_test.cpp transform_file_test.cpp range_smoothing_test.cpp
  DEPS ceilsim_localization)
ceilsim_test(NAME test_localization_registration
  SOURCES synthetic_scene.cpp registration_test.cpp frame_to_frame_test.cpp degeneracy_test.cpp
          motion_prior_test.cpp pose_graph_test.cpp
          keyframe_graph_test.cpp
  DEPS ceilsim_localization)
ceilsim_test(NAME test_localization_shared
  SOURCES shared_problem_test.cpp
  DEPS ceilsim_localization)
# Serial: two registrations of the 327k-point shared map at once lose the first one's output
# under ctest -j2 (not understood yet; each run alone passes).
ceilsim_test(NAME test_localization_cli
  SOURCES register_cli_test.cpp
  DEPS ceilsim_localization SERIAL)
if(TARGET ceilsim)
  add_dependencies(test_localization_cli ceilsim)
endif()
