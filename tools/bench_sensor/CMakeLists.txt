# Sensor benchmark: frames/s and Mrays/s of the exact caster and the marcher (docs/sensor.md).
add_executable(bench_sensor bench_sensor.cpp)
target_link_libraries(bench_sensor PRIVATE ceilsim_sensor ceilsim_world ceilsim_core)
ceilsim_warnings(bench_sensor)

# The Embree 3 peer, benchmark only: built when Embree is found (Debian libembree-dev, installed
# by `bash tools/deps.sh --bench`); ceilsim itself never depends on it.
find_package(embree 3 QUIET)
if(embree_FOUND)
  add_executable(bench_sensor_embree bench_sensor_embree.cpp)
  target_include_directories(bench_sensor_embree SYSTEM PRIVATE ${EMBREE_INCLUDE_DIRS})
  target_link_libraries(bench_sensor_embree PRIVATE ceilsim_sensor ceilsim_world ceilsim_core ${EMBREE_LIBRARY})
  ceilsim_warnings(bench_sensor_embree)
  message(STATUS "bench_sensor_embree: Embree ${EMBREE_VERSION} found")
else()
  message(STATUS "bench_sensor_embree: Embree 3 not found (optional: bash tools/deps.sh --bench)")
endif()
