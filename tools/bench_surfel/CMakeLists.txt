# Benchmark of the fused map's insertion (docs/mapping.md "Benchmark commands").
add_executable(bench_surfel bench_surfel.cpp)
target_link_libraries(bench_surfel PRIVATE ceilsim_sim ceilsim_mapping)
ceilsim_warnings(bench_surfel)
