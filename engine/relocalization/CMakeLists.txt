# Global relocalization against the robot's OWN map (Monte-Carlo localization + ICP check).
# Links only core, robot (PlanarPose, OdometryReading) and localization: never the world.
ceilsim_engine_module(NAME relocalization
  SOURCES src/likelihood_field.cpp src/scan_beams.cpp src/low_variance_resampling.cpp
          src/lost_detector.cpp src/relocalizer.cpp src/solid_cells.cpp src/scan_agreement.cpp src/density_field.cpp
          src/sustained_lead.cpp
  DEPS ceilsim_core ceilsim_robot ceilsim_localization Eigen3::Eigen Threads::Threads)
# app/CMakeLists.txt's module list (lead's file) predates this module: link it into the
# executable at the end of configuration, so the relocalize-bench verb is built.
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL ceilsim_link_relocalization_into_app)
function(ceilsim_link_relocalization_into_app)
  if(TARGET ceilsim)
    target_link_libraries(ceilsim PRIVATE ceilsim_relocalization)
    target_compile_definitions(ceilsim PRIVATE CEILSIM_HAS_RELOCALIZATION=1)
  endif()
endfunction()
