# The range camera: exact grid traversal and the report's fixed-step marcher, sensor noise.
ceilsim_engine_module(NAME sensor
  SOURCES src/exact_caster.cpp src/march_caster.cpp src/range_camera.cpp
          src/sensor_noise.cpp
  DEPS ceilsim_world ceilsim_core Threads::Threads)
target_include_directories(ceilsim_sensor PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
