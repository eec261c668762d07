// Pose (CONVENTIONS.md frames), Motion, and the file formats a Python user meets: TUM, PFM.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <string>

#include "arrays.h"
#include "bindings.h"
#include "ceilsim/core/io.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/sim/scenario.h"
#include "errors.h"

namespace ceilsim::python {
namespace {

const char* KindName(Motion::Kind k) {
  switch (k) {
    case Motion::Kind::kDrive:
      return "drive";
    case Motion::Kind::kTurn:
      return "turn";
    case Motion::Kind::kHeight:
      return "height";
    case Motion::Kind::kPitch:
      return "pitch";
    case Motion::Kind::kMeasure:
      return "measure";
    case Motion::Kind::kKidnap:
      return "kidnap";
    case Motion::Kind::kLost:
      return "lost";
  }
  return "?";
}

Motion Make(Motion::Kind kind, double value, const std::string& what) {
  if (!std::isfinite(value))
    throw InputError(what + ": " + std::to_string(value) + " is not finite");
  return Motion{kind, value, {}};
}

std::string PoseRepr(const Pose& p) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "Pose(x=%.6g, y=%.6g, z=%.6g, yaw=%.6g, pitch=%.6g, roll=%.6g)",
                p.position.x(), p.position.y(), p.position.z(), p.yaw, p.pitch, p.roll);
  return buf;
}

}  // namespace

