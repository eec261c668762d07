// PYBIND11_MODULE of ceilsim._ceilsim; the package's __init__.py re-exports it.
#include "bindings.h"

PYBIND11_MODULE(_ceilsim, m) {
  m.doc() = "ceilsim engine bindings (docs/python.md); import the package `ceilsim`";
  ceilsim::python::BindErrors(m);
  ceilsim::python::BindGeometry(m);
  ceilsim::python::BindRender(m);
  ceilsim::python::BindSimulation(m);
  ceilsim::python::BindEval(m);
}
