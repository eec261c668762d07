ceilsim_test(NAME test_localization_basics
  SOURCES se3_test.cpp voxel_downsample_test.cpp target_index_test.cpp
          adaptive_threshold_test.cpp transform_file_test.cpp
  DEPS ceilsim_localization)
ceilsim_test(NAME test_localization_registration
  SOURCES synthetic_scene.cpp registration_test.cpp frame_to_frame_test.cpp
  DEPS ceilsim_localization)
ceilsim_test(NAME test_localization_shared
  SOURCES shared_problem_test.cpp
  DEPS ceilsim_localization)
ceilsim_test(NAME test_localization_cli
  SOURCES register_cli_test.cpp
  DEPS ceilsim_localization)
if(TARGET ceilsim)
  add_dependencies(test_localization_cli ceilsim)
endif()
