// The shared registration problem (tests/data/icp, see its README): a 327k-point map
// with normals, one 320x240 scan in the camera body frame, T_true and T_init (0.10 m, 3 deg).
#include <gtest/gtest.h>

#include <cstring>

#include "ceilsim/core/io.h"
#include "ceilsim/core/pose.h"
#include "ceilsim/localization/registration.h"
#include "ceilsim/localization/registration_guard.h"
#include "ceilsim/localization/se3.h"
#include "ceilsim/localization/transform_file.h"
#include "ceilsim/localization/voxel_downsample.h"

namespace ceilsim::localization {
namespace {

const std::string kData = CEILSIM_SOURCE_DIR "/tests/data/icp/";

class SharedProblemTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    index_ = new TargetIndex(ReadPly(kData + "icp_map.ply"));
    source_ = new std::vector<Eigen::Vector3d>(
        VoxelDownsample(ReadPly(kData + "icp_scan_320x240.ply").points, 0.10));
    T_true_ = ReadTransformFile(kData + "icp_truth.txt", "T_true");
    T_init_ = ReadTransformFile(kData + "icp_truth.txt", "T_init");
  }
  static void TearDownTestSuite() {
    delete index_;
    delete source_;
  }
  // T_true turned by `yaw` about the camera centre (world z) and shifted by d along T_init's
  // perturbation direction.
  static Eigen::Isometry3d Offset(double yaw, double d) {
    Eigen::Isometry3d T = T_true_;
    T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * T.linear();
    T.translation() += d * (T_init_.translation() - T_true_.translation()).normalized();
    return T;
  }
  static TargetIndex* index_;
  static std::vector<Eigen::Vector3d>* source_;
  static Eigen::Isometry3d T_true_, T_init_;
};
TargetIndex* SharedProblemTest::index_ = nullptr;
std::vector<Eigen::Vector3d>* SharedProblemTest::source_ = nullptr;
Eigen::Isometry3d SharedProblemTest::T_true_, SharedProblemTest::T_init_;

TEST_F(SharedProblemTest, InitialGuessIsTenCentimetresAndThreeDegreesOff) {
  const PoseError e = ComparePoses(T_init_, T_true_);
  EXPECT_NEAR(e.translation, 0.10, 1e-9);
  EXPECT_NEAR(e.rotation, Deg2Rad(3.0), 1e-9);
  EXPECT_EQ(index_->size(), 327204u);
}

TEST_F(SharedProblemTest, PointToPlaneMeetsTheAccuracyTarget) {
  const RegistrationResult r = Register(*source_, *index_, T_init_);  // defaults: tau 0.5 m
  const PoseError e = ComparePoses(r.pose, T_true_);
  EXPECT_LE(e.translation, 0.5e-3);
  EXPECT_LE(e.rotation, Deg2Rad(0.02));
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.fitness, 0.99);
  EXPECT_TRUE(CheckRegistration(r).accepted);
}

TEST_F(SharedProblemTest, PointToPointReachesTheRightMinimum) {
  // Point-to-point is limited by the map's 2 cm sampling: measured 6.4 mm / 0.13 deg with
  // this source in 30 iterations (docs/localization.md); bound it at 1 cm / 0.3 deg.
  RegistrationOptions o;
  o.method = IcpMethod::kPointToPoint;
  const RegistrationResult r = Register(*source_, *index_, T_init_, o);
  const PoseError e = ComparePoses(r.pose, T_true_);
  EXPECT_LE(e.translation, 1e-2);
  EXPECT_LE(e.rotation, Deg2Rad(0.3));
}

TEST_F(SharedProblemTest, OneAndTwoThreadsGiveTheSameBytes) {
  RegistrationOptions o;
  o.threads = 1;
  const RegistrationResult a = Register(*source_, *index_, T_init_, o);
  o.threads = 2;
  const RegistrationResult b = Register(*source_, *index_, T_init_, o);
  EXPECT_EQ(std::memcmp(a.pose.matrix().data(), b.pose.matrix().data(), 16 * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.inlier_rmse, &b.inlier_rmse, sizeof(double)), 0);
}

// Convergence basin (measured by tools/bench_icp --basin, docs/localization.md): with
// tau = 1 m point-to-plane converges to 20 deg of yaw combined with 0.3 m and fails from
// 25 deg; with tau = 0.5 m yaw alone fails from 10 deg.
TEST_F(SharedProblemTest, PointToPlaneBasinHoldsTenDegreesAndThirtyCentimetres) {
  RegistrationOptions o;
  o.convergence.max_iterations = 100;
  o.convergence.max_correspondence_distance = 1.0;
  for (double sign : {1.0, -1.0}) {
    const RegistrationResult r = Register(*source_, *index_, Offset(sign * Deg2Rad(10), sign * 0.3), o);
    const PoseError e = ComparePoses(r.pose, T_true_);
    EXPECT_LE(e.translation, 1e-3) << "sign " << sign;
    EXPECT_LE(e.rotation, Deg2Rad(0.05)) << "sign " << sign;
    EXPECT_TRUE(CheckRegistration(r).accepted);
  }
}

TEST_F(SharedProblemTest, PointToPlaneBasinEndsWellBeforeSixtyDegrees) {
  RegistrationOptions o;
  o.convergence.max_iterations = 100;
  o.convergence.max_correspondence_distance = 1.0;
  const RegistrationResult r = Register(*source_, *index_, Offset(Deg2Rad(60), 0.3), o);
  const PoseError e = ComparePoses(r.pose, T_true_);
  EXPECT_GT(e.translation + e.rotation, 0.05);  // far from the truth (metres + radians)
}

TEST_F(SharedProblemTest, SmallCorrespondenceRadiusShrinksTheBasin) {
  // tau = 0.5 m (the peers' setting): 10 deg of yaw alone is already outside the basin.
  RegistrationOptions o;
  o.convergence.max_iterations = 100;
  const RegistrationResult r = Register(*source_, *index_, Offset(Deg2Rad(10), 0.0), o);
  EXPECT_GT(ComparePoses(r.pose, T_true_).translation, 0.01);
}

}  // namespace
}  // namespace ceilsim::localization
