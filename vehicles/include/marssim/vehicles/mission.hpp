#pragma once
#include <Eigen/Geometry>

#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "marssim/vehicles/physics_world.hpp"
#include "marssim/vehicles/quadrotor.hpp"
#include "marssim/vehicles/scripted_trajectory.hpp"
#include "marssim/vehicles/ugv.hpp"

namespace marssim::vehicles {

/// A mission leg's end: where to go (map axes, local: x east, y north, relative
/// to the scene origin), how fast, how high (UAV: above the terrain below the
/// waypoint) and how long to hold there.
struct MissionWaypoint {
  Eigen::Vector2d xy_T = Eigen::Vector2d::Zero();
  double speed_mps = 0.5;
  double agl_m = 0.0;
  double hold_s = 0.0;
};

struct VehicleSpec {
  std::string name;
  std::variant<UgvParams, QuadrotorParams> params;
  std::vector<MissionWaypoint> mission;  // the first is the start
  double start_yaw_rad = 0.0;            // heading, from north toward east
};

/// A runtime fault: reported with its time; the vehicle stops there, the run goes on.
struct VehicleFault {
  double t_s;
  std::string what;
};

/// What a vehicle did: truth at the physics rate, its wheel or rotor states
/// at 100 Hz, and the mission figures.
struct VehicleRun {
  std::vector<Waypoint> truth;            // X_NB, body forward-right-down, in N
  std::vector<std::string> state_header;  // columns of state_rows after t_s
  std::vector<std::vector<double>> state_rows;
  std::vector<VehicleFault> faults;
  double cross_track_rms_m = 0.0;
  double cross_track_max_m = 0.0;
  double energy_j = 0.0;
  bool mission_complete = false;
};

/// The steepest ground a UGV may start on: it rests on regolith (μ ≈ 0.7,
/// 35°) with margin. Scenes refuse steeper starts when they load.
constexpr double kMaxUgvStartSlopeDeg = 30.0;

/// Slope of the plane through the ground under a UGV's four wheels at its
/// mission start [deg], the plane it starts settled on.
double UgvStartSlopeDeg(const TerrainSurface& ground, const VehicleSpec& spec);

/// Flies and drives every vehicle of `specs` through its mission in one Bullet
/// world at `physics_rate_hz` for `duration_s`: UGVs with a pure-pursuit
/// path follower (look-ahead max(0.6 m, 1.5 s·v)) and yaw-rate feedback,
/// quadrotors with a cascaded position → velocity → attitude (geometric
/// control on SO(3), Lee et al. 2010) → rate → rotor-speed controller.
/// `progress`, when given, is called with the simulated time about once per simulated second.
std::vector<VehicleRun> SimulateMissions(PhysicsWorld& world, const std::vector<VehicleSpec>& specs, double duration_s,
                                         double physics_rate_hz,
                                         const std::function<void(double sim_s)>& progress = nullptr);

}  // namespace marssim::vehicles
