#pragma once
// The physics issue's 200 m course: a 50 m square on generated, cratered and
// rocky Mars terrain, driven once around from its south-west corner at 0.5 m/s.
// Shared by the vehicle tests and the navigation tests that ride it.
#include <vector>

#include "marssim/terrain/procedural.hpp"
#include "marssim/vehicles/mission.hpp"

namespace marssim::testing {

inline terrain::HeightGrid CourseTerrain() {
  terrain::TerrainGeneration c;
  c.size_x_m = c.size_y_m = 80.0;
  c.resolution_m = 0.2;
  c.detail.seed = 5;
  c.detail.crater_density_per_km2 = 400;
  c.detail.rock_area_fraction = 0.02;
  c.detail.roughness_rms_m = 0.03;
  return terrain::GenerateTerrain(c);
}

inline std::vector<vehicles::MissionWaypoint> CourseMission() {
  using vehicles::MissionWaypoint;
  return {MissionWaypoint{Eigen::Vector2d(-25, -25)}, MissionWaypoint{Eigen::Vector2d(-25, 25), 0.5},
          MissionWaypoint{Eigen::Vector2d(25, 25), 0.5}, MissionWaypoint{Eigen::Vector2d(25, -25), 0.5},
          MissionWaypoint{Eigen::Vector2d(-25, -25), 0.5}};
}

}  // namespace marssim::testing
