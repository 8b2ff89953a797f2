// Vehicle physics: a UGV settling on slopes and steps, driving a course,
// refusing to climb what it cannot; quadrotors hovering on two planets.
#include "marssim/vehicles/fleet.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/atmosphere.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/rotation.hpp"
#include "course_200m.hpp"

namespace marssim::vehicles {
namespace {

using core::DegToRad;

/// A plane tilted by `slope_deg` about the horizontal axis at `axis_deg` from east.
terrain::HeightGrid TiltedPlane(double slope_deg, double axis_deg, double size = 40.0) {
  const int n = static_cast<int>(size / 0.1) + 1;
  terrain::HeightGrid g(n, n, terrain::GridGeoref{0, 0, 0.1, 0.1, ""}, 0.0);
  const double t = std::tan(DegToRad(slope_deg)), a = DegToRad(axis_deg);
  // Gradient perpendicular to the tilt axis.
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = i * 0.1 - 0.5 * size, y = j * 0.1 - 0.5 * size;
      g.at(i, j) = static_cast<float>(t * (-std::sin(a) * x + std::cos(a) * y));
    }
  return g;
}

struct Scene {
  terrain::HeightGrid grid;
  core::MapFrame frame;
  PhysicsWorld world;
  Scene(terrain::HeightGrid g, const core::Planet& planet)
      : grid(std::move(g)), frame(Eigen::Vector3d(grid.east_m(grid.width() / 2), grid.north_m(grid.height() / 2), 0.0)),
        world(grid, frame, planet) {}
};

VehicleSpec ParkedUgv(double yaw_deg = 0.0) {
  VehicleSpec s;
  s.name = "ugv";
  s.params = UgvParams{};
  s.start_yaw_rad = DegToRad(yaw_deg);
  s.mission = {MissionWaypoint{}};
  return s;
}

/// Roll and pitch (ZYX Euler of R_NB) of the last truth sample.
Eigen::Vector3d FinalYpr(const VehicleRun& run) { return core::YawPitchRollFromRotation(run.truth.back().X_NB.linear()); }

}  // namespace

class SettleOnSlope : public ::testing::TestWithParam<double> {};

TEST_P(SettleOnSlope, RollAndPitchMatchTheTenDegreePlane) {
  const double axis = GetParam();
  Scene scene(TiltedPlane(10.0, axis), core::Mars());
  const auto runs = SimulateMissions(scene.world, {ParkedUgv(0.0)}, 5.0, 1000.0);
  ASSERT_TRUE(runs[0].faults.empty()) << runs[0].faults[0].what;
  // The plane's normal in N gives the attitude a resting body must take (yaw 0: facing north).
  const double t = std::tan(DegToRad(10.0)), a = DegToRad(axis);
  const double dh_de = -std::sin(a) * t, dh_dn = std::cos(a) * t;
  const double pitch = std::atan(dh_dn);                          // nose north, up the slope if positive
  const double roll = std::atan(-dh_de * std::cos(pitch));        // right (east) side down if positive
  const Eigen::Vector3d ypr = FinalYpr(runs[0]);
  std::printf("axis %3.0f°: pitch %.3f° (plane %.3f°), roll %.3f° (plane %.3f°)\n", axis, core::RadToDeg(ypr[1]),
              core::RadToDeg(pitch), core::RadToDeg(ypr[2]), core::RadToDeg(roll));
  EXPECT_NEAR(core::RadToDeg(ypr[1]), core::RadToDeg(pitch), 0.3);
  EXPECT_NEAR(core::RadToDeg(ypr[2]), core::RadToDeg(roll), 0.3);
  // And it stays put: no creep down the slope.
  const Eigen::Vector3d moved = runs[0].truth.back().X_NB.translation() - runs[0].truth[2000].X_NB.translation();
  EXPECT_LT(moved.norm(), 0.005);
}

INSTANTIATE_TEST_SUITE_P(Axes, SettleOnSlope, ::testing::Values(0.0, 45.0, 90.0, 135.0));

