# Tools: asset generation and benchmarks. Each tools/<name>/CMakeLists.txt adds its own target.
file(GLOB CEILSIM_TOOL_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${CEILSIM_TOOL_DIRS})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
