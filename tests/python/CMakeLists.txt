# The Python module's tests (pytest, Debian's python3-pytest), one CTest test per file. They run
# the module from build/python and the ceilsim executable for the command-line side.
if(NOT TARGET ceilsim_python)
  return()
endif()
file(GLOB CEILSIM_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t ${CEILSIM_PYTHON_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;CEILSIM_BINARY=$<TARGET_FILE:ceilsim>;CEILSIM_BUILD_DIR=${CMAKE_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}")
endforeach()
