// bench_surfel: times the fused map's insertion (SurfelMap::InsertFrame) frame by frame on the
// frames of a scenario (default: the default tour, 320x240, Kinect noise).
//   bench_surfel [--scenario FILE] [--frames N] [--threads N] [--repeat N]
// The frames are rendered first (true poses: the insertion's cost does not depend on whose
// pose it is), then inserted into a fresh map `repeat` times; printed: the median, p90 and
// mean wall time a frame over all frames (best repetition), the map's surfels and bytes.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "ceilsim/core/error.h"
#include "ceilsim/core/intrinsics.h"
#include "ceilsim/mapping/surfel_map.h"
#include "ceilsim/sim/scenario.h"
#include "ceilsim/sim/simulation.h"

using namespace ceilsim;

namespace {

// CPU time of the whole process (all threads): on a loaded machine a guide, not a result.
double CpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

// FNV-1a over every surfel's fields: two builds (or thread counts) that give the same digest
// gave the same map.
uint64_t Digest(const std::vector<SurfelValue>& surfels) {
  uint64_t h = 1469598103934665603ull;
  auto add = [&](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  for (const SurfelValue& s : surfels) {
    add(s.position.data(), 3 * sizeof(double));
    add(s.normal.data(), 3 * sizeof(double));
    add(&s.radius, sizeof(double));
    add(&s.sigma, sizeof(double));
    add(&s.count, sizeof(s.count));
    add(&s.range, sizeof(double));
    const unsigned char flags = (s.confirmed ? 1 : 0) | (s.kept ? 2 : 0);
    add(&flags, 1);
  }
  return h;
}

struct Frame {
  ImageF range;
  Eigen::Isometry3d pose;
};

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path;
  int frames_wanted = 0, threads = 0, repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_surfel: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    auto number = [&](int lo) {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < lo || n > 1000000) {
        std::fprintf(stderr, "bench_surfel: %s = '%s' is invalid (an integer >= %d)\n", a.c_str(),
                     v.c_str(), lo);
        std::exit(2);
      }
      return int(n);
    };
    if (a == "--scenario")
      scenario_path = value();
    else if (a == "--frames")
      frames_wanted = number(1);
    else if (a == "--threads")
      threads = number(0);
    else if (a == "--repeat")
      repeat = number(1);
    else {
      std::fprintf(stderr,
                   "usage: bench_surfel [--scenario FILE] [--frames N] [--threads N (0 = all)] "
                   "[--repeat N]\n");
      return 2;
    }
  }
  try {
    Scenario s = scenario_path.empty() ? DefaultScenario() : LoadScenario(scenario_path);
    s.map.method = MapMethod::kFused;
    PointMapOptions options = ResolvedMapOptions(s);
    options.fused.threads = threads;
    // Render with true poses and nothing mapped: only the frames are wanted.
    s.odometry = OdometryNoise{};
    s.localization.mode = LocalizationMode::kOdometry;
    Simulation sim(s);
    sim.PauseMapping(true);
    std::vector<Frame> frames;
    while (!sim.ScriptDone() && (frames_wanted == 0 || int(frames.size()) < frames_wanted)) {
      if (!sim.StepScript()) break;
      frames.push_back({sim.last_measurement().range, sim.TrueCameraPose().ToIsometry()});
    }
    if (frames.empty()) {
      std::fprintf(stderr, "bench_surfel: the scenario gave no frame\n");
      return 2;
    }
    const CameraIntrinsics K = s.camera.intrinsics;
    std::printf("%zu frames of %dx%d, threads %d (0 = all)\n", frames.size(), K.width, K.height,
                threads);
    std::vector<double> best;
    std::vector<std::vector<double>> best_stages;
    double best_total = 0.0, best_cpu = 0.0;
    size_t surfels = 0, confirmed = 0, bytes = 0, scratch = 0, visible = 0;
    uint64_t digest = 0;
    size_t early = 0;
    SurfelFrameStats sum;
    for (int rep = 0; rep < repeat; ++rep) {
      SurfelMap map(options);
      std::vector<double> ms;
      std::vector<std::vector<double>> stages(7);
      double cpu = 0.0;
      for (const Frame& f : frames) {
        const std::vector<Eigen::Vector3d> body = BackProject(Measurement{K, f.range});
        const double c0 = CpuMs();
        const auto t0 = std::chrono::steady_clock::now();
        const SurfelFrameStats st = map.InsertFrame(body, f.pose, K);
        const SurfelMap::StageTimes& t = map.LastStageTimes();
        const double lap[7] = {t.prepare, t.project, t.splat, t.measure,
                               t.merge,   t.gather,  t.update};
        for (int k = 0; k < 7; ++k) stages[size_t(k)].push_back(lap[k]);
        if (rep == 0) {
          sum.received += st.received;
          sum.merged += st.merged;
          sum.created += st.created;
          sum.unusable += st.unusable;
          sum.conflicting += st.conflicting;
          sum.violations += st.violations;
          sum.removed += st.removed;
          sum.kept += st.kept;
        }
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        cpu += CpuMs() - c0;
      }
      double total = 0.0;
      for (const double m : ms) total += m;
      if (rep == 0 || total < best_total) {
        best_total = total;
        best_cpu = cpu;
        best = ms;
        best_stages = stages;
      }
      scratch = map.ScratchBytes();
      visible = map.LastVisible();
      early = map.LastEarlyCulled();
      digest = Digest(map.Surfels(true));
      surfels = map.NumSurfels();
      confirmed = map.NumConfirmed();
      bytes = map.Bytes();
    }
    std::printf("insertion a frame (best of %d): median %.3f ms, p90 %.3f ms, mean %.3f ms\n",
                repeat, Quantile(best, 0.5), Quantile(best, 0.9), best_total / double(best.size()));
    std::printf("CPU time a frame, all threads: %.3f ms\n", best_cpu / double(best.size()));
    const char* names[7] = {"prepare", "project", "splat", "measure", "merge", "gather", "update"};
    std::printf("stages, median ms (SurfelMap::LastStageTimes):");
    for (int k = 0; k < 7; ++k)
      std::printf(" %s %.3f", names[k], Quantile(best_stages[size_t(k)], 0.5));
    std::printf("\n");
    std::printf("map: %zu surfels (%zu confirmed), %.1f MB, %.1f bytes a confirmed surfel\n",
                surfels, confirmed, double(bytes) / 1e6,
                confirmed ? double(bytes) / double(confirmed) : 0.0);
    std::printf(
        "measurements %zu: merged %zu, unusable %zu, conflicting %zu, violations %zu; "
        "surfels created %zu, removed %zu, kept single-view %zu\n",
        sum.received, sum.merged, sum.unusable, sum.conflicting, sum.violations, sum.created,
        sum.removed, sum.kept);
    std::printf(
        "of which per-frame scratch %.2f MB; surfels projected in the last frame: %zu (%zu "
        "rejected as occluded before decoding their normal)\n",
        double(scratch) / 1e6, visible, early);
    std::printf("map digest (FNV-1a of every surfel, confirmed or not): %016llx\n",
                static_cast<unsigned long long>(digest));
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
