ceilsim_test(NAME sim_tests SOURCES simulation_test.cpp scenario_test.cpp localization_loop_test.cpp
  scoring_overlap_test.cpp
  DEPS ceilsim_sim)
ceilsim_test(NAME run_cli_tests SOURCES run_cli_test.cpp DEPS ceilsim_core)
add_dependencies(run_cli_tests ceilsim)
# app/cli's progress line: its source compiled in (the verbs themselves live in the executable).
ceilsim_test(NAME progress_tests SOURCES progress_test.cpp ${CMAKE_SOURCE_DIR}/app/cli/progress.cpp
  DEPS ceilsim_core)
target_include_directories(progress_tests PRIVATE ${CMAKE_SOURCE_DIR}/app)
