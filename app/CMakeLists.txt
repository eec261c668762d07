# The one executable. Each command-line verb is a file in app/cli/ that registers itself;
# the GUI (when built) adds its verbs from app/gui/.
find_package(CLI11 REQUIRED)
file(GLOB CEILSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(ceilsim main.cpp ${CEILSIM_CLI_SOURCES})
target_include_directories(ceilsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ceilsim PRIVATE CLI11::CLI11)
ceilsim_warnings(ceilsim)
# Module libraries the verbs use; a module that does not exist yet is skipped.
foreach(m core world sensor robot mapping sim localization landmarks eval navigation)
  if(TARGET ceilsim_${m})
    target_link_libraries(ceilsim PRIVATE ceilsim_${m})
    string(TOUPPER ${m} M)
    target_compile_definitions(ceilsim PRIVATE CEILSIM_HAS_${M}=1)
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt AND CEILSIM_GUI)
  add_subdirectory(gui)
endif()
