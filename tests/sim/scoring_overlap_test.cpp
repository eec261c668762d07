// Scoring beside the next step (Simulation::OverlapScoring) gives the scores of scoring after
// each step, and ScoringQueue runs its jobs in order.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../../engine/sim/src/scoring_queue.h"
#include "ceilsim/mapping/point_map.h"
#include "ceilsim/sim/simulation.h"
#include "ceilsim/world/world_loader.h"

namespace ceilsim {
namespace {

TEST(ScoringQueue, RunsJobsInOrderOnOneThreadAndWaits) {
  ScoringQueue q(2);
  std::vector<int> order;  // written only by the queue's thread until Wait returns
  std::atomic<int> running{0}, most{0};
  for (int i = 0; i < 20; ++i)
    q.Submit([&, i] {
      const int now = ++running;
      most = std::max(most.load(), now);
      if (i % 5 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      order.push_back(i);
      --running;
    });
  q.Wait();
  ASSERT_EQ(order.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(order[size_t(i)], i);
  EXPECT_EQ(most.load(), 1);
}

#if defined(__linux__)
TEST(ScoringQueue, ItsThreadRunsAtTheNiceValueAboveTheCallers) {
  const auto nice_now = [] { return getpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid))); };
  const int caller = nice_now();
  int seen = -100;
  ScoringQueue q(1, 3);
  q.Submit([&] { seen = nice_now(); });
  q.Wait();
  EXPECT_EQ(seen, std::min(19, caller + 3));
  EXPECT_EQ(nice_now(), caller);  // the caller's own is unchanged
}
#endif

TEST(ScoringQueue, AFailedJobIsRethrownOnceAndDropsTheJobsAfterIt) {
  ScoringQueue q(8);
  std::atomic<int> ran{0};
  std::string what;
  try {
    q.Submit([&] { ++ran; });
    q.Submit([] { throw std::runtime_error("job 2"); });
    q.Submit([&] { ++ran; });  // dropped behind the failure, or refused by Submit rethrowing it
    q.Wait();
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  EXPECT_EQ(what, "job 2");
  EXPECT_EQ(ran.load(), 1);
  q.Wait();  // reported once only
  q.Submit([&] { ++ran; });
  q.Wait();
  EXPECT_EQ(ran.load(), 2);
}

// The default apartment's first 40 tour steps at 96 x 72 with Kinect noise and ICP, landmarks
// scored every second frame, scored after each step and beside the next one.
struct TourRun {
  std::vector<FrameRecord> frames;
  LandmarkTotals landmarks;
  Simulation::MapScore score;
  std::vector<Landmark> last;
  size_t points = 0;
};

TourRun RunTour(LocalizationMode mode, bool overlap, bool reset_map_midway) {
  Scenario s = DefaultScenario();
  s.camera.intrinsics.width = 96;
  s.camera.intrinsics.height = 72;
  s.localization.mode = mode;
  Simulation sim(s, LoadWorldOrDefault("default"));
  sim.set_landmark_score_every(2);
  sim.OverlapScoring(overlap);
  EXPECT_EQ(sim.overlapped_scoring(), overlap);
  sim.Measure();
  for (int i = 0; i < 40 && sim.StepScript(); ++i)
    if (reset_map_midway && i == 20) sim.ResetMap();
  sim.FinishScoring();
  TourRun r;
  r.frames = sim.frames();
  r.landmarks = sim.landmark_totals();
  r.score = sim.ScoreMap();
  r.last = sim.last_landmarks();
  r.points = sim.map().NumPoints();
  return r;
}

void ExpectSame(const TourRun& a, const TourRun& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    const FrameRecord &x = a.frames[i], &y = b.frames[i];
    EXPECT_EQ(x.estimate.position, y.estimate.position) << "frame " << i;
    EXPECT_EQ(x.estimate.yaw, y.estimate.yaw) << "frame " << i;
    EXPECT_EQ(x.localization.fitness, y.localization.fitness) << "frame " << i;
    EXPECT_EQ(x.map_points, y.map_points) << "frame " << i;
    EXPECT_GE(y.timings.scoring, 0.0);
  }
  EXPECT_EQ(a.landmarks.frames, b.landmarks.frames);
  EXPECT_EQ(a.landmarks.detections, b.landmarks.detections);
  EXPECT_EQ(a.landmarks.true_positives, b.landmarks.true_positives);
  EXPECT_EQ(a.landmarks.false_positives, b.landmarks.false_positives);
  EXPECT_EQ(a.landmarks.visible, b.landmarks.visible);
  EXPECT_EQ(a.landmarks.matched, b.landmarks.matched);
  EXPECT_EQ(a.score.completeness, b.score.completeness);
  EXPECT_EQ(a.score.accuracy_mean, b.score.accuracy_mean);
  EXPECT_EQ(a.score.accuracy_p95, b.score.accuracy_p95);
  EXPECT_EQ(a.points, b.points);
  ASSERT_EQ(a.last.size(), b.last.size());
  for (size_t i = 0; i < a.last.size(); ++i) EXPECT_EQ(a.last[i].point, b.last[i].point);
}

TEST(ScoringOverlap, TheScoresOfScoringAfterEachStep) {
  const TourRun after = RunTour(LocalizationMode::kIcp, false, false);
  // The run is worth comparing: frames scored, corners visible and detected, a map scored.
  EXPECT_EQ(after.frames.size(), 41u);
  EXPECT_EQ(after.landmarks.frames, 21u);
  EXPECT_GT(after.landmarks.visible, 20u);
  EXPECT_GT(after.landmarks.true_positives, 5u);
  EXPECT_GT(after.score.completeness, 0.5);
  for (int repeat = 0; repeat < 2; ++repeat)
    ExpectSame(after, RunTour(LocalizationMode::kIcp, true, false));
}

TEST(ScoringOverlap, TheSameScoresAcrossAMapResetAndInTheLandmarkModes) {
  ExpectSame(RunTour(LocalizationMode::kIcp, false, true),
             RunTour(LocalizationMode::kIcp, true, true));
  const TourRun both = RunTour(LocalizationMode::kBoth, false, false);
  EXPECT_GT(both.landmarks.detections, 0u);
  ExpectSame(both, RunTour(LocalizationMode::kBoth, true, false));
}

}  // namespace
}  // namespace ceilsim
