// landmark_eval: renders the default world along the default tour (true poses), runs each
// landmark detector configuration on every k-th frame, and scores the detections against the
// visible true corners (engine/eval). Prints one line per configuration.
// Usage: landmark_eval [--noise none|kinect] [--every k] [--tolerance m] [--seed n]
//        [--verbose 1] [--width m] [--half-rows n] [--min-angle deg] [--min-length m]
//        [--max-range m] [--gap px] [--min-support n]   (crease detector settings; defaults
//        are CreaseOptions') [--only text]   (only the configurations whose name holds text)
//        landmark_eval --list-corners 1: prints the default world's true corners (staircase ones
//        marked) and a count, then exits.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/eval/landmark_score.h"
#include "ceilsim/eval/true_corners.h"
#include "ceilsim/eval/visible_corners.h"
#include "ceilsim/landmarks/landmark_detector.h"
#include "ceilsim/robot/robot.h"
#include "ceilsim/sensor/range_camera.h"
#include "ceilsim/sim/scenario.h"
#include "ceilsim/world/world_loader.h"

using namespace ceilsim;

namespace {

struct Config {
  std::string name;
  DetectorOptions options;
};

std::vector<Config> Configs() {
  std::vector<Config> c;
  const DetectorOptions report = DetectorOptions::FaithfulReport();
  c.push_back({"report (faithful: step 1, thr 0.5)", report});
  DetectorOptions improved = report;
  improved.smoothing.method = Smoothing::kMedian;
  improved.smoothing.size = 5;
  improved.report.step = 3;
  c.push_back({"report + median 5x5 + step 3", improved});
  DetectorOptions crease;  // the defaults: median 3x3 (max_jump 0.1 m), then kCrease
  c.push_back({"crease (default: median 3x3, bands)", crease});
  crease.crease.band_height = 0.0;
  c.push_back({"crease, one per cluster", crease});
  DetectorOptions raw_crease;
  raw_crease.smoothing = SmoothingOptions{};
  c.push_back({"crease without smoothing", raw_crease});
  return c;
}

struct Totals {
  size_t tp = 0, fp = 0, matched = 0, visible = 0, detections = 0;
  size_t fp_at_staircase = 0;  // false positives within tolerance of a "staircase" corner
  double seconds = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string noise = "none";
  int every = 5;
  double tolerance = 0.1;
  uint64_t seed = 1;
  bool verbose = false;
  bool list_corners = false;
  CreaseOptions crease;  // the crease detector's settings, from the command line
  std::string only;      // run only the configurations whose name contains this
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--noise")) noise = argv[i + 1];
    else if (!std::strcmp(argv[i], "--every")) every = std::max(1, std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--tolerance")) tolerance = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--verbose")) verbose = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--list-corners")) list_corners = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--width")) crease.window_width = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--half-rows")) crease.window_half_rows = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--min-angle")) crease.min_angle = Deg2Rad(std::atof(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--min-length")) crease.min_cluster_length = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--max-range")) crease.max_range = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--gap"))
      crease.silhouette_gap = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--min-support"))
      crease.min_support = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--only"))
      only = argv[i + 1];
    else {
      std::fprintf(stderr, "landmark_eval: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  try {
    const World world = DefaultWorld();
    const Scenario scenario = DefaultScenario();
    CameraOptions camera = scenario.camera;
    camera.noise = noise == "kinect" ? SensorNoise::Kinect(seed) : SensorNoise{};
    const std::vector<eval::TrueCorner> corners = eval::ExtractTrueCorners(world);
    // Corners the ground truth drops as parts of digitised curves (and 1-cell wall ends).
    std::vector<eval::TrueCorner> staircase;
    {
      eval::TrueCornerOptions keep;
      keep.keep_staircase = true;
      for (const eval::TrueCorner& c : eval::ExtractTrueCorners(world, keep))
        if (c.staircase) staircase.push_back(c);
    }
    if (list_corners) {
      eval::TrueCornerOptions keep;
      keep.keep_staircase = true;
      size_t n[2][2][2] = {};  // [source][kind][staircase]
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<eval::TrueCorner> all = eval::ExtractTrueCorners(world, keep);
      const double ms = 1000.0 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (const eval::TrueCorner& c : all) {
        const bool object = c.source == eval::CornerSource::kObject;
        const bool concave = c.kind == eval::CornerKind::kConcave;
        ++n[object][concave][c.staircase];
        std::printf("%-6s %-7s (%.3f, %.3f, %.3f)%s\n", object ? "object" : "wall",
                    concave ? "concave" : "convex", c.bottom.x(), c.bottom.y(), c.bottom.z(),
                    c.staircase ? " staircase" : "");
      }
      std::printf("kept: wall %zu convex + %zu concave, object %zu convex + %zu concave; "
                  "staircase: wall %zu, object %zu; ExtractTrueCorners %.2f ms\n",
                  n[0][0][0], n[0][1][0], n[1][0][0], n[1][1][0], n[0][0][1] + n[0][1][1],
                  n[1][0][1] + n[1][1][1], ms);
      return 0;
    }
    std::vector<Config> configs;
    for (const Config& c : Configs())
      if (c.name.find(only) != std::string::npos) configs.push_back(c);
    for (Config& c : configs) {
      const double band = c.options.crease.band_height;
      c.options.crease = crease;
      c.options.crease.band_height = band;
    }
    std::vector<Totals> totals(configs.size());

    PlanarPose planar = DefaultTourStart();
    const std::vector<Motion> tour = DefaultTour(scenario);
    int frame = 0, scored = 0;
    for (size_t step = 0; step <= tour.size(); ++step, ++frame) {
      if (step > 0) {
        const Motion& m = tour[step - 1];
        if (m.kind == Motion::Kind::kDrive) planar = Compose(planar, m.value, 0.0);
        if (m.kind == Motion::Kind::kTurn) planar = Compose(planar, 0.0, m.value);
      }
      if (frame % every != 0) continue;
      Pose pose;
      pose.position = {planar.x, planar.y, scenario.sensor_height};
      pose.yaw = planar.yaw;
      pose.pitch = scenario.sensor_pitch;
      const Measurement m{camera.intrinsics, RenderRange(world, pose, camera, uint64_t(frame))};
      const ImageF exact = RenderRangeExact(world, pose, camera);
      const std::vector<eval::VisibleCorner> visible =
          eval::VisibleCorners(corners, pose, camera.intrinsics, exact);
      ++scored;
      for (size_t c = 0; c < configs.size(); ++c) {
        DetectorOptions o = configs[c].options;
        o.crease.gravity = pose.Rotation().transpose() * Eigen::Vector3d(0, 0, -1);
        const auto t0 = std::chrono::steady_clock::now();
        const std::vector<Landmark> found = DetectLandmarks(m, o);
        totals[c].seconds +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::vector<Eigen::Vector3d> world_points;
        for (const Landmark& l : found) world_points.push_back(pose.ToIsometry() * l.point);
        const eval::LandmarkScore s = eval::MatchLandmarks(world_points, visible, tolerance);
        totals[c].tp += s.true_positives;
        totals[c].fp += s.false_positives;
        totals[c].matched += s.matched_corners;
        totals[c].visible += s.visible;
        totals[c].detections += found.size();
        for (const Eigen::Vector3d& p : world_points) {
          bool true_positive = false, near_staircase = false;
          for (const eval::VisibleCorner& v : visible)
            true_positive = true_positive || eval::DistanceToCorner(v.corner, p) <= tolerance;
          if (true_positive) continue;
          for (const eval::TrueCorner& sc : staircase)
            near_staircase = near_staircase || eval::DistanceToCorner(sc, p) <= tolerance;
          totals[c].fp_at_staircase += near_staircase;
        }
        if (verbose && configs[c].name.rfind("crease (default", 0) == 0) {
          // The visible corners this detector missed, and its false positives.
          for (const eval::VisibleCorner& v : visible) {
            bool hit = false;
            for (const Eigen::Vector3d& p : world_points)
              hit = hit || eval::DistanceToCorner(v.corner, p) <= tolerance;
            if (hit) continue;
            const Eigen::Vector3d b = pose.ToIsometry().inverse() * v.points[v.points.size() / 2];
            double u = 0, row = 0;
            eval::ProjectBody(camera.intrinsics, b, &u, &row);
            std::printf("frame %d MISS %s %s at (%.2f, %.2f) dist %.2f u %.0f row %.0f samples %zu\n",
                        frame, v.corner.kind == eval::CornerKind::kConvex ? "convex" : "concave",
                        v.corner.source == eval::CornerSource::kWall ? "wall" : "object",
                        v.corner.bottom.x(), v.corner.bottom.y(), b.norm(), u, row, v.points.size());
          }
          for (size_t k = 0; k < world_points.size(); ++k) {
            double best = 1e9;
            for (const eval::VisibleCorner& v : visible)
              best = std::min(best, eval::DistanceToCorner(v.corner, world_points[k]));
            if (best > tolerance)
              std::printf("frame %d FP at (%.2f, %.2f, %.2f) u %d row %d nearest %.2f convex %d\n", frame,
                          world_points[k].x(), world_points[k].y(), world_points[k].z(), found[k].u,
                          found[k].row, best, int(found[k].convex));
          }
        }
      }
    }
    std::printf("default tour, %d frames scored (every %d), noise %s, tolerance %.3f m\n", scored,
                every, noise.c_str(), tolerance);
    std::printf("%-36s %9s %9s %9s %9s %9s %8s\n", "detector", "detected", "precision", "recall",
                "prec.-st", "per frame", "ms/frame");
    for (size_t c = 0; c < configs.size(); ++c) {
      const Totals& t = totals[c];
      const double precision = t.tp + t.fp ? double(t.tp) / double(t.tp + t.fp) : 0.0;
      const double recall = t.visible ? double(t.matched) / double(t.visible) : 0.0;
      // Precision when detections at staircase-marked corners count as neither TP nor FP.
      const size_t fp_other = t.fp - t.fp_at_staircase;
      const double precision_st = t.tp + fp_other ? double(t.tp) / double(t.tp + fp_other) : 0.0;
      std::printf("%-36s %9zu %9.3f %9.3f %9.3f %9.1f %8.1f\n", configs[c].name.c_str(),
                  t.detections, precision, recall, precision_st, double(t.detections) / scored,
                  1000.0 * t.seconds / scored);
    }
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "landmark_eval: %s\n", e.what());
    return 2;
  }
}
