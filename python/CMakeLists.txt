# The Python module `ceilsim` (docs/python.md): an adapter of the engine through pybind11, built
# into build/python/ceilsim (PYTHONPATH=build/python) and installed with `cmake --install`.
pybind11_add_module(ceilsim_python MODULE NO_EXTRAS
  src/module.cpp src/arrays.cpp src/errors.cpp src/geometry.cpp src/render.cpp src/simulation.cpp
  src/eval.cpp ${CMAKE_SOURCE_DIR}/app/cli/run_report.cpp)
set_target_properties(ceilsim_python PROPERTIES
  OUTPUT_NAME _ceilsim
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/ceilsim)
# run_report.cpp: metrics() has the keys of `ceilsim run`'s metrics.json by the same code.
target_include_directories(ceilsim_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                                                  ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(ceilsim_python PRIVATE ceilsim_sim ceilsim_eval ceilsim_world ceilsim_sensor
                                             ceilsim_mapping ceilsim_localization ceilsim_core)
ceilsim_warnings(ceilsim_python)

# The pure-Python part of the package, next to the extension.
set(CEILSIM_PYTHON_FILES __init__.py eval.py _scenario.py)
foreach(f ${CEILSIM_PYTHON_FILES})
  configure_file(ceilsim/${f} ${CMAKE_BINARY_DIR}/python/ceilsim/${f} COPYONLY)
endforeach()

set(CEILSIM_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the ceilsim package, relative to the prefix")
install(TARGETS ceilsim_python LIBRARY DESTINATION ${CEILSIM_PYTHON_INSTALL_DIR}/ceilsim
        COMPONENT python)
list(TRANSFORM CEILSIM_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ceilsim/)
install(FILES ${CEILSIM_PYTHON_FILES} DESTINATION ${CEILSIM_PYTHON_INSTALL_DIR}/ceilsim
        COMPONENT python)