TEST(Ugv, OneWheelOnATenCentimetreStep) {
  terrain::HeightGrid g = TiltedPlane(0.0, 0.0);
  // A block under the front-left wheel (facing north: front-left is north-west of the centre).
  const UgvParams p;
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      const double x = i * 0.1 - 20.0, y = j * 0.1 - 20.0;
      if (x < -0.5 * p.track_m + 0.15 && x > -0.5 * p.track_m - 0.25 && y > 0.5 * p.wheelbase_m - 0.2 && y < 0.5 * p.wheelbase_m + 0.25)
        g.at(i, j) = 0.10f;
    }
  Scene scene(std::move(g), core::Mars());
  const auto runs = SimulateMissions(scene.world, {ParkedUgv(0.0)}, 5.0, 1000.0);
  const Eigen::Vector3d ypr = FinalYpr(runs[0]);
  // Four equal springs: the chassis takes the least-squares plane of the four
  // contact heights, i.e. half the step across the wheelbase and across the track.
  const double pitch = core::RadToDeg(std::atan(0.05 / p.wheelbase_m));
  const double roll = core::RadToDeg(std::atan(0.05 / p.track_m));  // left side up: right side down, positive
  std::printf("step: pitch %.3f° (geometry %.3f°), roll %.3f° (geometry %.3f°)\n", core::RadToDeg(ypr[1]), pitch,
              core::RadToDeg(ypr[2]), roll);
  EXPECT_NEAR(core::RadToDeg(ypr[1]), pitch, 0.5);
  EXPECT_NEAR(core::RadToDeg(ypr[2]), roll, 0.5);
}

TEST(Quadrotor, HoverThrustEqualsWeightAndRotorSpeedScalesAsSqrtGOverRho) {
  double omega[2];
  int k = 0;
  for (const core::Planet* planet : {&core::Earth(), &core::Mars()}) {
    Scene scene(TiltedPlane(0.0, 0.0), *planet);
    VehicleSpec s;
    s.name = "quad";
    s.params = QuadrotorPreset("mars_quad");
    s.mission = {MissionWaypoint{Eigen::Vector2d::Zero(), 1.0, 3.0, 0.0}};
    const auto runs = SimulateMissions(scene.world, {s}, 8.0, 1000.0);
    ASSERT_TRUE(runs[0].faults.empty());
    const auto& row = runs[0].states.rows.back();
    const double thrust = row[5] + row[6] + row[7] + row[8];
    const double weight = std::get<QuadrotorParams>(s.params).mass_kg * planet->surface_gravity_mps2;
    omega[k++] = 0.25 * (row[1] + row[2] + row[3] + row[4]);
    std::printf("%s: hover thrust %.4f N, weight %.4f N, rotor %.1f rad/s\n", planet->name.c_str(), thrust, weight,
                omega[k - 1]);
    EXPECT_NEAR(thrust, weight, 0.01 * weight);
  }
  const double rho_e = core::Atmosphere(core::Earth(), 0).density_kgpm3, rho_m = core::Atmosphere(core::Mars(), 0).density_kgpm3;
  const double expected = std::sqrt((core::Mars().surface_gravity_mps2 / rho_m) / (core::Earth().surface_gravity_mps2 / rho_e));
  EXPECT_NEAR(omega[1] / omega[0], expected, 0.01 * expected);
}

TEST(Quadrotor, PelicanOnMarsIsRefusedWithItsThrustToWeight) {
  const double rho = core::Atmosphere(core::Mars(), 0).density_kgpm3;
  const QuadrotorParams pelican = QuadrotorPreset("pelican");
  EXPECT_NEAR(pelican.ThrustToWeight(core::Mars(), rho) / pelican.ThrustToWeight(core::Earth(), 1.225), 0.032, 0.002);
  try {
    pelican.Validate("uav", core::Mars(), rho);
    FAIL() << "a Pelican must not fly on Mars";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("thrust-to-weight is 0.0"), std::string::npos) << e.what();
  }
  EXPECT_GE(QuadrotorPreset("mars_quad").ThrustToWeight(core::Mars(), rho), 1.5);
}

TEST(Ugv, ReportsASlopeItCannotClimbAndClimbsTwentyDegrees) {
  for (double slope : {20.0, 40.0}) {
    Scene scene(TiltedPlane(slope, 0.0, 30.0), core::Mars());
    VehicleSpec s = ParkedUgv(0.0);
    s.mission.push_back(MissionWaypoint{Eigen::Vector2d(0, 8), 0.5, 0, 0});
    const auto runs = SimulateMissions(scene.world, {s}, 30.0, 1000.0);
    if (slope == 20.0) {
      EXPECT_TRUE(runs[0].faults.empty()) << runs[0].faults[0].what;
      EXPECT_TRUE(runs[0].figures.mission_complete);
    } else {
      ASSERT_EQ(runs[0].faults.size(), 1u);
      EXPECT_NE(runs[0].faults[0].what.find("cannot climb"), std::string::npos) << runs[0].faults[0].what;
      std::printf("40°: %s at t = %.1f s\n", runs[0].faults[0].what.c_str(), runs[0].faults[0].t_s);
    }
  }
}

