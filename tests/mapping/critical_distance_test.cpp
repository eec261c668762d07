#include "ceilsim/mapping/critical_distance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ceilsim/core/error.h"
#include "ceilsim/core/pose.h"

namespace ceilsim {
namespace {

CameraIntrinsics Vga() {
  CameraIntrinsics K;
  K.width = 640;
  K.height = 480;
  K.hfov = Deg2Rad(60.0);
  return K;
}

// The two pixels of the middle row either side of the principal point (W/2 - 1 and W/2 at
// row (H-1)/2, rays (f, +-0.5, 0)), at range d_c, are r apart.
TEST(CriticalDistance, NeighbouringCentralPixelsAreRApartAtIt) {
  for (const CameraIntrinsics& K : {Vga(), CameraIntrinsics{}}) {
    for (const double r : {0.005, 0.02, 0.05}) {
      const double dc = CriticalDistance(K, r);
      const double row = (K.height - 1) / 2.0;
      const Eigen::Vector3d a = dc * K.Ray(K.width / 2 - 1, row).normalized();
      const Eigen::Vector3d b = dc * K.Ray(K.width / 2, row).normalized();
      EXPECT_NEAR((a - b).norm(), r, 1e-9);
      // Vertically the same (square pixels).
      const Eigen::Vector3d c = dc * K.Ray((K.width - 1) / 2.0, K.height / 2 - 1).normalized();
      const Eigen::Vector3d d = dc * K.Ray((K.width - 1) / 2.0, K.height / 2).normalized();
      EXPECT_NEAR((c - d).norm(), r, 1e-9);
    }
  }
}

// By hand: f = 320 / tan(30 deg) = 554.2563, d_c = r sqrt(f^2 + 1/4) = 11.08513 m for r = 2 cm.
// The small-angle form r / alpha with alpha = 1/f (rad per pixel at the centre) is r f.
TEST(CriticalDistance, HandWorkedVgaValue) {
  const double f = 320.0 / std::tan(Deg2Rad(30.0));
  EXPECT_NEAR(f, 554.2563, 1e-4);
  EXPECT_NEAR(CriticalDistance(Vga(), 0.02), 11.08513, 1e-5);
  EXPECT_NEAR(CriticalDistance(Vga(), 0.02) / (0.02 * f), 1.0, 1e-6);
  // A 4-pixel-wide camera: f = 2 / tan(30 deg) = sqrt(12), d_c = r sqrt(12.25) = 3.5 r exactly.
  CameraIntrinsics tiny;
  tiny.width = 4;
  tiny.height = 1;
  EXPECT_NEAR(CriticalDistance(tiny, 0.02), 0.07, 1e-12);
}

// Off the axis the angle between neighbouring rays is smaller, so at d_c the points of
// neighbouring edge pixels are closer than r: d_c from the centre is the smallest per-pixel one.
TEST(CriticalDistance, EdgePixelsAreCloserThanRAtIt) {
  const CameraIntrinsics K = Vga();
  const double r = 0.02, dc = CriticalDistance(K, r);
  const double row = (K.height - 1) / 2.0;
  const double edge = (dc * K.Ray(0, row).normalized() - dc * K.Ray(1, row).normalized()).norm();
  // By hand: at the edge (image-plane x = 319 px) the angle per pixel is about
  // f / (f^2 + x^2) = cos^2(29.9 deg) / f, so the spacing is about 0.751 r.
  EXPECT_NEAR(edge / r, 0.751, 0.002);
  EXPECT_NEAR(CentralPixelAngle(K), 2.0 * std::atan(0.5 / K.Focal()), 1e-15);
}

TEST(CriticalDistance, RejectsNonPositiveThreshold) {
  EXPECT_THROW(CriticalDistance(Vga(), 0.0), InputError);
  try {
    CriticalDistance(Vga(), -0.5);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("threshold = -0.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ceilsim
