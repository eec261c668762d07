# Benchmark (not a test): whole-UI frame time under OSMesa and the 3D view's redraw time.
if(TARGET ceilsim_gui)
  add_executable(bench_gui bench_gui.cpp)
  target_link_libraries(bench_gui PRIVATE ceilsim_gui)
  ceilsim_warnings(bench_gui)
endif()
