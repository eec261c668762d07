# The simulation: world + camera + robot + map + localization + scoring, and scenario files.
ceilsim_engine_module(NAME sim
  SOURCES src/scenario.cpp src/tour.cpp src/simulation.cpp src/localizer.cpp src/surfel_target.cpp src/relocalization_loop.cpp
  DEPS ceilsim_relocalization ceilsim_world ceilsim_sensor ceilsim_robot ceilsim_mapping ceilsim_localization ceilsim_landmarks ceilsim_eval ceilsim_core)
target_link_libraries(ceilsim_sim PRIVATE yaml-cpp)