TEST(Ugv, StaysUprightAcrossATwentyDegreeSlopeAndReportsTippingOnSixtyFive) {
  {
    Scene scene(TiltedPlane(20.0, 0.0, 30.0), core::Mars());  // rises to the north
    VehicleSpec s = ParkedUgv(90.0);                          // drive east, along the contour
    s.mission.push_back(MissionWaypoint{Eigen::Vector2d(8, 0), 0.5, 0, 0});
    const auto runs = SimulateMissions(scene.world, {s}, 25.0, 500.0);
    EXPECT_TRUE(runs[0].faults.empty()) << runs[0].faults[0].what;
    EXPECT_TRUE(runs[0].figures.mission_complete);
    EXPECT_LE(runs[0].figures.cross_track_rms_m, 0.3);
  }
  Scene scene(TiltedPlane(65.0, 0.0, 30.0), core::Mars());
  const auto runs = SimulateMissions(scene.world, {ParkedUgv(90.0)}, 2.0, 500.0);
  ASSERT_EQ(runs[0].faults.size(), 1u);
  EXPECT_NE(runs[0].faults[0].what.find("tipped over"), std::string::npos) << runs[0].faults[0].what;
}

TEST(Ugv, SkidSteerTurnsWithTheSpeedDifference) {
  const UgvParams p;
  const auto w = SkidSteerWheelSpeeds(p, 0.5, 0.2);
  EXPECT_DOUBLE_EQ(w[0], w[2]);
  EXPECT_DOUBLE_EQ(w[1], w[3]);
  EXPECT_GT(w[1], w[0]);  // counter-clockwise: the right side runs faster
  EXPECT_NEAR(0.5 * (w[0] + w[1]) * p.wheel_radius_m, 0.5, 1e-12);
}

TEST(Ugv, DrivesA200mCourseOnMarsTerrainWithin30cmCrossTrackRms) {
  Scene scene(testing::CourseTerrain(), core::Mars());
  VehicleSpec s = ParkedUgv(0.0);
  s.mission = testing::CourseMission();
  const auto runs = SimulateMissions(scene.world, {s}, 480.0, 500.0);
  ASSERT_TRUE(runs[0].faults.empty()) << runs[0].faults[0].what;
  std::printf("course: cross-track RMS %.3f m, max %.3f m, energy %.0f J, complete %d\n", runs[0].figures.cross_track_rms_m,
              runs[0].figures.cross_track_max_m, runs[0].figures.energy_j, runs[0].figures.mission_complete);
  EXPECT_TRUE(runs[0].figures.mission_complete);
  EXPECT_LE(runs[0].figures.cross_track_rms_m, 0.3);
}

TEST(Ugv, DrivingOffTheDemIsAReportedFaultAndTheVehicleStops) {
  Scene scene(TiltedPlane(0.0, 0.0, 10.0), core::Mars());
  VehicleSpec s = ParkedUgv(0.0);
  s.mission.push_back(MissionWaypoint{Eigen::Vector2d(0, 4.95), 0.5, 0, 0});  // the DEM ends at 5 m
  const auto runs = SimulateMissions(scene.world, {s}, 20.0, 500.0);
  ASSERT_EQ(runs[0].faults.size(), 1u);
  EXPECT_NE(runs[0].faults[0].what.find("left the DEM"), std::string::npos) << runs[0].faults[0].what;
  // Stopped where it was: the pose no longer changes.
  const auto& last = runs[0].truth.back().X_NB.translation();
  EXPECT_LT((last - runs[0].truth[runs[0].truth.size() - 100].X_NB.translation()).norm(), 1e-9);
}

