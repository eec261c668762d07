# Benchmark of the point map (docs/mapping.md "## Benchmarks"): plain std::chrono, medians.
add_executable(bench_mapping bench_mapping.cpp)
target_include_directories(bench_mapping PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/mapping)
target_link_libraries(bench_mapping PRIVATE ceilsim_mapping)
ceilsim_warnings(bench_mapping)
