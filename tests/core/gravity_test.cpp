#include "marssim/core/gravity.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace marssim::core {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

// WGS 84 normal gravity (Somigliana's closed form, NIMA TR8350.2 table 3.4):
// a J2 model must come within a millimetre per second squared of it.
TEST(LocalGravity, EarthsEquatorAndPoleAreTheWgs84NormalGravity) {
  EXPECT_NEAR(LocalGravity(Earth(), 0.0, 0.0).g_N(Eigen::Vector3d::Zero()).z(), 9.7803253, 1e-3);
  EXPECT_NEAR(LocalGravity(Earth(), kPi / 2, 0.0).g_N(Eigen::Vector3d::Zero()).z(), 9.8321849, 1e-3);
}

// On Mars: GM/a²·(1 + 3/2·J2) − ω²a at the equator, GM/b²·(1 − 3·J2·a²/b²) at the pole, and
// g points straight down at both (symmetry).
TEST(LocalGravity, MarsEquatorAndPoleFollowTheJ2Formula) {
  const Planet& m = Mars();
  const double a = m.equatorial_radius_m, b = m.polar_radius_m;
  const Eigen::Vector3d eq = LocalGravity(m, 0.0, 0.0).g_N(Eigen::Vector3d::Zero());
  EXPECT_NEAR(eq.z(), m.gm_m3ps2 / (a * a) * (1 + 1.5 * m.j2) - m.rotation_rate_radps * m.rotation_rate_radps * a, 1e-12);
  EXPECT_NEAR(eq.z(), 3.707, 0.001);
  EXPECT_NEAR(eq.head<2>().norm(), 0.0, 1e-12);
  const Eigen::Vector3d pole = LocalGravity(m, kPi / 2, 0.0).g_N(Eigen::Vector3d::Zero());
  EXPECT_NEAR(pole.z(), m.gm_m3ps2 / (b * b) * (1 - 3 * m.j2 * a * a / (b * b)), 1e-12);
  EXPECT_NEAR(pole.head<2>().norm(), 0.0, 1e-9);
}

// Gravity weakens with height by the free-air gradient 2g/R, and leans toward the
// planet's centre away from the origin by the angle d/R of the planet's curvature.
TEST(LocalGravity, FallsWithHeightAndLeansWithTheCurvature) {
  const Planet& m = Mars();
  const LocalGravity g(m, 0.4, -2000.0);
  const double g0 = g.g_N(Eigen::Vector3d::Zero()).norm(), R = m.equatorial_radius_m;
  const double gradient = (g.g_N(Eigen::Vector3d(0, 0, -100)).norm() - g0) / 100.0;  // 100 m up (z is down)
  EXPECT_NEAR(gradient / (-2 * g0 / R), 1.0, 0.01);
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1000, 0, 0), Eigen::Vector3d(0, 1000, 0)}) {
    // Relative to the origin's (where an ellipsoid that is not an equipotential
    // already deflects it a little), the horizontal part turns back toward the
    // origin, by about g·d/R.
    const Eigen::Vector2d lean = (g.g_N(d) - g.g_N(Eigen::Vector3d::Zero())).head<2>();
    EXPECT_LT(lean.dot(d.head<2>()), 0.0);
    EXPECT_NEAR(lean.norm() / (g0 * 1000 / R), 1.0, 0.01) << d.transpose();
  }
  // The same point, asked twice, gives the same bits (the INS and the IMU truth share it).
  EXPECT_EQ(g.g_N(Eigen::Vector3d(3, 4, 5)), g.g_N(Eigen::Vector3d(3, 4, 5)));
}

TEST(LocalGravity, ThePlanetTurnsAboutTheLocalNorthAndVertical) {
  const double lat = 0.3;
  const Eigen::Vector3d w = LocalGravity(Mars(), lat, 0.0).w_IN_N();
  EXPECT_NEAR(w.x(), 7.0882e-5 * std::cos(lat), 1e-18);
  EXPECT_NEAR(w.y(), 0.0, 1e-18);
  EXPECT_NEAR(w.z(), -7.0882e-5 * std::sin(lat), 1e-18);
}

}  // namespace marssim::core
