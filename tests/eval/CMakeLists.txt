if(TARGET ceilsim_eval)
  ceilsim_test(NAME eval_test
    SOURCES trajectory_error_test.cpp true_corners_test.cpp landmark_score_test.cpp map_score_test.cpp
            seen_surface_test.cpp
    DEPS ceilsim_eval)
  # Runs the ceilsim executable (so it builds it first).
  ceilsim_test(NAME eval_cli_test SOURCES eval_cli_test.cpp DEPS ceilsim_eval)
  add_dependencies(eval_cli_test ceilsim)
endif()
