#pragma once
// The pieces of the `ceilsim` Python module (docs/python.md), one Bind function per concept.
#include <pybind11/pybind11.h>

namespace ceilsim::python {

namespace py = pybind11;

void BindErrors(py::module_& m);      // errors.cpp: InputError -> ValueError, files -> OSError
void BindGeometry(py::module_& m);    // geometry.cpp: Pose, Motion, TUM and PFM files
void BindRender(py::module_& m);      // render.cpp: World, Camera, SensorNoise, render()
void BindSimulation(py::module_& m);  // simulation.cpp: Simulation, Frame, GroundTruth
void BindEval(py::module_& m);        // eval.cpp: ATE, RPE

}  // namespace ceilsim::python
