# draw_world: draws the default world's images and YAML into assets/default/ (run by hand,
# the output is committed and embedded into ceilsim_world).
add_executable(draw_world draw_world.cpp)
target_include_directories(draw_world PRIVATE /usr/include/stb)
target_link_libraries(draw_world PRIVATE stb)
target_compile_definitions(draw_world PRIVATE CEILSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
ceilsim_warnings(draw_world)

# world_load_bench: times DefaultWorld(), LoadWorld(FILE) and Finalize() (docs/world.md "Benchmarks").
add_executable(world_load_bench world_load_bench.cpp)
target_link_libraries(world_load_bench PRIVATE ceilsim_world)
ceilsim_warnings(world_load_bench)