TEST(Quadrotor, SameMissionTwiceGivesIdenticalTruth) {
  std::vector<Waypoint> truth[2];
  for (auto& t : truth) {
    Scene scene(TiltedPlane(0.0, 0.0), core::Mars());
    VehicleSpec s;
    s.name = "quad";
    s.params = QuadrotorPreset("mars_quad");
    s.mission = {MissionWaypoint{Eigen::Vector2d(-5, 0), 2.0, 4.0}, MissionWaypoint{Eigen::Vector2d(5, 3), 2.0, 6.0}};
    t = SimulateMissions(scene.world, {s}, 6.0, 500.0)[0].truth;
  }
  ASSERT_EQ(truth[0].size(), truth[1].size());
  for (std::size_t k = 0; k < truth[0].size(); ++k) {
    ASSERT_TRUE(truth[0][k].X_NB.matrix() == truth[1][k].X_NB.matrix()) << k;
  }
}

/// Heading from north toward east, in [−90°, 270°), so that north and south lanes
/// and the turns between them read without a wrap.
double HeadingDeg(const Waypoint& w) {
  const double yaw = core::RadToDeg(core::YawPitchRollFromRotation(w.X_NB.linear())[0]);
  return yaw < -90.0 ? yaw + 360.0 : yaw;
}

// A lawnmower's lane change: north, a short leg east, then south. The yaw
// torque is capped (the rotors' drag torque is small), and a PD loop under the
// cap swung 60° past its heading; the velocity loop's integral, run on through
// the turn's saturated tilt, wound up and weaved the vehicle ±2 m about its
// next lane. Both stay settled now.
TEST(Quadrotor, TurnsOntoItsNextLaneWithoutOvershootingTheHeadingOrTheLane) {
  Scene scene(TiltedPlane(0.0, 0.0), core::Mars());
  VehicleSpec s;
  s.name = "quad";
  s.params = QuadrotorPreset("mars_quad");
  s.start_yaw_rad = 0.0;  // north
  s.mission = {MissionWaypoint{Eigen::Vector2d(-8, -15), 2.0, 5.0}, MissionWaypoint{Eigen::Vector2d(-8, 15), 2.0, 5.0},
               MissionWaypoint{Eigen::Vector2d(2, 15), 2.0, 5.0}, MissionWaypoint{Eigen::Vector2d(2, -15), 2.0, 5.0}};
  const VehicleRun run = SimulateMissions(scene.world, {s}, 60.0, 500.0)[0];
  ASSERT_TRUE(run.faults.empty());
  double lowest = 1e9, highest = -1e9, lane_error = 0.0;
  bool on_last_lane = false;
  for (const Waypoint& w : run.truth) {
    const double h = HeadingDeg(w);
    lowest = std::min(lowest, h);
    highest = std::max(highest, h);
    // N is north-east-down about the DEM's centre: the last lane runs at east 2 m.
    const Eigen::Vector3d p = w.X_NB.translation();
    on_last_lane = on_last_lane || h > 170.0;
    if (on_last_lane && p.x() < 8.0 && p.x() > -8.0) lane_error = std::max(lane_error, std::abs(p.y() - 2.0));
  }
  std::printf("heading %.2f° … %.2f°, largest cross-track on the last lane %.3f m\n", lowest, highest, lane_error);
  EXPECT_GT(lowest, -3.0);
  EXPECT_LT(highest, 183.0);
  EXPECT_TRUE(on_last_lane);
  EXPECT_LT(lane_error, 0.2);
}

TEST(Ugv, BadParametersNameTheVehicle) {
  UgvParams p;
  p.chassis_mass_kg = 0;
  EXPECT_THROW(p.Validate("rover1"), core::InputError);
  p = UgvParams{};
  p.max_wheel_torque_nm = 0;
  try {
    p.Validate("rover1");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle 'rover1': motor torque limit"), std::string::npos);
  }
}

}  // namespace marssim::vehicles

