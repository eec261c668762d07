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
# Same as ceilsim_embed(ceilsim_world NAMESPACE ceilsim::default_assets BASE ... HEADER ... FILES ...),
# but VERBATIM: ceilsim_embed's custom command lacks it, so with more than one file the ';' of the
# FILES list reaches the shell as a command separator (Makefile generator). Switch back to
# ceilsim_embed once cmake/CeilsimEmbed.cmake passes VERBATIM.
set(CEILSIM_DEFAULT_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/ceilsim_world_embedded.cpp)
list(TRANSFORM CEILSIM_DEFAULT_FILES PREPEND ${CEILSIM_DEFAULT_ASSETS}/ OUTPUT_VARIABLE CEILSIM_DEFAULT_ABS)
add_custom_command(
  OUTPUT ${CEILSIM_DEFAULT_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUT=${CEILSIM_DEFAULT_EMBEDDED} -DNS=ceilsim::default_assets
          -DHEADER=${CMAKE_CURRENT_SOURCE_DIR}/src/default_assets.h -DBASE=${CEILSIM_DEFAULT_ASSETS}
          "-DFILES=${CEILSIM_DEFAULT_FILES}" -P ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${CEILSIM_DEFAULT_ABS} ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding assets/default for DefaultWorld()"
  VERBATIM)
target_sources(ceilsim_world PRIVATE ${CEILSIM_DEFAULT_EMBEDDED})
