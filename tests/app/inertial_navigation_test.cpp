// The simulated IMU and the on-board INS agree: with ideal sensors, dead
// reckoning alone follows the truth the physics made. (Ideal: `errors: false`.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "course_200m.hpp"
#include "inertial_sensors.hpp"
#include "marssim/core/rotation.hpp"
#include "marssim/estimation/strapdown_ins.hpp"
#include "marssim/vehicles/fleet.hpp"

namespace marssim::app {
namespace {

/// The ideal ADIS16488 at 200 Hz, its case 0.2 m ahead of, 0.1 m right of and
/// 0.15 m above the body origin and turned 90° about z (a lever arm and axes that
/// are not the body's).
sensors::ImuConfig IdealImu() {
  sensors::ImuConfig c;
  c.model = sensors::ImuPreset("adis16488");
  c.errors = false;
  c.X_BU.translation() = Eigen::Vector3d(0.2, 0.1, -0.15);
  c.X_BU.linear() = core::RotZ(1.5707963267948966);
  return c;
}

/// Dead reckoning along `truth` from its first pose, with ideal IMU samples as
/// the stack sees them: rates averaged over each output period, times the period.
/// Returns the body pose X_NB the INS ends with.
Eigen::Isometry3d DeadReckon(const std::vector<vehicles::Waypoint>& truth, const core::LocalGravity& gravity) {
  const sensors::ImuConfig config = IdealImu();
  VehicleKinematics kinematics(gravity, config.X_BU.translation());
  kinematics.Update(vehicles::Trajectory(truth), true);
  sensors::Imu imu(config, core::RandomStream(1));
  const Eigen::Isometry3d X_NU0 = truth.front().X_NB * config.X_BU;
  const Eigen::Vector3d v0 = (truth[1].X_NB * config.X_BU.translation() - X_NU0.translation()) /
                             core::ToSeconds(truth[1].t - truth[0].t);
  estimation::StrapdownIns ins(gravity, {Eigen::Quaterniond(X_NU0.linear()), v0, X_NU0.translation()});
  const double period_s = core::ToSeconds(imu.output_period());
  for (core::Time t = imu.output_period(); t <= truth.back().t; t += imu.output_period()) {
    const sensors::ImuReading r = imu.Sample(t, [&](core::Time ti) { return kinematics.At(ti); });
    ins.Propagate({r.gyro_radps * period_s, r.accel_mps2 * period_s, period_s});
  }
  Eigen::Isometry3d X_NU = Eigen::Isometry3d::Identity();
  X_NU.linear() = ins.state().q_NU.toRotationMatrix();
  X_NU.translation() = ins.state().p_OU_N;
  return X_NU * config.X_BU.inverse();
}

}  // namespace

TEST(InertialNavigation, AtRestOnMarsForTenMinutesTheInsStaysWithinAMillimetreAndAMicroradian) {
  const core::LocalGravity gravity(core::Mars(), core::DegToRad(12.6), -3000.0);  // Ares4's latitude and depth
  vehicles::Waypoint still{0, Eigen::Isometry3d::Identity()};
  still.X_NB.linear() = core::RotationFromYawPitchRoll(0.8, 0.04, -0.02);
  still.X_NB.translation() = Eigen::Vector3d(3.0, -2.0, 0.5);
  std::vector<vehicles::Waypoint> truth;
  for (int k = 0; k <= 600 * 500; ++k) {
    still.t = core::FromSeconds(k / 500.0);
    truth.push_back(still);
  }
  const Eigen::Isometry3d X_NB = DeadReckon(truth, gravity);
  const double position = (X_NB.translation() - still.X_NB.translation()).norm();
  const double attitude = Eigen::AngleAxisd(X_NB.linear().transpose() * still.X_NB.linear()).angle();
  std::printf("10 min at rest: %.3g m, %.3g rad\n", position, attitude);
  EXPECT_LT(position, 1e-3);
  EXPECT_LT(attitude, 1e-6);
}

// The physics issue's 200 m course (a 50 m square on cratered, rocky Mars
// terrain, driven by truth): the INS alone ends within 0.2 % of the distance.
TEST(InertialNavigation, OnThe200mCourseIdealDeadReckoningEndsWithinTwoTenthsOfAPercentOfTheDistance) {
  const terrain::HeightGrid grid = testing::CourseTerrain();
  const core::MapFrame frame(Eigen::Vector3d(grid.east_m(grid.width() / 2), grid.north_m(grid.height() / 2), 0.0));
  vehicles::PhysicsWorld world(grid, frame, core::Mars());
  vehicles::VehicleSpec s;
  s.name = "ugv";
  s.params = vehicles::UgvParams{};
  s.mission = testing::CourseMission();
  const auto runs = vehicles::SimulateMissions(world, {s}, 480.0, 500.0);
  ASSERT_TRUE(runs[0].faults.empty()) << runs[0].faults[0].what;
  const std::vector<vehicles::Waypoint>& truth = runs[0].truth;
  double distance = 0.0;
  for (std::size_t k = 1; k < truth.size(); ++k) distance += (truth[k].X_NB.translation() - truth[k - 1].X_NB.translation()).norm();
  const Eigen::Isometry3d X_NB = DeadReckon(truth, core::LocalGravity(core::Mars(), 0.3, 0.0));
  const double error = (X_NB.translation() - truth.back().X_NB.translation()).norm();
  std::printf("200 m course: %.1f m driven, INS error %.3f m (%.3f %%)\n", distance, error, 100 * error / distance);
  EXPECT_GT(distance, 195.0);
  EXPECT_LT(error, 0.002 * distance);
}

}  // namespace marssim::app