namespace marssim::vehicles {

// Wheel angles are what a UGV's encoders read: logged for the UGVs that ask
// only, and only from the step their reader still needs.
TEST(FleetLog, LogsWheelAnglesForTheUgvsThatAskOnlyAsFarBackAsTheirReaderNeeds) {
  Scene s(TiltedPlane(0.0, 0.0), core::Mars());
  VehicleSpec a = ParkedUgv(), b = ParkedUgv();
  a.name = "a";
  b.name = "b";
  a.mission = {MissionWaypoint{Eigen::Vector2d(-10, -5), 0.5}, MissionWaypoint{Eigen::Vector2d(10, -5), 0.5}};
  b.mission = {MissionWaypoint{Eigen::Vector2d(-10, 5), 0.5}, MissionWaypoint{Eigen::Vector2d(10, 5), 0.5}};
  Fleet fleet(s.world, {a, b}, 200.0);
  const core::Time end = core::FromSeconds(4.0);
  FleetLog log(fleet, end, {true, false});
  while (fleet.time() < end) {
    fleet.Step();
    log.Record(fleet);
    // A reader done with everything before 50 ms ago.
    log.DropWheelAnglesBefore(0, fleet.time() - core::FromSeconds(0.05));
  }
  EXPECT_TRUE(log.wheel_angles(1).t.empty());
  const WheelAngleLog& wheels = log.wheel_angles(0);
  // 50 ms at 200 Hz is 10 steps, and the one at or before the reader's time.
  ASSERT_EQ(wheels.t.size(), 11u);
  ASSERT_EQ(wheels.angle_rad.size(), wheels.t.size());
  EXPECT_EQ(wheels.t.front(), end - core::FromSeconds(0.05));
  EXPECT_EQ(wheels.t.back(), end);
  EXPECT_GT(wheels.angle_rad.back()[0], 1.0);  // it drove: 4 s at up to 0.5 m/s on wheels of ~0.1 m radius
  // Dropping before a time between two steps keeps the step before it.
  log.DropWheelAnglesBefore(0, end - core::FromSeconds(0.0125));
  EXPECT_EQ(log.wheel_angles(0).t.front(), end - core::FromSeconds(0.015));
}

}  // namespace marssim::vehicles

namespace marssim::vehicles {
namespace {

/// Runs `fleet` for `seconds` of physics steps.
void StepFor(Fleet& fleet, double seconds) {
  for (int k = 0; k < static_cast<int>(seconds * fleet.physics_rate_hz()); ++k) fleet.Step();
}

}  // namespace

TEST(Fleet, AnExternalCommandReplacesThePilotUntilWithdrawn) {
  Scene scene(TiltedPlane(0.0, 0.0, 30.0), core::Mars());
  VehicleSpec s = ParkedUgv(0.0);                                      // facing north
  s.mission.push_back(MissionWaypoint{Eigen::Vector2d(-8, 0), 0.5, 0, 0});  // the pilot would go west
  Fleet fleet(scene.world, {s}, 500.0);
  const Eigen::Vector3d start = fleet.Truth(0).X_WB.translation();
  ExternalCommand north{ExternalCommand::Kind::kBodyVelocity, {}, 0.5, 0.0};
  fleet.Command(0, north);
  StepFor(fleet, 4.0);
  const Eigen::Vector3d driven = fleet.Truth(0).X_WB.translation() - start;
  EXPECT_GT(driven.y(), 1.5);  // north, as commanded: 0.5 m/s less the spin-up
  EXPECT_LT(std::abs(driven.x()), 0.1);
  fleet.Command(0, std::nullopt);
  StepFor(fleet, 8.0);
  EXPECT_LT(fleet.Truth(0).X_WB.translation().x(), start.x() - 2.0);  // the pilot took it west again
  EXPECT_TRUE(fleet.faults(0).empty());
}

TEST(Fleet, ACommandThatDoesNotFitTheVehicleIsAnInputErrorNamingIt) {
  Scene scene(TiltedPlane(0.0, 0.0, 30.0), core::Mars());
  Fleet fleet(scene.world, {ParkedUgv(0.0)}, 500.0);
  const auto expect_refused = [&](ExternalCommand c, const std::string& what) {
    try {
      fleet.Command(0, c);
      FAIL() << what;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("vehicle 'ugv': " + what), std::string::npos) << e.what();
    }
  };
  expect_refused({ExternalCommand::Kind::kRotorSpeeds, {100, 100, 100, 100}}, "a UGV takes wheel speeds or a body velocity");
  expect_refused({ExternalCommand::Kind::kBodyVelocity, {}, 3.0, 0.0}, "speed 22.222 rad/s, expected one in [-12.0, 12.0]");
  expect_refused({ExternalCommand::Kind::kWheelSpeeds, {1, 1, 13, 1}}, "speed 13.000 rad/s, expected one in [-12.0, 12.0]");
  expect_refused({ExternalCommand::Kind::kWheelSpeeds, {1, std::nan(""), 1, 1}}, "speed nan rad/s");
}

}  // namespace marssim::vehicles
