// World, Camera, SensorNoise and render(): `ceilsim render` from Python, the same bytes.
#include "render.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <memory>
#include <string>

#include "arrays.h"
#include "bindings.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/sensor/range_camera.h"
#include "ceilsim/world/world_loader.h"
#include "errors.h"

namespace ceilsim::python {

SensorNoise NoiseFrom(const py::object& noise, uint64_t seed) {
  SensorNoise n;
  if (noise.is_none()) {
  } else if (py::isinstance<py::str>(noise)) {
    const std::string name = noise.cast<std::string>();
    if (name == "kinect")
      n = SensorNoise::Kinect(seed);
    else if (name != "none")
      throw InputError("noise: '" + name + "' is not one of none, kinect (or a SensorNoise)");
  } else if (py::isinstance<SensorNoise>(noise)) {
    n = noise.cast<SensorNoise>();
  } else {
    throw InputError("noise: expected None, 'none', 'kinect' or a SensorNoise, got " +
                     std::string(py::str(py::type::handle_of(noise).attr("__name__"))));
  }
  n.seed = seed;
  n.Validate("noise");
  return n;
}

namespace {

py::dict Info(const World& w) {
  py::dict d;
  d["source"] = w.source;
  d["cols"] = w.cols;
  d["rows"] = w.rows;
  d["scale_m"] = w.scale;
  d["origin_m"] = py::make_tuple(w.origin.x(), w.origin.y());
  d["extent_m"] = py::make_tuple(w.Extent().x(), w.Extent().y());
  d["floor_m"] = w.floor;
  d["ceiling_m"] = w.ceiling;
  d["floor_min_m"] = w.floor_min;
  d["floor_max_m"] = w.floor_max;
  d["height_map"] = !w.floor_offset.empty();
  d["objects"] = w.objects.size();
  d["free_area_m2"] = w.FreeArea();
  d["warnings"] = w.warnings;
  return d;
}

CameraOptions MakeCamera(int width, int height, double hfov_deg, double min_range, double max_range,
                         const std::string& method, double march_step, int threads) {
  CameraOptions c;
  c.intrinsics.width = width;
  c.intrinsics.height = height;
  c.intrinsics.hfov = Deg2Rad(hfov_deg);
  c.intrinsics.min_range = min_range;
  c.intrinsics.max_range = max_range;
  c.method = ParseCastMethod(method, "camera.method");
  c.march_step = march_step;
  c.threads = threads;
  c.Validate("camera");
  return c;
}

}  // namespace

void BindRender(py::module_& m) {
  py::class_<World, std::shared_ptr<World>>(m, "World",
                                            "A world (docs/world.md); only the simulation and "
                                            "the camera see it")
      .def_static(
          "load",
          [](const std::filesystem::path& file) {
            const std::string path = file.string();
            return std::make_shared<World>(
                WithFile(path, FileAccess::kRead, [&] { return LoadWorld(path); }));
          },
          py::arg("path"), "A ceilsim or ROS map_server world YAML")
      .def_static(
          "default", [] { return std::make_shared<World>(DefaultWorld()); },
          "The built-in 10 x 8 m apartment")
      .def_readonly("source", &World::source)
      .def_readonly("cols", &World::cols)
      .def_readonly("rows", &World::rows)
      .def_readonly("scale", &World::scale, "metres per cell")
      .def_readonly("floor", &World::floor)
      .def_readonly("ceiling", &World::ceiling)
      .def_readonly("warnings", &World::warnings)
      .def_property_readonly(
          "origin", [](const World& w) { return py::make_tuple(w.origin.x(), w.origin.y()); })
      .def_property_readonly(
          "extent", [](const World& w) { return py::make_tuple(w.Extent().x(), w.Extent().y()); })
      .def_property_readonly("free_area", &World::FreeArea, "m^2")
      .def_property_readonly(
          "wall",
          [](py::object self) {
            const World& w = self.cast<const World&>();
            py::array_t<uint8_t> a({py::ssize_t(w.rows), py::ssize_t(w.cols)},
                                   {py::ssize_t(w.cols), py::ssize_t(1)}, w.wall.data(), self);
            py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
            return a;
          },
          "(rows, cols) uint8, 1 = wall; row iy = 0 is the SOUTH edge (not the image's top). "
          "A read-only view of the engine's grid (no copy)")
      .def("occupied",
           [](const World& w, double x, double y, double z) {
             return w.Occupied({x, y, z});
           })
      .def("info", &Info, "What `ceilsim info` prints, as a dict")
      .def("__repr__", [](const World& w) {
        return "<ceilsim.World " + w.source + ": " + std::to_string(w.cols) + " x " +
               std::to_string(w.rows) + " cells>";
      });

  py::class_<SensorNoise>(m, "SensorNoise",
                          "Noise stages (docs/sensor.md), all off by default; the seed is "
                          "render()'s or the scenario's")
      .def(py::init<>())
      .def_static(
          "kinect", [] { return SensorNoise::Kinect(0); }, "Every stage on (--noise kinect)")
      .def_readwrite("axial", &SensorNoise::axial)
      .def_readwrite("axial_a", &SensorNoise::axial_a)
      .def_readwrite("axial_b", &SensorNoise::axial_b)
      .def_readwrite("axial_c", &SensorNoise::axial_c)
      .def_readwrite("lateral", &SensorNoise::lateral)
      .def_readwrite("lateral_sigma_px", &SensorNoise::lateral_sigma_px)
      .def_readwrite("quantize", &SensorNoise::quantize)
      .def_readwrite("quant_coefficient", &SensorNoise::quant_coefficient)
      .def_readwrite("quant_step", &SensorNoise::quant_step)
      .def_readwrite("dropout", &SensorNoise::dropout)
      .def_readwrite("dropout_probability", &SensorNoise::dropout_probability)
      .def_readwrite("edges", &SensorNoise::edges)
      .def_readwrite("edge_threshold", &SensorNoise::edge_threshold)
      .def_readwrite("edge_missing_probability", &SensorNoise::edge_missing_probability);

  py::class_<CameraOptions>(m, "Camera", "Range camera: pinhole, square pixels (CONVENTIONS.md)")
      .def(py::init(&MakeCamera), py::arg("width"), py::arg("height"), py::arg("hfov_deg") = 60.0,
           py::arg("min_range") = 0.1, py::arg("max_range") = 20.0, py::arg("method") = "exact",
           py::arg("march_step") = 0.01, py::arg("threads") = 0,
           "Defaults as `ceilsim render`; threads 0 = all cores (same bytes for any count)")
      .def_property_readonly("width", [](const CameraOptions& c) { return c.intrinsics.width; })
      .def_property_readonly("height", [](const CameraOptions& c) { return c.intrinsics.height; })
      .def_property_readonly(
          "hfov", [](const CameraOptions& c) { return c.intrinsics.hfov; }, "rad")
      .def_property_readonly("hfov_deg",
                             [](const CameraOptions& c) { return Rad2Deg(c.intrinsics.hfov); })
      .def_property_readonly("min_range",
                             [](const CameraOptions& c) { return c.intrinsics.min_range; })
      .def_property_readonly("max_range",
                             [](const CameraOptions& c) { return c.intrinsics.max_range; })
      .def_property_readonly(
          "focal", [](const CameraOptions& c) { return c.intrinsics.Focal(); },
          "f = (W/2) / tan(hfov/2), pixels")
      .def_property_readonly("method",
                             [](const CameraOptions& c) { return std::string(ToString(c.method)); })
      .def_readonly("threads", &CameraOptions::threads)
      .def("__repr__", [](const CameraOptions& c) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "Camera(%d, %d, hfov_deg=%.9g, min_range=%g, max_range=%g, method='%s')",
                      c.intrinsics.width, c.intrinsics.height, Rad2Deg(c.intrinsics.hfov),
                      c.intrinsics.min_range, c.intrinsics.max_range, ToString(c.method));
        return std::string(buf);
      });

  m.def(
      "render",
      [](const World& world, const Pose& pose, const CameraOptions& camera, const py::object& noise,
         uint64_t seed, uint64_t frame, bool depth) {
        CameraOptions o = camera;
        o.noise = NoiseFrom(noise, seed);
        ImageF image;
        {
          py::gil_scoped_release release;
          image = RenderRange(world, pose, o, frame);
          if (depth) image = RangeToDepth(o.intrinsics, image);
        }
        return TakeImage(std::move(image));
      },
      py::arg("world"), py::arg("pose"), py::arg("camera"), py::arg("noise") = py::none(),
      py::arg("seed") = 0, py::arg("frame") = 0, py::arg("depth") = false,
      "RANGE (or, depth=True, DEPTH) image, (H, W) float32 metres, 0 = no data; the bytes of "
      "`ceilsim render` with the same pose, camera, --noise and --seed (frame: the pose's index "
      "in a --poses file). Releases the GIL.");
  m.def(
      "range_to_depth",
      [](const CameraOptions& camera, const py::array& range) {
        return TakeImage(RangeToDepth(camera.intrinsics, ToImage(range, "range_to_depth")));
      },
      py::arg("camera"), py::arg("range"));
  m.def(
      "back_project",
      [](const CameraOptions& camera, const py::array& range) {
        Measurement meas{camera.intrinsics, ToImage(range, "back_project")};
        if (meas.range.width != camera.intrinsics.width ||
            meas.range.height != camera.intrinsics.height)
          throw InputError("back_project: the image is " + std::to_string(meas.range.width) +
                           " x " + std::to_string(meas.range.height) + ", the camera " +
                           std::to_string(camera.intrinsics.width) + " x " +
                           std::to_string(camera.intrinsics.height));
        return PointsArray(BackProject(meas));
      },
      py::arg("camera"), py::arg("range"),
      "Valid pixels of a RANGE image -> (N, 3) points in camera body axes (x forward, y left, z "
      "up)");
}

}  // namespace ceilsim::python
