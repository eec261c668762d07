# Sensor benchmark: frames/s and Mrays/s of the exact caster and the marcher (docs/sensor.md).
add_executable(bench_sensor bench_sensor.cpp)
target_link_libraries(bench_sensor PRIVATE ceilsim_sensor ceilsim_world ceilsim_core)
ceilsim_warnings(bench_sensor)
