ceilsim_test(NAME test_relocalization_units
  SOURCES likelihood_field_test.cpp low_variance_resampling_test.cpp lost_detector_test.cpp
          options_test.cpp scan_agreement_test.cpp density_field_test.cpp
  DEPS ceilsim_relocalization)
# The scenario test builds a world and maps it through the simulation (tests may see the world;
# the relocalization library cannot).
ceilsim_test(NAME test_relocalization_kidnap
  SOURCES kidnap_test.cpp
  DEPS ceilsim_relocalization ceilsim_sim)
