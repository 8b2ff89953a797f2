// Pilots follow the state they are told, not the body: the same pilot steers
// back toward the path from wherever it is told the vehicle is.
#include "marssim/vehicles/pilots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "marssim/core/planet.hpp"
#include "marssim/core/rotation.hpp"

namespace marssim::vehicles {
namespace {

struct Flat {
  terrain::HeightGrid grid{401, 401, terrain::GridGeoref{-20.0, -20.0, 0.1, 0.1, ""}, 0.0};
  core::MapFrame frame;
  TerrainSurface surface{grid, frame};
};

/// Facing east (ENU heading 0), body forward-right-down.
FollowedState EastFacingAt(double x, double y, double z = 0.0) {
  FollowedState s;
  s.X_WB.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  s.X_WB.translation() = Eigen::Vector3d(x, y, z);
  return s;
}

VehicleSpec EastLeg(VehicleSpec s, double agl_m = 0.0) {
  s.mission = {{Eigen::Vector2d(0, 0), 1.0, agl_m}, {Eigen::Vector2d(15, 0), 1.0, agl_m}};
  s.start_yaw_rad = core::kPi / 2;
  return s;
}

}  // namespace

TEST(UgvPilot, TurnsBackTowardThePathFromTheSideItIsToldItIsOn) {
  Flat f;
  VehicleSpec s;
  s.params = UgvParams{};
  s = EastLeg(s);
  for (const double y : {-0.5, 0.5}) {
    UgvPilot pilot(f.surface, s);
    const UgvCommand c = pilot.Control(EastFacingAt(2.0, y), 0.01);
    EXPECT_DOUBLE_EQ(c.forward_speed_mps, 1.0);
    // Right of the path (y < 0): turn left, counter-clockwise: the right wheels run faster.
    const double right_minus_left = c.wheel_radps[1] - c.wheel_radps[0];
    EXPECT_GT(y < 0 ? right_minus_left : -right_minus_left, 0.1) << y;
    EXPECT_DOUBLE_EQ(c.wheel_radps[0], c.wheel_radps[2]);
  }
}

TEST(UgvPilot, SlowsIntoTheLastWaypoint) {
  Flat f;
  VehicleSpec s;
  s.params = UgvParams{};
  UgvPilot pilot(f.surface, EastLeg(s));
  EXPECT_NEAR(pilot.Control(EastFacingAt(14.5, 0.0), 0.01).forward_speed_mps, 0.6 * 0.5 + 0.05, 1e-9);
}

// Holding at the start, the wheels are held still whatever yaw rate the pilot
// is told: a yaw-rate feedback at zero speed dithered them on the gyro's
// noise, and the on-board stack took the dither for motion. Driving, the same
// feedback still acts.
TEST(UgvPilot, HoldingItHoldsItsWheelsStillWhateverItIsTold) {
  Flat f;
  VehicleSpec s;
  s.params = UgvParams{};
  s = EastLeg(s);
  FollowedState turning = EastFacingAt(0.0, 0.0);
  turning.w_WB_W = Eigen::Vector3d(0.0, 0.0, 0.05);
  s.mission.front().hold_s = 5.0;
  const UgvCommand held = UgvPilot(f.surface, s).Control(turning, 0.01);
  EXPECT_EQ(held.forward_speed_mps, 0.0);
  for (const double w : held.wheel_radps) EXPECT_EQ(w, 0.0);
  s.mission.front().hold_s = 0.0;
  const UgvCommand driving = UgvPilot(f.surface, s).Control(turning, 0.01);
  EXPECT_GT(driving.wheel_radps[0] - driving.wheel_radps[1], 0.01);  // turning back clockwise
}

TEST(QuadrotorPilot, AtItsTargetAndAtRestItCommandsHoverOnEveryRotor) {
  Flat f;
  VehicleSpec s;
  s.params = QuadrotorPreset("mars_quad");
  s.mission = {{Eigen::Vector2d(0, 0), 1.0, 5.0}};  // a single waypoint: hold there
  const double g = core::Mars().surface_gravity_mps2, rho = 0.015;
  QuadrotorPilot pilot(f.surface, s, g, rho);
  const std::array<double, 4> w = pilot.Control(EastFacingAt(0, 0, 5.0), 0.002);
  const RotorModel rotors{std::get<QuadrotorParams>(s.params), rho};
  const double hover = rotors.SpeedForThrust(std::get<QuadrotorParams>(s.params).mass_kg * g / 4.0);
  for (double wi : w) EXPECT_NEAR(wi, hover, 1e-6 * hover);
}

TEST(QuadrotorPilot, ClimbsWhenToldItIsBelowItsTarget) {
  Flat f;
  VehicleSpec s;
  s.params = QuadrotorPreset("mars_quad");
  s.mission = {{Eigen::Vector2d(0, 0), 1.0, 5.0}};
  const double g = core::Mars().surface_gravity_mps2, rho = 0.015;
  QuadrotorPilot low(f.surface, s, g, rho), high(f.surface, s, g, rho);
  const auto sum = [](const std::array<double, 4>& w) { return std::accumulate(w.begin(), w.end(), 0.0); };
  EXPECT_GT(sum(low.Control(EastFacingAt(0, 0, 4.0), 0.002)), sum(high.Control(EastFacingAt(0, 0, 6.0), 0.002)));
}

// On its feet with a first leg straight up: holding at the start (an INS
// aligning) it stays on the ground with its rotors stopped, wherever the
// estimate it is given puts it (hover thrust steered by an estimate still
// aligning tipped it over on sloping ground); without the hold it climbs.
TEST(QuadrotorPilot, HoldingAtTheStartItStaysWhereItStarts) {
  Flat f;
  VehicleSpec s;
  s.params = QuadrotorPreset("mars_quad");
  const double g = core::Mars().surface_gravity_mps2, rho = 0.015;
  const RotorModel rotors{std::get<QuadrotorParams>(s.params), rho};
  const double hover = rotors.SpeedForThrust(std::get<QuadrotorParams>(s.params).mass_kg * g / 4.0);
  const auto sum = [](const std::array<double, 4>& w) { return std::accumulate(w.begin(), w.end(), 0.0); };
  const double on_feet = 0.5 * std::get<QuadrotorParams>(s.params).body_size_m.z() + 0.02;
  for (const double hold_s : {5.0, 0.0}) {
    s.mission = {{Eigen::Vector2d(0, 0), 1.0, 0.0, hold_s}, {Eigen::Vector2d(0, 0), 1.0, 10.0}};
    QuadrotorPilot pilot(f.surface, s, g, rho);
    const double thrust = sum(pilot.Control(EastFacingAt(0, 0, on_feet), 0.002));
    if (hold_s > 0.0) {
      EXPECT_EQ(thrust, 0.0) << "holding at the start, its rotors stay stopped";
      FollowedState off = EastFacingAt(0.4, -0.3, on_feet);
      off.X_WB.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()).toRotationMatrix() * off.X_WB.linear();
      for (const double w : pilot.Control(off, 0.002)) EXPECT_EQ(w, 0.0);
    } else {
      EXPECT_GT(thrust, 4.0 * hover * 1.01) << "no hold: it climbs the first leg";
    }
  }
}

}  // namespace marssim::vehicles
