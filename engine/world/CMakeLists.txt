# The world: wall grid, floor height map, voxel objects, loaders and the built-in default world.
ceilsim_engine_module(NAME world
  SOURCES src/world.cpp src/gray_image.cpp src/world_loader.cpp src/default_world.cpp
  DEPS ceilsim_core)
target_include_directories(ceilsim_world PRIVATE /usr/include/stb ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ceilsim_world PRIVATE stb yaml-cpp)

# assets/default/* (drawn by tools/draw_world) embedded so DefaultWorld() needs no files.
set(CEILSIM_DEFAULT_ASSETS ${CMAKE_SOURCE_DIR}/assets/default)
file(GLOB_RECURSE CEILSIM_DEFAULT_FILES CONFIGURE_DEPENDS RELATIVE ${CEILSIM_DEFAULT_ASSETS}
  ${CEILSIM_DEFAULT_ASSETS}/*.yaml ${CEILSIM_DEFAULT_ASSETS}/*.png)
list(SORT CEILSIM_DEFAULT_FILES)
ceilsim_embed(ceilsim_world NAMESPACE ceilsim::default_assets BASE ${CEILSIM_DEFAULT_ASSETS}
  HEADER ${CMAKE_CURRENT_SOURCE_DIR}/src/default_assets.h FILES ${CEILSIM_DEFAULT_FILES})
