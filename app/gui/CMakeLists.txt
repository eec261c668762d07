# The Dear ImGui front end: a platform layer (GLFW window, OSMesa off-screen), ImGui's OpenGL 3
# backend compiled from the sources Debian's libimgui-dev ships, the panels, and the `gui` and
# `snapshot` verbs. Nothing here is linked by engine/.
get_filename_component(CEILSIM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
find_library(IMGUI_LIBRARY imgui REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
set(IMGUI_BACKENDS_DIR /usr/share/doc/libimgui-dev/examples/backends)
if(NOT EXISTS ${IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "ImGui's OpenGL 3 backend source not found in ${IMGUI_BACKENDS_DIR} (apt install libimgui-dev)")
endif()

# Platform layer + ImGui renderer: no simulation needed.
add_library(ceilsim_gui_platform STATIC
  gl_loader.cpp platform.cpp platform_osmesa.cpp platform_glfw.cpp input_feeder.cpp gui_context.cpp
  ${IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp)
# The backend uses our loader (IMGUI_IMPL_OPENGL_LOADER_CUSTOM + the force-included header):
# ImGui's own gl3w dlopens libGL.so, which is not OSMesa.
set_source_files_properties(${IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp PROPERTIES
  COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
  COMPILE_OPTIONS "-include;${CMAKE_CURRENT_SOURCE_DIR}/gl_loader.h;-w")
target_include_directories(ceilsim_gui_platform PUBLIC
  ${CEILSIM_ROOT}/app ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends /usr/include/stb)
target_link_libraries(ceilsim_gui_platform PUBLIC ceilsim_core ${IMGUI_LIBRARY} ${STB_LIBRARY}
  PkgConfig::OSMESA PkgConfig::GLFW)
ceilsim_warnings(ceilsim_gui_platform)

# The UI itself needs the simulation, the map and the explorer; until those exist it is skipped.
if(TARGET ceilsim_sim AND TARGET ceilsim_mapping AND TARGET ceilsim_explore)
  file(GLOB CEILSIM_GUI_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ui_*.cpp)
  add_library(ceilsim_gui STATIC ${CEILSIM_GUI_UI_SOURCES}
    map_view.cpp map_points.cpp ui_script.cpp gui_run.cpp file_access.cpp)
  target_link_libraries(ceilsim_gui PUBLIC ceilsim_gui_platform ceilsim_sim ceilsim_mapping
    ceilsim_world ceilsim_sensor ceilsim_explore)
  target_include_directories(ceilsim_gui PUBLIC ${CEILSIM_ROOT}/app)
  if(TARGET ceilsim_sweep)  # the parameter panel's "Save as sweep base"
    target_link_libraries(ceilsim_gui PUBLIC ceilsim_sweep)
    target_compile_definitions(ceilsim_gui PRIVATE CEILSIM_HAS_SWEEP=1)
  endif()
  ceilsim_warnings(ceilsim_gui)
  # shaders/*.vert|frag embedded so the binary runs from any folder. Same as
  # ceilsim_embed(ceilsim_gui NAMESPACE ceilsim::gui::shaders BASE shaders HEADER gui/shaders.h ...)
  # but VERBATIM (as engine/world does): without it the ';' of a multi-file list reaches the shell.
  file(GLOB CEILSIM_SHADERS RELATIVE ${CEILSIM_ROOT}/shaders CONFIGURE_DEPENDS
    ${CEILSIM_ROOT}/shaders/*.vert ${CEILSIM_ROOT}/shaders/*.frag)
  list(SORT CEILSIM_SHADERS)
  list(TRANSFORM CEILSIM_SHADERS PREPEND ${CEILSIM_ROOT}/shaders/ OUTPUT_VARIABLE CEILSIM_SHADERS_ABS)
  set(CEILSIM_SHADERS_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/ceilsim_gui_shaders.cpp)
  add_custom_command(
    OUTPUT ${CEILSIM_SHADERS_EMBEDDED}
    COMMAND ${CMAKE_COMMAND} -DOUT=${CEILSIM_SHADERS_EMBEDDED} -DNS=ceilsim::gui::shaders
            -DHEADER=${CMAKE_CURRENT_SOURCE_DIR}/shaders.h -DBASE=${CEILSIM_ROOT}/shaders
            "-DFILES=${CEILSIM_SHADERS}" -P ${CEILSIM_ROOT}/cmake/EmbedFiles.cmake
    DEPENDS ${CEILSIM_SHADERS_ABS} ${CEILSIM_ROOT}/cmake/EmbedFiles.cmake
    COMMENT "Embedding shaders/"
    VERBATIM)
  target_sources(ceilsim_gui PRIVATE ${CEILSIM_SHADERS_EMBEDDED})
  target_sources(ceilsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/verb_gui.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/verb_snapshot.cpp)
  target_link_libraries(ceilsim PRIVATE ceilsim_gui)
else()
  message(STATUS "ceilsim GUI: panels skipped until engine modules sim and mapping exist")
endif()
