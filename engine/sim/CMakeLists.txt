# The simulation: world + camera + robot + map + localization + scoring, and scenario files.
ceilsim_engine_module(NAME sim
  SOURCES src/scenario.cpp src/tour.cpp src/simulation.cpp src/localizer.cpp
  DEPS ceilsim_world ceilsim_sensor ceilsim_robot ceilsim_mapping ceilsim_localization ceilsim_eval ceilsim_core)
target_link_libraries(ceilsim_sim PRIVATE yaml-cpp)
foreach(m landmarks)
  if(EXISTS ${CMAKE_SOURCE_DIR}/engine/${m}/CMakeLists.txt)
    target_link_libraries(ceilsim_sim PUBLIC ceilsim_${m})
    string(TOUPPER ${m} M)
    target_compile_definitions(ceilsim_sim PRIVATE CEILSIM_HAS_${M}=1)
  endif()
endforeach()
