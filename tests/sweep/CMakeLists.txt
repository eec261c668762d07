if(NOT TARGET ceilsim_sweep)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)
ceilsim_test(NAME sweep_tests SOURCES sweep_spec_test.cpp sweep_results_test.cpp
  DEPS ceilsim_sweep)
# The local runner end to end through the binary (tiny runs: 40x30 camera, a few frames).
ceilsim_test(NAME sweep_cli_tests SOURCES sweep_cli_test.cpp DEPS ceilsim_core nlohmann_json::nlohmann_json)
add_dependencies(sweep_cli_tests ceilsim)
# A real one-node Slurm cluster (munged, slurmctld, slurmd) started and stopped by the test in
# its own folder on free ports; the same 2 x 2 sweep on Slurm and locally, metrics compared.
find_program(CEILSIM_SLURMCTLD slurmctld PATHS /usr/sbin)
find_program(CEILSIM_MUNGED munged PATHS /usr/sbin)
if(CEILSIM_SLURMCTLD AND CEILSIM_MUNGED)
  add_test(NAME SweepSlurm.OneNodeClusterMatchesLocal
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:ceilsim>
                   ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(SweepSlurm.OneNodeClusterMatchesLocal PROPERTIES
    TIMEOUT 300 RESOURCE_LOCK slurm_cluster)
else()
  message(STATUS "slurmctld / munged not found: the Slurm sweep test is not built (tools/deps.sh --test installs them)")
endif()
