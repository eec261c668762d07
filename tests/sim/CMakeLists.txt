ceilsim_test(NAME sim_tests SOURCES simulation_test.cpp scenario_test.cpp localization_loop_test.cpp
  DEPS ceilsim_sim)
ceilsim_test(NAME run_cli_tests SOURCES run_cli_test.cpp DEPS ceilsim_core)
add_dependencies(run_cli_tests ceilsim)
