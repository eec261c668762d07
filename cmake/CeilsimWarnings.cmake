# One function for warnings: every ceilsim target calls it.
function(ceilsim_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wshadow=local)  # GCC's spelling; clang has none
  endif()
  if(CEILSIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Declares an engine library from engine/<module>/src and engine/<module>/include.
# ceilsim_engine_module(NAME name SOURCES ... DEPS ...)
function(ceilsim_engine_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_library(ceilsim_${M_NAME} STATIC ${M_SOURCES})
  target_include_directories(ceilsim_${M_NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(ceilsim_${M_NAME} PUBLIC ${M_DEPS})
  ceilsim_warnings(ceilsim_${M_NAME})
endfunction()
