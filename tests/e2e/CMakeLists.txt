# End-to-end tests of `ceilsim serve` in Debian's headless chromium through playwright-core
# (npm; tools/test.sh runs `npm ci` here). One CTest test per file; each starts its own servers
# on free ports (--port 0), so they run in parallel.
# A sanitizer's build serves 5-15x slower (TSan) or 2-3x (ASan): the tests' waits, deadlines and
# latency bounds are multiplied by CEILSIM_TIME_FACTOR (lib/harness.js; the server's own limits
# never are), and the guard's real-server tests by CEILSIM_TEST_TIME_FACTOR (the limits they
# give their server too; test_connection_guard.cpp). The normal build runs them at 1, where
# every bound is the promise of docs/reliability.md itself.
if(CEILSIM_TSAN)
  set(CEILSIM_E2E_TIME_FACTOR 10 CACHE STRING "Time factor of the e2e tests' bounds (TSan build)")
elseif(CEILSIM_SANITIZE)
  set(CEILSIM_E2E_TIME_FACTOR 3 CACHE STRING "Time factor of the e2e tests' bounds (ASan build)")
else()
  set(CEILSIM_E2E_TIME_FACTOR 1 CACHE STRING "Time factor of the e2e tests' bounds")
endif()
if(NOT CEILSIM_E2E_TIME_FACTOR MATCHES "^[1-9][0-9]?$")
  message(FATAL_ERROR "CEILSIM_E2E_TIME_FACTOR must be a whole number from 1 to 99, not '${CEILSIM_E2E_TIME_FACTOR}'")
endif()
math(EXPR CEILSIM_E2E_TIMEOUT "180 * ${CEILSIM_E2E_TIME_FACTOR}")
find_program(NODE_EXECUTABLE node)
if(NOT NODE_EXECUTABLE)
  message(STATUS "e2e tests: node not found, skipped")
  return()
endif()
file(GLOB CEILSIM_E2E_TESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.test.js)
foreach(f ${CEILSIM_E2E_TESTS})
  string(REPLACE ".test.js" "" name ${f})
  add_test(NAME e2e.${name} COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run.js ${f}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(e2e.${name} PROPERTIES
    ENVIRONMENT "CEILSIM_BINARY=$<TARGET_FILE:ceilsim>;CEILSIM_TIME_FACTOR=${CEILSIM_E2E_TIME_FACTOR}"
    TIMEOUT ${CEILSIM_E2E_TIMEOUT} LABELS e2e
    # Timed browser checks (frames after a hover, latency bounds) flaked once when run beside
    # other tests on 2 cores: they run alone.
    RUN_SERIAL TRUE)
endforeach()

# The web pieces that need no browser (JSON reader, input batches, token, frame hub).
if(TARGET ceilsim_web)
  ceilsim_test(NAME test_web SOURCES test_web_units.cpp DEPS ceilsim_web)
  ceilsim_test(NAME test_connection_guard SOURCES test_connection_guard.cpp DEPS ceilsim_web)
  target_compile_definitions(test_connection_guard PRIVATE
    CEILSIM_TEST_TIME_FACTOR=${CEILSIM_E2E_TIME_FACTOR})
endif()
