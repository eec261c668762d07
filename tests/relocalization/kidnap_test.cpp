// Relocalization from a known kidnap on a small world: an L-shaped 6 m x 4 m room with a pillar
// (not symmetric), mapped by a few noise-free measurements at known poses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ceilsim/mapping/point_map.h"
#include "ceilsim/relocalization/relocalizer.h"
#include "ceilsim/sim/simulation.h"
#include "l_room.h"

namespace ceilsim::relocalization {
namespace {

Scenario Quiet() {
  Scenario s = DefaultScenario();
  s.world = "L-room";
  s.tour = false;
  s.camera.intrinsics.width = 160;
  s.camera.intrinsics.height = 120;
  s.camera.noise = SensorNoise{};
  s.odometry = OdometryNoise{};
  s.localization.mode = LocalizationMode::kOdometry;
  // The report's map: one frame makes points (the fused map confirms a surfel in its second
  // frame), at the exact positions these tests work out.
  s.map.method = MapMethod::kReport;
  s.start = {1.0, 1.0, 0.0};
  return s;
}

void GoTo(Simulation& sim, const PlanarPose& p) {
  sim.Kidnap(p);
  const PlanarPose e = sim.robot().Estimate();
  sim.InjectOdometryError(p.x - e.x, p.y - e.y, WrapAngle(p.yaw - e.yaw));
}

std::vector<Eigen::Vector3d> MapTheRoom(Simulation& sim) {
  for (const PlanarPose& p :
       {PlanarPose{1.0, 1.0, 0}, PlanarPose{1.0, 3.2, 0}, PlanarPose{3.0, 2.5, 0},
        PlanarPose{3.2, 0.6, 0}, PlanarPose{5.2, 1.4, 0}, PlanarPose{3.6, 3.5, 0}}) {
    GoTo(sim, p);
    for (int k = 0; k < 8; ++k) {
      sim.Measure();
      sim.Turn(kPi / 4);
    }
  }
  std::vector<Eigen::Vector3d> pts;
  for (const MapPoint& p : sim.map().Points()) pts.push_back(p.position);
  return pts;
}

RelocalizerOptions Small(uint64_t seed) {
  RelocalizerOptions o;
  o.initial_particles = 40000;
  o.particles = 5000;
  o.seed = seed;
  return o;
}

struct Outcome {
  bool found = false;
  int frames = 0;
  PlanarPose best;
  std::vector<Particle> hypotheses;
};

// Kidnaps to `where` and relocalizes, turning 36 deg between frames, at most 10 frames.
Outcome Relocalize(Simulation& sim, Relocalizer& reloc, const PlanarPose& where) {
  sim.Kidnap(where);
  Outcome out;
  for (int f = 0; f < 10 && !reloc.found(); ++f) {
    OdometryReading odo;
    if (f > 0) {
      sim.Turn(Deg2Rad(36.0));
      odo.turn = Deg2Rad(36.0);
    }
    sim.Measure();
    reloc.Update(sim.last_measurement(), odo);
    out.frames = f + 1;
  }
  out.found = reloc.found();
  out.best = reloc.best();
  out.hypotheses = reloc.hypotheses();
  return out;
}

class KidnapTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new Simulation(Quiet(), LRoom());
    map_ = new std::vector<Eigen::Vector3d>(MapTheRoom(*sim_));
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete map_;
  }
  static Simulation* sim_;
  static std::vector<Eigen::Vector3d>* map_;
};
Simulation* KidnapTest::sim_ = nullptr;
std::vector<Eigen::Vector3d>* KidnapTest::map_ = nullptr;

TEST_F(KidnapTest, FreeSpaceComesFromTheMap) {
  Relocalizer reloc(*map_, 0.6, 0.0, Small(1));
  // Free cells keep half the robot's radius (0.1 m) from the solid cells: x in [0.2, 6.0],
  // y in [0.2, 4.0] (5.8 x 3.8 = 22.04 m^2) less the notch grown by 0.1 m (x > 4.0, y > 2.5:
  // 2.0 x 1.5 = 3.0) and the pillar grown by 0.1 m (0.6 x 0.6 = 0.36): 18.68 m^2, in 0.1 m
  // cells where the map saw the floor.
  EXPECT_GT(reloc.free_area(), 17.0);
  EXPECT_LT(reloc.free_area(), 19.5);
  for (const Particle& p : reloc.hypotheses()) {  // no particle inside the pillar or the notch
    EXPECT_FALSE(p.x > 2.05 && p.x < 2.35 && p.y > 1.05 && p.y < 1.35);
    ASSERT_FALSE(p.x > 4.2 && p.y > 2.7) << p.x << " " << p.y;
  }
}

