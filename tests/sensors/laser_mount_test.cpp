#include "marssim/sensors/laser_mount.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/rotation.hpp"

// The simulated mount: a turret turning at its motor's rate, read by its encoder.
namespace marssim::sensors {

TEST(LaserMount, TurretTurnsContinuouslyAndTheEncoderQuantisesToATenthOfADegree) {
  const LaserMount m = LaserMount::Turret(comm::UgvTurret(Eigen::Vector3d::Zero(), 0.2), TurretMotion{4.0});
  EXPECT_NEAR(m.turret_rate_radps(), core::kPi / 2, 1e-15);
  EXPECT_NEAR(m.TurretAngle(core::FromSeconds(1.0)), core::kPi / 2, 1e-12);
  EXPECT_NEAR(m.TurretAngle(core::FromSeconds(9.0)), 4.5 * core::kPi, 1e-12);  // slip rings: no wrap
  const double res = core::DegToRad(0.1);
  for (double t = 0.0; t < 8.0; t += 0.0173) {
    const double enc = m.EncoderAngle(core::FromSeconds(t));
    const double truth = std::fmod(m.TurretAngle(core::FromSeconds(t)), 2 * core::kPi);
    EXPECT_NEAR(std::remainder(enc / res, 1.0), 0.0, 1e-9);
    EXPECT_GE(std::remainder(truth - enc, 2 * core::kPi), -1e-12);
    EXPECT_LT(std::remainder(truth - enc, 2 * core::kPi), res);
  }
}

TEST(LaserMount, TheTruePoseFollowsTheGeometryAtTheTrueAngle) {
  const comm::LaserMountGeometry g = comm::UgvTurret(Eigen::Vector3d(0.1, 0, -0.3), 0.25);
  const LaserMount m = LaserMount::Turret(g, TurretMotion{10.0, 0.3});
  const core::Time t = core::FromSeconds(2.5);
  EXPECT_TRUE(m.X_BL(t).isApprox(g.X_BL_AtAngle(0.3 + 2.0 * core::kPi / 10.0 * 2.5), 1e-15));
  const LaserMount fixed = LaserMount::Fixed(comm::UavVerticalMount(Eigen::Vector3d(0, 0, 0.1)));
  EXPECT_FALSE(fixed.is_turret());
  EXPECT_EQ(fixed.EncoderAngle(t), 0.0);
}

}  // namespace marssim::sensors
