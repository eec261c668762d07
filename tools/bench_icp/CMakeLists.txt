# Benchmark and convergence-basin sweep of ICP on the shared registration problem.
add_executable(bench_icp bench_icp.cpp)
target_link_libraries(bench_icp PRIVATE ceilsim_localization)
ceilsim_warnings(bench_icp)
target_compile_definitions(bench_icp PRIVATE CEILSIM_ICP_DATA="${CMAKE_SOURCE_DIR}/tests/data/icp")
