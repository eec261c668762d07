# Tests mirror the engine's folders: tests/<module>/CMakeLists.txt, each calling ceilsim_test().
find_package(GTest REQUIRED)
include(GoogleTest)

# ceilsim_test(NAME name SOURCES ... DEPS ... [SERIAL]): one GoogleTest executable, tests found
# by CTest. SERIAL: the executable's tests never run at the same time as each other.
function(ceilsim_test)
  cmake_parse_arguments(T "SERIAL" "NAME" "SOURCES;DEPS" ${ARGN})
  # TSan runs the heaviest tests (the loop closure over a tour) 5-15x slower than 300 s allow.
  set(timeout 300)
  if(CEILSIM_TSAN)
    set(timeout 1800)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE GTest::gtest_main ${T_DEPS})
  target_compile_definitions(${T_NAME} PRIVATE
    CEILSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CEILSIM_BINARY="$<TARGET_FILE:ceilsim>")
  ceilsim_warnings(${T_NAME})
  if(T_SERIAL)
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout} RESOURCE_LOCK ${T_NAME})
  else()
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout})
  endif()
endfunction()

file(GLOB CEILSIM_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${CEILSIM_TEST_DIRS})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
