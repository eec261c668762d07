ceilsim_test(NAME world_test
  SOURCES world_test.cpp world_loader_test.cpp ros_map_test.cpp default_world_test.cpp
  DEPS ceilsim_world)
target_include_directories(world_test PRIVATE /usr/include/stb ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(world_test PRIVATE stb)

# `ceilsim info`: runs the built binary, so it lives apart from world_test and builds ceilsim.
ceilsim_test(NAME world_info_cli_test SOURCES info_cli_test.cpp DEPS ceilsim_world)
add_dependencies(world_info_cli_test ceilsim)

# The building corpus (tools/floorplans/buildings.h): each building generated into a temp
# folder, loaded as a ROS map, sized and its reachable floor computed.
ceilsim_test(NAME buildings_test SOURCES buildings_test.cpp DEPS ceilsim_buildings ceilsim_explore)
