// ATE and RPE of TUM trajectories: `ceilsim eval`'s numbers (engine/eval).
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "ceilsim/core/error.h"
#include "ceilsim/eval/trajectory_error.h"

namespace ceilsim::python {
namespace {

py::dict Stats(const eval::ErrorStats& s) {
  py::dict d;
  d["rmse"] = s.rmse;
  d["mean"] = s.mean;
  d["median"] = s.median;
  d["max"] = s.max;
  d["min"] = s.min;
  d["std"] = s.std;
  d["count"] = s.count;
  return d;
}

eval::AssociationOptions Association(double max_diff, double offset) {
  if (!(max_diff > 0.0))
    throw InputError("max_diff: " + std::to_string(max_diff) + " is not > 0 s");
  eval::AssociationOptions a;
  a.max_difference = max_diff;
  a.offset = offset;
  return a;
}

}  // namespace

void BindEval(py::module_& m) {
  m.def(
      "_ate",
      [](const py::array& truth, const py::array& est, const std::string& align, double max_diff,
         double offset) {
        const eval::Alignment a = eval::ParseAlignment(align, "align");
        const auto t = ToTrajectory(truth, "truth"), e = ToTrajectory(est, "est");
        const auto assoc = Association(max_diff, offset);
        eval::AteResult r;
        {
          py::gil_scoped_release release;
          r = eval::ComputeAte(t, e, a, assoc);
        }
        py::dict d = Stats(r.translation);
        d["associated"] = r.associated;
        d["scale"] = r.scale;
        d["align"] = eval::AlignmentName(a);
        Eigen::Isometry3d T;
        T.matrix() = r.alignment;
        d["alignment"] = MatrixArray(T);
        d["errors"] = py::array_t<double>(py::ssize_t(r.errors.size()), r.errors.data());
        return d;
      },
      py::arg("truth"), py::arg("est"), py::arg("align"), py::arg("max_diff"), py::arg("offset"));
  m.def(
      "_rpe",
      [](const py::array& truth, const py::array& est, double delta, bool all_pairs,
         const std::string& align, double max_diff, double offset) {
        if (!(delta > 0.0)) throw InputError("delta: " + std::to_string(delta) + " is not > 0 m");
        eval::RpeOptions o;
        o.delta = delta;
        o.all_pairs = all_pairs;
        o.align = eval::ParseAlignment(align, "align");
        o.association = Association(max_diff, offset);
        const auto t = ToTrajectory(truth, "truth"), e = ToTrajectory(est, "est");
        eval::RpeResult r;
        {
          py::gil_scoped_release release;
          r = eval::ComputeRpe(t, e, o);
        }
        py::dict d;
        d["delta_m"] = delta;
        d["pairs"] = r.pairs;
        d["associated"] = r.associated;
        d["translation_per_metre"] = r.translation_per_metre;
        d["rotation_deg_per_metre"] = r.rotation_per_metre;
        d["translation_m"] = Stats(r.translation);
        d["rotation_deg"] = Stats(r.rotation);
        return d;
      },
      py::arg("truth"), py::arg("est"), py::arg("delta"), py::arg("all_pairs"), py::arg("align"),
      py::arg("max_diff"), py::arg("offset"));
}

}  // namespace ceilsim::python