TEST_F(KidnapTest, RelocalizesAfterAKnownKidnap) {
  for (const PlanarPose& where :
       {PlanarPose{4.7, 1.0, Deg2Rad(100.0)}, PlanarPose{0.8, 3.5, Deg2Rad(-30.0)},
        PlanarPose{3.4, 3.6, Deg2Rad(170.0)}}) {
    Relocalizer reloc(*map_, 0.6, 0.0, Small(7));
    const Outcome o = Relocalize(*sim_, reloc, where);
    ASSERT_TRUE(o.found) << where.x << "," << where.y;
    const PlanarPose truth = sim_->true_pose();
    EXPECT_LT(std::hypot(o.best.x - truth.x, o.best.y - truth.y), 0.1) << where.x << "," << where.y;
    EXPECT_LT(std::abs(WrapAngle(o.best.yaw - truth.yaw)), Deg2Rad(3.0))
        << where.x << "," << where.y;
  }
}

// The frames' yaw tweaks are relative to the current frame, so they must hold the turn error
// accumulated over the search: odometry that reports 35 deg for each true 36 deg turn is 9 deg
// off between the first and the tenth frame. Within +-10 deg (the default) every frame of the
// search lies on the map at the true pose; within +-5 deg the first frames cannot.
TEST_F(KidnapTest, TweaksHoldTheTurnErrorAccumulatedOverTheSearch) {
  auto explained_at_truth = [&](double frame_yaw_deg) {
    RelocalizerOptions o = Small(5);
    o.verify_frame_yaw = Deg2Rad(frame_yaw_deg);
    Relocalizer reloc(*map_, 0.6, 0.0, o);
    sim_->Kidnap({1.4, 2.2, Deg2Rad(20.0)});
    std::vector<ScanAgreement> per_frame;
    for (int f = 0; f < 10; ++f) {
      OdometryReading odo;
      if (f > 0) {
        sim_->Turn(Deg2Rad(36.0));
        odo.turn = Deg2Rad(35.0);
      }
      sim_->Measure();
      reloc.Update(sim_->last_measurement(), odo);
    }
    per_frame = reloc.AgreementPerFrame(sim_->true_pose());
    EXPECT_EQ(per_frame.size(), 10u);
    ScanAgreement first_three;  // the frames 7-9 deg off
    for (size_t k = 0; k < 3 && k < per_frame.size(); ++k) first_three += per_frame[k];
    std::printf("    +-%.0f deg: first three frames explained %.1f %%, contradicted %.1f %%\n",
                frame_yaw_deg, 100 * first_three.explained_share(),
                100 * first_three.contradicted_share());
    return first_three;
  };
  // Measured: 100 % explained, 0 contradicted; clamped at 5 deg (2-4 deg left over): 92.3 %, 6.0 %.
  const ScanAgreement wide = explained_at_truth(10.0), narrow = explained_at_truth(5.0);
  EXPECT_GT(wide.explained_share(), 0.99);
  EXPECT_EQ(wide.contradicted, 0u);
  EXPECT_LT(narrow.explained_share(), 0.95);
  EXPECT_GT(narrow.contradicted_share(), 0.03);
}

TEST_F(KidnapTest, SameSeedSameResultWhateverTheThreads) {
  RelocalizerOptions a = Small(3), b = Small(3);
  b.threads = 1;
  Relocalizer ra(*map_, 0.6, 0.0, a), rb(*map_, 0.6, 0.0, b);
  const PlanarPose where{1.4, 2.2, Deg2Rad(45.0)};
  const Outcome oa = Relocalize(*sim_, ra, where);
  const Outcome ob = Relocalize(*sim_, rb, where);
  EXPECT_EQ(oa.found, ob.found);
  EXPECT_EQ(oa.frames, ob.frames);
  EXPECT_EQ(oa.best.x, ob.best.x);
  EXPECT_EQ(oa.best.y, ob.best.y);
  EXPECT_EQ(oa.best.yaw, ob.best.yaw);
  ASSERT_EQ(oa.hypotheses.size(), ob.hypotheses.size());
  for (size_t i = 0; i < oa.hypotheses.size(); ++i) {
    ASSERT_EQ(oa.hypotheses[i].x, ob.hypotheses[i].x) << i;
    ASSERT_EQ(oa.hypotheses[i].yaw, ob.hypotheses[i].yaw) << i;
  }
  // A different seed spreads other particles.
  Relocalizer rc(*map_, 0.6, 0.0, Small(4));
  EXPECT_NE(rc.hypotheses()[0].x, Relocalizer(*map_, 0.6, 0.0, Small(3)).hypotheses()[0].x);
}

}  // namespace
}  // namespace ceilsim::relocalization
