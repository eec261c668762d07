#include "arrays.h"

#include <cmath>
#include <memory>
#include <string>

#include "ceilsim/core/error.h"

namespace ceilsim::python {

py::array_t<float> TakeImage(ImageF&& image) {
  auto* data = new std::vector<float>(std::move(image.data));
  py::capsule owner(data, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  const py::ssize_t h = image.height, w = image.width;
  return py::array_t<float>({h, w}, {w * py::ssize_t(sizeof(float)), py::ssize_t(sizeof(float))},
                            data->data(), owner);
}

py::array_t<float> ViewImage(const ImageF& image, py::handle owner) {
  const py::ssize_t h = image.height, w = image.width;
  py::array_t<float> a({h, w}, {w * py::ssize_t(sizeof(float)), py::ssize_t(sizeof(float))},
                       image.data.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

ImageF ToImage(const py::array& array, const std::string& what) {
  if (array.ndim() != 2)
    throw InputError(what + ": expected an (H, W) array, got " + std::to_string(array.ndim()) +
                     " dimensions");
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a) throw InputError(what + ": not convertible to float32");
  ImageF image(int(a.shape(1)), int(a.shape(0)));
  std::copy(a.data(), a.data() + a.size(), image.data.begin());
  return image;
}

py::array_t<double> PointsArray(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> a({py::ssize_t(points.size()), py::ssize_t(3)});
  auto r = a.mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) r(py::ssize_t(i), k) = points[i][k];
  return a;
}

py::array_t<double> TrajectoryArray(const std::vector<StampedPose>& trajectory) {
  py::array_t<double> a({py::ssize_t(trajectory.size()), py::ssize_t(8)});
  auto r = a.mutable_unchecked<2>();
  for (size_t i = 0; i < trajectory.size(); ++i) {
    Eigen::Quaterniond q(trajectory[i].pose.linear());
    q.normalize();  // as WriteTum
    const Eigen::Vector3d t = trajectory[i].pose.translation();
    const double row[8] = {
        trajectory[i].timestamp, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
    for (int k = 0; k < 8; ++k) r(py::ssize_t(i), k) = row[k];
  }
  return a;
}

std::vector<StampedPose> ToTrajectory(const py::array& array, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a || a.ndim() != 2 || a.shape(1) != 8)
    throw InputError(what + ": expected an (N, 8) array of TUM rows (t tx ty tz qx qy qz qw)");
  auto r = a.unchecked<2>();
  std::vector<StampedPose> out;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    for (int k = 0; k < 8; ++k)
      if (!std::isfinite(r(i, k)))
        throw InputError(what + "[" + std::to_string(i) + "]: value " + std::to_string(k) +
                         " is not finite");
    const Eigen::Quaterniond q(r(i, 7), r(i, 4), r(i, 5), r(i, 6));
    if (!(q.norm() > 1e-6))
      throw InputError(what + "[" + std::to_string(i) + "]: quaternion has zero norm");
    StampedPose s;
    s.timestamp = r(i, 0);
    s.pose.linear() = q.normalized().toRotationMatrix();
    s.pose.translation() = Eigen::Vector3d(r(i, 1), r(i, 2), r(i, 3));
    out.push_back(s);
  }
  return out;
}

py::array_t<double> MatrixArray(const Eigen::Isometry3d& T) {
  py::array_t<double> a({py::ssize_t(4), py::ssize_t(4)});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r(i, j) = T.matrix()(i, j);
  return a;
}

Eigen::Isometry3d ToIsometry(const py::array& array, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw InputError(what + ": expected a 4 x 4 matrix");
  auto r = a.unchecked<2>();
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) M(i, j) = r(i, j);
  if (!M.allFinite()) throw InputError(what + ": the matrix is not finite");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      std::abs(R.determinant() - 1.0) > 1e-6 ||
      (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-12)
    throw InputError(what +
                     ": not a rigid transform (rotation not orthonormal or last row not 0 0 0 1)");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = M;
  return T;
}

}  // namespace ceilsim::python
