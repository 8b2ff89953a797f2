// The mount geometry a vehicle knows reproduces the paper's beam equations.
#include "marssim/comm/laser_mount_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/rotation.hpp"

namespace marssim::comm {
namespace {

Eigen::Vector3d Beam(double alpha) { return Eigen::Vector3d(std::cos(alpha), std::sin(alpha), 0.0); }

}  // namespace

TEST(LaserMountGeometry, UavVerticalScannerIsPaperEquation3) {
  // X_N = X_0 + R_NB (X_L + X_S), X_S = d·(0, sin α, cos α): the scan plane is body y–z.
  const Eigen::Vector3d lever(0.05, -0.02, 0.1);
  const LaserMountGeometry g = UavVerticalMount(lever);
  Eigen::Isometry3d X_NB = Eigen::Isometry3d::Identity();
  X_NB.linear() = core::RotationFromYawPitchRoll(0.4, 0.1, -0.2);
  X_NB.translation() = Eigen::Vector3d(1, 2, -5);
  const double d = 7.5;
  for (double alpha = -2.3; alpha <= 2.3; alpha += 0.1) {
    const Eigen::Vector3d via_chain = X_NB * g.X_BL_AtAngle(0.7) * (d * Beam(alpha));  // a fixed mount ignores the angle
    const Eigen::Vector3d paper = X_NB.translation() + X_NB.linear() * (lever + d * Eigen::Vector3d(0, std::sin(alpha), std::cos(alpha)));
    EXPECT_LT((via_chain - paper).norm(), 1e-12) << alpha;
  }
}

TEST(LaserMountGeometry, UgvTurretIsPaperEquation5WithTheTypoFixed) {
  // In the turret base T0: X_t = d·(sin φ cos θ, sin φ sin θ, cos φ), φ = π/2 − α, so |X_t| = d.
  const LaserMountGeometry g = UgvTurret(Eigen::Vector3d(0.1, 0, -0.3), 0.25);
  const double d = 4.0;
  for (double theta = 0.0; theta < 6.3; theta += 0.7) {
    for (double alpha = -2.3; alpha <= 2.3; alpha += 0.3) {
      const Eigen::Vector3d p_B = g.X_BL_AtAngle(theta) * (d * Beam(alpha));
      const Eigen::Vector3d p_T0 = g.X_BT0.inverse() * p_B - Eigen::Vector3d(0, 0, 0.25);
      const double phi = core::kPi / 2 - alpha;
      const Eigen::Vector3d paper(d * std::sin(phi) * std::cos(theta), d * std::sin(phi) * std::sin(theta), d * std::cos(phi));
      EXPECT_LT((p_T0 - paper).norm(), 1e-12);
      EXPECT_NEAR(p_T0.norm(), d, 1e-12);
    }
  }
}

TEST(LaserMountGeometry, TurretAxisPointsUpAndFrontStepIsHorizontal) {
  const LaserMountGeometry g = UgvTurret(Eigen::Vector3d::Zero(), 0.3);
  // The laser sits 0.3 m above the base: up is −z in the body.
  EXPECT_NEAR(g.X_BL_AtAngle(1.0).translation().z(), -0.3, 1e-12);
  const Eigen::Vector3d front = g.X_BL_AtAngle(0.0).linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(front.z(), 0.0, 1e-12);
  EXPECT_NEAR(front.x(), 1.0, 1e-12);
}

}  // namespace marssim::comm
