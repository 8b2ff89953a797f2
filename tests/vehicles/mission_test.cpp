// Missions: where a vehicle starts, and how its progress along the legs,
// holds and cross-track statistics follow the positions it is given.
#include "marssim/vehicles/mission.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "marssim/core/rotation.hpp"

namespace marssim::vehicles {
namespace {

/// A 20 m square grid at 0.1 m: flat, or sloping up toward the north by `slope_deg`.
terrain::HeightGrid Plane(double slope_deg = 0.0) {
  terrain::HeightGrid g(201, 201, terrain::GridGeoref{-10.0, -10.0, 0.1, 0.1, ""}, 0.0);
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) g.at(i, j) = static_cast<float>(std::tan(core::DegToRad(slope_deg)) * g.north_m(j));
  return g;
}

struct Ground {
  terrain::HeightGrid grid;
  core::MapFrame frame;  // origin at (0, 0, 0): W is the grid's own axes
  TerrainSurface surface{grid, frame};
  explicit Ground(double slope_deg = 0.0) : grid(Plane(slope_deg)) {}
};

VehicleSpec EastThenNorth(double hold_s = 0.0) {
  VehicleSpec s;
  s.name = "ugv";
  s.params = UgvParams{};
  s.mission = {{Eigen::Vector2d(0, 0)}, {Eigen::Vector2d(4, 0), 0.5, 0.0, hold_s}, {Eigen::Vector2d(4, 3), 0.8}};
  return s;
}

}  // namespace

TEST(MissionProgress, LegsAdvanceAtEachEndAndTheSpeedIsTheLegs) {
  Ground g;
  MissionProgress p(g.surface, EastThenNorth());
  double s;
  EXPECT_DOUBLE_EQ(p.Advance(Eigen::Vector3d(1, 0, 0), 0.01, 0.15, &s), 0.5);
  EXPECT_EQ(p.leg(), 0u);
  EXPECT_NEAR(s, 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(p.Advance(Eigen::Vector3d(3.9, 0, 0), 0.01, 0.15, &s), 0.8);  // within 0.15 m: the next leg
  EXPECT_EQ(p.leg(), 1u);
  EXPECT_TRUE(p.on_last_leg());
  EXPECT_DOUBLE_EQ(p.Advance(Eigen::Vector3d(4, 2.95, 0), 0.01, 0.15, &s), 0.0);
  EXPECT_TRUE(p.done());
}

TEST(MissionProgress, AHoldStopsTheVehicleForItsDuration) {
  Ground g;
  MissionProgress p(g.surface, EastThenNorth(0.05));
  double s;
  p.Advance(Eigen::Vector3d(4, 0, 0), 0.01, 0.15, &s);
  EXPECT_TRUE(p.holding());
  int held = 0;
  while (p.Advance(Eigen::Vector3d(4, 0, 0), 0.01, 0.15, &s) == 0.0 && held < 100) ++held;
  EXPECT_EQ(held, 5);  // 0.05 s at 0.01 s per call, then the second leg at 0.8 m/s
  EXPECT_EQ(p.leg(), 1u);
}

// A hold on the first waypoint is a wait at the start: the first leg follows it.
TEST(MissionProgress, AHoldOnTheFirstWaypointWaitsAtTheStart) {
  Ground g;
  VehicleSpec spec = EastThenNorth();
  spec.mission.front().hold_s = 0.05;
  MissionProgress p(g.surface, spec);
  EXPECT_TRUE(p.holding());
  double s;
  int held = 0;
  while (p.Advance(Eigen::Vector3d(0, 0, 0), 0.01, 0.15, &s) == 0.0 && held < 100) ++held;
  EXPECT_EQ(held, 5);
  EXPECT_EQ(p.leg(), 0u);  // then the first leg at its speed
  EXPECT_DOUBLE_EQ(p.Advance(Eigen::Vector3d(1, 0, 0), 0.01, 0.15, &s), 0.5);
}

TEST(MissionProgress, CrossTrackIsTheDistanceOfTheGivenPositionsFromThePath) {
  Ground g;
  MissionProgress p(g.surface, EastThenNorth());
  double s;
  p.Advance(Eigen::Vector3d(1, 0.3, 0), 0.01, 0.15, &s);
  p.Advance(Eigen::Vector3d(2, -0.4, 0), 0.01, 0.15, &s);
  EXPECT_NEAR(p.cross_track_max_m(), 0.4, 1e-12);
  EXPECT_NEAR(p.cross_track_rms_m(), std::sqrt((0.09 + 0.16) / 2.0), 1e-12);
}

TEST(StartPose, AUgvSettlesOnThePlaneUnderItsWheels) {
  Ground g(10.0);
  const VehicleSpec spec = EastThenNorth();
  EXPECT_NEAR(UgvStartSlopeDeg(g.surface, spec), 10.0, 1e-6);
  VehicleSpec north = spec;
  north.start_yaw_rad = 0.0;  // facing up the slope: nose up
  const Eigen::Vector3d ypr_N = core::YawPitchRollFromRotation(core::MapFrame::R_NM() * UgvStartPose(g.surface, north, UgvParams{}).linear());
  EXPECT_NEAR(core::RadToDeg(ypr_N[1]), 10.0, 1e-6);
  EXPECT_NEAR(ypr_N[2], 0.0, 1e-9);
}

TEST(StartPose, AQuadrotorAboveItsAglStartsLevelAndAirborne) {
  Ground g(10.0);
  VehicleSpec s;
  s.params = QuadrotorPreset("mars_quad");
  s.mission = {{Eigen::Vector2d(0, 2), 2.0, 5.0}};
  EXPECT_TRUE(StartsAirborne(s));
  const QuadrotorParams& p = std::get<QuadrotorParams>(s.params);
  const Eigen::Isometry3d X = QuadrotorStartPose(g.surface, s, p);
  EXPECT_NEAR(X.linear().col(2).z(), -1.0, 1e-12);  // body z (down) points down
  const double ground = *g.surface.Height(0, 2);
  EXPECT_NEAR(X.translation().z() - ground, 5.0 + 0.5 * p.body_size_m.z() + 0.02, 1e-9);  // agl to the feet's clearance
  s.mission.front().agl_m = 0.0;
  EXPECT_FALSE(StartsAirborne(s));
}

}  // namespace marssim::vehicles
