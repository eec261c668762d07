# The Python module's tests (pytest, Debian's python3-pytest), one CTest test per file. They run
# the module from build/python and the ceilsim executable for the command-line side.
if(NOT TARGET ceilsim_python)
  return()
endif()
file(GLOB CEILSIM_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
# Under ASan (tools/sanitize.sh) the interpreter is not instrumented: its runtime has to be
# loaded first, and Python's own allocations are not ours to report as leaks. libstdc++ is
# preloaded right after it: python3 does not link libstdc++, so without it ASan's __cxa_throw
# interceptor finds no real __cxa_throw at start and the first C++ exception (a bad input's
# error) aborts with "CHECK failed: real___cxa_throw != 0".
set(CEILSIM_PYTHON_SANITIZER_ENV "")
if(CEILSIM_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE CEILSIM_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE CEILSIM_LIBSTDCXX OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(CEILSIM_LIBSTDCXX "${CEILSIM_LIBSTDCXX}" REALPATH)
  set(CEILSIM_PYTHON_SANITIZER_ENV
      ";LD_PRELOAD=${CEILSIM_LIBASAN}:${CEILSIM_LIBSTDCXX};ASAN_OPTIONS=detect_leaks=0")
endif()
foreach(t ${CEILSIM_PYTHON_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;CEILSIM_BINARY=$<TARGET_FILE:ceilsim>;CEILSIM_BUILD_DIR=${CMAKE_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}${CEILSIM_PYTHON_SANITIZER_ENV}")
endforeach()
