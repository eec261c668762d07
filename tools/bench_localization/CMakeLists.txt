# bench_localization: runs the default tour (or a scenario) under each localization mode, with
# and without sensor noise, and prints ATE, frames refused and step times per stage
# (docs/localization.md "Benchmarks"). A program, not a test.
if(TARGET ceilsim_sim AND TARGET ceilsim_eval)
  add_executable(bench_localization bench_localization.cpp)
  target_link_libraries(bench_localization PRIVATE ceilsim_sim ceilsim_eval ceilsim_core)
  ceilsim_warnings(bench_localization)
endif()
