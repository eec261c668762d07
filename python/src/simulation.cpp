// Simulation in the loop from Python: the robot steps and measures, the user's code may give the
// estimate (localization.mode external), ceilsim maps with it and scores it against the truth,
// which only GroundTruth reads.
#include "ceilsim/sim/simulation.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "arrays.h"
#include "bindings.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/localization/target_index.h"
#include "ceilsim/mapping/point_map.h"
#include "ceilsim/sim/relocalization_loop.h"
#include "cli/json.h"
#include "cli/run_report.h"
#include "errors.h"

namespace ceilsim::python {
namespace {

// A Simulation and the lock that serialises calls from several Python threads. Every lock is
// taken with the GIL released (a thread holding the lock may need the GIL to return).
struct PySimulation {
  explicit PySimulation(const Scenario& s) : sim(s) {}
  Simulation sim;
  std::mutex mutex;
  double wall_s = 0.0;  // seconds spent in measure/step, for metrics' wall_time_s
};

template <typename Fn>
auto Locked(PySimulation& s, Fn&& fn) {
  py::gil_scoped_release release;
  std::lock_guard<std::mutex> lock(s.mutex);
  return fn();
}

// One frame as the robot has it: its record (without the truth) and its own copy of the range
// image, which the simulation overwrites at its next measurement.
struct Frame {
  FrameRecord record;
  CameraIntrinsics intrinsics;
  ImageF range;
};

std::unique_ptr<Frame> MakeFrame(const Simulation& sim) {
  auto f = std::make_unique<Frame>();
  f->record = sim.frames().back();
  f->record.truth = Pose{};  // never handed out: GroundTruth is the way to the truth
  f->intrinsics = sim.last_measurement().intrinsics;
  f->range = sim.last_measurement().range;
  return f;
}

std::unique_ptr<Frame> Timed(PySimulation& s, const std::function<void()>& step) {
  return Locked(s, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    step();
    s.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return MakeFrame(s.sim);
  });
}

struct GroundTruth {
  std::shared_ptr<PySimulation> s;
};

Scenario ScenarioFrom(const std::string& kind, const std::string& text) {
  if (kind == "default") return DefaultScenario();
  if (kind == "file") return WithFile(text, FileAccess::kRead, [&] { return LoadScenario(text); });
  if (kind == "text") return ParseScenario(text, "scenario");
  throw InputError("Simulation: unknown scenario kind '" + kind + "'");
}

std::vector<Motion> Script(const Scenario& s) {
  return s.tour ? DefaultTour(s) : SplitMotions(s.motions, s.max_step_distance, s.max_step_turn);
}

// The keys and values of `ceilsim run --no-relocalize`'s metrics.json (app/cli/run.cpp), from
// the same code where it is shared (AddRunReport).
cli::JsonObject Metrics(const Simulation& sim, double wall_s) {
  cli::JsonObject m = cli::RunMetricsHead(sim, cli::MeasureRun(sim), wall_s, false);
  m.Add("relocalization.enabled", false)
      .Add("relocalization.lost_events", 0)
      .Add("relocalization.found", 0)
      .Add("relocalization.recovery_frames", 0)
      .Add("relocalization.compute_ms", 0.0)
      .Add("relocalization.state", std::string(ToString(LoopState::kTracking)));
  cli::AddRunReport(sim, &m);
  return m;
}

py::dict LocalizationDict(const LocalizationReport& r) {
  py::dict d;
  d["attempted"] = r.attempted;
  d["accepted"] = r.accepted;
  d["fitness"] = r.fitness;
  d["rmse_m"] = r.rmse;
  d["iterations"] = r.iterations;
  d["position_sigma_m"] = r.position_sigma;
  d["yaw_sigma_rad"] = r.yaw_sigma;
  d["message"] = r.message;
  return d;
}

void MakeDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw FileError{"save: cannot create directory '" + dir + "' (" + ec.message() + ")", false};
}

}  // namespace

