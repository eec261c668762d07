ceilsim_test(NAME sensor_test
  SOURCES exact_caster_test.cpp range_camera_test.cpp sensor_noise_test.cpp render_cli_test.cpp
  DEPS ceilsim_sensor ceilsim_world ceilsim_core)
