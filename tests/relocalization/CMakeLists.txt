ceilsim_test(NAME test_relocalization_units
  SOURCES likelihood_field_test.cpp low_variance_resampling_test.cpp lost_detector_test.cpp
          options_test.cpp scan_agreement_test.cpp density_field_test.cpp
          free_space_test.cpp sustained_lead_test.cpp
  DEPS ceilsim_relocalization)
# The scenario tests (a known kidnap; being lost in the simulation loop) build a world and map
# it through the simulation (tests may see the world; the relocalization library cannot).
ceilsim_test(NAME test_relocalization_kidnap
  SOURCES kidnap_test.cpp relocalization_loop_test.cpp
  DEPS ceilsim_relocalization ceilsim_sim)
# `ceilsim run --kidnap / --lost / --no-relocalize` end to end.
ceilsim_test(NAME test_relocalization_cli SOURCES run_relocalization_cli_test.cpp DEPS ceilsim_core)
add_dependencies(test_relocalization_cli ceilsim)
# Open and repetitive space (issue 13): nothing to register against is not lost; identical
# rooms are told apart only by the robot's belief.
ceilsim_test(NAME test_relocalization_open_repetitive
  SOURCES open_and_repetitive_test.cpp
  DEPS ceilsim_relocalization ceilsim_sim)
