# `ceilsim serve`: the Dear ImGui UI rendered off-screen (OSMesa, through app/gui's platform
# layer) and served to web browsers with cpp-httplib; frames as MJPEG (libturbojpeg). Needs
# app/gui's platform library; the simulator's UI is added once app/gui builds it.
if(NOT TARGET ceilsim_gui_platform)
  message(STATUS "ceilsim serve: skipped (needs app/gui's ceilsim_gui_platform)")
  return()
endif()
get_filename_component(CEILSIM_ROOT ${CMAKE_CURRENT_LIST_DIR}/../.. ABSOLUTE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
find_path(HTTPLIB_INCLUDE_DIR httplib.h REQUIRED)
find_library(HTTPLIB_LIBRARY cpp-httplib REQUIRED)

set(d ${CMAKE_CURRENT_LIST_DIR})
add_library(ceilsim_web STATIC
  ${d}/json_value.cpp ${d}/browser_input.cpp ${d}/access_token.cpp ${d}/jpeg_encoder.cpp
  ${d}/frame_delta.cpp ${d}/frame_hub.cpp ${d}/input_sequencer.cpp ${d}/render_loop.cpp ${d}/web_server.cpp ${d}/connection_guard.cpp ${d}/probe_session.cpp)
target_include_directories(ceilsim_web PUBLIC ${CEILSIM_ROOT}/app ${HTTPLIB_INCLUDE_DIR})
target_link_libraries(ceilsim_web PUBLIC ceilsim_gui_platform ceilsim_core PkgConfig::TURBOJPEG
  ${HTTPLIB_LIBRARY} Threads::Threads nlohmann_json::nlohmann_json)
ceilsim_warnings(ceilsim_web)
ceilsim_embed(ceilsim_web NAMESPACE ceilsim::web::assets BASE ${CMAKE_CURRENT_LIST_DIR}/assets
  HEADER web/assets.h FILES page.html)

# The simulator's UI behind the page, once app/gui's UI library (and so engine/sim) exists.
if(TARGET ceilsim_gui AND EXISTS ${CMAKE_CURRENT_LIST_DIR}/sim_session.cpp)
  target_sources(ceilsim_web PRIVATE ${d}/sim_session.cpp)
  target_link_libraries(ceilsim_web PUBLIC ceilsim_gui)
  target_compile_definitions(ceilsim_web PUBLIC CEILSIM_WEB_HAS_SIM_UI=1)
endif()

target_sources(ceilsim PRIVATE ${CMAKE_CURRENT_LIST_DIR}/verb_serve.cpp)
target_link_libraries(ceilsim PRIVATE ceilsim_web)
