# Floor plan generator: five worlds of different shapes from seeds (docs/navigation.md).
# Run: build/bin/floorplans [OUT_DIR] (default: the source tree's assets/floorplans/).
add_executable(floorplans floorplans.cpp)
target_include_directories(floorplans PRIVATE /usr/include/stb)
target_link_libraries(floorplans PRIVATE stb)
target_compile_definitions(floorplans PRIVATE CEILSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
ceilsim_warnings(floorplans)
