# Floor plan generator: five worlds of different shapes from seeds (docs/navigation.md).
# Run: build/bin/floorplans [OUT_DIR] (default: the source tree's assets/floorplans/).
add_executable(floorplans floorplans.cpp)
target_include_directories(floorplans PRIVATE /usr/include/stb)
target_link_libraries(floorplans PRIVATE stb)
target_compile_definitions(floorplans PRIVATE CEILSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
ceilsim_warnings(floorplans)

# The building corpus (issue 13, docs/world.md): ROS map_server YAML + PGM drawn like SLAM maps,
# committed in assets/corpus/ (2.6 MB of PGM, 26 kB compressed); regenerate with
# build/bin/buildings [OUT_DIR] [NAME...] (default: the source tree's assets/corpus/).
add_library(ceilsim_buildings STATIC buildings.cpp)
target_include_directories(ceilsim_buildings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
ceilsim_warnings(ceilsim_buildings)
add_executable(buildings buildings_main.cpp)
target_link_libraries(buildings PRIVATE ceilsim_buildings)
target_compile_definitions(buildings PRIVATE CEILSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
ceilsim_warnings(buildings)
