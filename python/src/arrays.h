#pragma once
// NumPy arrays of engine data. Zero-copy where the engine's buffer can be handed over or is
// owned by a Python object (docs/python.md "Copies"); points and trajectories are copies.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <vector>

#include "ceilsim/core/image.h"
#include "ceilsim/core/io.h"

namespace ceilsim::python {

namespace py = pybind11;

// Takes the image's buffer over: the array owns it (no copy).
py::array_t<float> TakeImage(ImageF&& image);
// A read-only (H, W) view of an image that `owner` keeps alive (no copy).
py::array_t<float> ViewImage(const ImageF& image, py::handle owner);
// (H, W) float32 C-contiguous -> image (a copy); throws InputError naming `what`.
ImageF ToImage(const py::array& array, const std::string& what);
// (N, 3) float64, a copy.
py::array_t<double> PointsArray(const std::vector<Eigen::Vector3d>& points);
// TUM rows (N, 8): timestamp tx ty tz qx qy qz qw, the quaternion of world <- optical.
py::array_t<double> TrajectoryArray(const std::vector<StampedPose>& trajectory);
// (N, 8) -> poses, as ReadTum turns a TUM line into a pose; throws InputError naming `what`.
std::vector<StampedPose> ToTrajectory(const py::array& array, const std::string& what);
// 4 x 4 float64 <-> isometry.
py::array_t<double> MatrixArray(const Eigen::Isometry3d& T);
Eigen::Isometry3d ToIsometry(const py::array& array, const std::string& what);

}  // namespace ceilsim::python