void BindGeometry(py::module_& m) {
  py::class_<Pose>(m, "Pose",
                   "Camera pose in the world (x east, y north, z up; metres). yaw about +z "
                   "(0 = looking along +x), positive pitch looks up, roll about the viewing axis; "
                   "radians. R(world<-camera body) = Rz(yaw) Ry(-pitch) Rx(roll), body axes x "
                   "forward, y left, z up.")
      .def(py::init([](double x, double y, double z, double yaw, double pitch, double roll) {
             Pose p;
             p.position = {x, y, z};
             p.yaw = yaw;
             p.pitch = pitch;
             p.roll = roll;
             return p;
           }),
           py::arg("x") = 0.0, py::arg("y") = 0.0, py::arg("z") = 0.0, py::arg("yaw") = 0.0,
           py::arg("pitch") = 0.0, py::arg("roll") = 0.0)
      .def_static(
          "from_degrees",
          [](double x, double y, double z, double yaw, double pitch, double roll) {
            Pose p;
            p.position = {x, y, z};
            p.yaw = Deg2Rad(yaw);
            p.pitch = Deg2Rad(pitch);
            p.roll = Deg2Rad(roll);
            return p;
          },
          py::arg("x"), py::arg("y"), py::arg("z"), py::arg("yaw_deg") = 0.0,
          py::arg("pitch_deg") = 0.0, py::arg("roll_deg") = 0.0,
          "Angles in degrees, converted exactly as the command line converts --pose")
      .def_static(
          "parse", [](const std::string& text) { return ParsePose(text, "pose"); }, py::arg("text"),
          "'x,y,z,yaw,pitch,roll' (metres, degrees), as --pose")
      .def_static(
          "from_matrix",
          [](const py::array& T) { return Pose::FromIsometry(ToIsometry(T, "Pose.from_matrix")); },
          py::arg("T"), "4 x 4 world <- camera body")
      .def_static(
          "from_optical_matrix",
          [](const py::array& T) {
            return Pose::FromIsometry(OpticalToBodyPose(ToIsometry(T, "Pose.from_optical_matrix")));
          },
          py::arg("T"), "4 x 4 world <- camera optical frame (x right, y down, z forward)")
      .def_property(
          "x", [](const Pose& p) { return p.position.x(); },
          [](Pose& p, double v) { p.position.x() = v; })
      .def_property(
          "y", [](const Pose& p) { return p.position.y(); },
          [](Pose& p, double v) { p.position.y() = v; })
      .def_property(
          "z", [](const Pose& p) { return p.position.z(); },
          [](Pose& p, double v) { p.position.z() = v; })
      .def_readwrite("yaw", &Pose::yaw)
      .def_readwrite("pitch", &Pose::pitch)
      .def_readwrite("roll", &Pose::roll)
      .def(
          "matrix", [](const Pose& p) { return MatrixArray(p.ToIsometry()); },
          "4 x 4 world <- camera body (x forward, y left, z up)")
      .def(
          "optical_matrix",
          [](const Pose& p) { return MatrixArray(BodyToOpticalPose(p.ToIsometry())); },
          "4 x 4 world <- camera optical frame (x right, y down, z forward), as TUM stores it")
      .def("__str__", [](const Pose& p) { return FormatPose(p); })
      .def("__repr__", &PoseRepr)
      .def("__eq__", [](const Pose& a, const Pose& b) {
        return a.position == b.position && a.yaw == b.yaw && a.pitch == b.pitch && a.roll == b.roll;
      });

  py::class_<Motion>(m, "Motion", "One scripted step: drive, turn, sensor height or pitch, ...")
      .def_static(
          "drive", [](double m_) { return Make(Motion::Kind::kDrive, m_, "Motion.drive"); },
          py::arg("metres"), "Drive along the heading (negative: backwards)")
      .def_static(
          "turn", [](double r) { return Make(Motion::Kind::kTurn, r, "Motion.turn"); },
          py::arg("radians"), "Turn in place, counter-clockwise positive")
      .def_static(
          "height", [](double z) { return Make(Motion::Kind::kHeight, z, "Motion.height"); },
          py::arg("metres"), "Set the sensor height above z = 0")
      .def_static(
          "pitch", [](double r) { return Make(Motion::Kind::kPitch, r, "Motion.pitch"); },
          py::arg("radians"), "Set the sensor pitch (positive looks up)")
      .def_static(
          "measure", [] { return Motion{}; }, "Measure without moving")
      .def_static(
          "lost",
          [] {
            return Motion{Motion::Kind::kLost, 0.0, {}};
          },
          "Tell the robot it is lost")
      .def_static(
          "kidnap",
          [](double x, double y, double yaw) {
            Motion k{Motion::Kind::kKidnap, 0.0, {x, y, yaw}};
            return k;
          },
          py::arg("x"), py::arg("y"), py::arg("yaw"),
          "Move the true pose without telling the robot (metres, radians)")
      .def_property_readonly("kind",
                             [](const Motion& mo) { return std::string(KindName(mo.kind)); })
      .def_readonly("value", &Motion::value, "metres (drive, height) or radians (turn, pitch)")
      .def_property_readonly(
          "target",
          [](const Motion& mo) { return py::make_tuple(mo.target.x, mo.target.y, mo.target.yaw); })
      .def("__repr__", [](const Motion& mo) {
        if (mo.kind == Motion::Kind::kKidnap)
          return "Motion.kidnap(" + std::to_string(mo.target.x) + ", " +
                 std::to_string(mo.target.y) + ", " + std::to_string(mo.target.yaw) + ")";
        if (mo.kind == Motion::Kind::kMeasure || mo.kind == Motion::Kind::kLost)
          return std::string("Motion.") + KindName(mo.kind) + "()";
        char buf[96];
        std::snprintf(buf, sizeof buf, "Motion.%s(%.17g)", KindName(mo.kind), mo.value);
        return std::string(buf);
      });

  m.def(
      "read_tum",
      [](const std::filesystem::path& file) {
        const std::string path = file.string();
        return TrajectoryArray(WithFile(path, FileAccess::kRead, [&] { return ReadTum(path); }));
      },
      py::arg("path"), "TUM file -> (N, 8) rows t tx ty tz qx qy qz qw");
  m.def(
      "write_tum",
      [](const std::filesystem::path& file, const py::array& trajectory) {
        const std::string path = file.string();
        const auto poses = ToTrajectory(trajectory, "write_tum");
        WithFile(path, FileAccess::kWrite, [&] {
          WriteTum(path, poses);
          return 0;
        });
      },
      py::arg("path"), py::arg("trajectory"));
  m.def(
      "read_pfm",
      [](const std::filesystem::path& file) {
        const std::string path = file.string();
        return TakeImage(WithFile(path, FileAccess::kRead, [&] { return ReadPfm(path); }));
      },
      py::arg("path"), "PFM -> (H, W) float32, row 0 the top");
  m.def(
      "write_pfm",
      [](const std::filesystem::path& file, const py::array& image) {
        const std::string path = file.string();
        const ImageF im = ToImage(image, "write_pfm");
        WithFile(path, FileAccess::kWrite, [&] {
          WritePfm(path, im);
          return 0;
        });
      },
      py::arg("path"), py::arg("image"));
  m.def(
      "write_png16",
      [](const std::filesystem::path& file, const py::array& image) {
        const std::string path = file.string();
        const ImageF im = ToImage(image, "write_png16");
        WithFile(path, FileAccess::kWrite, [&] {
          WritePng16(path, im);
          return 0;
        });
      },
      py::arg("path"), py::arg("metres"), "16-bit PNG, 5000 units per metre (TUM RGB-D)");
}

}  // namespace ceilsim::python
