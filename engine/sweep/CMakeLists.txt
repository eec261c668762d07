# Parameter sweeps (docs/sweeps.md): the spec and its runs, the plan a sweep folder keeps, the
# collected table, its plots and the HTML report. Running processes is the app's (app/cli).
find_package(nlohmann_json 3 REQUIRED)
ceilsim_engine_module(NAME sweep
  SOURCES src/sweep_spec.cpp src/sweep_plan.cpp src/sweep_results.cpp src/sweep_plot.cpp
          src/sweep_report.cpp src/atomic_file.cpp
  DEPS ceilsim_sim ceilsim_core nlohmann_json::nlohmann_json)
target_link_libraries(ceilsim_sweep PRIVATE yaml-cpp stb)
target_include_directories(ceilsim_sweep PRIVATE /usr/include/stb)
# Linked into the executable at the end of configuration (as engine/explore does), so that
# app/CMakeLists.txt's module list need not change.
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL ceilsim_link_sweep_into_app)
function(ceilsim_link_sweep_into_app)
  if(TARGET ceilsim)
    target_link_libraries(ceilsim PRIVATE ceilsim_sweep)
    target_compile_definitions(ceilsim PRIVATE CEILSIM_HAS_SWEEP=1)
  endif()
endfunction()
