# Frontier exploration on a Simulation: decides from the robot's own data only (estimate, map,
# measurements, bump flags); the ground truth is used for scoring coverage alone.
ceilsim_engine_module(NAME explore
  SOURCES src/explorer.cpp src/coverage.cpp src/coverage_plot.cpp src/exploration_run.cpp src/grid_image.cpp
    src/tour_planner.cpp
  DEPS ceilsim_navigation ceilsim_sim ceilsim_world ceilsim_core)
target_include_directories(ceilsim_explore PRIVATE /usr/include/stb)
target_link_libraries(ceilsim_explore PRIVATE stb)
# app/CMakeLists.txt's module list (the lead's file) does not name this module yet: link it
# into the executable at the end of configuration so the explore verb is built.
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL ceilsim_link_explore_into_app)
function(ceilsim_link_explore_into_app)
  if(TARGET ceilsim)
    target_link_libraries(ceilsim PRIVATE ceilsim_explore)
    target_compile_definitions(ceilsim PRIVATE CEILSIM_HAS_EXPLORE=1)
  endif()
endfunction()