void BindSimulation(py::module_& m) {
  py::class_<Frame>(m, "Frame", "What the robot got from one step (no true pose)")
      .def_property_readonly("index", [](const Frame& f) { return f.record.index; })
      .def_property_readonly(
          "timestamp", [](const Frame& f) { return f.record.timestamp; },
          "seconds: index / steps_per_second (the TUM timestamps)")
      .def_property_readonly(
          "range", [](py::object self) { return ViewImage(self.cast<const Frame&>().range, self); },
          "(H, W) float32 RANGE image, metres, 0 = no data; a read-only view of the frame's own "
          "copy (no further copy)")
      .def_property_readonly(
          "depth", [](const Frame& f) { return TakeImage(RangeToDepth(f.intrinsics, f.range)); },
          "(H, W) float32 DEPTH (along the optical axis), computed on each access")
      .def(
          "points",
          [](const Frame& f) {
            return PointsArray(BackProject(Measurement{f.intrinsics, f.range}));
          },
          "(N, 3) points of the valid pixels in camera body axes (x forward, y left, z up)")
      .def_property_readonly(
          "odometry",
          [](const Frame& f) {
            const PlanarPose& d = f.record.odometry_delta;
            return py::make_tuple(d.x, d.y, d.yaw);
          },
          "(dx, dy, dyaw): the wheels' report since the previous frame, in the base frame at "
          "the previous frame (x forward, y left; metres, radians)")
      .def_property_readonly("bumped", [](const Frame& f) { return f.record.bumped; })
      .def_property_readonly(
          "estimate", [](const Frame& f) { return f.record.estimate; },
          "The robot's camera pose belief after the step (built-in localizer, "
          "or odometry in mode external until set_estimate)")
      .def_property_readonly("localization",
                             [](const Frame& f) { return LocalizationDict(f.record.localization); })
      .def_property_readonly("map_points", [](const Frame& f) { return f.record.map_points; })
      .def_property_readonly("timings_ms", [](const Frame& f) {
        const StepTimings& t = f.record.timings;
        py::dict d;
        d["render"] = t.render;
        d["backproject"] = t.backproject;
        d["localize"] = t.localize;
        d["insert"] = t.insert;
        d["total"] = t.total;
        return d;
      });

  py::class_<PySimulation, std::shared_ptr<PySimulation>> sim(m, "_Simulation");
  sim.def(py::init([](const std::string& kind, const std::string& text) {
            return std::make_shared<PySimulation>(ScenarioFrom(kind, text));
          }),
          py::arg("kind"), py::arg("text"))
      .def(
          "step",
          [](PySimulation& s, const Motion& mo) { return Timed(s, [&] { s.sim.Step(mo); }); },
          py::arg("motion"), "Applies the motion, measures; returns the Frame. Releases the GIL.")
      .def(
          "measure", [](PySimulation& s) { return Timed(s, [&] { s.sim.Measure(); }); },
          "Measures without moving; returns the Frame. Releases the GIL.")
      .def(
          "step_script",
          [](PySimulation& s) -> std::unique_ptr<Frame> {
            return Locked(s, [&]() -> std::unique_ptr<Frame> {
              if (s.sim.ScriptDone()) return nullptr;
              const auto t0 = std::chrono::steady_clock::now();
              s.sim.StepScript();
              s.wall_s +=
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
              return MakeFrame(s.sim);
            });
          },
          "The scenario's next scripted motion (as `ceilsim run`); None when the script is done")
      .def_property_readonly(
          "script",
          [](PySimulation& s) { return Locked(s, [&] { return Script(s.sim.scenario()); }); },
          "The scenario's motions, split as the simulation runs them")
      .def_property_readonly(
          "script_done",
          [](PySimulation& s) { return Locked(s, [&] { return s.sim.ScriptDone(); }); })
      .def(
          "set_estimate",
          [](PySimulation& s, const Pose& p) { Locked(s, [&] { s.sim.SetEstimate(p); }); },
          py::arg("pose"),
          "Mode external: the camera pose your localizer estimated for the last frame; the frame "
          "enters the map at exactly this pose and it is the frame's estimate")
      .def(
          "finish_frame", [](PySimulation& s) { Locked(s, [&] { s.sim.FinishFrame(); }); },
          "Mode external: the open frame enters the map at the robot's odometry belief")
      .def_property_readonly(
          "frame_open",
          [](PySimulation& s) { return Locked(s, [&] { return s.sim.frame_open(); }); })
      .def_property_readonly(
          "estimate",
          [](PySimulation& s) {
            return Locked(s, [&] { return s.sim.robot().EstimatedCameraPose(); });
          },
          "The robot's current camera pose belief")
      .def_property_readonly(
          "camera",
          [](PySimulation& s) {
            return Locked(s, [&] {
              CameraOptions c = s.sim.scenario().camera;
              c.noise = SensorNoise{};
              return c;
            });
          },
          "The scenario's Camera (its noise is the scenario's, not part of the Camera)")
      .def_property_readonly(
          "frame_count",
          [](PySimulation& s) { return Locked(s, [&] { return s.sim.frames().size(); }); })
      .def_property_readonly(
          "distance_travelled",
          [](PySimulation& s) { return Locked(s, [&] { return s.sim.distance_travelled(); }); },
          "metres")
      .def_property_readonly(
          "bumps", [](PySimulation& s) { return Locked(s, [&] { return s.sim.bumps(); }); })
      .def(
          "trajectory",
          [](PySimulation& s, const std::string& which) {
            const auto t = Locked(s, [&] {
              if (which == "estimate") return s.sim.EstimatedTrajectory();
              if (which == "odometry") return s.sim.OdometryTrajectory();
              if (which == "online") return s.sim.OnlineTrajectory();
              throw InputError("trajectory: '" + which +
                               "' is not estimate, odometry or online (the truth: "
                               "ground_truth.trajectory())");
            });
            return TrajectoryArray(t);
          },
          py::arg("which") = "estimate",
          "(N, 8) TUM rows of the camera optical frame, one per frame")
      .def(
          "map_points",
          [](PySimulation& s) {
            const auto pts = Locked(s, [&] { return s.sim.map().Points(); });
            std::vector<Eigen::Vector3d> p;
            p.reserve(pts.size());
            for (const MapPoint& q : pts) p.push_back(q.position);
            return PointsArray(p);
          },
          "(N, 3) float64 world points of the map, a copy (the map keeps them in cells)")
      .def(
          "map_weights",
          [](PySimulation& s) {
            const auto pts = Locked(s, [&] { return s.sim.map().Points(); });
            py::array_t<uint32_t> w(py::ssize_t(pts.size()));
            auto r = w.mutable_unchecked<1>();
            for (size_t i = 0; i < pts.size(); ++i) r(py::ssize_t(i)) = pts[i].count;
            return w;
          },
          "(N,) uint32 observations merged into each map point, same order as map_points()")
      .def(
          "map_surfels",
          [](PySimulation& s) {
            const auto pts = Locked(s, [&] { return s.sim.map().Points(); });
            const auto n = py::ssize_t(pts.size());
            std::vector<Eigen::Vector3d> position, normal;
            position.reserve(pts.size());
            normal.reserve(pts.size());
            py::array_t<double> radius(n), sigma(n), range(n);
            py::array_t<uint32_t> confidence(n);
            auto rr = radius.mutable_unchecked<1>(), rs = sigma.mutable_unchecked<1>(),
                 rg = range.mutable_unchecked<1>();
            auto rc = confidence.mutable_unchecked<1>();
            for (py::ssize_t i = 0; i < n; ++i) {
              const MapPoint& q = pts[size_t(i)];
              position.push_back(q.position);
              normal.push_back(q.normal);
              rr(i) = q.radius;
              rs(i) = q.sigma;
              rg(i) = q.range;
              rc(i) = q.count;
            }
            py::dict d;
            d["position"] = PointsArray(position);
            d["normal"] = PointsArray(normal);
            d["radius"] = radius;
            d["sigma"] = sigma;
            d["confidence"] = confidence;
            d["range"] = range;
            return d;
          },
          "The map's points with what the fused map keeps of each (map.method: fused): a dict of "
          "'position' (N, 3), 'normal' (N, 3) unit towards the sensor that saw it, 'radius' (N,) "
          "m, 'sigma' (N,) m (1/sqrt of the merged weights), 'confidence' (N,) uint32 frames "
          "merged, 'range' (N,) m of the nearest measurement merged; rows as map_points(). "
          "map.method: report has zero normals, radius, sigma and range")
      .def(
          "map_normals",
          [](PySimulation& s, int k) {
            const auto normals = Locked(s, [&] {
              std::vector<Eigen::Vector3d> p;
              for (const MapPoint& q : s.sim.map().Points()) p.push_back(q.position);
              localization::TargetIndexOptions o;
              o.normal_neighbours = k > 0 ? k : s.sim.scenario().localization.normal_neighbours;
              o.Validate();
              localization::TargetIndex index(std::move(p), {}, o);
              return index.normals();
            });
            return PointsArray(normals);
          },
          py::arg("k") = 0,
          "(N, 3) unit PCA normals of the map points over k neighbours (0: the scenario's "
          "localization.normal_neighbours), sign arbitrary, zero where undefined; computed")
      .def(
          "metrics",
          [](PySimulation& s) {
            const std::string text = Locked(s, [&] {
              s.sim.FinishFrame();
              return Metrics(s.sim, s.wall_s).Dump();
            });
            return py::module_::import("json").attr("loads")(text);
          },
          "A dict with the keys of `ceilsim run --no-relocalize`'s metrics.json (an open frame "
          "enters the map first)")
      .def(
          "save",
          [](PySimulation& s, const std::filesystem::path& folder) {
            const std::string dir = folder.string();
            Locked(s, [&] {
              MakeDir(dir);
              s.sim.FinishFrame();
              WritePly(dir + "/map.ply", s.sim.map().ToCloud());
              WriteTum(dir + "/trajectory_true.txt", s.sim.TrueTrajectory());
              WriteTum(dir + "/trajectory_odom.txt", s.sim.OdometryTrajectory());
              WriteTum(dir + "/trajectory_est.txt", s.sim.EstimatedTrajectory());
              std::ofstream mf(dir + "/metrics.json");
              if (!mf) throw FileError{dir + "/metrics.json: cannot open for writing", false};
              mf << Metrics(s.sim, s.wall_s).Dump() << "\n";
            });
          },
          py::arg("out_dir"), "The files of `ceilsim run --out DIR`, with the same bytes");

  py::class_<GroundTruth>(m, "GroundTruth",
                          "The simulator's truth, for scoring only: the robot, the map and "
                          "set_estimate never read it")
      .def(
          "pose",
          [](GroundTruth& g) { return Locked(*g.s, [&] { return g.s->sim.TrueCameraPose(); }); },
          "The true camera pose now")
      .def(
          "planar",
          [](GroundTruth& g) {
            const PlanarPose p = Locked(*g.s, [&] { return g.s->sim.true_pose(); });
            return py::make_tuple(p.x, p.y, p.yaw);
          },
          "The true base pose (x, y, yaw)")
      .def(
          "trajectory",
          [](GroundTruth& g) {
            return TrajectoryArray(Locked(*g.s, [&] { return g.s->sim.TrueTrajectory(); }));
          },
          "(N, 8) TUM rows of the true camera optical frame, one per frame")
      .def(
          "map_score",
          [](GroundTruth& g) {
            const auto sc = Locked(*g.s, [&] { return g.s->sim.ScoreMap(); });
            py::dict d;
            d["accuracy_mean_m"] = sc.accuracy_mean;
            d["accuracy_max_m"] = sc.accuracy_max;
            d["completeness"] = sc.completeness;
            return d;
          },
          "The map against the true surface (metrics' map.*), without the open frame");
  sim.def_property_readonly(
      "ground_truth", [](std::shared_ptr<PySimulation> s) { return GroundTruth{std::move(s)}; },
      "GroundTruth: the true pose and trajectory, for scoring");
}

}  // namespace ceilsim::python
